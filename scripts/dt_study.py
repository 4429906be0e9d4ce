#!/usr/bin/env python3
"""Time step, substeps and PGS iterations against MoorDyn on the cross-check's
vertical line (docs/convergence.md, "Time step and substeps"): 120 s of forced heave
at two amplitude/period pairs, ahcsim at several rapier settings, MoorDyn at two of
its time steps as the reference. Prints a Markdown table.

usage: dt_study.py AHCSIM_BINARY
"""

import csv
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import moordyn_crosscheck as mc  # noqa: E402

# (dt, substeps, PGS iterations, stabilization iterations)
SETTINGS = [
    (0.002, 8, 1, 1),
    (0.005, 2, 1, 1),
    (0.005, 2, 4, 1),
    (0.005, 2, 5, 1),
    (0.005, 2, 6, 1),
    (0.005, 1, 12, 1),
    (0.0025, 1, 8, 1),
    (0.002, 4, 2, 1),
    (0.01, 2, 6, 1),
]
MOORDYN_DTM = ["0.0005", "0.002"]


def main():
    binary = sys.argv[1]
    mc.DURATION = 120.0
    print("| Heave | dt (ms) | substeps | PGS | ms per simulated s | top tension max / min (kN) | load heave range (m) |")
    print("|---|---|---|---|---|---|---|")
    for amp, period in [(0.5, 5.0), (1.5, 3.0)]:
        for dt, ss, pgs, stab in SETTINGS:
            with tempfile.TemporaryDirectory() as w:
                scene = os.path.join(w, "s.toml")
                out_dt = 0.01 if abs(round(0.01 / dt) - 0.01 / dt) < 1e-9 else dt
                text = mc.SCENE.format(
                    duration=mc.DURATION, dt=dt, ramp=mc.RAMP, g=mc.G, rho=mc.RHO, amp=amp,
                    period=period, d=mc.D, area=mc.AREA, mu=mc.MU, length=mc.LENGTH,
                    seg=mc.LENGTH / mc.SEGMENTS, c=mc.C_JOINT, mass=mc.MASS, volume=mc.VOLUME,
                )
                text = text.replace(
                    "substeps = 8",
                    f"substeps = {ss}\npgs_iterations = {pgs}\nstabilization_iterations = {stab}",
                )
                text = text.replace(f"output_interval_s = {dt}", f"output_interval_s = {out_dt}")
                with open(scene, "w") as f:
                    f.write(text)
                start = time.perf_counter()
                r = subprocess.run([binary, "run", scene, "--out", os.path.join(w, "o")],
                                   capture_output=True, text=True)
                wall = time.perf_counter() - start
                label = f"| {amp} m / {period:g} s | {1000 * dt:g} | {ss} | {pgs} |"
                if r.returncode != 0:
                    print(f"{label} — | stopped: {r.stderr.strip().split('. Likely')[0]} | — |")
                    continue
                t, top, z = [], [], []
                with open(os.path.join(w, "o", "timeseries.csv")) as f:
                    for row in csv.DictReader(f):
                        t.append(float(row["time_s"]))
                        top.append(float(row["rope_tension_n"]))
                        z.append(float(row["load_displacement_z_m"]))
                hi, lo, rng = mc.figures(t, top, z)
                print(f"{label} {1000 * wall / mc.DURATION:.1f} | {hi / 1e3:.2f} / {lo / 1e3:.2f} | {rng:.3f} |")
        base = mc.MD_INPUT
        for dtm in MOORDYN_DTM:
            mc.MD_INPUT = base.replace("0.0005   dtM", f"{dtm}   dtM")
            with tempfile.TemporaryDirectory() as w:
                mc.TIMES["moordyn"] = 0.0
                hi, lo, rng = mc.figures(*mc.moordyn_case(w, amp, period))
            ms = 1000 * mc.TIMES["moordyn"] / mc.DURATION
            print(f"| {amp} m / {period:g} s | MoorDyn, dtM {1000 * float(dtm):g} ms | | | {ms:.1f} | {hi / 1e3:.2f} / {lo / 1e3:.2f} | {rng:.3f} |")
        mc.MD_INPUT = base

if __name__ == "__main__":
    main()
