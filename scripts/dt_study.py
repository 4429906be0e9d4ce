#!/usr/bin/env python3
"""Time step, substeps and PGS iterations against MoorDyn on the cross-check's
vertical line (docs/convergence.md, "Time step and substeps"): two of its original
cases (1000 m, 50 segments, 0.5 m / 5 s taut and 1.5 m / 3 s slack), ahcsim at
several rapier settings and at the implicit solvers' steps, MoorDyn at two of its
internal steps as the reference; figures over the cross-check's window. Prints a
Markdown table.

usage: dt_study.py AHCSIM_BINARY
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import moordyn_crosscheck as mc  # noqa: E402

# (dt, substeps, PGS iterations) of rapier's joints, or (dt, line solver).
SETTINGS = [
    (0.002, 8, 1),
    (0.005, 2, 1),
    (0.005, 2, 4),
    (0.005, 2, 6),
    (0.005, 1, 12),
    (0.0025, 1, 8),
    (0.002, 4, 2),
    (0.01, 2, 6),
    (0.002, "direct"),
    (0.01, "direct"),
    (0.02, "direct"),
    (0.002, "generalized-alpha"),
    (0.02, "generalized-alpha"),
]
CASES = ["0.5 m / 5.0 s", "1.5 m / 3.0 s"]
MOORDYN_DTM = [0.0005, 0.002]


def solver_key(setting):
    """A cross-check solver entry for `setting`: its key and table label."""
    if isinstance(setting[1], str):
        dt, solver = setting
        key = f"study-{solver}-{dt}"
        mc.SOLVER[key] = (key, solver, dt, solver, [])
        return key, f"{solver} | {1000 * dt:g} | — | —"
    dt, substeps, pgs = setting
    key = f"study-rapier-{dt}-{substeps}-{pgs}"
    mc.SOLVER[key] = (key, "rapier", dt, None, [])
    mc.RAPIER_SETTINGS[key] = (f'line_solver = "rapier"\nsubsteps = {substeps}\n'
                               f"pgs_iterations = {pgs}")
    return key, f"rapier | {1000 * dt:g} | {substeps} | {pgs}"


def row(case, label, figs, cpu, duration):
    return (f"| {case} | {label} | {1000 * cpu / duration:.1f} | {figs['max'] / 1e3:.2f} / "
            f"{figs['min'] / 1e3:.2f} | {figs['range']:.3f} |")


def main():
    binary = sys.argv[1]
    print("| Case | solver | dt (ms) | substeps | PGS | CPU ms per simulated s | top tension "
          "max / min (kN) | load heave range (m) |")
    print("|---|---|---|---|---|---|---|---|")
    for case in CASES:
        duration = mc.CASE[case].duration
        for setting in SETTINGS:
            key, label = solver_key(setting)
            figs, why, _, cpu = mc.ahcsim_run(binary, key, case)
            if figs is None:
                print(f"| {case} | {label} | — | {why} | — |")
            else:
                print(row(case, label, figs, cpu, duration))
        for dtm in MOORDYN_DTM:
            figs, _, cpu = mc.moordyn_run(case, dtm)
            print(row(case, f"MoorDyn | {1000 * dtm:g} (dtM) | | ", figs, cpu, duration))


if __name__ == "__main__":
    main()
