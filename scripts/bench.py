#!/usr/bin/env python3
"""Wall time per simulated second and real-time factor of ahcsim on the bundled
benchmark scenes; with --moordyn, the CPU time of ahcsim's generalized-α solve and
of MoorDyn (PyPI `moordyn`) on the cross-check's vertical lines, MoorDyn at its
cheapest internal step within 1 % of its own finest, and ahcsim's error against
that finest.

Each ahcsim figure is the wall time of one `ahcsim run` process (start-up and
output included) on a copy of the scene with its duration set here.

usage: bench.py AHCSIM_BINARY [SECONDS]
       bench.py --compare OLD_BINARY NEW_BINARY [SECONDS] [REPEATS]

       bench.py --instructions OLD_BINARY NEW_BINARY [SECONDS]   (also the
                                     cross-check's slack cases; needs moordyn)

       bench.py --moordyn BINARY

       bench.py --counts BINARY [BINARY ...]

       bench.py --segments BINARY

--counts gives each binary's Newton iterations and factorisations on the
generalized-α scenes; --segments the generalized-α solve's cost per segment past
the start. --compare times two binaries in one run, alternating them scene by scene (REPEATS
times each, default 5, median kept), for a before/after of a change. On a shared
machine the runs spread by tens of per cent; --instructions counts the instructions
each binary executes on the same scenes (valgrind, exact from run to run).
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# (name, scene, the line solver to run it with in place of the scene's, or None)
SCENES = [
    ("bare 1000 m line, 50 segments, still", "scenes/bare/line-1000m-still.toml", None),
    ("paper 55 kN / 1000 m / level 3, ideal AHC", "scenes/paper/table5-level3-55kN-1000m-ahc-on.toml", None),
    ("55 kN / 1000 m / sea state 3, ideal AHC, sheave contact (generalized-α, no mass scaling)", "scenes/contact/ss3-55kN-ahc-contact.toml", None),
    ("the same with the drum modelled (sheave and drum contact)", "scenes/contact/ss3-55kN-ahc-drum-contact.toml", None),
    ("sheave contact, the direct solve (backward Euler, mass-scaled)", "scenes/contact/ss3-55kN-ahc-contact.toml", "direct"),
    ("sheave and drum contact, the direct solve", "scenes/contact/ss3-55kN-ahc-drum-contact.toml", "direct"),
]


def run_scene(binary, rel, seconds, workdir, prefix=(), solver=None, edits=()):
    """Wall time of `ahcsim run` on a copy of scene `rel` lasting `seconds` (with
    `line_solver = solver` if given, and each (pattern, replacement) of `edits`
    applied to its lines), run under the command `prefix` (e.g. valgrind) if
    given; and the finished process."""
    src = os.path.join(ROOT, rel)
    with open(src) as f:
        text = f.read()
    text = re.sub(r"(?m)^duration_s = .*$", f"duration_s = {seconds}", text, count=1)
    if solver:
        text = re.sub(r"(?m)^line_solver = .*$", f'line_solver = "{solver}"', text, count=1)
    for pattern, replacement in edits:
        text = re.sub(f"(?m){pattern}", replacement, text)
    # Keep relative paths (records) valid: write the copy beside the original.
    copy = os.path.join(os.path.dirname(src), f".bench-{os.getpid()}.toml")
    with open(copy, "w") as f:
        f.write(text)
    try:
        out = os.path.join(workdir, os.path.basename(rel))
        start = time.perf_counter()
        p = subprocess.run([*prefix, binary, "run", copy, "--out", out], check=True,
                           capture_output=True, text=True)
        return time.perf_counter() - start, p
    finally:
        os.remove(copy)


def cpu_seconds(binary, rel, seconds, workdir, solver=None, edits=()):
    """CPU time (user + system) of one `ahcsim run`: less disturbed than wall time by
    other work on a shared machine."""
    import resource
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run_scene(binary, rel, seconds, workdir, solver=solver, edits=edits)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def instructions(binary, rel, seconds, workdir, solver=None):
    """Instructions one `ahcsim run` executes (valgrind's callgrind): unlike times,
    the same from run to run and undisturbed by other work on the machine."""
    _, p = run_scene(binary, rel, seconds, workdir,
                     ("valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null"),
                     solver)
    m = re.search(r"Collected : (\d+)", p.stderr)
    if not m:
        raise RuntimeError(f"callgrind gave no count on {rel}: {p.stderr[-500:]}")
    return int(m.group(1))


def compare(old, new, seconds, repeats, measure, what, fmt):
    """A before / after table: `measure(binary, scene, seconds, workdir)` of each
    scene, the two binaries alternating, median of `repeats`."""
    print(f"ahcsim before / after, {seconds:g} s simulated per scene, median of {repeats} "
          f"alternating runs: {what}\n")
    print("| Scene | Before | After | After / before | Spread of the runs (before, after) |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for name, rel, solver in SCENES:
            vals = {old: [], new: []}
            for _ in range(repeats):
                for b in (old, new):
                    vals[b].append(measure(b, rel, seconds, work, solver))
            med = {b: sorted(v)[len(v) // 2] for b, v in vals.items()}
            spread = {b: (max(v) - min(v)) / med[b] for b, v in vals.items()}
            print(f"| {name} | {fmt(med[old])} | {fmt(med[new])} | {med[new] / med[old]:.4f} "
                  f"| {100 * spread[old]:.0f} %, {100 * spread[new]:.0f} % |")


def solver_counts(binaries, seconds):
    """The generalized-α solve's Newton iterations and tangent factorisations
    (the summary's `line_solver_*`) on the two contact scenes over `seconds`, and
    on the cross-check's public slack case (120 s at dt 2 ms), for each binary."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import moordyn_crosscheck as mc

    print("| Case | " + " | ".join(f"`{b}` iterations / factorisations" for b in binaries) + " |")
    print("|---|" + "---|" * len(binaries))
    keys = ("line_solver_newton_iterations", "line_solver_factorizations")
    for name, rel, solver in SCENES:
        # The contact scenes as bundled (the generalized-α solve).
        if solver is not None or "scenes/contact/" not in rel:
            continue
        cells = []
        for b in binaries:
            with tempfile.TemporaryDirectory() as work:
                run_scene(b, rel, seconds, work, solver=solver)
                out = os.path.join(work, os.path.basename(rel), "summary.json")
                with open(out) as f:
                    m = json.load(f)["metrics"]
            cells.append(" / ".join(f"{m[k]:.0f}" for k in keys))
        print(f"| {name}, {seconds:g} s | " + " | ".join(cells) + " |")
    cells = []
    for b in binaries:
        figs, stop, _, _ = mc.ahcsim_run(b, "galpha-2ms", "public")
        cells.append(stop or " / ".join(f"{figs['solver'][k]:.0f}" for k in keys))
    print("| the cross-check's public case, generalized-α at dt 2 ms | " + " | ".join(cells) + " |")


# The segments of the heaving 1000 m line (`cargo bench -- segments-generalized-alpha`)
# and the two durations whose difference is the cost past the start.
SEGMENT_RUNS = [(50, 1.0, 201.0), (1000, 1.0, 21.0), (10_000, 1.0, 5.0)]


def segments(binary):
    """CPU per segment per simulated second of the generalized-α solve on the
    heaving 1000 m line at dt 20 ms, from the difference of two run lengths (so
    without the start-up and the first second's tangent refreshes)."""
    rel = "scenes/bare/line-1000m-heave-direct.toml"
    print("| Segments | CPU, shorter run | CPU, longer run | µs per segment per simulated s past the start |")
    print("|---|---|---|---|")
    for n, short, long_ in SEGMENT_RUNS:
        edits = [(r"^(fine|coarse)_length_m = .*$", rf"\1_length_m = {1000.0 / n}")]
        cpu = []
        for secs in (short, long_):
            with tempfile.TemporaryDirectory() as work:
                cpu.append(cpu_seconds(binary, rel, secs, work, "generalized-alpha", edits))
        per = (cpu[1] - cpu[0]) / (long_ - short) / n * 1e6
        print(f"| {n} | {cpu[0]:.2f} s ({short:g} s) | {cpu[1]:.2f} s ({long_:g} s) | {per:.1f} |")


def main():
    if sys.argv[1] == "--counts":
        solver_counts(sys.argv[2:], 30.0)
        return
    if sys.argv[1] == "--segments":
        segments(sys.argv[2])
        return
    if sys.argv[1] == "--moordyn":
        moordyn_speed(sys.argv[2])
        return
    if sys.argv[1] == "--instructions":
        seconds = float(sys.argv[4]) if len(sys.argv) > 4 else 2.0
        compare(sys.argv[2], sys.argv[3], seconds, 1, instructions,
                "instructions executed by `ahcsim run` (valgrind callgrind; start-up and "
                "output included)", lambda n: f"{n / 1e9:.3f} G")
        slack_instructions(sys.argv[2], sys.argv[3], seconds)
        return
    if sys.argv[1] == "--compare":
        seconds = float(sys.argv[4]) if len(sys.argv) > 4 else 20.0
        repeats = int(sys.argv[5]) if len(sys.argv) > 5 else 5
        compare(sys.argv[2], sys.argv[3], seconds, repeats, cpu_seconds,
                "CPU time of `ahcsim run` per simulated second",
                lambda c: f"{1000 * c / seconds:.1f} ms")
        return
    binary = sys.argv[1]
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
    print(f"ahcsim, {seconds:g} s simulated per scene (wall time of `ahcsim run`):\n")
    print("| Scene | Wall per simulated s | Real-time factor |")
    print("|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for name, rel, solver in SCENES:
            wall, _ = run_scene(binary, rel, seconds, work, solver=solver)
            print(f"| {name} | {1000 * wall / seconds:.1f} ms | {seconds / wall:.1f}× |")
    # Escape-study throughput: two contact runs side by side, as a study runs them.
    rel = "scenes/contact/ss4-55kN-no-ahc-contact.toml"
    with tempfile.TemporaryDirectory() as work:
        start = time.perf_counter()
        procs = []
        for k in range(2):
            src = os.path.join(ROOT, rel)
            with open(src) as f:
                text = re.sub(r"(?m)^duration_s = .*$", f"duration_s = {seconds}", f.read(), count=1)
            copy = os.path.join(work, f"s{k}.toml")
            with open(copy, "w") as f:
                f.write(text)
            procs.append(subprocess.Popen([binary, "run", copy, "--out", os.path.join(work, f"r{k}")],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for p in procs:
            p.wait()
        wall = time.perf_counter() - start
    per_run = wall * 600.0 / seconds
    print(f"\nEscape-study throughput: two {seconds:g} s runs of {rel} side by side took {wall:.1f} s, "
          f"so about {2 * 3600 / per_run:.0f} runs of 600 s per hour on 2 cores (issue 18: 1000)")
    print("\nAgainst MoorDyn at equal accuracy: `python3 scripts/bench.py --moordyn BINARY`")


# Cases of the cross-check (scripts/moordyn_crosscheck.py) for the speed at equal
# accuracy: taut ones, where the target is ahcsim at <= 0.2x MoorDyn's time,
# and slack ones, where it is no slower than MoorDyn.
TAUT = ["0.5 m / 5.0 s", "0.5 m / 3.0 s", "H1", "H3"]
SLACK = ["public", "H6", "H7"]
# MoorDyn's internal steps tried, finest first: the finest is its reference.
DTMS = [0.00025, 0.0005, 0.001, 0.002]
# ahcsim's settings (the cross-check's solver keys) for each kind of case.
AHCSIM = {"taut": ["galpha-20ms"], "slack": ["galpha-2ms", "galpha-tol"]}


def off(f, ref):
    """The largest error of figures `f` against `ref`: max, mean and heave range
    relative to themselves, the minimum relative to the maximum (it is 0 or near it
    where the line goes slack)."""
    errs = [abs(f[k] / ref[k] - 1) for k in ("max", "mean", "range")]
    return max(errs + [abs(f["min"] - ref["min"]) / ref["max"]])


def slack_instructions(old, new, seconds):
    """Rows of the before / after table for the cross-check's slack cases
    (`SLACK`) on the generalized-α solve at dt 2 ms, `seconds` long."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import moordyn_crosscheck as mc

    with tempfile.TemporaryDirectory() as work:
        for key in SLACK:
            scene = os.path.join(work, "scene.toml")
            with open(scene, "w") as f:
                f.write(mc.scene_text(key, "galpha-2ms", seconds))
            n = {}
            for b in (old, new):
                p = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                                    b, "run", scene, "--out", os.path.join(work, f"run-{len(n)}")],
                                   check=True, capture_output=True, text=True)
                n[b] = int(re.search(r"Collected : (\d+)", p.stderr).group(1))
            print(f"| MoorDyn cross-check {key} (slack), generalized-α at dt 2 ms | "
                  f"{n[old] / 1e9:.3f} G | {n[new] / 1e9:.3f} G | {n[new] / n[old]:.4f} | one run each |")


def moordyn_speed(binary):
    """CPU per simulated second of MoorDyn at its cheapest internal step within 1 % of
    its own finest (`DTMS`), and of ahcsim's generalized-α solve, on the cross-check's
    cases; ahcsim's time is its whole process (start-up, CSV of every 2 ms step),
    MoorDyn's its stepping loop called from Python every 2 ms."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import moordyn_crosscheck as mc

    print("| Case | MoorDyn dtM (cheapest within 1 % of its 0.25 ms) | MoorDyn CPU per s | "
          "ahcsim setting | ahcsim CPU per s | ahcsim off MoorDyn 0.25 ms | ahcsim / MoorDyn time |")
    print("|---|---|---|---|---|---|---|")
    ratios = {"taut": [], "slack": []}
    for kind, keys in (("taut", TAUT), ("slack", SLACK)):
        for key in keys:
            dur = mc.CASE[key].duration
            runs = []
            for dtm in DTMS:
                figs, _, cpu = mc.moordyn_run(key, dtm)
                if not all(map(math.isfinite, (figs["max"], figs["min"]))):
                    break
                runs.append((dtm, figs, cpu))
            ref = runs[0][1]
            dtm, _, md_cpu = [r for r in runs if off(r[1], ref) < 0.01][-1]
            for sk in AHCSIM[kind]:
                figs, stop, _, cpu = mc.ahcsim_run(binary, sk, key)
                if figs is None:
                    print(f"| {key} | {1e3 * dtm:g} ms | {1e3 * md_cpu / dur:.1f} ms | "
                          f"{mc.SOLVER[sk][1]} | stopped: {stop} | | |")
                    continue
                ratios[kind].append(cpu / md_cpu)
                print(f"| {key} ({kind}) | {1e3 * dtm:g} ms | {1e3 * md_cpu / dur:.1f} ms | "
                      f"{mc.SOLVER[sk][1]} | {1e3 * cpu / dur:.1f} ms | "
                      f"{100 * off(figs, ref):.2f} % | {cpu / md_cpu:.2f} |")
    for kind, target in (("taut", "≤ 0.2"), ("slack", "≤ 1")):
        r = ratios[kind]
        if r:
            print(f"\n{kind} cases: ahcsim / MoorDyn CPU time {min(r):.2f}–{max(r):.2f} "
                  f"(target {target})")


if __name__ == "__main__":
    main()
