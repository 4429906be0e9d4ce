#!/usr/bin/env python3
"""Time step, substeps and PGS iterations against MoorDyn on the cross-check's
vertical line (docs/convergence.md, "Time step and substeps"): 120 s of forced heave
at two amplitude/period pairs, ahcsim at several rapier settings, MoorDyn at two of
its time steps as the reference. Prints a Markdown table.

usage: dt_study.py AHCSIM_BINARY
"""

import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import moordyn_crosscheck as mc  # noqa: E402

# (dt, substeps, PGS iterations[, line solver]); stabilization iterations stay at 1.
SETTINGS = [
    (0.002, 8, 1),
    (0.005, 2, 1),
    (0.005, 2, 4),
    (0.005, 2, 5),
    (0.005, 2, 6),
    (0.005, 1, 12),
    (0.0025, 1, 8),
    (0.002, 4, 2),
    (0.01, 2, 6),
    # The direct line solver (backward Euler; substeps and PGS do not apply to it).
    (0.002, 1, 1, "direct"),
    (0.005, 1, 1, "direct"),
    (0.01, 1, 1, "direct"),
    (0.02, 1, 1, "direct"),
]
MOORDYN_DTM = ["0.0005", "0.002"]


def main():
    binary = sys.argv[1]
    mc.DURATION = 120.0
    print("| Heave | solver | dt (ms) | substeps | PGS | ms per simulated s | top tension max / min (kN) | load heave range (m) |")
    print("|---|---|---|---|---|---|---|---|")
    for amp, period in [(0.5, 5.0), (1.5, 3.0)]:
        for setting in SETTINGS:
            dt, ss, pgs, *solver = setting
            if solver:
                label = f"| {amp} m / {period:g} s | {solver[0]} | {1000 * dt:g} | — | — |"
            else:
                label = f"| {amp} m / {period:g} s | rapier | {1000 * dt:g} | {ss} | {pgs} |"
            with tempfile.TemporaryDirectory() as w:
                mc.TIMES["ahcsim"] = 0.0
                try:
                    hi, lo, rng = mc.figures(*mc.ahcsim_case(binary, w, amp, period, setting))
                except subprocess.CalledProcessError as e:
                    print(f"{label} — | stopped: {e.stderr.strip().split('. Likely')[0]} | — |")
                    continue
            ms = 1000 * mc.TIMES["ahcsim"] / mc.DURATION
            print(f"{label} {ms:.1f} | {hi / 1e3:.2f} / {lo / 1e3:.2f} | {rng:.3f} |")
        for dtm in MOORDYN_DTM:
            with tempfile.TemporaryDirectory() as w:
                mc.TIMES["moordyn"] = 0.0
                hi, lo, rng = mc.figures(*mc.moordyn_case(w, amp, period, dtm))
            ms = 1000 * mc.TIMES["moordyn"] / mc.DURATION
            print(f"| {amp} m / {period:g} s | MoorDyn | {1000 * float(dtm):g} (dtM) | | | {ms:.1f} | {hi / 1e3:.2f} / {lo / 1e3:.2f} | {rng:.3f} |")


if __name__ == "__main__":
    main()
