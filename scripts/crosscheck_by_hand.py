#!/usr/bin/env python3
"""The cross-check's runs by hand: one case of scripts/moordyn_crosscheck.py in
MoorDyn and in ahcsim with one setting changed, figures side by side (MoorDyn /
ahcsim, over the case's window). The figures the notes give as "by hand" come
from these commands.

usage: crosscheck_by_hand.py AHCSIM_BINARY CASE [options]
  CASE        a case key ("H5", "0.5 m / 1.5 s", ...) or "sway": the original
              1000 m line heaved 0.01 m and swayed --sway m at the top, 1.5 s
  --dt S      ahcsim's step (default 0.002), generalized-alpha
  --lateral M the lateral seed of both codes (default the cross-check's 1 mm)
  --seg M     segment length of both codes (default 20; the wire's BA kept)
  --dtm S     MoorDyn's internal step (default the case's, 0.0005)
  --top-hung  the load a box hung by its top face in both (MoorDyn's Body)
  --rot-drag  MoorDyn Body's rotational C_D·A (m^5, default 0; ahcsim has none)
  --ei NM2    MoorDyn's bending stiffness EI (N·m²; default the wire's E·πd⁴/64,
              7206 N·m², as ahcsim's bushings by Eq 12; 0 as before stop 29)
  --sway M    the top's sway for CASE "sway" (default 0.3)
  --tol M     ahcsim's simulation.step_tolerance_m (default none: every step dt)
  --out S     ahcsim's output interval (default its dt)
  --keep DIR  copy ahcsim's run (timeseries.csv, summary.json) to DIR (new)
  --set 'OLD=>NEW'  replace OLD by NEW in ahcsim's scene (repeatable; \n a new
              line), e.g. 'in_slack = true=>in_slack = false',
              'shear_n_s_m = 1000.0=>shear_n_s_m = 0.0',
              '{solver}=>{solver}\nrho_infinity = 0.5'
  --ahcsim-only  skip MoorDyn (its columns then read —)
e.g. crosscheck_by_hand.py $CARGO_TARGET_DIR/release/ahcsim "1.5 m / 1.5 s" --lateral 0 --dt 0.0005
"""
import argparse
import importlib.util
import math
import os
import sys

spec = importlib.util.spec_from_file_location(
    "xc", os.path.join(os.path.dirname(os.path.abspath(__file__)), "moordyn_crosscheck.py"))
xc = importlib.util.module_from_spec(spec)
sys.modules["xc"] = xc
spec.loader.exec_module(xc)

ap = argparse.ArgumentParser()
ap.add_argument("binary")
ap.add_argument("case")
ap.add_argument("--dt", type=float, default=0.002)
ap.add_argument("--lateral", type=float, default=xc.LATERAL)
ap.add_argument("--seg", type=float, default=xc.SEG)
ap.add_argument("--dtm", type=float, default=None)
ap.add_argument("--top-hung", action="store_true")
ap.add_argument("--rot-drag", type=float, default=0.0)
ap.add_argument("--ei", type=float, default=xc.EI)
ap.add_argument("--sway", type=float, default=0.3)
ap.add_argument("--tol", type=float, default=None)
ap.add_argument("--out", type=float, default=None)
ap.add_argument("--keep", default=None)
ap.add_argument("--set", action="append", default=[])
ap.add_argument("--ahcsim-only", action="store_true")
a = ap.parse_args()

if a.case == "sway":
    case = xc.Case("sway", "original", 1000.0, xc.PAPER_WIRE,
                   xc.Load(9071.62, 3.375, 0.0, 0.02 * xc.DRAG_AREA), 0.01, 1.5, 10.0, 60.0)
    a.lateral = a.sway
else:
    case = xc.CASE[a.case]
# The same wire: its BA = c·20 m whatever the segments.
case = case._replace(seg=a.seg, hung="top" if a.top_hung else case.hung)
xc.CASE[case.key] = case
xc.LATERAL, xc.KEEP, xc.OUT_DT = a.lateral, a.keep, a.out
xc.EI = a.ei
xc.MD_BODY = xc.MD_BODY.replace("|0 {ca}", f"|{a.rot_drag:g} {{ca}}")
xc.SOLVER["by-hand"] = ("by-hand", "by hand", a.dt, "generalized-alpha", [])
if a.tol is not None:
    xc.SOLVER_EXTRA["by-hand"] = f"\nstep_tolerance_m = {a.tol!r}"

for edit in a.set:
    old, new = edit.replace("\\n", "\n").split("=>")
    if old not in xc.SCENE:
        sys.exit(f"--set: {old!r} is not in ahcsim's scene")
    xc.SCENE = xc.SCENE.replace(old, new)

a.dtm = a.dtm or case.dtm
nan = float("nan")
md = (dict.fromkeys(("max", "min", "mean", "range", "lateral"), nan) if a.ahcsim_only
      else xc.moordyn_run(case.key, a.dtm)[0])
ah, why, wall, cpu = xc.ahcsim_run(a.binary, "by-hand", case.key)
if ah is None:
    sys.exit(f"ahcsim: {why}")
print(f"{case.key}: MoorDyn (dtM {a.dtm * 1e3:g} ms) / ahcsim (dt {a.dt * 1e3:g} ms), "
      f"segments {a.seg:g} m, seed {a.lateral * 1e3:g} mm" + (", top-hung" if a.top_hung else "")
      + (f", tolerance {a.tol:g} m" if a.tol is not None else "")
      + "".join(f", set {e!r}" for e in a.set) + f"; ahcsim {cpu:.1f} s CPU")
for f, scale, unit in (("max", 1e3, "kN"), ("min", 1e3, "kN"), ("mean", 1e3, "kN"),
                       ("range", 1.0, "m"), ("lateral", 1e-3, "mm")):
    rel = f" ({100 * (ah[f] / md[f] - 1):+.1f} %)" if md[f] and not math.isnan(md[f]) else ""
    print(f"  {f:8s} {md[f] / scale:10.4g} / {ah[f] / scale:10.4g} {unit}{rel}")
for k, v in sorted(ah["solver"].items()):
    print(f"  {k} {v:g}")
