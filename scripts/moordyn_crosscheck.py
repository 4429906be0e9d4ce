#!/usr/bin/env python3
"""Cross-check of ahcsim's flexible rope against MoorDyn v2 (PyPI `moordyn`).

A vertical 1000 m line of 32 mm wire with a 55 kN (submerged) load hangs from a
top point driven in heave, z = A sin(2 pi t / T). Both codes use the same line:
50 segments of 20 m, EA, mass, drag, and axial damping (ahcsim: c per joint;
MoorDyn: BA = c * segment length). MoorDyn starts with the line uniformly stretched
to the static stretch and settles with the top still before the forcing starts;
ahcsim starts in exact static equilibrium.

Compared over the last 40 s of a 60 s forcing: maximum and minimum top tension
and the load heave range. Writes a Markdown table; exits 1 if a case that is
expected to agree within its tolerance does not.

usage: moordyn_crosscheck.py AHCSIM_BINARY OUTPUT.md
"""

import collections
import csv
import importlib.metadata
import os
import subprocess
import sys
import tempfile
import time

import moordyn

LENGTH = 1000.0
SEGMENTS = 50
D = 0.032
AREA = 8.0425e-4
EA = 1.4e11 * AREA
MU = 4.1
MASS = 9071.62
VOLUME = 3.375
CDA_Z = 0.02 * 7.07
RHO, G = 1025.0, 9.81
C_JOINT = 1.0e4  # N s/m per joint (20 m of rope)
BA = C_JOINT * LENGTH / SEGMENTS
DT = 0.002
DURATION = 60.0
RAMP = 10.0  # amplitude ramp (smoothstep) at the start of the forcing
WINDOW = 20.0  # compare t in [WINDOW, DURATION]
SETTLE = 40.0

# (amplitude m, period s, tolerance on each compared figure or None: an open
# defect, not gated, NOTES below)
CASES = [
    (0.5, 8.0, 0.05),
    (0.5, 5.0, 0.05),
    (0.5, 3.0, 0.05),
    (0.5, 1.5, None),
    (1.5, 8.0, 0.05),
    (1.5, 5.0, 0.05),
    (1.5, 3.0, 0.05),
    (1.5, 1.5, None),
]

NOTES = """
Both codes use MoorDyn's slack convention here: a segment's spring carries no
compression but its dashpot acts in compression too (MoorDyn's Line.cpp applies
Td = BA·l̇/l to every segment; ahcsim `rope.damping.in_slack = true`). Without it,
ahcsim's slack joints carry no force at all, and the 0.5 m / 1.5 s case, driven 22 %
below the line's axial resonance (T0 = 1.918 s), gave 389 kN against MoorDyn's
213 kN: the slack spells, undamped, let the near-resonant response build up.

Cases without a tolerance are **open defects**, not agreements: the two codes still
disagree beyond 5 % and the cause is not found yet (issue 17):

- 0.5 m at 1.5 s: rapier's joints (dt 2 ms × 8 substeps) are 19 % off MoorDyn, while
  the direct solver at dt 2 ms agrees within 2.4 % (table below). rapier's slack dashpot
  is a velocity motor solved per substep; whether it damps as MoorDyn's does is not
  yet checked.
- 1.5 m at 1.5 s (the top's acceleration 2.6 g, violent slack and snap): 9 % with
  rapier's joints, 11 % with the direct solver at dt 2 ms.
"""

W_LOAD = (MASS - RHO * VOLUME) * G
W_ROPE = (MU - RHO * 3.141592653589793 * D * D / 4) * G
STATIC_TOP = W_LOAD + W_ROPE * LENGTH
# Static stretch: load tension at the bottom, plus the rope's weight above.
STRETCH = (W_LOAD * LENGTH + 0.5 * W_ROPE * LENGTH**2) / EA

MD_INPUT = f"""--------------------- MoorDyn Input File ------------------------------------
ahcsim cross-check: vertical wire with a load
---------------------- LINE TYPES -----------------------------------
TypeName   Diam    Mass/m     EA        BA/-zeta    EI    Cd     Ca    CdAx    CaAx
(name)     (m)     (kg/m)     (N)       (N-s/-)     (-)   (-)    (-)   (-)     (-)
wire       {D}   {MU}        {EA:.6e}  {BA:.6e}    0     0.4    0.0   0.01    0.0
---------------------- POINTS --------------------------------
ID   Attachment  X     Y     Z       Mass      Volume   CdA     Ca
(#)  (-)         (m)   (m)   (m)     (kg)      (m^3)    (m^2)   (-)
1    Coupled     0     0     0       0         0        0       0
2    Free        0     0    {-(LENGTH + STRETCH):.6f}    {MASS}   {VOLUME}    {CDA_Z:.6f}  0
---------------------- LINES --------------------------------------
ID   LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)  (name)    (#)      (#)      (m)       (-)      (-)
1    wire      1        2        {LENGTH}    {SEGMENTS}       -
---------------------- OPTIONS -----------------------------------------
0.0005   dtM       time step (s)
5000     WtrDpth   water depth (m)
{RHO}     rho       water density
{G}     g         gravity
0.0      TmaxIC    no dynamic relaxation: start from the stretched line
------------------------- need this line --------------------------------------
"""

SCENE = """name = "crosscheck"
model = "flexible"
[simulation]
duration_s = {duration}
dt_s = {dt}
output_interval_s = {dt}
gravity_m_s2 = {g}
water_density_kg_m3 = {rho}
substeps = 8
[bare_line]
top_motion = "sinusoid"
amplitude_m = {amp}
period_s = {period}
ramp_s = {ramp}
[rope]
diameter_m = {d}
youngs_modulus_pa = 1.4e11
area_m2 = {area}
mass_per_length_kg_m = {mu}
length_m = {length}
normal_drag_coefficient = 0.4
tangential_drag_coefficient = 0.01
[rope.segments]
fine_length_m = {seg}
fine_span_m = 0.0
growth_ratio = 1.0
coarse_length_m = {seg}
[rope.damping]
axial_n_s_m = {c}
shear_n_s_m = 1000.0
rotational_n_m_s_rad = 10.0
# MoorDyn's segment dashpot acts in compression too (Line.cpp: Td = BA·l̇/l on every
# segment, T = 0 only for the spring): the same convention here.
in_slack = true
[load]
mass_kg = {mass}
volume_m3 = {volume}
drag_coefficient_x = 1.53
drag_area_x_m2 = 7.07
drag_coefficient_z = 0.02
drag_area_z_m2 = 7.07
"""


class Quiet:
    """MoorDyn prints every step on stdout: silence file descriptor 1."""

    def __enter__(self):
        sys.stdout.flush()
        self.saved = os.dup(1)
        self.null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(self.null, 1)

    def __exit__(self, *exc):
        sys.stdout.flush()
        os.dup2(self.saved, 1)
        os.close(self.null)
        os.close(self.saved)


def moordyn_case(workdir, amp, period, dtm="0.0005"):
    """The line in MoorDyn, with internal time step `dtm` (s, as written in its input)."""
    path = os.path.join(workdir, "line.txt")
    with open(path, "w") as f:
        f.write(MD_INPUT.replace("0.0005   dtM", f"{dtm}   dtM"))
    import math

    w = 2 * math.pi / period
    t_out, top, load_z = [], [], []
    with Quiet():
        s = moordyn.Create(path)
        moordyn.Init(s, [0, 0, 0], [0, 0, 0])
        load = moordyn.GetPoint(s, 2)
        t = 0.0
        n_settle = int(round(SETTLE / DT))
        for _ in range(n_settle):
            moordyn.Step(s, [0, 0, 0], [0, 0, 0], t, DT)
            t += DT
        z_static = moordyn.GetPointPos(load)[2]
        start = time.perf_counter()
        for i in range(int(round(DURATION / DT))):
            tau = (i + 1) * DT
            u = min(tau / RAMP, 1.0)
            g, gd = 3 * u * u - 2 * u**3, (6 * u - 6 * u * u) / RAMP if u < 1 else 0.0
            z = amp * g * math.sin(w * tau)
            v = amp * (gd * math.sin(w * tau) + g * w * math.cos(w * tau))
            f = moordyn.Step(s, [0, 0, z], [0, 0, v], t, DT)
            t += DT
            t_out.append(tau)
            top.append(math.sqrt(f[0] ** 2 + f[1] ** 2 + f[2] ** 2))
            load_z.append(moordyn.GetPointPos(load)[2] - z_static)
        TIMES["moordyn"] += time.perf_counter() - start
        moordyn.Close(s)
    return t_out, top, load_z


def ahcsim_case(binary, workdir, amp, period, rapier=None, timer="ahcsim"):
    """The line in ahcsim. `rapier`: optional (dt, substeps, PGS iterations[,
    line solver]) instead of DT, 8, 1 (and the default "rapier" solver); then rows
    are written every 10 ms where dt divides it. The process's wall time, up to its
    stop if it stops, adds to TIMES[timer]. A run that stops raises
    subprocess.CalledProcessError (its stderr is the reason)."""
    dt, ss, pgs, *solver = rapier or (DT, 8, 1)
    scene = os.path.join(workdir, "scene.toml")
    text = SCENE.format(
        duration=DURATION, dt=dt, ramp=RAMP, g=G, rho=RHO, amp=amp, period=period, d=D,
        area=AREA, mu=MU, length=LENGTH, seg=LENGTH / SEGMENTS, c=C_JOINT,
        mass=MASS, volume=VOLUME,
    )
    # The implicit solve has no PGS iterations (a scene that sets them is refused).
    if solver and solver[0] == "direct":
        text = text.replace("substeps = 8", f"substeps = {ss}")
    else:
        text = text.replace("substeps = 8", f"substeps = {ss}\npgs_iterations = {pgs}")
    if solver:
        text = text.replace("substeps = ", f'line_solver = "{solver[0]}"\nsubsteps = ', 1)
    if rapier and abs(round(0.01 / dt) - 0.01 / dt) < 1e-9:
        text = text.replace(f"output_interval_s = {dt}", "output_interval_s = 0.01")
    with open(scene, "w") as f:
        f.write(text)
    out = os.path.join(workdir, "run")
    start = time.perf_counter()
    try:
        subprocess.run([binary, "run", scene, "--out", out], check=True,
                       capture_output=True, text=True)
    finally:
        TIMES[timer] += time.perf_counter() - start
    t, top, z = [], [], []
    with open(os.path.join(out, "timeseries.csv")) as f:
        for row in csv.DictReader(f):
            t.append(float(row["time_s"]))
            top.append(float(row["rope_tension_n"]))
            z.append(float(row["load_displacement_z_m"]))
    return t, top, z


TIMES = collections.defaultdict(float)
# The direct line solver's settings (dt, substeps, PGS, solver) in the second table.
DIRECT = [(0.002, 1, 1, "direct"), (0.02, 1, 1, "direct")]
DIRECT_TOL = 0.03


def figures(t, top, z):
    sel = [i for i, ti in enumerate(t) if ti >= WINDOW]
    tt = [top[i] for i in sel]
    zz = [z[i] for i in sel]
    return max(tt), min(tt), max(zz) - min(zz)


def rel(a, b, scale):
    return abs(a - b) / scale


def main():
    binary, out_md = sys.argv[1], sys.argv[2]
    rows, direct_rows, failures = [], [], 0
    for amp, period, tol in CASES:
        with tempfile.TemporaryDirectory() as wd:
            a = figures(*ahcsim_case(binary, wd, amp, period))
            m = figures(*moordyn_case(wd, amp, period))
        # Tension extremes are compared relative to MoorDyn's maximum (a minimum
        # near zero has no meaningful relative error); the heave range to itself.
        e_max = rel(a[0], m[0], m[0])
        e_min = rel(a[1], m[1], m[0])
        e_rng = rel(a[2], m[2], m[2])
        worst = max(e_max, e_min, e_rng)
        if tol is None:
            verdict, tol_text = "open defect", "—"
        else:
            ok = worst <= tol
            failures += 0 if ok else 1
            verdict, tol_text = ("pass" if ok else "FAIL"), f"{100*tol:.0f} %"
        slack = "yes" if m[1] < 0.02 * STATIC_TOP else "no"
        rows.append(
            f"| {amp} | {period} | {slack} | {m[0]/1e3:.1f} / {a[0]/1e3:.1f} | "
            f"{m[1]/1e3:.1f} / {a[1]/1e3:.1f} | {m[2]:.3f} / {a[2]:.3f} | "
            f"{100*worst:.1f} % | {tol_text} | {verdict} |"
        )
        print(rows[-1], flush=True)
        # The direct line solver (docs/convergence.md) on the same case: gated at 3 %
        # where the wire stays taut (the accuracy of the speed comparison with
        # MoorDyn), open (not gated) where it goes slack.
        cells = []
        for setting in DIRECT:
            with tempfile.TemporaryDirectory() as wd:
                try:
                    d = figures(*ahcsim_case(binary, wd, amp, period, setting, timer=setting))
                except subprocess.CalledProcessError as e:
                    cells.append("stopped: " + e.stderr.strip().split(". Likely")[0].split(": ", 1)[-1])
                    continue
            err = max(rel(d[0], m[0], m[0]), rel(d[1], m[1], m[0]), rel(d[2], m[2], m[2]))
            verdict = "open"
            if slack == "no":
                ok = err <= DIRECT_TOL
                failures += 0 if ok else 1
                verdict = "pass" if ok else "FAIL"
            cells.append(f"{d[0]/1e3:.1f} / {d[1]/1e3:.1f} kN, {d[2]:.3f} m: {100*err:.1f} % ({verdict})")
        direct_rows.append(f"| {amp} | {period} | {slack} | " + " | ".join(cells) + " |")
        print(direct_rows[-1], flush=True)
    with open(out_md, "w") as f:
        f.write(
            "# Cross-check against MoorDyn\n\n"
            "Written by `scripts/moordyn_crosscheck.py` (run by `.ci/run`). A vertical "
            f"{LENGTH:.0f} m line of 32 mm wire, {SEGMENTS} segments, {W_LOAD/1e3:.1f} kN "
            f"submerged load (static top tension {STATIC_TOP/1e3:.2f} kN); the top heaves "
            f"as A·g(t)·sin(2πt/T) for {DURATION:.0f} s, with g a smoothstep ramp over the "
            f"first {RAMP:.0f} s; figures over t = {WINDOW:.0f}–{DURATION:.0f} s. Axial damping "
            f"{C_JOINT:.0f} N·s/m per joint in ahcsim, BA = {BA:.0f} N·s in MoorDyn "
            f"(moordyn {importlib.metadata.version('moordyn')}). Tension errors are "
            "relative to MoorDyn's maximum tension, the heave-range error to MoorDyn's "
            "range.\n\n"
            "| A (m) | T (s) | slack | max tension MoorDyn / ahcsim (kN) | "
            "min tension (kN) | load heave range (m) | worst error | tolerance | |\n"
            "|---|---|---|---|---|---|---|---|---|\n"
        )
        f.write("\n".join(rows) + "\n")
        f.write(NOTES)
        f.write(
            "\n## The direct line solver\n\n"
            "`simulation.line_solver = \"direct\"`: the bushings solved by backward Euler in "
            "one block-tridiagonal solve per step (`src/solver/chain/`). MoorDyn's figures as "
            "above; each cell is max / min tension, load heave range, and the worst error. "
            f"Gated at {100 * DIRECT_TOL:.0f} % where the wire stays taut. Where it goes slack "
            "the cells are open (not gated, issue 17): backward Euler damps the snap wave, so "
            "its peaks run low at the larger step; that is the suspected cause, not yet shown.\n\n"
            "| A (m) | T (s) | slack | " + " | ".join(f"direct, dt {1000 * d[0]:g} ms" for d in DIRECT) + " |\n"
            "|---|---|---|" + "---|" * len(DIRECT) + "\n"
        )
        f.write("\n".join(direct_rows) + "\n")
        simulated = DURATION * len(CASES)
        f.write(
            "\nWall time per simulated second over these runs, one core: MoorDyn "
            f"{1e3 * TIMES['moordyn'] / simulated:.0f} ms (its stepping loop, called "
            f"from Python every {DT * 1e3:.0f} ms, internal dtM 0.5 ms); ahcsim "
            f"{1e3 * TIMES['ahcsim'] / simulated:.0f} ms (whole process, writing every "
            "sample to CSV; dt 2 ms, 8 substeps). `cargo bench --bench sim` times the rig alone.\n"
        )
        f.write(
            "The direct solver, same measure: "
            + ", ".join(f"dt {1000 * d[0]:g} ms {1e3 * TIMES[d] / simulated:.1f} ms" for d in DIRECT)
            + " (runs that stopped included up to their stop).\n"
        )
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
