#!/usr/bin/env python3
"""Cross-check of ahcsim's flexible rope against MoorDyn v2 (PyPI `moordyn`).

Vertical lines of 32 mm wire with a load hang from a top point driven in heave,
z = A g(t) sin(2 pi t / T) (g a smoothstep ramp, or none), and by the same small
lateral seed in both codes, x = A_lat g(t) sin(2 pi t / T) with A_lat = 1 mm
(ahcsim: `bare_line.lateral_amplitude_m`; MoorDyn: the same x motion of its coupled
top point). Three sets of cases:

- the original eight: 1000 m, a 9.07 t load with no added mass, A = 0.5 and 1.5 m,
  T = 1.5-8 s, 60 s of forcing;
- issue 18's held-out set: lines of 1000-3000 m, loads of 5.6-8.7 t with added mass
  C_A = 1 and drag C_D S = 7.07 m^2, A = 0.35-1.2 m, T = 1.8-7 s, near the load's
  axial resonance T0 or going slack, among them the issue's public case; 120 s;
- top-hung: two held-out taut cases with the load a rigid 1.5 m box hung by its top
  face (ahcsim's default; MoorDyn's Body with the line's end on a point of it).

Both codes use the same line (20 m segments, EA, mass, drag, the axial dashpot BA:
MoorDyn BA / l per segment, ahcsim BA over each joint's elastic length; no rope
added mass in either) and the same load (mass, buoyancy of its volume, added mass
C_A rho V, the quadratic drag C_D S |v| v on the velocity vector; a point, ahcsim's
box hung by its centre, except the top-hung set). MoorDyn starts from its static
solve (stationary initial conditions), ahcsim in exact static equilibrium. The
purely axial problem of every case is also integrated by scripts/axial_reference.c
in both codes' discretizations: where they differ, or a figure changes with the
reference's own step (chaos), the slack cases' tolerances carry that.

Compared over a whole number of forcing periods ending at the end of the run (at
least the last 40 s, 60 s for the held-out set): maximum, minimum and mean top
tension and the load heave range. Each case is classified from MoorDyn's run: slack
(a segment shorter than its unstretched length in the window), near resonance
(T/T0 in [0.5, 1.5]) or taut; the classification sets the tolerances. Every run of
every solver is gated: it passes, fails, or is expected to fail (EXPECTED_FAIL,
strict: an expected failure that passes fails the check). A run that stops fails.
Writes a Markdown table; exits 1 on any failure or unexpected pass.

usage: moordyn_crosscheck.py AHCSIM_BINARY OUTPUT.md
environment: CROSSCHECK_JOBS   runs at once (default 2, at most the cores)
"""

import collections
import concurrent.futures
import csv
import json
import importlib.metadata
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import moordyn

# ---------------------------------------------------------------------- the models

D = 0.032
AREA = 8.0425e-4
E = 1.4e11
EA = E * AREA  # 1.126e8 N
SEG = 20.0  # segment length (m), both codes (a case may set its own: Case.seg)
# The wire's bending stiffness (N m^2) in both codes: ahcsim's bushings have Eq 12's
# E·πR⁴/(4L) per joint, MoorDyn's line type EI.
EI = E * math.pi * D**4 / 64.0
RHO, G = 1025.0, 9.81
DT = 0.002  # MoorDyn's coupling step, and the sampling of both codes' histories
DTM = 0.0005  # MoorDyn's internal step
LATERAL = 0.001  # lateral seed amplitude (m), both codes
DRAG_AREA = 7.07  # the load's reference area S (m^2); C_D = C_D S / S

# A rope: mass per metre, normal and tangential drag coefficients (MoorDyn Cd,
# CdAx: normal on d l, tangential on pi d l, as ahcsim's), axial dashpot per
# 20 m joint (N s/m).
Rope = collections.namedtuple("Rope", "mu cn ct c_joint")
# The original cross-check's wire (its damping and drag as the paper's scenes).
PAPER_WIRE = Rope(4.1, 0.4, 0.01, 1.0e4)
# Issue 18's wire: 4.0 kg/m, C_n 1.2, C_t 0.008, c = 0.05 sqrt(EA m') per segment.
WIRE_32 = Rope(4.0, 1.2, 0.008, 0.05 * math.sqrt(EA * 4.0))

# A load: mass in air, displaced volume (buoyancy; 1.5 m box), added-mass
# coefficient on rho V, and C_D S on every axis (MoorDyn's point drag is
# 1/2 rho C_D S |v| v; ahcsim's the same coefficient along x, y and z).
Load = collections.namedtuple("Load", "mass volume ca cds")

# A case: key, set ("original" / "held-out" / "top-hung"), length, rope, load,
# amplitude, period, ramp (s; 0: the forcing starts at full amplitude at t = 0),
# duration, and how the line holds the load: "centre" (a point load: MoorDyn's
# Point) or "top" (a rigid box hung by its top face, HANG m above its centre:
# MoorDyn's Body with the line's end on a point of it, ahcsim's default); the
# segment length of both codes (m) and MoorDyn's internal step (s).
Case = collections.namedtuple(
    "Case", "key group length rope load amp period ramp duration hung seg dtm",
    defaults=("centre", SEG, DTM))
HANG = 0.75


def original(amp, period):
    return Case(f"{amp} m / {period} s", "original", 1000.0, PAPER_WIRE,
                Load(9071.62, 3.375, 0.0, 0.02 * DRAG_AREA), amp, period, 10.0, 60.0)


def held_out(key, length, mass, amp, period, ramp=10.0):
    return Case(key, "held-out", length, WIRE_32, Load(mass, 3.375, 1.0, 1.0 * DRAG_AREA),
                amp, period, ramp, 120.0)


CASES = [
    original(0.5, 8.0),
    original(0.5, 5.0),
    original(0.5, 3.0),
    original(0.5, 1.5),
    original(1.5, 8.0),
    original(1.5, 5.0),
    original(1.5, 3.0),
    original(1.5, 1.5),
    # Issue 18's held-out ranges: 1000-3000 m, 5.6-8.7 t, C_A = 1, C_D S = 7.07 m^2,
    # A 0.6-1.2 m, T 1.8-7 s; near resonance and slack (T0 in the doc).
    held_out("H1", 3000.0, 8700.0, 0.6, 4.5),  # taut, near resonance (T/T0 1.08)
    held_out("H2", 2500.0, 8700.0, 0.6, 4.5),  # taut, near resonance (1.22)
    held_out("H3", 3000.0, 8700.0, 1.2, 7.0),  # taut, off resonance (1.69)
    held_out("H4", 1000.0, 5600.0, 1.2, 1.8),  # slack, at resonance (0.94)
    held_out("H5", 2500.0, 6500.0, 1.2, 3.0),  # slack below resonance (0.87)
    held_out("H6", 1500.0, 8700.0, 0.6, 3.2),  # slack above resonance (1.17)
    held_out("H7", 1000.0, 8700.0, 1.2, 3.0),  # slack above resonance (1.38)
    # The issue's public case: 1500 m, 6.5 t, 0.35 m at 2.1 s from t = 0.
    held_out("public", 1500.0, 6500.0, 0.35, 2.1, ramp=0.0),
]
# The load as a rigid 1.5 m box hung by its top face, a pendulum about that point
# (ahcsim's default; MoorDyn's Body): taut near and off the resonance.
CASES += [CASE_._replace(key=f"{CASE_.key} top-hung", group="top-hung", hung="top")
          for CASE_ in CASES if CASE_.key in ("H1", "H3")]
CASE = {c.key: c for c in CASES}
# The window: a whole number of periods ending at the end of the run, at least
# this long.
WINDOW = {"original": 40.0, "held-out": 60.0, "top-hung": 60.0}


def submerged_weights(case):
    w_load = (case.load.mass - RHO * case.load.volume) * G
    w_rope = (case.rope.mu - RHO * math.pi * D * D / 4) * G
    return w_load, w_rope


def static_top(case):
    w_load, w_rope = submerged_weights(case)
    return w_load + w_rope * case.length


def t0(case):
    """Period of the load's axial mode on the line fixed at the top: the line's
    distributed mass exactly, beta tan beta = m' L / (M + A), omega0 = beta c / L
    with c = sqrt(EA / m')."""
    ratio = case.rope.mu * case.length / (case.load.mass + case.load.ca * RHO * case.load.volume)
    lo, hi = 0.0, math.pi / 2
    for _ in range(100):
        b = 0.5 * (lo + hi)
        lo, hi = (b, hi) if b * math.tan(b) < ratio else (lo, b)
    return 2 * math.pi * case.length / (b * math.sqrt(EA / case.rope.mu))


def window(case):
    n = math.ceil(WINDOW[case.group] / case.period - 1e-9)
    return case.duration - n * case.period, case.duration


def slack_band(case):
    """Below this (2 % of the static top tension) a minimum tension is slack."""
    return 0.02 * static_top(case)


# ---------------------------------------------------------------------- MoorDyn

MD_INPUT = """--------------------- MoorDyn Input File ------------------------------------
ahcsim cross-check: vertical wire with a load
---------------------- LINE TYPES -----------------------------------
TypeName   Diam    Mass/m     EA        BA/-zeta    EI    Cd     Ca    CdAx    CaAx
(name)     (m)     (kg/m)     (N)       (N-s/-)     (-)   (-)    (-)   (-)     (-)
wire       {d}   {mu}        {ea:.6e}  {ba:.6e}    {ei:.6e}     {cn}    0.0   {ct}     0.0
{bodies}---------------------- POINTS --------------------------------
ID   Attachment  X     Y     Z       Mass      Volume   CdA     Ca
(#)  (-)         (m)   (m)   (m)     (kg)      (m^3)    (m^2)   (-)
1    Coupled     0     0     0       0         0        0       0
{load_point}
---------------------- LINES --------------------------------------
ID   LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)  (name)    (#)      (#)      (m)       (-)      (-)
1    wire      1        2        {length}    {segments}       -
---------------------- OPTIONS -----------------------------------------
{dtm}   dtM       time step (s)
5000     WtrDpth   water depth (m)
{rho}     rho       water density
{g}     g         gravity
100      TmaxIC    stationary solve for the static initial conditions (at most 100 s)
1e-9     ThreshIC  its convergence threshold
------------------------- need this line --------------------------------------
"""


# The load as a point, or as a body (its translational drag C_D·S on the velocity
# vector, none on its rotation, as ahcsim's; its inertia the box's with the added
# mass, as ahcsim scales it) with the line's end on a point HANG m above its centre.
MD_POINT_LOAD = "2    Free        0     0    {z_load:.6f}    {mass}   {volume}    {cds:.6f}  {ca}"
MD_BODY = """---------------------- BODIES -----------------------------------
ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG* I* Volume CdA* Ca
(#) (-) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)
1 Free 0 0 {z_body:.6f} 0 0 0 {mass} 0 {inertia:.6f} {volume} {cds:.6f}|0 {ca}
"""
MD_BODY_POINT = "2    Body1       0     0    {hang}    0    0    0  0"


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


def forcing(case, tau):
    """The top's heave, its rate, and the lateral seed's x and rate at time tau."""
    w = 2 * math.pi / case.period
    if case.ramp > 0 and tau < case.ramp:
        u = tau / case.ramp
        g, gd = 3 * u * u - 2 * u**3, (6 * u - 6 * u * u) / case.ramp
    else:
        g, gd = 1.0, 0.0
    s, c = math.sin(w * tau), math.cos(w * tau)
    shape, rate = g * s, gd * s + g * w * c
    return case.amp * shape, case.amp * rate, LATERAL * shape, LATERAL * rate


def moordyn_run(key, dtm=None):
    """The case in MoorDyn at internal step `dtm` (default the case's): (figures,
    wall s, CPU s)."""
    case = CASE[key]
    dtm = dtm or case.dtm
    n_seg = round(case.length / case.seg)
    w_load, w_rope = submerged_weights(case)
    stretch = (w_load * case.length + 0.5 * w_rope * case.length**2) / EA
    load = dict(z_load=-(case.length + stretch), mass=case.load.mass,
                volume=case.load.volume, cds=case.load.cds, ca=case.load.ca)
    if case.hung == "top":
        inertia = (case.load.mass + case.load.ca * RHO * case.load.volume) * 2 * 1.5**2 / 12
        bodies = MD_BODY.format(z_body=load["z_load"] - HANG, inertia=inertia, **load)
        load_point = MD_BODY_POINT.format(hang=HANG)
    else:
        bodies, load_point = "", MD_POINT_LOAD.format(**load)
    text = MD_INPUT.format(
        d=D, mu=case.rope.mu, ea=EA, ba=case.rope.c_joint * SEG, ei=EI, cn=case.rope.cn,
        ct=case.rope.ct, bodies=bodies, load_point=load_point, length=case.length,
        segments=n_seg, dtm=f"{dtm:g}", rho=RHO, g=G,
    )
    t_from, _ = window(case)
    hist = History()
    with tempfile.TemporaryDirectory() as wd, Quiet():
        path = os.path.join(wd, "line.txt")
        with open(path, "w") as f:
            f.write(text)
        start, cpu = time.perf_counter(), time.process_time()
        s = moordyn.Create(path)
        moordyn.Init(s, [0, 0, 0], [0, 0, 0])
        # The load's centre, as ahcsim reports it: the point, or the body.
        if case.hung == "top":
            body = moordyn.GetBody(s, 1)
            centre = lambda: moordyn.GetBodyPos(body)  # noqa: E731
        else:
            point = moordyn.GetPoint(s, 2)
            centre = lambda: moordyn.GetPointPos(point)  # noqa: E731
        line = moordyn.GetLine(s, 1)
        z_static = centre()[2]
        t = 0.0
        min_strain = math.inf
        for i in range(round(case.duration / DT)):
            tau = (i + 1) * DT
            z, v, x, vx = forcing(case, tau)
            f = moordyn.Step(s, [x, 0, z], [vx, 0, v], t, DT)
            t += DT
            p = centre()
            # The top tension as ahcsim reports it: the line's force on the top
            # point along the top segment, positive in tension, 0 in compression
            # (a slack segment's dashpot can push).
            r0, r1 = moordyn.GetLineNodePos(line, 0), moordyn.GetLineNodePos(line, 1)
            axis = [r1[k] - r0[k] for k in range(3)]
            top = sum(f[k] * axis[k] for k in range(3)) / math.sqrt(sum(a * a for a in axis))
            hist.add(tau, max(top, 0.0), p[2] - z_static, p[0])
            # Slack: a segment shorter than its unstretched length (every 10 ms).
            if tau >= t_from - 1e-9 and i % 5 == 4:
                r = [moordyn.GetLineNodePos(line, k) for k in range(n_seg + 1)]
                min_strain = min(min_strain,
                                 min(math.dist(r[k], r[k + 1]) for k in range(n_seg))
                                 / (case.length / n_seg) - 1)
        moordyn.Close(s)
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    out = hist.figures(case)
    out["min_strain"] = min_strain
    return out, wall, cpu


class History:
    def __init__(self):
        self.t, self.top, self.z, self.x = [], [], [], []

    def add(self, t, top, z, x):
        self.t.append(t)
        self.top.append(top)
        self.z.append(z)
        self.x.append(x)

    def figures(self, case):
        """Max, min, mean top tension, heave range, largest lateral offset of the
        load, over the case's window."""
        a, b = window(case)
        sel = [i for i, ti in enumerate(self.t) if a - 1e-9 <= ti <= b + 1e-9]
        tt = [self.top[i] for i in sel]
        zz = [self.z[i] for i in sel]
        return {
            "max": max(tt), "min": min(tt), "mean": sum(tt) / len(tt),
            "range": max(zz) - min(zz), "lateral": max(abs(self.x[i]) for i in sel),
        }


# ---------------------------------------------------------------------- the 1-D references

# scripts/axial_reference.c: the purely axial problem (no lateral seed) as a chain
# of lumped masses integrated by RK4, in MoorDyn's discretization (mode 0: nodes
# at the segment ends) and in ahcsim's (mode 1: masses at the segment centres,
# half-length end joints), each at two steps. Independent of both codes' solvers.
REF_SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "axial_reference.c")
REF_DT = (1e-4, 5e-5)


def reference_build(folder):
    path = os.path.join(folder, "axial_reference")
    subprocess.run(["cc", "-O2", "-o", path, REF_SOURCE, "-lm"], check=True)
    return path


def reference_run(ref_binary, key, mode, dt):
    """The case's axial chain in one discretization at step `dt`: its figures."""
    c = CASE[key]
    args = [mode, c.length, c.rope.mu, EA, c.rope.ct, c.rope.c_joint * SEG / c.seg,
            c.load.mass, c.load.volume, c.load.ca, c.load.cds, c.amp, c.period, c.ramp,
            c.duration, dt, c.seg]
    p = subprocess.run([ref_binary, *map(str, args)], capture_output=True, text=True,
                       check=True)
    hist = History()
    for line in p.stdout.splitlines():
        t, top, z = map(float, line.split(","))
        hist.add(t, top, z, 0.0)
    return hist.figures(c)


# The cases whose axial chain is the same (the top-hung ones are their point
# twins in 1-D): the reference runs once for each such problem.
AXIAL_TWIN = {c.key: next(d.key for d in CASES if d[2:9] == c[2:9] and d.seg == c.seg)
              for c in CASES}


def reference_gap_and_change(refs, f):
    """Figure `f` of the 1-D references: the gap between the two discretizations
    (the finer step of each) and the larger change of one with its step."""
    gap = abs(refs[(1, REF_DT[1])][f] - refs[(0, REF_DT[1])][f])
    change = max(abs(refs[(mode, REF_DT[0])][f] - refs[(mode, REF_DT[1])][f])
                 for mode in (0, 1))
    return gap, change


def reference_allowance(refs, m):
    """Per figure, what the 1-D references say no comparison of the two codes at
    these segments can resolve: the gap plus the change with the step (a figure
    that changes with the step of a converged RK4 is not determined: chaos).
    Relative to MoorDyn's figure `m`, the minimum in N."""
    return {f: sum(reference_gap_and_change(refs, f)) / (1.0 if f == "min" else abs(m[f]))
            for f in FIGURES}


# ---------------------------------------------------------------------- ahcsim

SCENE = """name = "crosscheck"
model = "flexible"
[simulation]
duration_s = {duration}
dt_s = {dt}
output_interval_s = {out_dt}
gravity_m_s2 = {g}
water_density_kg_m3 = {rho}
{solver}
[bare_line]
top_motion = "sinusoid"
amplitude_m = {amp}
lateral_amplitude_m = {lateral}
period_s = {period}
ramp_s = {ramp}
[rope]
diameter_m = {d}
youngs_modulus_pa = {e}
area_m2 = {area}
mass_per_length_kg_m = {mu}
length_m = {length}
normal_drag_coefficient = {cn}
tangential_drag_coefficient = {ct}
[rope.segments]
fine_length_m = {seg}
fine_span_m = 0.0
growth_ratio = 1.0
coarse_length_m = {seg}
[rope.damping]
# MoorDyn's BA (N s): each joint gets BA / its elastic length, as MoorDyn's segment
# BA / l (the half-length end joints twice the others).
axial_n_s = {ba}
shear_n_s_m = 1000.0
rotational_n_m_s_rad = 10.0
# MoorDyn's segment dashpot acts in compression too (Line.cpp: Td = BA·l̇/l on every
# segment, T = 0 only for the spring): the same convention here.
in_slack = true
[load]
mass_kg = {mass}
volume_m3 = {volume}
drag_coefficient_x = {cd}
drag_area_x_m2 = {s}
drag_coefficient_z = {cd}
drag_area_z_m2 = {s}
added_mass_coefficient = {ca}
# Its drag on the velocity vector (½ρ C_D S |v| v), as MoorDyn's Point and Body; a
# point load hung by its centre (0), or the box by its top face (0.75 m).
attachment_height_m = {hang}
drag_law = "vector"
"""

# ahcsim's solvers: (key, label, dt, line solver or None for rapier's joints at
# 8 substeps and 1 PGS iteration, the cases it runs).
ALL = [c.key for c in CASES]
ORIGINAL = [c.key for c in CASES if c.group == "original"]
# The generalized-α solve choosing its own step within dt 20 ms to this local error (m).
STEP_TOL = 1e-4
SOLVERS = [
    ("galpha-2ms", "generalized-alpha, dt 2 ms", 0.002, "generalized-alpha", ALL),
    ("galpha-20ms", "generalized-alpha, dt 20 ms", 0.02, "generalized-alpha", ALL),
    ("galpha-tol", f"generalized-alpha, dt 20 ms, step to {STEP_TOL:g} m", 0.02, "generalized-alpha",
     ALL),
    ("rapier", "rapier's joints, dt 2 ms × 8 substeps", DT, None, ORIGINAL),
    ("direct-2ms", "direct, dt 2 ms", 0.002, "direct", ALL),
    ("direct-20ms", "direct, dt 20 ms", 0.02, "direct", ALL),
]
SOLVER = {s[0]: s for s in SOLVERS}
# A directory to copy ahcsim's run into (scripts/crosscheck_by_hand.py --keep), or None.
KEEP = None
# ahcsim's output interval there (s), or None: its dt.
OUT_DT = None
# rapier's joints' [simulation] lines by solver key, where not 8 substeps and 1 PGS
# iteration (scripts/dt_study.py).
RAPIER_SETTINGS = {}
# Scene lines a solver adds to [simulation] (its step control).
SOLVER_EXTRA = {"galpha-tol": f"\nstep_tolerance_m = {STEP_TOL!r}"}
# The step sweep behind the notes' statement on the order of the implicit solvers:
# both at dt 5 and 10 ms as well, on two taut cases (2 and 20 ms are in the tables).
SWEEP_CASES = ["0.5 m / 3.0 s", "H1"]
SWEEP_DT = [0.002, 0.005, 0.01, 0.02]
for _name, _solver in (("galpha", "generalized-alpha"), ("direct", "direct")):
    for _dt in (0.005, 0.01):
        _key = f"{_name}-{_dt * 1e3:g}ms"
        SOLVER[_key] = (_key, f"{_solver}, dt {_dt * 1e3:g} ms", _dt, _solver, SWEEP_CASES)


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def scene_text(key, solver_key, duration=None):
    """The case's ahcsim scene with one solver, lasting `duration` (s; default the
    case's). Every step is written (every 2 ms, as MoorDyn is sampled, at dt 2 ms)."""
    case = CASE[key]
    _, _, dt, line_solver, _ = SOLVER[solver_key]
    if line_solver is None:
        solver = RAPIER_SETTINGS.get(
            solver_key, 'line_solver = "rapier"\nsubsteps = 8\npgs_iterations = 1')
    else:
        # The implicit solves have no PGS iterations (a scene that sets them is
        # refused); ρ∞ is the default (0.8).
        solver = f'line_solver = "{line_solver}"\nsubsteps = 1' + SOLVER_EXTRA.get(solver_key, "")
    return SCENE.format(
        duration=duration or case.duration, dt=dt, out_dt=OUT_DT or dt, g=G, rho=RHO, solver=solver,
        amp=case.amp, lateral=LATERAL, period=case.period, ramp=case.ramp, d=D, e=E,
        area=AREA, mu=case.rope.mu, length=case.length, cn=case.rope.cn, ct=case.rope.ct,
        seg=case.seg, ba=case.rope.c_joint * SEG, hang=HANG if case.hung == "top" else 0.0,
        mass=case.load.mass, volume=case.load.volume,
        cd=case.load.cds / DRAG_AREA, s=DRAG_AREA, ca=case.load.ca,
    )


def ahcsim_run(binary, solver_key, key):
    """The case in ahcsim with one solver: (figures or None, stop reason, wall s,
    CPU s), from `scene_text`."""
    case = CASE[key]
    text = scene_text(key, solver_key)
    with tempfile.TemporaryDirectory() as wd:
        scene = os.path.join(wd, "scene.toml")
        with open(scene, "w") as f:
            f.write(text)
        out = os.path.join(wd, "run")
        start, cpu = time.perf_counter(), children_cpu()
        p = subprocess.run([binary, "run", scene, "--out", out], capture_output=True, text=True)
        wall, cpu = time.perf_counter() - start, children_cpu() - cpu
        if p.returncode != 0:
            return None, stop_reason(p), wall, cpu
        hist = History()
        with open(os.path.join(out, "timeseries.csv")) as f:
            for row in csv.DictReader(f):
                hist.add(float(row["time_s"]), float(row["rope_tension_n"]),
                         float(row["load_displacement_z_m"]), float(row["load_x_m"]))
        figs = hist.figures(case)
        # The line solve's step record, where it gives one (generalized-α).
        with open(os.path.join(out, "summary.json")) as f:
            metrics = json.load(f).get("metrics", {})
        figs["solver"] = {k: v for k, v in metrics.items() if k.startswith("line_solver_")}
        if KEEP:
            shutil.copytree(out, KEEP)
    return figs, None, wall, cpu


def stop_reason(p):
    """The diagnostic of an ahcsim run that exited non-zero, on one line."""
    lines = [ln.strip() for ln in (p.stderr or "").splitlines() if ln.strip()]
    hit = [ln for ln in lines if "numerical trouble" in ln or "model limit" in ln]
    text = (hit or lines or ["no message"])[-1]
    text = text.split(". Likely cause")[0].split(". Remedy")[0]
    text = text.split(": the implicit line solve")[0]
    if text.startswith("error: "):
        text = text[len("error: "):]
    what = "stopped" if p.returncode == 3 else f"exit {p.returncode}"
    return f"{what}: {text}".replace("|", "\\|")


# ---------------------------------------------------------------------- gating

FIGURES = ("max", "min", "mean", "range")

# Tolerances: per figure, relative to MoorDyn's figure, except the minimum of a
# slack case (the difference, within the case's slack band). Reasons in NOTES.
GALPHA_TOL = {  # issue 18's, for the generalized-alpha solver at dt 2 and 20 ms
    "taut": dict.fromkeys(FIGURES, 0.01),
    "near resonance": dict.fromkeys(FIGURES, 0.05),
    "slack": {"max": 0.10, "mean": 0.01, "range": 0.05},
}
TOL = 0.05  # rapier's joints on every case; the direct solver where the wire goes slack
DIRECT_TOL = 0.03  # the direct solver where the wire stays taut


def tolerances(solver_key, kind):
    if solver_key.startswith("galpha"):
        return GALPHA_TOL[kind]
    t = DIRECT_TOL if solver_key.startswith("direct") and kind != "slack" else TOL
    return {f: t for f in FIGURES if not (kind == "slack" and f == "min")}


def classify(case, md):
    if md["min_strain"] < 0:
        return "slack"
    return "near resonance" if 0.5 <= case.period / t0(case) <= 1.5 else "taut"


# Runs expected to fail their tolerance until issue 18 is closed:
# (solver key, case key) -> why. Strict: one that passes is reported as
# "unexpected pass — remove the expectation" and fails the check, so this list stays
# true. The expectation covers accuracy only: a run that stops is a failure. None
# for the generalized-alpha solver: its rows are held to issue 18's tolerances.
ISSUE = "issue 18"
BE_SNAP = ("slack and snap; the direct solver's peaks run low, more so at the larger "
           "step: backward Euler damping the snap wave is the suspected cause, not shown")
FIRST_ORDER = ("taut near the resonance; the minimum high and the heave range low, within 3 % "
               "at dt 2 ms: backward Euler's first-order damping of the load's axial mode, as "
               "on 0.5 m / 3.0 s (the step sweep in the notes)")
AXIAL_SLACK = ("slack; fails as well with no lateral seed (run by hand with "
               "lateral_amplitude_m = 0): first-order backward Euler in the snaps")
# Measured by hand (the notes).
GA_LATERAL = ("slack, seeded, and bistable: the purely axial problem has a high branch "
              "beside the low one from rest (1-D references started on it: 377–409 kN, heave "
              "range 5.9–8.2 m, against 206–215 kN, 2.1–2.3 m), and the codes' 3-D runs can "
              "land on either; refined, both land low and agree (by hand: within 2.6 / 0.0 / "
              "3.7 % at 5 m and 2.1 / 0.0 / 0.5 % at 1.25 m segments; MoorDyn's max 199.3 kN at "
              "20 m and 231.1 at 1.25 m, ahcsim's 228.4 and 235.8), ahcsim high at 1.75, 2 and "
              "2.5 m; the last section)")
GA_VIOLENT = ("slack with violent snaps (the top at 2.6 g), seeded: chaotic in both codes, "
              "at 5 m segments each code's heave range moves by 11-16 % with its own step; with no "
              "seed (a plane motion) at dt 0.5 ms it agrees within 0.6 % (by hand, the last "
              "section)")
GA_SLACK_20MS = ("slack at dt 20 ms: a snap's wave crosses a 20 m segment in 3.8 ms, a fifth "
                 "of the step (a step in which a joint turns slack or taut is redone as "
                 "halves down to 2.5 ms, and where Newton fails down to 1/64; the run "
                 "completes); the public case passes at the same dt with the step chosen to a tolerance (its rows)")
EXPECTED_FAIL = {
    ("rapier", "0.5 m / 1.5 s"): "slack 22 % below the axial resonance, and bistable: "
    "rapier's joints land on the high branch of the axial response (the 1-D references "
    "started on it: 377–409 kN, heave range 5.9–8.2 m; the last section), MoorDyn on the "
    "low one",
    ("rapier", "1.5 m / 1.5 s"): "violent slack and snap (the top's acceleration 2.6 g); "
    "cause not shown",
    ("direct-2ms", "1.5 m / 3.0 s"): BE_SNAP,
    ("direct-2ms", "1.5 m / 1.5 s"): BE_SNAP,
    ("direct-20ms", "0.5 m / 1.5 s"): BE_SNAP,
    ("direct-20ms", "1.5 m / 3.0 s"): BE_SNAP,
    # ("direct-20ms", "1.5 m / 1.5 s") passes since MoorDyn has the wire's bending
    # stiffness (stop 29: its max 677.6 -> 575.9 kN).
    # Found when the minimum was first measured on its own scale (it had been divided
    # by the maximum): taut, but the minimum is first-order in dt (NOTES).
    ("direct-20ms", "0.5 m / 3.0 s"): "taut; the minimum tension is off by an error linear in "
    "the step (first-order backward Euler; the step sweep in the notes)",
    # Since the lateral seed (it passed without one).
    ("direct-2ms", "0.5 m / 1.5 s"): "slack; passes with no lateral seed (run by hand). Seeded, "
    "the direct solver lands on the high branch of this bistable case (the 1-D references "
    "started on it: 377–409 kN, heave range 5.9–8.2 m; the last section), MoorDyn on the "
    "low one",
    # The held-out set.
    ("direct-20ms", "H1"): FIRST_ORDER,
    ("direct-20ms", "H2"): FIRST_ORDER,
    ("direct-20ms", "H1 top-hung"): FIRST_ORDER,
    ("direct-2ms", "H5"): AXIAL_SLACK,
    ("direct-20ms", "H5"): AXIAL_SLACK,
    ("direct-2ms", "H6"): BE_SNAP,
    ("direct-20ms", "H6"): BE_SNAP,
    ("direct-2ms", "H7"): AXIAL_SLACK,
    ("direct-20ms", "H7"): AXIAL_SLACK,
    ("direct-20ms", "public"): AXIAL_SLACK,
    # The generalized-α solver on the slack cases (issue 18, open).
    ("galpha-2ms", "0.5 m / 1.5 s"): GA_LATERAL,
    ("galpha-20ms", "0.5 m / 1.5 s"): GA_SLACK_20MS,
    ("galpha-20ms", "1.5 m / 1.5 s"): GA_SLACK_20MS,
    ("galpha-20ms", "public"): GA_SLACK_20MS,
    ("galpha-tol", "0.5 m / 1.5 s"): GA_LATERAL,
    # Stop 32 (Newton's tolerance raised in snaps and slack spells): the generalized-α
    # rows of 1.5 m / 1.5 s at dt 2 ms and with the step to a tolerance, and H4 at
    # 20 ms, pass; they are chaotic (GA_VIOLENT), so a change at the round-off level
    # can undo that.
}
# The issue's MoorDyn figures for its public case: top tension min and max (N),
# load heave range (m), in steady state.
PUBLIC_ISSUE = (3.7e3, 178e3, 0.762)


def compare(a, m, tol, band, allow=None):
    """ahcsim's figures `a` against MoorDyn's `m`: per figure, (cell text, within
    tolerance). Relative to MoorDyn's own figure where `tol` names it; the minimum
    of a slack case as the difference, within `band`. `allow`: what the 1-D
    references say the comparison cannot resolve, added to each (slack cases)."""
    allow = allow or dict.fromkeys(FIGURES, 0.0)
    out = {}
    for f in FIGURES:
        scale, fmt = (1.0, ".3f") if f == "range" else (1e3, ".1f")
        if f in tol:
            e = abs(a[f] - m[f]) / abs(m[f])
            out[f] = (f"{m[f] / scale:{fmt}} / {a[f] / scale:{fmt}} ({100 * e:.1f} %)",
                      e <= tol[f] + allow[f])
        else:
            d = abs(a[f] - m[f])
            out[f] = (f"{m[f] / 1e3:.2f} / {a[f] / 1e3:.2f} (Δ {d / 1e3:.2f} kN)",
                      d <= band + allow[f])
    return out


def tol_text(tol, band, allow=None):
    if allow is None:
        vals = sorted(set(tol.values()))
        if len(vals) == 1 and len(tol) == len(FIGURES):
            return f"{100 * vals[0]:.0f} %"
    allow = allow or dict.fromkeys(FIGURES, 0.0)

    def plus(f, x):
        return f" + {x:.1f}" if allow[f] else ""
    text = ", ".join(f"{f} {100 * tol[f]:.0f}{plus(f, 100 * allow[f])} %"
                     for f in FIGURES if f in tol)
    return text + (f"; min ±{band / 1e3:.2f}{plus('min', allow['min'] / 1e3)} kN"
                   if "min" not in tol else "")


# ---------------------------------------------------------------------- the run

def main():
    binary, out_md = sys.argv[1], sys.argv[2]
    started = time.perf_counter()
    ran = {(key, c) for key, *_, cases in SOLVERS for c in cases}
    stale = sorted(set(EXPECTED_FAIL) - ran)
    if stale:
        sys.exit(f"EXPECTED_FAIL names runs that are not made: {stale}")
    jobs = max(1, min(int(os.environ.get("CROSSCHECK_JOBS", "2")), os.cpu_count() or 1))
    # MoorDyn once per case (shared by every solver's row) and again at half its
    # step (its own convergence); ahcsim once per solver and case. The costliest
    # runs first, so that the pool's workers finish together.
    todo = [("md", c.key, dtm) for c in CASES for dtm in (c.dtm, c.dtm / 2)]
    todo += [("ref", k, (mode, dt)) for k in sorted(set(AXIAL_TWIN.values()))
             for mode in (0, 1) for dt in REF_DT]
    todo += [("ah", c, key) for key, *_, cases in SOLVER.values() for c in cases]
    todo.sort(key=lambda j: -job_cost(j))
    md, half, ahc = {}, {}, {}
    refs = collections.defaultdict(dict)  # case -> (mode, dt) -> figures
    build = tempfile.TemporaryDirectory()
    ref_binary = reference_build(build.name)
    times = collections.defaultdict(lambda: [0.0, 0.0, 0.0])  # wall, CPU, simulated s
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {}
        for job in todo:
            if job[0] == "md":
                futures[pool.submit(moordyn_run, job[1], job[2])] = job
            elif job[0] == "ref":
                futures[pool.submit(reference_run, ref_binary, job[1], *job[2])] = job
            else:
                futures[pool.submit(ahcsim_run, binary, job[2], job[1])] = job
        for fut in concurrent.futures.as_completed(futures):
            job = futures[fut]
            if job[0] == "ref":
                for k, twin in AXIAL_TWIN.items():
                    if twin == job[1]:
                        refs[k][job[2]] = fut.result()
                continue
            if job[0] == "md":
                figs, wall, cpu = fut.result()
                own = job[2] == CASE[job[1]].dtm
                (md if own else half)[job[1]] = figs
                name = "moordyn" if own else "moordyn-half"
                text = f"MoorDyn dtM {job[2] * 1e3:g} ms, {job[1]}: {fmt_figs(figs)}"
            else:
                figs, why, wall, cpu = fut.result()
                ahc[(job[2], job[1])] = (figs, why, cpu)
                name = job[2]
                text = f"{job[2]}, {job[1]}: {fmt_figs(figs) if figs else why}"
            print(f"{text} ({wall:.1f} s)", flush=True)
            t = times[name]
            t[0] += wall
            t[1] += cpu
            t[2] += CASE[job[1]].duration

    rows = collections.defaultdict(list)  # solver key -> table rows
    outcome = collections.defaultdict(list)  # status -> "solver, case: detail"
    kinds = {c.key: classify(c, md[c.key]) for c in CASES}
    for key, label, _, _, cases in SOLVERS:
        for ck in cases:
            case, m, kind = CASE[ck], md[ck], kinds[ck]
            band = slack_band(case)
            tol = tolerances(key, kind)
            allow = reference_allowance(refs[ck], m) if kind == "slack" else None
            expected = EXPECTED_FAIL.get((key, ck))
            name = f"{label}, {ck}"
            a, why, _ = ahc[(key, ck)]
            tt = tol_text(tol, band, allow)
            if a is None:
                # Numerical trouble (or any other exit) is a failure of the case;
                # an expected failure covers accuracy only.
                cells, lateral, status = ["—"] * 4, "—", f"FAIL ({why})"
                outcome["FAIL"].append(f"{name}: {why}")
            else:
                checks = compare(a, m, tol, band, allow)
                cells = [checks[f][0] for f in FIGURES]
                lateral = f"{1e3 * m['lateral']:.1f} / {1e3 * a['lateral']:.1f}"
                ok = all(k for _, k in checks.values())
                bad = ", ".join(f for f in FIGURES if not checks[f][1])
                if ok and expected:
                    status = "unexpected pass — remove the expectation"
                    outcome[status].append(f"{name} (expected: {expected})")
                elif ok:
                    status = "pass"
                    outcome[status].append(name)
                elif expected:
                    status = f"expected fail ({ISSUE})"
                    outcome[status].append(f"{name}: {bad} off ({expected})")
                else:
                    status = "FAIL"
                    outcome[status].append(f"{name}: {bad} beyond {tt}")
            rows[key].append(f"| {ck} | {kind} | " + " | ".join(cells)
                             + f" | {lateral} | {tt} | {status} |")
    elapsed = time.perf_counter() - started
    order = ["pass", f"expected fail ({ISSUE})", "unexpected pass — remove the expectation",
             "FAIL"]
    total = sum(len(v) for v in outcome.values())
    summary = (f"{total} runs: " + ", ".join(f"{len(outcome[k])} {k}" for k in order if outcome[k]))
    write_doc(out_md, rows, md, half, ahc, kinds, times, elapsed, jobs, summary, refs)
    print(f"\n{summary}; {elapsed:.0f} s with {jobs} at once")
    for k in order[1:]:
        for line in outcome[k]:
            print(f"{k}: {line}")
    failed = outcome["FAIL"] or outcome["unexpected pass — remove the expectation"]
    sys.exit(1 if failed else 0)


def job_cost(job):
    """A rough cost, for the order of the pool: length × simulated seconds × a
    cost per metre-second measured for each code."""
    case = CASE[job[1]]
    if job[0] == "md":
        per = 0.4 * DTM / job[2] * SEG / case.seg
    elif job[0] == "ref":
        per = 0.03 * REF_DT[0] / job[2][1]
    else:
        per = {"rapier": 5.0, "galpha-2ms": 1.5, "direct-2ms": 0.5}.get(job[2], 0.1)
        per *= SEG / case.seg
    return per * case.length * case.duration


def fmt_figs(f):
    return (f"max {f['max'] / 1e3:.1f} min {f['min'] / 1e3:.2f} mean {f['mean'] / 1e3:.2f} kN, "
            f"range {f['range']:.3f} m, lateral {1e3 * f['lateral']:.1f} mm"
            + (f", min strain {f['min_strain']:.2e}" if "min_strain" in f else ""))


def write_doc(out_md, rows, md, half, ahc, kinds, times, elapsed, jobs, summary, refs):
    def kn(x):
        return f"{x / 1e3:.1f}"

    def rel(a, b):
        return 100 * abs(a - b) / abs(b)

    pub = md["public"]
    with open(out_md, "w") as f:
        f.write(
            "# Cross-check against MoorDyn\n\n"
            "Written by `scripts/moordyn_crosscheck.py` (run by `.ci/run`, which fails if "
            f"the script does), with moordyn {importlib.metadata.version('moordyn')}. Vertical "
            "lines of 32 mm wire with a load hang from a top point that heaves as "
            "A·g(t)·sin(2πt/T), g a smoothstep ramp over the first 10 s (or none: full "
            "amplitude from t = 0). Every run of both codes is seeded the same way: the top "
            f"also moves across the line, x = {LATERAL * 1e3:g} mm·g(t)·sin(2πt/T) (ahcsim "
            "`bare_line.lateral_amplitude_m`; the same x motion, and its rate, of MoorDyn's "
            "coupled top point), so that a lateral motion grows from the same seed in both "
            "codes and not from round-off in one of them.\n\n"
            "Both codes model the same line and load: 20 m segments (ahcsim: rigid capsules "
            "on 6-DOF bushings; MoorDyn: lumped nodes), the same "
            f"EA = {EA:.4g} N, the same bending stiffness EI = E·πd⁴/64 = {EI:.0f} N·m² "
            "(MoorDyn's line type EI; ahcsim's bushings, Eq 12's E·πR⁴/(4L) per joint), mass "
            "per metre, normal drag ½ρC_n·d·l·|v_n|v_n and tangential drag "
            "½ρC_t·πd·l·|v_t|v_t, no added mass on the rope in either code (MoorDyn Ca = "
            "CaAx = 0; ahcsim has none), the same axial dashpot BA = c·20 m (MoorDyn: BA/l "
            "on each segment; ahcsim `rope.damping.axial_n_s`: BA over each joint's elastic "
            "length, c on the 20 m joints and 2c on the two half-length end joints, as their "
            "stiffness is 2EA/l), acting in compression too in both (below); the same point "
            "load: its mass, the buoyancy of its volume (3.375 m³; in ahcsim a 1.5 m box "
            "hung by its centre, `load.attachment_height_m = 0`, so that its rotation leaves "
            "its translation alone), its added mass C_A·ρ·V (MoorDyn: the point's Ca on its "
            "volume; ahcsim `load.added_mass_coefficient`) and the same drag ½ρC_D·S·|v|v "
            "on the velocity vector (ahcsim `load.drag_law = \"vector\"`, "
            "`drag_coefficient_x` = `drag_coefficient_z`). MoorDyn starts from its "
            f"stationary static solve, steps at dtM = {DTM * 1e3:g} ms, coupled every "
            f"{DT * 1e3:g} ms; ahcsim starts in exact static equilibrium. Both histories are "
            f"sampled every {DT * 1e3:g} ms (ahcsim's dt 20 ms rows: every step).\n\n"
            "## The cases\n\n"
            "T0 is the period of the load's axial mode on the line held at the top, with "
            "the line's distributed mass: β·tan β = m′L/(M + C_A·ρV), T0 = 2πL/(β·c), "
            "c = √(EA/m′). A case is **slack** where one of MoorDyn's segments is shorter "
            "than its unstretched length at some sample in the window (every 10 ms; the "
            "smallest strain is in the table), else **near resonance** where T/T0 is in "
            "[0.5, 1.5], else **taut**. The window is a whole number of periods ending at the "
            f"end of the run, at least {WINDOW['original']:g} s (original set) or "
            f"{WINDOW['held-out']:g} s (held-out set).\n\n"
            "- **Original set** (the cross-check's first eight cases): 1000 m of the "
            f"paper's wire (m′ {PAPER_WIRE.mu} kg/m, C_n {PAPER_WIRE.cn}, C_t {PAPER_WIRE.ct}, "
            f"c = {PAPER_WIRE.c_joint:.0f} N·s/m per joint), a 9.07 t load with no added "
            f"mass and C_D·S = 0.02 × 7.07 m², {CASES[0].duration:g} s of forcing.\n"
            "- **Held-out set** (issue 18): the 32 mm wire of the issue (m′ "
            f"{WIRE_32.mu} kg/m, C_n {WIRE_32.cn}, C_t {WIRE_32.ct}, axial dashpot "
            f"0.05·√(EA·m′) = {WIRE_32.c_joint:.0f} N·s/m per joint, BA = "
            f"{WIRE_32.c_joint * SEG:.0f} N·s), loads of 5.6–8.7 t with C_A = 1 and "
            f"C_D·S = 1.0 × 7.07 m², {CASE['H1'].duration:g} s of forcing, within the "
            "issue's held-out ranges "
            "(1000–3000 m, 0.6–1.2 m, 1.8–7 s): two taut cases near the resonance (H1, H2), a "
            "taut long line off it (H3), four that go slack at, below and above it (H4–H7), "
            "and the issue's public case (1500 m, 6.5 t, 0.35 m at 2.1 s from t = 0, no "
            "ramp).\n\n"
            "| case | set | length (m) | load (t) | C_A | C_D·S (m²) | A (m) | T (s) | ramp (s) "
            "| T0 (s) | T/T0 | static top tension (kN) | window (s) | MoorDyn min strain "
            "| kind |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
        )
        for c in CASES:
            a, b = window(c)
            f.write(
                f"| {c.key} | {c.group} | {c.length:.0f} | {c.load.mass / 1e3:.2f} | "
                f"{c.load.ca:g} | {c.load.cds:.3g} | {c.amp} | {c.period} | {c.ramp:g} | "
                f"{t0(c):.3f} | {c.period / t0(c):.2f} | {kn(static_top(c))} | "
                f"{a:.1f}–{b:.0f} | {100 * md[c.key]['min_strain']:+.3f} % | {kinds[c.key]} |\n"
            )
        f.write(
            f"\nThe public case in MoorDyn here: {kn(pub['min'])}–{kn(pub['max'])} kN at the "
            f"top and a load heave range of {pub['range']:.3f} m over t = "
            f"{window(CASE['public'])[0]:.1f}–{window(CASE['public'])[1]:.0f} s, against the "
            f"issue's {PUBLIC_ISSUE[0] / 1e3:g}–{PUBLIC_ISSUE[1] / 1e3:g} kN and "
            f"{PUBLIC_ISSUE[2]} m in steady state.\n\n"
            "**MoorDyn's own convergence.** Every case is run again at dtM = "
            f"{DTM / 2 * 1e3:g} ms; the change of each figure (relative; the slack cases' "
            "minimum as the difference):\n\n"
            "| case | max tension (kN) | min tension (kN) | mean tension (kN) | heave range (m) | "
            "load lateral max (mm) |\n|---|---|---|---|---|---|\n"
        )
        for c in CASES:
            m, h = md[c.key], half[c.key]
            if kinds[c.key] == "slack":
                mn = f"{kn(m['min'])} → {kn(h['min'])} (Δ {abs(m['min'] - h['min']) / 1e3:.2f})"
            else:
                mn = f"{kn(m['min'])} → {kn(h['min'])} ({rel(h['min'], m['min']):.2f} %)"
            f.write(
                f"| {c.key} | {kn(m['max'])} → {kn(h['max'])} ({rel(h['max'], m['max']):.2f} %) "
                f"| {mn} | {m['mean'] / 1e3:.2f} → {h['mean'] / 1e3:.2f} "
                f"({rel(h['mean'], m['mean']):.2f} %) | {m['range']:.3f} → {h['range']:.3f} "
                f"({rel(h['range'], m['range']):.2f} %) | {1e3 * m['lateral']:.1f} → "
                f"{1e3 * h['lateral']:.1f} |\n"
            )
        f.write(
            "\n**The 1-D references** (`scripts/axial_reference.c`, RK4; every case, no "
            "lateral seed): the axial chain alone in MoorDyn's discretization (masses at the "
            "segment ends) and in ahcsim's (at the segment centres, half-length end joints), "
            f"each at steps of {REF_DT[0] * 1e3:g} and {REF_DT[1] * 1e3:g} ms. Where the two "
            "discretizations of the same continuum differ at these 20 m segments, or a "
            "figure changes with the step of a converged RK4 (chaos), no comparison of the "
            "two codes can resolve that difference: on the slack cases the gap plus the "
            "larger change is added to each tolerance (the tolerance column: issue 18's + "
            "this). Measured by hand on the public case, both discretizations converge to "
            "one answer as the segments shorten (max / min / range at 20, 10, 5, 2.5 m: "
            "MoorDyn's 178.2 / 3.45 / 0.767, 169.1 / 4.66 / 0.762, 167.3 / 4.36 / 0.762, "
            "167.1 / 4.37 / 0.762; ahcsim's 179.3 / 6.73 / 0.758, 168.9 / 4.58 / 0.762, "
            "167.2 / 4.39 / 0.762, 167.1 / 4.37 / 0.762; kN, kN, m; RK4 at 0.025 ms, the "
            "last argument of `axial_reference` the segment length, c = 21224 N·s / it).\n\n"
            "| case | kind | max (kN): MoorDyn's / ahcsim's (step change) | min (kN) | mean (kN) "
            "| heave range (m) | added to the tolerance |\n|---|---|---|---|---|---|---|\n"
        )
        for c in CASES:
            r = refs[c.key]
            fine = (r[(0, REF_DT[1])], r[(1, REF_DT[1])])

            def cell(f, scale, fmt):
                ch = reference_gap_and_change(r, f)[1]
                return (f"{fine[0][f] / scale:{fmt}} / {fine[1][f] / scale:{fmt}} "
                        f"({ch / scale:{fmt}})")
            if kinds[c.key] == "slack":
                al = reference_allowance(r, md[c.key])
                added = (", ".join(f"{f} {100 * al[f]:.1f} %" for f in ("max", "mean", "range"))
                         + f"; min {al['min'] / 1e3:.2f} kN")
            else:
                added = "— (not slack)"
            f.write(f"| {c.key} | {kinds[c.key]} | {cell('max', 1e3, '.1f')} | "
                    f"{cell('min', 1e3, '.2f')} | {cell('mean', 1e3, '.2f')} | "
                    f"{cell('range', 1.0, '.3f')} | {added} |\n")
        f.write(
            "\n## Results\n\n"
            "Every run is gated. Each cell gives MoorDyn's figure, ahcsim's, and the error "
            "on the figure's own scale: the maximum, mean and minimum top tension and the "
            "load heave range relative to MoorDyn's, except the minimum of a slack case, "
            "given as the difference Δ, which must be within the case's slack band (2 % of "
            "its static top tension, in the tolerance column). The load's largest lateral "
            "offset in the window (MoorDyn / ahcsim) is reported, not gated. Status: "
            "`pass`; `FAIL`; "
            f"`expected fail ({ISSUE})`, a known disagreement that {ISSUE} is to remove "
            "(each listed with what was measured of its cause); `unexpected pass — remove the "
            "expectation`, which fails the check like a `FAIL` so that the list of expected "
            "failures stays true. A run that stops (ahcsim exit 3, numerical trouble) is a "
            "`FAIL` whether or not it is expected to fail: the expectation is about "
            "accuracy. The generalized-α rows that are expected to fail are the slack cases, "
            "where it disagrees with MoorDyn as the other solvers do (last section); issue 18 "
            "stays open on them. This run: "
            f"{summary}.\n"
        )
        header = (
            "| case | kind | max tension MoorDyn / ahcsim (kN) | min tension (kN) | "
            "mean tension (kN) | load heave range (m) | load lateral max (mm) | tolerance | "
            "status |\n|---|---|---|---|---|---|---|---|---|\n"
        )
        intro = {
            "galpha": "`simulation.line_solver = \"generalized-alpha\"`, ρ∞ = 0.8 (the "
            "default), 1 substep: issue 18's tolerances (below).",
            "rapier": "rapier's joints (`line_solver = \"rapier\"`), 8 substeps, 1 PGS "
            "iteration. The original set only: on the held-out lines of 1500–3000 m "
            "rapier's joints at dt 2 ms × 8 substeps cost too much for `.ci/run` (Time).",
            "direct": "`simulation.line_solver = \"direct\"`: backward Euler in one "
            "block-tridiagonal solve per step, 1 substep.",
        }
        for key, label, *_ in SOLVERS:
            f.write(f"\n### {label}\n\n{intro[key.split('-')[0]]}\n\n")
            f.write(header + "\n".join(rows[key]) + "\n")
        f.write(f"\n## Expected failures ({ISSUE})\n\n")
        labels = {key: label for key, label, *_ in SOLVERS}
        for (key, ck), why in EXPECTED_FAIL.items():
            f.write(f"- {labels[key]}, {ck}: {why}.\n")
        f.write(notes(md, half, ahc, kinds, refs))

        def per_s(k, i):  # ms per simulated second
            return 1e3 * times[k][i] / times[k][2] if times[k][2] else float("nan")

        # rapier's joints on the held-out set, from their cost on the 1000 m line.
        rapier_estimate = sum(per_s("rapier", 1) / 1e3 * (c.length / 1000) ** 1.5 * c.duration
                              for c in CASES if c.group == "held-out")

        f.write(
            "\n## Time\n\n"
            f"This script took {elapsed / 60:.1f} min of wall time, {jobs} runs at a time on "
            f"{os.cpu_count()} cores (`CROSSCHECK_JOBS`); the machine's load average over the "
            f"5 minutes before this was written was {os.getloadavg()[1]:.1f}. Wall time and "
            "CPU time (user + system) per simulated second, each run on one core: MoorDyn "
            f"{per_s('moordyn', 0):.0f} ms wall, {per_s('moordyn', 1):.0f} ms CPU at dtM "
            f"{DTM * 1e3:g} ms (its stepping loop, called from Python every {DT * 1e3:g} ms, "
            "with the slack check), "
            f"{per_s('moordyn-half', 0):.0f} ms wall, {per_s('moordyn-half', 1):.0f} ms CPU at "
            f"{DTM / 2 * 1e3:g} ms; ahcsim (the whole process, writing every sample to CSV) "
            + "; ".join(f"{label} {per_s(key, 0):.1f} ms wall, {per_s(key, 1):.1f} ms CPU"
                        for key, label, *_ in SOLVERS)
            + " (runs that stopped included up to their stop). These mix lines of 1000–3000 m "
            "(50–150 segments). `cargo bench --bench sim` times the rig alone. Wall time "
            "depends on the machine's other work; CPU time much less.\n\n"
            "rapier's joints run the original set only: at their "
            f"{per_s('rapier', 1):.0f} ms CPU per simulated second on its 1000 m line, with a "
            "cost growing as about N^1.5 in the segments (issue 18), the held-out set's "
            f"{sum(c.duration for c in CASES if c.group == 'held-out'):.0f} s on 1000–3000 m "
            f"would add about {rapier_estimate / 60:.0f} "
            "CPU-minutes (an estimate from that figure, not measured) to the "
            f"{sum(t[1] for t in times.values()) / 60:.0f} CPU-minutes of this check's runs, "
            "whose wall time is to stay within about 10 minutes on 2 cores.\n"
        )


def err(a, m, f):
    return 100 * abs(a[f] - m[f]) / abs(m[f])


def md_converged(md, half, kinds, keys, ga):
    """A sentence on MoorDyn's change at half its step over `keys`, and where it
    is over 1 %, the generalized-α row's largest error there for scale."""
    def change(k):
        figs = [f for f in FIGURES if not (kinds[k] == "slack" and f == "min")]
        return max((err(half[k], md[k], f), f) for f in figs)
    off = [(k, *change(k)) for k in keys if change(k)[0] > 1.0]
    within = max(change(k)[0] for k in keys)
    if not off:
        return (f"MoorDyn is converged on them at its step: at half the step its figures "
                f"change by {within:.1f} % at most.")
    rest = [k for k in keys if k not in {o[0] for o in off}]
    text = "; ".join(f"{e:.1f} % on {k} ({f})" for k, e, f in off)
    scale = "; ".join(
        "on {0} the largest, {2} {1:.0f} % (MoorDyn's own change there {3:.1f} %)".format(
            k, *max((err(ga[k], md[k], f), f, err(half[k], md[k], f)) for f in FIGURES
                    if not (kinds[k] == "slack" and f == "min")))
        for k, _, _ in off)
    return (f"At half its step MoorDyn's figures change by {text}"
            + (f", and by {max(change(k)[0] for k in rest):.1f} % at most on the others"
               if rest else "")
            + (": a peak set by a violent snap is a weak figure"
               if all(f == "max" for _, _, f in off) else ": a weak figure there")
            + f". Of ahcsim's errors, {scale}.")


def notes(md, half, ahc, kinds, refs):
    """The notes, with every figure from this run."""
    taut = [k for k in kinds if kinds[k] != "slack"]
    slack = [k for k in kinds if kinds[k] == "slack"]
    ga = {dt: {k: ahc[(f"galpha-{dt}ms", k)][0] for k in kinds} for dt in (2, 20)}
    lat = {k: md[k]["lateral"] for k in kinds}

    def worst(keys, dt):
        e = [(err(ga[dt][k], md[k], f), k, f) for k in keys if ga[dt][k] for f in FIGURES]
        return max(e) if e else (float("nan"), "—", "—")

    orig = CASE["0.5 m / 1.5 s"]
    top_above = [k for k in slack if md[k]["min"] >= slack_band(CASE[k])]
    out = [
        "\n## How the figures are compared, and why these tolerances\n\n"
        "**Generalized-α: issue 18's tolerances.** Taut cases: 1 % on every figure. The issue "
        "asks for it at dt 20 ms, the step at which the solver is to be fast; the dt 2 ms row "
        "is held to the same. Near resonance: 5 %, both steps. Slack: peak 10 %, mean 1 %, "
        "heave range 5 %. The issue names dt 2 ms for these; the dt 20 ms row is held to the "
        "same (the issue gives nothing looser, and a run that stops fails whatever its "
        "tolerance). The minimum of a slack case, which the issue does not name, is held to "
        "the slack band as for the other solvers. The slack cases that fail are strict "
        "expected failures with what was measured of their cause (last section): a defect "
        "of the model that issue 18 keeps open, gated so that a change in them shows.\n\n"
        "**rapier's joints and the direct solver: the tolerances kept.** 5 % (rapier's joints "
        "everywhere, the direct solver where the wire goes slack): the tolerance the "
        "cross-check held before the held-out set, for the modelling that the two codes do not "
        "share: ahcsim's segments are rigid capsules with rotational inertia on 6-DOF "
        "bushings, MoorDyn's are lumped point masses with no bending; the compared extremes "
        "in the slack cases are snap peaks set by the instant a segment re-tensions. 3 % (the "
        "direct solver where the wire stays taut): the accuracy at which the README states the "
        "direct solver's speed against MoorDyn; a speed claim holds only at the accuracy it is "
        "made at. The mean tension, new in the comparison, is held to the same tolerance as "
        "the other figures of the row.\n\n"
        "**The minimum.** Where the wire stays taut, MoorDyn's minimum is a figure like the "
        "maximum and is held to the same relative tolerance. Where it goes slack, the top's "
        "minimum is set by the slack spell, near zero or a small residue of it: a relative "
        "error on it means nothing, and a fraction of the dynamic range would pass a code that "
        "never goes slack. What matters there is that ahcsim is as slack as MoorDyn, so the "
        "test is the difference Δ within the case's slack band, 2 % of its static top tension."
        + (" In " + " and ".join(top_above) + " the line goes slack below the top while the "
           "top's minimum stays above the band; the same test holds."
           if top_above else "") + "\n\n"
        "**The top tension** in both codes is the line's force on the top point along the top "
        "segment, positive in tension and 0 when it would push (ahcsim's `rope_tension_n`: "
        "spring and dashpot of the top joint, and while it is slack its dashpot's pull; "
        "MoorDyn: its coupled point's force projected on the top segment, which includes the "
        "top node's half segment, as ahcsim's top joint carries all of the first "
        "segment).\n\n"
        "**The lateral seed.** A vertical line under a modulated tension is parametrically "
        "excited across, so a lateral motion grows from whatever seeds it; without a seed it "
        "grows from round-off in one code and from nothing in the other, and the comparison "
        "depends on round-off. Seeded the same in both codes, the load's largest lateral "
        f"offset in the window is {1e3 * max(lat[k] for k in taut):.1f} mm in MoorDyn over "
        "the taut and near-resonance cases (generalized-α at dt 2 ms: "
        f"{1e3 * max(ga[2][k]['lateral'] for k in taut if ga[2][k]):.1f} mm) and up to "
        f"{1e3 * max(lat[k] for k in slack):.0f} mm over the slack cases "
        f"({1e3 * max(ga[2][k]['lateral'] for k in slack if ga[2][k]):.0f} mm). The load's "
        "drag acts on the velocity vector in both codes, so a heaving load's drag damps its "
        "sway as well (ahcsim's default, the paper's, is per axis, ½ρC_i·S_i·|v_i|v_i, which "
        "leaves a heaving load's sway almost undamped). The load's lateral offset is reported, "
        "not gated: from a 1 mm seed it is a small residue of waves attenuated by drag along "
        "1–3 km, and it depends on the segments (by hand, a 1000 m line swayed 0.3 m at 1.5 s "
        "at the top: the load's offset 19 / 2.9 mm in ahcsim / MoorDyn with 20 m segments, "
        "13.7 / 5.2 mm with 10 m; both the same within 0.6 % at 3–20 s).\n\n"
        "**The slack convention.** Both codes use MoorDyn's: a segment's spring carries no "
        "compression but its dashpot acts in compression too (MoorDyn's Line.cpp applies "
        "Td = BA·l̇/l to every segment; ahcsim `rope.damping.in_slack = true`). Without it, "
        "ahcsim's slack joints carry no force at all, and on the original 0.5 m / 1.5 s case, "
        f"driven {100 * (1 - orig.period / t0(orig)):.0f} % below the line's axial resonance "
        f"(T0 = {t0(orig):.3f} s), the undamped slack spells let the near-resonant response "
        "build up (measured when the convention was adopted).\n\n"
        "**The implicit solvers' order.** Errors against MoorDyn of the minimum tension and "
        "the heave range on two taut cases, at dt 2, 5, 10 and 20 ms:\n\n"
        "| case | solver | " + " | ".join(f"dt {1e3 * d:g} ms" for d in SWEEP_DT)
        + " |\n|---|---|" + "---|" * len(SWEEP_DT) + "\n"
    ]
    for ck in SWEEP_CASES:
        for name, label in (("galpha", "generalized-α"), ("direct", "direct")):
            cells = []
            for d in SWEEP_DT:
                a = ahc[(f"{name}-{1e3 * d:g}ms", ck)][0]
                cells.append("stopped" if a is None else
                             f"min {100 * (a['min'] / md[ck]['min'] - 1):+.1f} %, range "
                             f"{100 * (a['range'] / md[ck]['range'] - 1):+.1f} %")
            out.append(f"| {ck} | {label} | " + " | ".join(cells) + " |\n")
    out.append(
        "\nThe direct solver's errors grow about linearly with the step: a first-order time "
        "error (backward Euler's numerical damping of the load's axial response), not a "
        "modelling difference; the generalized-α solver's stay at what the two codes' "
        "models differ by.\n\n"
        "## What the generalized-α rows show\n\n"
    )
    w2, w20 = worst(taut, 2), worst(taut, 20)
    out.append(
        f"On every taut and near-resonance case it is within its tolerance at both steps: the "
        f"largest error is {w2[0]:.1f} % at dt 2 ms ({w2[2]}, {w2[1]}) and {w20[0]:.1f} % at "
        f"dt 20 ms ({w20[2]}, {w20[1]}).\n\n"
    )
    stopped20 = [k for k in slack if ga[20][k] is None]
    if stopped20:
        out.append(
            f"At dt 20 ms it stops on {len(stopped20)} of the {len(slack)} slack cases "
            f"({', '.join(stopped20)}): Newton does not converge, or its tangent is singular, "
            "in the first slack spells (the times are in the table). By hand, at dt 5 ms it "
            "runs through the ones tried (H4–H7, the public case, 0.5 m / 1.5 s), with "
            "disagreements like those at dt 2 ms.\n\n"
        )
    bad2, bad_keys, allowed = [], [], []
    for k in slack:
        a = ga[2][k]
        if a is None:
            continue
        tol, allow = GALPHA_TOL["slack"], reference_allowance(refs[k], md[k])
        off = [f"{f} {100 * (a[f] / md[k][f] - 1):+.0f} %" for f in tol
               if err(a, md[k], f) > 100 * (tol[f] + allow[f])]
        if off:
            bad2.append(f"{k} ({', '.join(off)})")
            bad_keys.append(k)
        else:
            by = [f"{f} {100 * (a[f] / md[k][f] - 1):+.1f} % (allowed {100 * tol[f]:.0f} + "
                  f"{100 * allow[f]:.1f} %)" for f in tol if err(a, md[k], f) > 100 * tol[f]]
            if by:
                allowed.append(f"{k}: {', '.join(by)}")
    if bad2:
        out.append(
            f"At dt 2 ms it fails on {len(bad2)} of the {len(slack)} slack cases: "
            + "; ".join(bad2) + f". {md_converged(md, half, kinds, bad_keys, ga[2])}\n\n"
        )
    if allowed:
        out.append(
            "It passes only with what the 1-D references cannot resolve added to issue 18's "
            "tolerances on " + "; ".join(allowed) + ".\n\n"
        )
    tol_rows = {k: ahc[("galpha-tol", k)] for k in kinds}
    tol_bad = [k for k in slack if tol_rows[k][0] is None
               or ("galpha-tol", k) in EXPECTED_FAIL]
    cpu = lambda key, ks: sum(ahc[(key, k)][2] for k in ks) / sum(CASE[k].duration for k in ks)
    out.append(
        f"**The step chosen to a tolerance** (`simulation.step_tolerance_m = {STEP_TOL:g}`, dt 20 ms: "
        "the solve takes dt/2^k, one to three levels finer where the local error estimate (β − 1/6)·h²·|Δv̇| "
        "is above the tolerance): it passes every taut and near-resonance case as dt 20 ms "
        f"does, and {len(slack) - len(tol_bad)} of the {len(slack)} slack cases, all but "
        + ", ".join(tol_bad) + f" (seeded; they fail at dt 2 ms as well: the last section). CPU per simulated "
        f"second on the slack cases: {1e3 * cpu('galpha-tol', slack):.0f} ms, against "
        f"{1e3 * cpu('galpha-2ms', slack):.0f} ms at a fixed dt 2 ms; on the taut ones "
        f"{1e3 * cpu('galpha-tol', taut):.1f} ms against {1e3 * cpu('galpha-20ms', taut):.1f} ms "
        "at a fixed 20 ms (the estimate stays below the tolerance there).\n\n"
    )
    out.append(
        "**What the slack disagreements were.** Until this version the generalized-α solver "
        "failed five of the eight slack cases at dt 2 ms (H5's heave range +63 %). Found by "
        "hand (`scripts/crosscheck_by_hand.py` reruns every figure marked so on the current code; those of the old laws came from the builds of the time), four differences of the two models, not of the "
        "solver, and each removed: (1) the load. ahcsim's box hung by its top face, a "
        "pendulum about that point coupled to the line's sway; MoorDyn's load was a point. "
        "MoorDyn's own Body hung the same way (0.75 m above its centre, the same inertia, no "
        "rotational drag) swings as ahcsim's did: on H5 its heave range is 3.71 m and the "
        "load's lateral offset 1.22 m, against 2.05 m and 0.06 m as a point (ahcsim top-hung, "
        "dt 0.5 ms: 3.16 m, 1.3 m); with a rotational drag ½ρ·0.95 m⁵·|ω|ω, a 1.5 m cube's "
        "with C_D = 1, still 3.28 m and 1.66 m. The point cases now hang ahcsim's box by its "
        "centre (`load.attachment_height_m = 0`); the top-hung cases compare the two codes' "
        "rigid loads. (2) The load's drag, per axis in ahcsim and on the velocity vector in "
        "MoorDyn (`load.drag_law`). (3) The end joints' dashpot: the same c on every joint "
        "left the half-length end joints half the damping ratio of the others; with BA over "
        "each joint's length (`rope.damping.axial_n_s`) the two discretizations' 1-D "
        "references agree on 1.5 m / 1.5 s within 1.3 % (they differed by 9 % on the range), "
        "and ahcsim with no lateral seed agrees with MoorDyn on 0.5 m / 1.5 s within 0.1 %. "
        "(4) The reported tension of a slack joint left out its dashpot's pull.\n\n"
        "**What is left.** 1.5 m / 1.5 s (the top at 2.6 g), seeded: it passes since stop 32 "
        "at dt 2 ms and with the step to a tolerance, failed before on the mean (+2.5 %) at "
        "dt 2 ms; chaotic (below), a pass a change at the round-off level can undo. Its "
        "differences are the lateral response "
        "as on 0.5 m / 1.5 s below, not the step. The wire's bending stiffness in MoorDyn "
        "(stop 29; before, MoorDyn had none) moved MoorDyn's max from 677.6 to 575.9 kN and "
        "its mean from 85.5 to 87.4 kN at these 20 m segments. Against MoorDyn with no "
        "bending stiffness (by hand, before stop 29): seeded at dt 0.5 ms it was off as well (max "
        "−8.5 %, mean +3.8 %, range −5.0 %); with no lateral seed at 0.5 ms −0.6 %, +0.2 %, "
        "+0.1 %, and at dt 2 ms max −24 %, mean −1.5 %, range −2.2 % (by hand, "
        "`scripts/crosscheck_by_hand.py`, `--lateral 0`). It is also sensitive: two runs of "
        "it with no seed whose load heave differs by 4e-6 m at 3.8 s differ by 1.1 cm at 16.7 s "
        "(a fixed 0.25 ms step against dt 2 ms with the step chosen to 1e-8 m, by hand; 0.5 "
        "against 0.25 ms: 8e-7 m, then 6e-5 m), so the "
        "step's error in the taut spells between the snaps, which a local error control lets "
        "through, moves its peaks. At 5 m segments, both codes with the wire's bending "
        "stiffness (by hand), each code's own heave range moves by 11–16 % with its step (its max by 1.3 and 4.8 %, its mean by 3.5 and 2.7 %): MoorDyn's "
        "max and heave range 624.9 kN and 13.13 m at dtM 0.1 ms, 616.9 kN and 14.56 m at "
        "0.05 ms; ahcsim's 580.6 kN and 16.13 m at dt 1 ms, 608.2 kN and 13.60 m at 0.5 ms "
        "(mean 86.2 and 88.5 kN against MoorDyn's 89.0 and 85.9): chaotic at that "
        "resolution. "
        "0.5 m / 1.5 s, seeded: bistable (below), and at 20 m segments MoorDyn far from its "
        "own refined answer. The load's lateral offset is "
        f"{1e3 * md['0.5 m / 1.5 s']['lateral']:.0f} mm in MoorDyn and "
        + (f"{1e3 * ga[2]['0.5 m / 1.5 s']['lateral']:.0f}" if ga[2]['0.5 m / 1.5 s'] else "—")
        + " mm in ahcsim. By hand (`scripts/crosscheck_by_hand.py BINARY \"0.5 m / 1.5 s\" "
        "--seg L --dtm S --dt S`; both codes with the wire's bending stiffness, ahcsim the binary of 080396c unless said, max kN / "
        "heave range m, MoorDyn / ahcsim): 20 m 199.3 / 2.261 and 228.4 / 2.516 (dtM 0.5 ms, "
        "dt 2 ms); 10 m 215.5 / 2.396 and 234.7 / 2.745 (0.25 ms, 2 ms); 5 m 230.3 / 2.628 "
        "and 236.3 / 2.726 (0.1 ms, 2 ms; at 0.05 ms and 1 ms 228.4 / 2.627 and 236.4 / "
        "2.722): within the issue's slack tolerances there (+2.6 %, mean +0.0 %, +3.7 %); "
        "2.5 m 234.5 / 2.669 and 304.7 / 4.634 (0.05 ms, 1 ms; MoorDyn at 0.025 ms 231.7 / "
        "2.661; ahcsim 309.9 / 4.734 at 0.5 ms and 306.3 / 4.679 at 0.25 ms with a build "
        "of stop 29 before its stopping rule's change, and 366.8 / 5.139 at 1 ms with stop 29's "
        "and stop 30's); 1.25 m (stop 30) 231.1 / 2.683 and 235.8 / 2.669 (dtM 0.01 ms, dt 1 ms; "
        "+2.1 %, mean −0.0 %, −0.5 %; the load's lateral offset 592 and 199 mm); 2 m 229.9 / "
        "2.598 and 379.8 / 7.76 (dtM 0.02 ms, dt 1 ms). ahcsim alone at dt 1 ms (stop 30; "
        "the same script with `--ahcsim-only`, each change of the scene by `--set`, the seed by "
        "`--lateral 0`): "
        "1.5 m 239.2 / 2.680, 1.75 m 399.7 / 7.19, 2.25 m 233.4 / 2.639, 3 m 236.1 / 2.734, "
        "4 m 235.8 / 2.720; at 2 m 374.3 / 7.77 at 0.5 ms and 376.6 / 7.77 at 0.25 ms, the "
        "same with ρ∞ = 0.5, a tenth of the shear modulus, 20 times the rotational dashpot, "
        "without the dashpot in slack (372.2 / 8.37, the load's lateral offset 0.18 m) and "
        "with no lateral seed (381.5 / 6.34, the load not moving sideways). Not scattered "
        "round one answer but two: the 0.5 m / 1.5 s case is bistable. The purely axial 1-D "
        "references (`scripts/axial_reference.c`) from rest give 215.2 / 2.264 at 2, 2.5 "
        "and 5 m (206 / 2.07 over 49.5–90 s of a 90 s run); at A = 0.6 m, over the same window, they jump to 451 kN "
        "/ 8.48 m; driven at 0.6 m until 40 s and brought down to 0.5 m by 50 s (its last "
        "argument PRE = 1.2) they stay on that high branch, 377.2 / 5.90 (ahcsim's "
        "discretization) and 407.5 / 8.09 (MoorDyn's) at 20 m, 407.3 / 8.16 and 408.8 / 8.07 "
        "at 2 m, over 100–150 s. ahcsim at 1.75–2.5 m (and rapier's joints at 20 m, 384 / "
        "5.97 in the table) lands on the high branch, MoorDyn and the references from rest on "
        "the low one; which one a 3-D run reaches depends on its transient, not on an error "
        "of either code that this shows. The taut 0.5 m / 3 s case at 2 m equals the "
        "references (137.9 / 37.53 / 87.22 kN, 1.786 m). What is left: a gate that names the "
        "branch (or a case away from the jump). "
        "With no bending stiffness MoorDyn's line has no resolved answer: at "
        "5 m 375 / 8.38 (dtM 0.1 ms) and 402 / 7.99 (0.05 ms). With no lateral seed at 5 m, "
        "MoorDyn (215.0 / 2.264) agrees with the 1-D references (215.2 / 2.264 in both "
        "discretizations at 20, 10 and 5 m, RK4 at 0.02 ms); ahcsim does not (230.5 / 2.616 "
        "at dt 1 ms): its line leaves the vertical plane from round-off (the load's offset "
        "across the seed's plane 1e-17 m at 5 s, 1e-5 m at 19 s, 0.13 m at most), and its "
        "heave parts from the references' at t = 19.4 s, in a slack spell. "
        "The same segment dependence shows on a taut line swayed 0.3 m "
        "at the top at 1.5 s (by hand): the load's sway with 20 / 10 / 5 m segments is 19.2 / "
        "13.7 / 11.95 mm in ahcsim (11.1 mm at 2.5 m) and 2.9 / 5.2 / 7.4 mm in MoorDyn (then with no "
        "bending stiffness; at 2.5 m and dtM 0.05 ms its run blew up), both moving to about 10–11 mm. H4 is "
        "chaotic: the 1-D references' figures change with the step of a converged RK4 (the "
        "table above), so its tolerance carries that change. A slack top-hung case is not "
        "gated for the same reason: on H5 hung by its top face MoorDyn's Body gives a heave "
        "range of 3.71 m at dtM 0.5 ms and 4.29 m at 0.25 ms (max 325 and 315 kN); ahcsim "
        "3.54 m at dt 0.5 ms and 4.38 m at 2 ms (317 and 361 kN), by hand. Issue 18 stays "
        "open on these.\n"
    )
    return "".join(out)


if __name__ == "__main__":
    main()
