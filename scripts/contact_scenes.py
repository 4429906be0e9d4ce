#!/usr/bin/env python3
"""The contact scenes' tables of docs/contact.md ("Scenes"): every scene in
scenes/contact/ run as bundled (the generalized-α solve, dt 2 ms), at dt 1 and 5 ms,
and with the direct solve and rapier's at dt 2 ms. Each run is one `ahcsim run` process, one at a time
(the wall times are comparable). Prints a Markdown table.

usage: contact_scenes.py AHCSIM_BINARY [SCENE_NAME ...]
"""

import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = [("generalized-alpha", "0.002"), ("generalized-alpha", "0.001"),
         ("generalized-alpha", "0.005"), ("direct", "0.002"), ("rapier", "0.002")]


def run(binary, rel, solver, dt, work):
    src = os.path.join(ROOT, rel)
    text = open(src).read()
    text = re.sub(r"(?m)^dt_s = .*$", f"dt_s = {dt}", text, count=1)
    text = re.sub(r'(?m)^line_solver = .*$', f'line_solver = "{solver}"', text, count=1)
    # Beside the original, so that paths in the scene stay valid.
    copy = os.path.join(os.path.dirname(src), f".contact-scenes-{os.getpid()}.toml")
    out = os.path.join(work, f"{os.path.basename(rel)}-{solver}-{dt}")
    open(copy, "w").write(text)
    try:
        start = time.perf_counter()
        subprocess.run([binary, "run", copy, "--out", out], check=True, capture_output=True)
        wall = time.perf_counter() - start
    finally:
        os.remove(copy)
    rows = list(csv.DictReader(open(os.path.join(out, "timeseries.csv"))))[1:]
    summary = json.load(open(os.path.join(out, "summary.json")))
    m = summary["metrics"]
    tension = [float(r["rope_tension_n"]) for r in rows]
    lateral = max(float(r["rope_lateral_offset_m"]) for r in rows)
    escapes = f"{m['escape_events']:.0f}"
    if m.get("first_escape_time_s") is not None:
        escapes += (f", first {m['first_escape_time_s']:.2f} s (roll "
                    f"{abs(m['first_escape_ship_roll_rad']) * 57.29578:.1f}°, "
                    f"{m['first_escape_tension_before_n'] / 1e3:.1f} kN)")
    return (f"| {os.path.basename(rel)[:-5]} | {solver} | {float(dt) * 1e3:g} ms | "
            f"{min(tension) / 1e3:.1f}–{max(tension) / 1e3:.1f} kN | {escapes} | "
            f"{lateral * 1e3:.1f} mm | {m['slack_events']:.0f}, {m['snap_peak_n'] / 1e3:.1f} kN | "
            f"{summary['status']} | {wall:.1f} s |")


def main():
    binary = os.path.abspath(sys.argv[1])
    wanted = sys.argv[2:]
    scenes = sorted(f for f in os.listdir(os.path.join(ROOT, "scenes/contact"))
                    if f.endswith(".toml") and (not wanted or f[:-5] in wanted))
    print("| Scene | Solve | dt | Tension | Escapes | Max lateral offset | Slack events, snap peak | Status | Wall |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for f in scenes:
            for solver, dt in CASES:
                print(run(binary, f"scenes/contact/{f}", solver, dt, work), flush=True)


if __name__ == "__main__":
    main()
