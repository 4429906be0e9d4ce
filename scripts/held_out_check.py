#!/usr/bin/env python3
"""A held-out cross-check of ahcsim against MoorDyn on vertical-line cases that
scripts/moordyn_crosscheck.py does not hold (N1-N5, chosen at stop 33 and never
tuned to), with that script's own models, runs, figures and gating: MoorDyn at
its step and half of it, ahcsim's generalized-alpha solve at dt 2 ms, 20 ms and
20 ms with the step chosen to 1e-4 m, and the 1-D axial references. The figures
are in docs/held-out-check.md.

usage: held_out_check.py BINARY OUTDIR run [CASES...]     # every job; results
                                                          # kept in OUTDIR/results.json
                                                          # (ahcsim's for this BINARY only)
       held_out_check.py BINARY OUTDIR extra SOLVERKEY CASES...  # e.g. galpha-1ms
       held_out_check.py BINARY OUTDIR report [CASES...]  # tables, also OUTDIR/report.md
       held_out_check.py BINARY OUTDIR check [CASES...]   # what the gating needs (no
                                                          # MoorDyn at half its step), the
                                                          # report, exit 1 if a gated run fails
Needs the moordyn package (pip install moordyn==2.7.2) and a C compiler.
"""
import concurrent.futures
import hashlib
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import moordyn_crosscheck as mc  # noqa: E402

BIN = os.path.abspath(sys.argv[1]) if len(sys.argv) > 2 else None
OUT = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else None
RAW = os.path.join(OUT, "results.json") if OUT else None
NEW = [
    mc.held_out("N1", 2000.0, 7500.0, 0.9, 5.5),
    mc.held_out("N2", 1200.0, 6000.0, 0.8, 2.4),
    mc.held_out("N3", 2800.0, 5600.0, 1.0, 4.0),
    mc.held_out("N4", 1000.0, 8700.0, 0.6, 1.9),
    mc.held_out("N5", 1800.0, 7000.0, 0.5, 6.5, ramp=0.0),
]
# Fresh cases (stop 36, an independent reviewer's, never tuned to): run by name,
# e.g. `held_out_check.py BINARY OUTDIR check F1 F1h F4`; not in CI (docs/held-out-check.md).
# The 32 mm EA and EI are the script's; a lighter and a heavier rope by mass and drag
# (a 2.0 kg/m steel rope is refused by ahcsim's density check).
LIGHT = mc.Rope(3.3, 0.8, 0.02, 0.05 * math.sqrt(mc.EA * 3.3))
HEAVY = mc.Rope(7.0, 1.5, 0.015, 0.05 * math.sqrt(mc.EA * 7.0))


def fresh(key, length, mass, amp, period, ramp=10.0, rope=mc.WIRE_32, seg=mc.SEG, dtm=mc.DTM):
    """Issue 18's load (1.5 m box volume, C_A 1, C_D S 7.07 m^2), 120 s."""
    return mc.Case(key, "fresh", length, rope, mc.Load(mass, 3.375, 1.0, 1.0 * mc.DRAG_AREA),
                   amp, period, ramp, 120.0, "centre", seg, dtm)


_F6 = fresh("F6", 2000.0, 7500.0, 0.25, 1.0)
_F6b = fresh("F6b", 2000.0, 12000.0, 0.1, 1.0)
FRESH = [
    fresh("F1", 2000.0, 7000.0, 0.5, 3.6, rope=LIGHT),            # light rope
    fresh("F1h", 2000.0, 7000.0, 0.5, 3.6, rope=HEAVY),           # heavy rope
    fresh("F2", 1500.0, 7000.0, 0.6, 3.5, seg=10.0, dtm=0.00025),  # 10 m segments
    fresh("F3", 1500.0, 7000.0, 0.6, 3.5, seg=50.0),               # 50 m segments
    fresh("F3m", 1500.0, 7000.0, 0.6, 3.5),                        # the same line, 20 m
    fresh("F4", 3000.0, 4000.0, 0.6, 6.0),                         # 3000 m, light load
    fresh("F5", 1000.0, 8700.0, 0.15, 0.9, ramp=0.0),              # short period, no ramp
    _F6._replace(period=mc.t0(_F6)),                               # T/T0 = 1.000
    _F6b._replace(period=mc.t0(_F6b)),                             # T/T0 = 1.000, taut
    fresh("F7", 500.0, 15000.0, 1.0, 3.0),                         # short line, heavy load
]
# Fresh set G (stop 38, an independent checker's, never tuned to): kinds not in N1-N5 / F1-F7;
# run by name (`held_out_check.py BINARY OUTDIR check G1 ... G15`), not in CI
# (docs/held-out-check.md "Stop 38"). HELD_OUT_JOBS sets the worker count (default 2).
G = [
    fresh("G1", 300.0, 10000.0, 0.6, 3.0),                     # short line, load dominates
    fresh("G2", 2000.0, 7500.0, 2.0, 12.0),                    # long period, far below resonance
    fresh("G3", 1500.0, 8000.0, 0.5, 5.0),                     # lateral top motion 0.4 m
    fresh("G4", 1000.0, 4500.0, 0.8, 2.5),                     # light load, slack often
    fresh("G5", 3000.0, 18000.0, 1.0, 7.0),                    # heavy load on 3000 m
    fresh("G6", 2500.0, 9000.0, 0.4, 4.0, rope=LIGHT),         # near resonance, light rope
    fresh("G7", 1500.0, 10000.0, 0.25, 2.7, rope=HEAVY),       # below resonance, heavy rope
    fresh("G8", 400.0, 8000.0, 0.3, 4.0),                      # short line, lateral 0.5 m > heave
    # A second round, harder versions of the same kinds.
    fresh("G9", 1000.0, 6000.0, 0.8, 2.5),                     # lateral 0.8 m = heave, slack
    fresh("G10", 300.0, 12000.0, 3.0, 14.0),                   # short line, 14 s, 3 m heave
    fresh("G11", 2000.0, 4000.0, 1.0, 3.0),                    # light 4 t load on 2000 m
    fresh("G12", 1500.0, 6000.0, 0.5, 2.5, rope=LIGHT),        # light rope at resonance
    fresh("G13", 3000.0, 20000.0, 0.5, 5.4),                   # 20 t on 3000 m at resonance
    fresh("G14", 160.0, 12000.0, 0.15, 1.0),                   # 160 m, 12 t, near resonance
    fresh("G15", 400.0, 8000.0, 0.3, 6.7),                     # lateral 0.5 m near the 1st sway mode
    # Diagnostics of the failures: G9 with the 1 mm seed, G12 with no lateral motion.
    fresh("G9s", 1000.0, 6000.0, 0.8, 2.5),
    fresh("G12n", 1500.0, 6000.0, 0.5, 2.5, rope=LIGHT),
    fresh("G3f", 1500.0, 8000.0, 0.5, 5.0, seg=10.0, dtm=0.00025),  # G3 at 10 m segments
]
# Lateral top amplitude per case (m); every other case the script's 1 mm seed.
LATERAL_BY_KEY = {"G3": 0.4, "G8": 0.5, "G9": 0.8, "G15": 0.5, "G12n": 0.0, "G3f": 0.4}
mc.WINDOW["fresh"] = 60.0
mc.CASES += NEW + FRESH + G
for c in NEW + FRESH + G:
    mc.CASE[c.key] = c
# A 1 ms generalized-alpha setting, as crosscheck_by_hand.py --dt 0.001 builds it.
mc.SOLVER["galpha-1ms"] = ("galpha-1ms", "generalized-alpha, dt 1 ms", 0.001, "generalized-alpha", [])
mc.SOLVER["galpha-0.5ms"] = ("galpha-0.5ms", "generalized-alpha, dt 0.5 ms", 0.0005, "generalized-alpha", [])
SOLVERS3 = ["galpha-2ms", "galpha-20ms", "galpha-tol"]


def binary_sha256():
    h = hashlib.sha256()
    with open(BIN, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def load():
    """The results kept in OUTDIR; ahcsim's only where they are this BINARY's
    (MoorDyn's and the 1-D references' do not depend on it)."""
    sha = binary_sha256()
    res = {}
    if os.path.exists(RAW):
        with open(RAW) as f:
            res = json.load(f)
    if res.get("binary_sha256") != sha:
        res = {k: v for k, v in res.items() if not k.startswith("ah|")}
    res["binary_sha256"] = sha
    return res


def save(res):
    tmp = RAW + ".tmp"
    with open(tmp, "w") as f:
        json.dump(res, f, indent=1)
    os.replace(tmp, RAW)


def job(kind, key, arg, ref_bin=None):
    mc.LATERAL = LATERAL_BY_KEY.get(key, 0.001)
    if kind == "md":
        figs, wall, cpu = mc.moordyn_run(key, arg)
        return dict(figs=figs, wall=wall, cpu=cpu)
    if kind == "ref":
        mode, dt = arg
        return dict(figs=mc.reference_run(ref_bin, key, mode, dt))
    figs, why, wall, cpu = mc.ahcsim_run(BIN, arg, key)
    return dict(figs=figs, why=why, wall=wall, cpu=cpu)


def name(kind, key, arg):
    if kind == "md":
        return f"md|{key}|{arg:g}"
    if kind == "ref":
        return f"ref|{key}|{arg[0]}|{arg[1]:g}"
    return f"ah|{key}|{arg}"


def run(todo):
    res = load()
    todo = [j for j in todo if name(*j) not in res]
    build = tempfile.TemporaryDirectory()
    ref_bin = mc.reference_build(build.name)
    with concurrent.futures.ProcessPoolExecutor(max_workers=int(os.environ.get("HELD_OUT_JOBS", "2"))) as pool:
        futs = {pool.submit(job, *j, ref_bin): j for j in todo}
        for f in concurrent.futures.as_completed(futs):
            j = futs[f]
            r = f.result()
            res[name(*j)] = r
            save(res)
            fg = r["figs"]
            print(name(*j), mc.fmt_figs(fg) if fg else r.get("why"),
                  f"cpu {r.get('cpu', 0):.1f} s wall {r.get('wall', 0):.1f} s", flush=True)


def cmd_run(keys, half=True):
    todo = []
    for k in keys:
        c = mc.CASE[k]
        todo += [("md", k, c.dtm)] + ([("md", k, c.dtm / 2)] if half else [])
        todo += [("ah", k, s) for s in SOLVERS3]
        todo += [("ref", k, (mode, dt)) for mode in (0, 1) for dt in mc.REF_DT]
    # costliest first
    todo.sort(key=lambda j: -(mc.CASE[j[1]].length * (4 if j[0] == "md" else 1)))
    run(todo)


def rel(a, m):
    return 100 * (a / m - 1) if m else float('nan')


def cmd_report(keys):
    """Prints the tables; returns the gated runs that failed."""
    res = load()
    out = []
    failed = []
    for k in keys:
        c = mc.CASE[k]
        md = res.get(name("md", k, c.dtm)); hf = res.get(name("md", k, c.dtm / 2))
        if not md:
            continue
        m = md["figs"]
        kind = mc.classify(c, m)
        band = mc.slack_band(c)
        refs = {}
        for mode in (0, 1):
            for dt in mc.REF_DT:
                r = res.get(name("ref", k, (mode, dt)))
                if r:
                    refs[(mode, dt)] = r["figs"]
        allow = mc.reference_allowance(refs, m) if kind == "slack" and len(refs) == 4 else None
        a0, b0 = mc.window(c)
        out.append(f"\n## {k}: {c.length:.0f} m, {c.load.mass:.0f} kg, A {c.amp} m, T {c.period} s, "
                   f"ramp {c.ramp:g} s, lateral {LATERAL_BY_KEY.get(k, 0.001):g} m, rope {c.rope.mu:g} kg/m; T0 {mc.t0(c):.3f} s, T/T0 {c.period / mc.t0(c):.3f}; "
                   f"static top {mc.static_top(c) / 1e3:.1f} kN, slack band {band / 1e3:.2f} kN; "
                   f"window {a0:.1f}-{b0:.0f} s; MoorDyn min strain {100 * m['min_strain']:+.4f} % -> kind: {kind}")
        out.append(f"MoorDyn dtM {c.dtm * 1e3:g} ms: {mc.fmt_figs(m)}; CPU {md['cpu']:.1f} s (wall {md['wall']:.1f})")
        if hf:
            h = hf["figs"]
            out.append(f"MoorDyn dtM {c.dtm * 5e2:g} ms: {mc.fmt_figs(h)}; CPU {hf['cpu']:.1f} s; change "
                       + ", ".join(f"{f} {rel(h[f], m[f]):+.2f} %" for f in mc.FIGURES)
                       + f" (min Δ {(h['min'] - m['min']) / 1e3:+.2f} kN)")
        if refs:
            for mode in (0, 1):
                for dt in mc.REF_DT:
                    if (mode, dt) in refs:
                        out.append(f"  1-D ref mode {mode} ({'MoorDyn' if mode == 0 else 'ahcsim'} discr.) dt {dt:g}: "
                                   + mc.fmt_figs(refs[(mode, dt)]))
        if allow:
            out.append("  reference allowance: " + ", ".join(
                f"{f} {100 * allow[f]:.2f} %" if f != "min" else f"min {allow[f] / 1e3:.2f} kN"
                for f in mc.FIGURES))
        for s in SOLVERS3 + ["galpha-1ms", "galpha-0.5ms"]:
            r = res.get(name("ah", k, s))
            if not r:
                continue
            tol = mc.tolerances(s, kind)
            if r["figs"] is None:
                out.append(f"| {s} | FAIL ({r['why']}) | cpu {r['cpu']:.1f} s |")
                if s in SOLVERS3:
                    failed.append(f"{k} {s}")
                continue
            a = r["figs"]
            chk = mc.compare(a, m, tol, band, allow)
            ok = all(v for _, v in chk.values())
            bad = [f for f in mc.FIGURES if not chk[f][1]]
            gated = s in SOLVERS3
            if gated and not ok:
                failed.append(f"{k} {s}: " + ",".join(bad))
            status = ("pass" if ok else "FAIL: " + ",".join(bad)) if gated else (
                "(not gated; would " + ("pass" if ok else "fail: " + ",".join(bad)) + ")")
            out.append(f"| {s} | " + " | ".join(chk[f][0] for f in mc.FIGURES)
                       + f" | lat {1e3 * m['lateral']:.1f}/{1e3 * a['lateral']:.1f} mm | tol {mc.tol_text(tol, band, allow)}"
                       + f" | {status} | cpu {r['cpu']:.1f} s | "
                       + " ".join(f"{kk}={vv:g}" for kk, vv in sorted((a.get('solver') or {}).items())))
    text = "\n".join(out)
    print(text)
    with open(os.path.join(OUT, "report.md"), "w") as f:
        f.write(text + "\n")
    return failed


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    os.makedirs(OUT, exist_ok=True)
    what = sys.argv[3]
    keys = sys.argv[4:] or [c.key for c in NEW]
    if what == "run":
        cmd_run(keys)
    elif what == "extra":
        s = keys[0]
        run([("ah", k, s) for k in keys[1:]])
    elif what == "check":
        cmd_run(keys, half=False)
        failed = cmd_report(keys)
        if failed:
            sys.exit("held-out check: FAILED: " + "; ".join(failed))
        print(f"held-out check: every gated run of {', '.join(keys)} passes")
    else:
        cmd_report(keys)
