#!/usr/bin/env python3
"""Runs the test suite's mutation check: each plausible physics bug in MUTANTS is
applied alone to a copy of the tree, the tests meant to catch it are run, and the
outcome is written as a Markdown table (docs/mutations.md).

    python3 scripts/mutants.py [--only ID,ID] [--out docs/mutations.md]

The copy lives in a temporary folder and builds into its own cargo target dir
($AHCSIM_MUTANTS_TARGET, default ~/.cache/ahcsim-mutants-target), so the
working tree and its build are never touched. A mutant must compile; one that
does not is reported as such, not as caught. The unmutated copy runs first and
must pass, or nothing is reported.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# id, the bug in words, file, exact text, its replacement, the test filters.
MUTANTS = [
    # The rigid model (src/model/rigid.rs), against the Cartesian pendulum.
    ("rigid-eq10-inertia-sign", "Eq 10: the inertia term's sign flipped",
     "src/model/rigid.rs", "wet_weight * cb - inertia * dot(a, e_r)",
     "wet_weight * cb + inertia * dot(a, e_r)",
     ["rigid_model_matches_a_cartesian_pendulum"]),
    ("rigid-eq10-drag-dropped", "Eq 10: the load drag dropped from the tension",
     "src/model/rigid.rs", "- inertia * dot(a, e_r) + dot(drag, e_r);",
     "- inertia * dot(a, e_r);",
     ["rigid_model_matches_a_cartesian_pendulum"]),
    ("rigid-eq9-ship-forcing", "Eq 9: the pivot's acceleration a_B·e_β dropped",
     "src/model/rigid.rs", "- (2.0 * ld * beta_d + dot(ab, e_b)) / l;",
     "- (2.0 * ld * beta_d) / l;",
     ["rigid_model_matches_a_cartesian_pendulum"]),
    ("rigid-eq9-coriolis", "Eq 9: the Coriolis term 2·l̇·β̇ dropped",
     "src/model/rigid.rs", "- (2.0 * ld * beta_d + dot(ab, e_b)) / l;",
     "- (dot(ab, e_b)) / l;",
     ["rigid_model_matches_a_cartesian_pendulum"]),
    ("rigid-rope-drag-x4", "Eq 8: the rope-drag moment lumped at the tip (×4)",
     "src/model/rigid.rs", "beta_d.abs() * beta_d * l.powi(4) / 4.0",
     "beta_d.abs() * beta_d * l.powi(4)",
     ["rigid_model_matches_a_cartesian_pendulum"]),
    ("rigid-ideal-ahc-sign", "ideal AHC paying out the wrong way (rigid)",
     "src/model/rigid.rs", "[self.p.length0_m + bk.p.z - self.zb0, bk.v.z, bk.a.z]",
     "[self.p.length0_m - bk.p.z + self.zb0, -bk.v.z, -bk.a.z]",
     ["rigid_model_matches_a_cartesian_pendulum"]),
    # Hydrodynamics (src/env/hydro.rs).
    ("rope-normal-drag-off", "no normal drag on the rope",
     "src/env/hydro.rs", "let fn_ = -0.5 * w.rho * cn * d * l * vn.length() * vn;",
     "let fn_ = 0.0 * vn;",
     ["swinging_line_decays"]),
    ("rope-normal-drag-x2", "the rope's normal drag doubled (C_n on the radius)",
     "src/env/hydro.rs", "let fn_ = -0.5 * w.rho * cn * d * l * vn.length() * vn;",
     "let fn_ = -1.0 * w.rho * cn * d * l * vn.length() * vn;",
     ["swinging_line_decays"]),
    ("load-lateral-drag-off", "no lateral (x, y) drag on the load",
     "src/env/hydro.rs", "-h.drag_x * v.x.abs() * v.x,", "0.0 * v.x,",
     ["swinging_line_decays"]),
    ("load-heave-drag-sign", "the load's heave drag with its sign flipped",
     "src/env/hydro.rs", "- h.drag_z * v.z.abs() * v.z,", "+ h.drag_z * v.z.abs() * v.z,",
     ["axial_mode_decays"]),
    ("load-added-mass-weighs", "the added mass's gravity correction (+A·g) dropped",
     "src/env/hydro.rs", "w.rho * w.g * h.volume_m3 + h.added_mass_kg * w.g",
     "w.rho * w.g * h.volume_m3",
     ["statics_and_period_with_added_mass"]),
    ("load-buoyancy-low", "the load's buoyancy 10 % low",
     "src/env/hydro.rs", "w.rho * w.g * h.volume_m3 + h.added_mass_kg * w.g",
     "0.9 * w.rho * w.g * h.volume_m3 + h.added_mass_kg * w.g",
     ["slack_wire_cannot_push", "heavier_load_larger_tension"]),
    ("rope-buoyancy-metallic", "the rope's buoyancy on its metallic area (0.58·πd²/4) "
     "rather than its nominal displacement",
     "src/env/hydro.rs", "w.rho * w.g * std::f64::consts::PI * d * d / 4.0 * l,",
     "w.rho * w.g * 0.58 * std::f64::consts::PI * d * d / 4.0 * l,",
     ["statics_and_period_with_added_mass"]),
    # The line's bodies and bushings.
    ("load-added-mass-no-inertia", "the load's added mass left out of its inertia",
     "src/rig/line.rs", "load_mass.set_mass(load.mass_kg + load_hydro.added_mass_kg, true);",
     "load_mass.set_mass(load.mass_kg, true);",
     ["statics_and_period_with_added_mass"]),
    ("ea-nominal-area", "EA from the nominal circle πd²/4, not the metallic area",
     "src/rope/props.rs", "self.e_pa * self.area_m2\n",
     "self.e_pa * std::f64::consts::PI * self.diameter_m.powi(2) / 4.0\n",
     ["statics_and_period_with_added_mass", "snap_peak_matches"]),
    ("axial-damping-off", "no axial damping in the bushings",
     "src/rope/props.rs", "[a, s, s, r, r, r]", "[0.0, s, s, r, r, r]",
     ["axial_mode_decays"]),
    ("axial-damping-x2", "the bushings' axial damping doubled",
     "src/rope/props.rs", "[a, s, s, r, r, r]", "[2.0 * a, s, s, r, r, r]",
     ["axial_mode_decays"]),
    ("slack-pushes-rapier", "a slack joint keeps its spring (the wire pushes), rapier's joints",
     "src/rig/bushing.rs", "let taut = a.stretch_m + a.rate_m_s * dt > -1e-12;",
     "let taut = true || a.stretch_m + a.rate_m_s * dt > -1e-12;",
     ["slack_wire_cannot_push", "snap_peak_matches"]),
    ("slack-pushes-direct", "a slack joint keeps its spring (the wire pushes), the direct solve",
     "src/solver/chain/mod.rs", "let (kx, cx) = if jt.taut {", "let (kx, cx) = if true || jt.taut {",
     ["slack_wire_cannot_push", "snap_peak_matches"]),
    ("torsion-e-for-g", "the torsion stiffness K44 with E in place of G",
     "src/rope/props.rs", "self.g_pa * PI * r4 / (2.0 * l),", "self.e_pa * PI * r4 / (2.0 * l),",
     ["load_spins_on_the_wire"]),
    ("torsion-polar-r4-over-4", "the torsion stiffness K44 on R⁴/4 (the bending I) for J = R⁴/2",
     "src/rope/props.rs", "self.g_pa * PI * r4 / (2.0 * l),", "self.g_pa * PI * r4 / (4.0 * l),",
     ["load_spins_on_the_wire"]),
    ("bending-g-for-e", "the bending stiffness K55 = K66 with G in place of E",
     "src/rope/props.rs", "let bend = self.e_pa * PI * r4 / (4.0 * l);",
     "let bend = self.g_pa * PI * r4 / (4.0 * l);",
     ["hanging_cantilever_rings"]),
    ("shear-1e-3", "the shear stiffness K22 = K33 a thousand times low (G·A/L in the wrong units)",
     "src/rope/props.rs", "let shear = self.g_pa * self.area_m2 / l;",
     "let shear = 1e-3 * self.g_pa * self.area_m2 / l;",
     ["hanging_cantilever_rings"]),
    # The realistic controller (src/control.rs), against its transfer function.
    ("ahc-delay-ignored", "the motion sensor's delay ignored",
     "src/control.rs", "(cfg.sensor_delay_s / dt).round() as usize",
     "0",
     ["controller_residual_matches", "sensor_delay_sets"]),
    ("ahc-bias-dropped", "the motion sensor's bias dropped",
     "src/control.rs", "let zm = zm + self.cfg.sensor_bias_m + noise;", "let zm = zm + noise;",
     ["sensor_bias_offsets"]),
    ("ahc-integral-no-dt", "the PID's integral without Δt",
     "src/control.rs", "self.integral += error * dt;", "self.integral += error;",
     ["controller_residual_matches"]),
    ("ahc-derivative-sign", "the PID's derivative with its sign flipped",
     "src/control.rs", "+ c.kd * deriv)", "- c.kd * deriv)",
     ["controller_residual_matches"]),
    ("ahc-feedforward-undelayed", "feed-forward of the undelayed heave rate",
     "src/control.rs", "let v_cmd = self.command(dt, zm, zdm, prev.payout_m);",
     "let v_cmd = self.command(dt, zm, zd, prev.payout_m);",
     ["controller_residual_matches"]),
    # The generalized-α solve (src/solver/galpha/), against the continuous rod
    # and the loop's convergence order.
    ("galpha-gamma-damped", "generalized-α with γ 0.05 above its second-order value "
     "(numerical damping, first order)",
     "src/solver/galpha/scheme.rs", "let gamma = 0.5 + alpha_f - alpha_m;",
     "let gamma = 0.55 + alpha_f - alpha_m;",
     ["undamped_taut_line_keeps", "realistic_ahc_baseline_converges"]),
    ("galpha-beta-trapezoid", "generalized-α with β = ¼ whatever ρ∞ (β out of step "
     "with γ)",
     "src/solver/galpha/scheme.rs", "let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);",
     "let beta = 0.25;",
     ["undamped_taut_line_keeps", "realistic_ahc_baseline_converges"]),
    ("galpha-top-mean-velocity", "the top's velocity in the solve the mean over the step",
     "src/solver/galpha/mod.rs", ".map_or(v3(p1.translation - p0.translation) / h, v3),",
     ".map_or(v3(p1.translation - p0.translation) / h, |_| v3(p1.translation - p0.translation) / h),",
     ["realistic_ahc_baseline_converges"]),
    # Ship motion (src/env/rao.rs) and the sea (src/env/sea.rs).
    ("rao-heave-damping-sign", "heave/pitch radiation damping with its sign flipped",
     "src/env/rao.rs", "let denom = Complex::new(1.0 - 2.0 * k * t, damp);",
     "let denom = Complex::new(1.0 - 2.0 * k * t, -damp);",
     ["closed_form_rao_heave_and_pitch_resonance"]),
    ("rao-heave-added-mass", "heave added mass dropped (1 − 2kT → 1 − kT)",
     "src/env/rao.rs", "let denom = Complex::new(1.0 - 2.0 * k * t, damp);",
     "let denom = Complex::new(1.0 - k * t, damp);",
     ["closed_form_rao_heave_and_pitch_resonance"]),
    ("rao-roll-damping-half", "roll damping 2ζ → ζ",
     "src/env/rao.rs", "Complex::new(1.0 - r * r, 2.0 * hull.roll_damping_ratio * r)",
     "Complex::new(1.0 - r * r, hull.roll_damping_ratio * r)",
     ["closed_form_rao_roll_resonance"]),
    ("sea-spectrum-shifted", "the spectrum sampled at 1.05·ω (Hs kept)",
     "src/env/sea.rs", "amplitude: (2.0 * spectrum.density(omega) * d_omega).sqrt(),",
     "amplitude: (2.0 * 1.05 * spectrum.density(1.05 * omega) * d_omega).sqrt(),",
     ["three_hour_record_statistics"]),
    # The winch.
    ("ideal-ahc-ship-heave", "ideal AHC following the ship's heave at O, not B's",
     "src/model/flexible/mod.rs",
     ".update(self.p.dt, d.p[2] - self.p.rest[2], d.v[2], self.top_tension);",
     ".update(self.p.dt, d.ship.heave[0], d.ship.heave[1], self.top_tension);",
     ["ideal_ahc_cuts_load_heave_by_90_percent_in_a_pitching"]),
]


def copy_tree(dst: Path) -> None:
    ignore = shutil.ignore_patterns("target", ".git", "runs", "__pycache__", "*.rrd")
    # Fresh modification times (shutil.copy, not copy2): cargo decides what to
    # rebuild by them, and a copy that looked older than the last build would
    # run a stale binary.
    shutil.copytree(ROOT, dst, ignore=ignore, dirs_exist_ok=True, copy_function=shutil.copy)


def run_tests(tree: Path, filters, target: str, timeout_s: int):
    env = dict(os.environ, CARGO_TARGET_DIR=target)
    cmd = ["cargo", "test", "--release", "--test", "main", "--", *filters]
    t0 = time.time()
    try:
        p = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True,
                           timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return "timeout", f"no result in {timeout_s} s", time.time() - t0
    out = p.stdout + p.stderr
    if "error[E" in out or "could not compile" in out:
        return "does not compile", "", time.time() - t0
    m = re.search(r"test result: (\w+)\. (\d+) passed; (\d+) failed", out)
    if not m:
        return "no test ran", out[-300:], time.time() - t0
    passed, failed = int(m.group(2)), int(m.group(3))
    if passed + failed == 0:
        return "no test ran", "the filters matched nothing", time.time() - t0
    if failed == 0:
        return "passed", f"{passed} passed", time.time() - t0
    # The first panic's message: the line after "panicked at".
    lines = out.splitlines()
    msg = ""
    for i, line in enumerate(lines):
        if "panicked at" in line:
            name = re.search(r"thread '([^']+)'", line)
            # The message: the lines after the panic up to the backtrace.
            body = []
            for nxt in lines[i + 1:i + 12]:
                if nxt.startswith(("stack backtrace", "note:", "thread '")):
                    break
                body.append(nxt.strip().strip('",'))
            text = " ".join(b for b in body if b not in ("[", "]"))
            msg = (name.group(1).split("::")[-1] + ": " if name else "") + text
            break
    return "caught", f"{failed} of {passed + failed} failed; {msg[:220]}", time.time() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", help="comma-separated mutant ids")
    ap.add_argument("--out", default=str(ROOT / "docs" / "mutations.md"))
    ap.add_argument("--timeout", type=int, default=1800)
    a = ap.parse_args()
    chosen = [m for m in MUTANTS if not a.only or m[0] in a.only.split(",")]
    if not chosen:
        print("no mutant matches --only", file=sys.stderr)
        return 2
    target = os.environ.get("AHCSIM_MUTANTS_TARGET",
                            str(Path.home() / ".cache" / "ahcsim-mutants-target"))
    rows = []
    with tempfile.TemporaryDirectory(prefix="ahcsim-mutants-") as tmp:
        tree = Path(tmp) / "tree"
        copy_tree(tree)
        filters = sorted({f for m in chosen for f in m[5]})
        status, detail, secs = run_tests(tree, filters, target, a.timeout)
        print(f"unmutated: {status} ({detail}) in {secs:.0f} s", flush=True)
        if status != "passed":
            print("the unmutated tree must pass first", file=sys.stderr)
            return 1
        for mid, bug, rel, old, new, tests in chosen:
            path = tree / rel
            text = path.read_text()
            if text.count(old) != 1:
                rows.append((mid, bug, rel, tests, "not applied",
                             f"the text occurs {text.count(old)} times"))
                print(f"{mid}: not applied", flush=True)
                continue
            path.write_text(text.replace(old, new))
            try:
                status, detail, secs = run_tests(tree, tests, target, a.timeout)
            finally:
                path.write_text(text)
            rows.append((mid, bug, rel, tests, status, detail))
            print(f"{mid}: {status} ({secs:.0f} s) {detail}", flush=True)
    out = Path(a.out)
    if a.only and out.exists():
        # Keep the other mutants' rows of the last full run; replace these.
        ids = {r[0] for r in rows}
        kept = [line for line in out.read_text().splitlines()
                if line.startswith("| `") and line.split("`")[1] not in ids]
        old = {line.split("`")[1]: line for line in kept}
    else:
        old = {}
    order = {m[0]: i for i, m in enumerate(MUTANTS)}
    caught = sum(r[4] == "caught" for r in rows) + sum(
        "| caught |" in line for line in old.values())
    total = len(rows) + len(old)
    md = [
        "# Mutation check of the test suite",
        "",
        "Generated by `python3 scripts/mutants.py` (each mutant applied alone to a copy of",
        "the tree, the named tests run with `cargo test --release`); see docs/testing.md.",
        f"Result: **{caught} of {total} mutants caught**.",
        "",
        "| Mutant | Bug | File | Tests | Outcome | Detail |",
        "|---|---|---|---|---|---|",
    ]
    lines = dict(old)
    for mid, bug, rel, tests, status, detail in rows:
        d = detail.replace("|", "\\|")
        lines[mid] = (f"| `{mid}` | {bug} | `{rel}` | {', '.join(f'`{t}`' for t in tests)} "
                      f"| {status} | {d} |")
    md += [lines[k] for k in sorted(lines, key=lambda k: order.get(k, len(order)))]
    out.write_text("\n".join(md) + "\n")
    print(f"wrote {out}")
    return 0 if caught == total else 1


if __name__ == "__main__":
    sys.exit(main())
