#!/usr/bin/env python3
"""A scene at other steps and rho_inf against a reference setting: copies of the
scene with `duration_s`, `dt_s` and `simulation.rho_infinity` set, each run by
`ahcsim run` (CPU by the process's own user + system time), and over the window
WINDOW_START..duration: the load heave std, the top tension's min, max and std,
the compensation efficiency 1 - std(load heave)/std(B heave), and Newton
iterations per step; each setting's figures relative to the reference's. Prints a
Markdown table (docs/contact.md "Speed", stop 36).

usage: step_compare.py BINARY SCENE DURATION_S WINDOW_START_S REF OTHER...
       where REF and each OTHER are DT_S:RHO_INF, e.g.
       step_compare.py ahcsim scenes/contact/ss3-55kN-ahc-drum-contact.toml 40 20 \
           0.001:0.8 0.005:0 0.01:0
"""

import csv
import json
import os
import re
import resource
import statistics as st
import subprocess
import sys
import tempfile


def run(binary, scene, duration, dt, rho, work):
    """Figures of one setting: (cpu s, dict of figures) over the window."""
    with open(scene) as f:
        text = f.read()
    text = re.sub(r"(?m)^duration_s = .*$", f"duration_s = {duration}", text, count=1)
    text = re.sub(r"(?m)^dt_s = .*$", f"dt_s = {dt}", text, count=1)
    text = re.sub(r"(?m)^rho_infinity = .*\n", "", text)
    text = re.sub(r"(?m)^\[simulation\]$", f"[simulation]\nrho_infinity = {rho}", text, count=1)
    # Relative paths in the scene stay valid: the copy sits beside it.
    copy = os.path.join(os.path.dirname(os.path.abspath(scene)), f".step-compare-{dt}-{rho}.toml")
    out = os.path.join(work, f"run-{dt}-{rho}")
    with open(copy, "w") as f:
        f.write(text)
    try:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([binary, "run", copy, "--out", out], check=True, capture_output=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    finally:
        os.remove(copy)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return cpu, figures(out)


def figures(out):
    t0 = WINDOW
    rows = [r for r in csv.DictReader(open(os.path.join(out, "timeseries.csv")))
            if float(r["time_s"]) >= t0 - 1e-9]
    z = [float(r["load_displacement_z_m"]) for r in rows]
    b = [float(r["b_heave_m"]) for r in rows]
    tension = [float(r["rope_tension_n"]) for r in rows]
    m = json.load(open(os.path.join(out, "summary.json")))["metrics"]
    return {
        "load heave std": st.pstdev(z),
        "tension min": min(tension),
        "tension max": max(tension),
        "efficiency": 1.0 - st.pstdev(z) / st.pstdev(b),
        "tension std": st.pstdev(tension),
        "it/step": m["line_solver_newton_iterations"] / m["line_solver_steps"],
    }


if __name__ == "__main__":
    if len(sys.argv) < 7:
        sys.exit(__doc__)
    binary, scene, duration, WINDOW = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    settings = [tuple(s.split(":")) for s in sys.argv[5:]]
    with tempfile.TemporaryDirectory() as work:
        results = [(s, *run(binary, scene, duration, s[0], s[1], work)) for s in settings]
    (_, ref_cpu, ref) = results[0]
    keys = ["load heave std", "tension min", "tension max", "efficiency", "tension std"]
    print(f"Reference dt {settings[0][0]} s, rho_inf {settings[0][1]}: CPU {ref_cpu:.2f} s, "
          + ", ".join(f"{k} {ref[k]:.6g}" for k in keys))
    print("\n| dt, rho_inf | CPU | it./step | " + " | ".join(keys) + " |")
    print("|---|---|---|" + "---|" * len(keys))
    for (dt, rho), cpu, f in results[1:]:
        rel = " | ".join(f"{100 * (f[k] / ref[k] - 1):+.2f} %" for k in keys)
        print(f"| {dt} s, {rho} | {cpu:.2f} s ({duration / cpu:.1f}x) | {f['it/step']:.2f} | {rel} |")
