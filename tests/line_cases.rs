//! Named physical cases of the flexible line, each against an answer worked out
//! here from the scene's numbers (not from the code under test): a wire that
//! cannot push, a controlled snap, quadratic and linear damping of the axial
//! mode, lateral drag on a swinging line, statics and the natural period with
//! added mass and a metallic area apart from the nominal circle.
//!
//! Each test names the bugs it catches; `docs/testing.md` lists the mutations
//! each was run against and how it failed.

use std::f64::consts::PI;
use std::path::Path;

use ahcsim::Scene;
use ahcsim::env::vessel::ShipMotion;
use ahcsim::model::flexible::FlexibleSim;
use rapier3d_f64::math::Vector;

use crate::common::{fit_slope, mean_period, rel, scene_from, setting, static_top_n};

pub(crate) const G: f64 = 9.81;
pub(crate) const RHO: f64 = 1025.0;
/// The paper's load: 9 071.62 kg, 3.375 m³ (55 kN submerged at g = 9.81).
pub(crate) const M: f64 = 9071.62;
pub(crate) const V: f64 = 3.375;

/// A bare vertical line of `length_m` in `segments` equal segments, top at the
/// surface; `top` is the `[bare_line]` body.
pub(crate) fn line(dir: &Path, length_m: f64, segments: usize, top: &str) -> Scene {
    let seg = length_m / segments as f64;
    let text = format!(
        r#"name = "case"
model = "flexible"
[simulation]
duration_s = 10.0
dt_s = 0.002
output_interval_s = 0.01
gravity_m_s2 = {G}
water_density_kg_m3 = {RHO}
substeps = 8
[bare_line]
{top}
[rope]
diameter_m = 0.032
youngs_modulus_pa = 1.4e11
shear_modulus_pa = 8.0e10
area_m2 = 8.0425e-4
mass_per_length_kg_m = 4.1
length_m = {length_m}
normal_drag_coefficient = 0.0
tangential_drag_coefficient = 0.0
[rope.segments]
fine_length_m = {seg}
fine_span_m = 0.0
growth_ratio = 1.0
coarse_length_m = {seg}
[load]
mass_kg = {M}
volume_m3 = {V}
size_m = [1.5, 1.5, 1.5]
drag_coefficient_x = 0.0
drag_area_x_m2 = 7.07
drag_coefficient_z = 0.0
drag_area_z_m2 = 7.07
"#
    );
    let mut s = scene_from(&text, dir).unwrap_or_else(|e| panic!("{e}"));
    // The TOML above leaves the rest at its defaults; tests edit the fields.
    s.rope.damping.axial_n_s_m = Some(0.0);
    s
}

/// Writes a top record `heave(t)` sampled every `dt` to `dir/top.csv`.
fn record(dir: &Path, duration_s: f64, dt: f64, heave: impl Fn(f64) -> f64) {
    let mut csv = String::from("time_s,heave_m\n");
    let n = (duration_s / dt).round() as usize;
    for i in 0..=n {
        let t = i as f64 * dt;
        csv.push_str(&format!("{t},{}\n", heave(t)));
    }
    std::fs::write(dir.join("top.csv"), csv).unwrap();
}

const RECORD_TOP: &str = "top_motion = \"record\"\nrecord = \"top.csv\"";

fn solvers() -> [(&'static str, ahcsim::input::LineSolver); 3] {
    use ahcsim::input::LineSolver::{Direct, GeneralizedAlpha, Rapier};
    [
        ("rapier", Rapier),
        ("direct", Direct),
        ("generalized-alpha", GeneralizedAlpha),
    ]
}

/// A wire cannot push. The top is dropped faster than anything can fall
/// (1.2 g, from t = 1 s): the rope (wet weight 0.80 of its weight) and the
/// load ((m − ρV)/m = 0.62) fall freely, so from 0.3 s after the drop (the
/// release wave crosses 200 m in 0.04 s) the top and load tensions are exactly
/// zero and the load's acceleration is (m − ρV)·g/m within 1 % (over 1.5 s,
/// the fit of its velocity; drag is off, so free fall is exact).
///
/// Catches: a slack joint that pushes (spring or dashpot in compression), a
/// slack joint frozen at its last force, and buoyancy or gravity on the load
/// by the wrong amount. Both line solvers.
#[test]
fn slack_wire_cannot_push_and_the_load_falls_freely() {
    for (name, solver) in solvers() {
        let dir = tempfile::tempdir().unwrap();
        record(dir.path(), 3.0, 0.002, |t| {
            let u = (t - 1.0).max(0.0);
            -0.5 * 1.2 * G * u * u
        });
        let mut s = line(dir.path(), 200.0, 20, RECORD_TOP);
        s.simulation.duration_s = 3.0;
        s.simulation.line_solver = solver;
        let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::calm());
        assert!(err.is_none(), "{name}: {err:?}");
        let c = |n| series.column(n).unwrap();
        let (t, top, bottom, v) = (
            c("time_s"),
            c("rope_tension_n"),
            c("load_tension_n"),
            c("load_velocity_z_m_s"),
        );
        let window: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= 1.3).collect();
        for &i in &window {
            assert!(
                top[i] == 0.0 && bottom[i] == 0.0,
                "{name}: t {} s: top {} N, load {} N in free fall",
                t[i],
                top[i],
                bottom[i]
            );
        }
        let (tw, vw): (Vec<f64>, Vec<f64>) = window.iter().map(|&i| (t[i], v[i])).unzip();
        let slope = fit_slope(&tw, &vw);
        let expect = -(M - RHO * V) * G / M;
        eprintln!("free fall ({name}): {slope:.4} m/s² vs {expect:.4} m/s²");
        assert!(rel(slope, expect) < 0.01, "{name}: {slope} vs {expect}");
    }
}

/// A controlled snap. A 30 t load (so that the line's 410 kg is 1.4 % of
/// M + A33) hangs on 100 m, still; at t = 1 s the top drops δ = 0.6 m in 0.3 s (a
/// cubic smoothstep, faster than the load can fall) and stays there. The load,
/// with added mass A33 = C_A·ρV, falls freely from rest by δ − s₀ (s₀ its
/// static stretch) and hits the taut line at v = √(2·a_f·(δ − s₀)),
/// a_f = (m − ρV)·g/(m + A33). A mass M + A33 caught by a spring K = EA/L under
/// its wet weight W peaks at F = W + √(W² + K·(M + A33)·v²) (energy balance;
/// DNV-RP-H103's F_snap = v·√(K·(M + A33)) is its increment when W is small).
///
/// The formula is for the load's mode alone. The impact also sets the line's
/// own axial waves ringing (its 10 m segments' modes near 100 Hz), which
/// without structural damping the second-order solve keeps (measured +8 % on
/// the peak at 2 ms and +32 % at 0.5 ms with no axial damping, the load's
/// excursion within 0.3 % of the others'): the wire here has a dashpot of
/// c = 1e4 N·s/m per joint (0.47·√(EA·m)), which damps them and costs the
/// load's mode ζ ≈ 0.25 %.
///
/// Catches: snap peaks too small or too large (the stiffness on re-tension, a
/// dashpot or the solver eating the impact, a slack wire that pushes and so
/// brakes the fall, buoyancy on the falling load wrong). Tolerance 2 % for
/// rapier's joints and the generalized-α solve: the line's own mass (1.4 % of
/// M + A33) takes part in the impact and the formula leaves it out, and so does
/// the dashpot (measured −0.8 % and −1.0 % at 2 ms; generalized-α at 0.5 ms
/// within 0.02 % of 2 ms); 3 % for the first-order direct solve, whose
/// numerical damping takes a little more of the impact (measured −2.0 %).
/// The generalized-α solve also at dt 20 ms choosing its own step to a
/// tolerance of 1e-5 m, same 2 % (output every 20 ms: the peak, 0.27 s wide,
/// is sampled within 0.2 %).
#[test]
fn snap_peak_matches_the_energy_balance_of_dnv_rp_h103() {
    use ahcsim::input::LineSolver::{Direct, GeneralizedAlpha, Rapier};
    let (length, delta, tau, mass_kg) = (100.0, 0.6, 0.3, 30_000.0);
    let ca = 0.69;
    let mut bad = vec![];
    for (name, solver, dt, step_tolerance, tol) in [
        ("rapier", Rapier, 0.002, None, 0.02),
        ("direct", Direct, 0.002, None, 0.03),
        ("generalized-alpha", GeneralizedAlpha, 0.002, None, 0.02),
        (
            "generalized-alpha, controlled",
            GeneralizedAlpha,
            0.02,
            Some(1e-5),
            0.02,
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        record(dir.path(), 4.0, 0.002, |t| {
            let u = ((t - 1.0) / tau).clamp(0.0, 1.0);
            -delta * u * u * (3.0 - 2.0 * u)
        });
        let mut s = line(dir.path(), length, 10, RECORD_TOP);
        s.simulation.duration_s = 4.0;
        s.simulation.line_solver = solver;
        s.simulation.dt_s = dt;
        s.simulation.output_interval_s = dt.max(0.01);
        s.simulation.step_tolerance_m = step_tolerance;
        s.load.added_mass_coefficient = ca;
        s.load.mass_kg = mass_kg;
        s.rope.damping.axial_n_s_m = Some(1.0e4);
        let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::calm());
        if let Some(e) = err {
            bad.push(format!("{name}: {e}"));
            continue;
        }
        let ea = 1.4e11 * 8.0425e-4;
        let (k, w, mass) = (ea / length, (mass_kg - RHO * V) * G, mass_kg + ca * RHO * V);
        let s0 = w * length / ea;
        let v = (2.0 * w / mass * (delta - s0)).sqrt();
        let expect = w + (w * w + k * mass * v * v).sqrt();
        let peak = series
            .column("load_tension_n")
            .unwrap()
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        eprintln!(
            "snap ({name}): peak {peak:.0} N vs {expect:.0} N (v {v:.3} m/s, DNV increment {:.0} N)",
            v * (k * mass).sqrt()
        );
        if rel(peak, expect) > tol {
            bad.push(format!("{name}: {peak} vs {expect}"));
        }
        // The controlled solve took shorter steps where it had to, every one
        // within its tolerance.
        if step_tolerance.is_some() {
            let fig = |k: &str| series.events.get(k).copied().unwrap_or(f64::NAN);
            let (steps, over) = (
                fig("line_solver_steps"),
                fig("line_solver_steps_over_tolerance"),
            );
            let world = (4.0 / dt).round();
            eprintln!(
                "snap ({name}): {steps} steps for {world} world steps, {over} over tolerance"
            );
            if !(steps > world && over == 0.0) {
                bad.push(format!(
                    "{name}: {steps} steps for {world}, {over} over tolerance"
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Positive peaks of `x` (local maxima above zero).
pub(crate) fn peaks(x: &[f64]) -> Vec<f64> {
    (1..x.len() - 1)
        .filter(|&i| x[i] > 0.0 && x[i] >= x[i - 1] && x[i] > x[i + 1])
        .map(|i| x[i])
        .collect()
}

/// Least-squares slope of y against 0, 1, 2, … (per cycle, for peaks).
fn slope(y: &[f64]) -> f64 {
    let k: Vec<f64> = (0..y.len()).map(|k| k as f64).collect();
    fit_slope(&k, y)
}

/// Sets the line moving sideways (x) in a shape: each segment and the load at
/// `depth` below the top gets the velocity and the turn rate (about y) that
/// `shape(depth)` gives as (v, dv/d depth).
fn kick_sideways(sim: &mut FlexibleSim, shape: impl Fn(f64) -> (f64, f64)) {
    let top_z = sim.rig.world.bodies[sim.rig.top].translation().z;
    for h in crate::common::line_bodies(sim) {
        let b = &mut sim.rig.world.bodies[h];
        let (v, slope) = shape(top_z - b.translation().z);
        b.set_linvel(Vector::new(v, 0.0, 0.0), true);
        b.set_angvel(Vector::new(0.0, -slope, 0.0), true);
    }
}

/// Runs a line kicked at t = 0 and returns (time, series of `what(sim)`).
pub(crate) fn kicked(
    s: &Scene,
    secs: f64,
    kick: impl FnOnce(&mut FlexibleSim),
    what: impl Fn(&FlexibleSim) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let motion = ShipMotion::calm();
    let mut sim = FlexibleSim::from_scene(s, &motion).unwrap();
    // Past the start-up check of rapier's joints (which a kick would trip).
    for _ in 0..30 {
        sim.step().unwrap();
    }
    kick(&mut sim);
    let steps = (secs / s.simulation.dt_s).round() as usize;
    let (mut t, mut y) = (vec![], vec![]);
    for _ in 0..steps {
        sim.step().unwrap();
        t.push(sim.time());
        y.push(what(&sim));
    }
    (t, y)
}

/// The axial mode's damping, linear and quadratic. A 200 m line (10 segments)
/// with the load kicked down at 0.2 m/s rings at its axial mode, with
/// M_eff = M + m·L/3 and K = EA/L (DNV-RP-H103's T0). A control run with no
/// damping measures the solver's own damping of the mode (log decrement δ₀:
/// rapier's joints about 0.007, backward Euler πωΔt ≈ 0.05), which the two
/// runs below then carry on top of what they test:
/// - Load heave drag only (C_z = 1): quadratic damping, whose amplitude decays
///   per cycle as Δ(1/a) = (8/3)·k/M_eff + δ₀/a, k = ½ρC_zS_z (the energy
///   balance over a cycle of a harmonic oscillation).
/// - Bushing axial dashpots only (c per bushing, none in slack): linear
///   damping, log decrement 2πζ/√(1 − ζ²) + δ₀, ζ = c_eff/(2√(K·M_eff)). The
///   bushings carry equal forces, so each stretches in proportion to its
///   elastic length l_j and c_eff = c·Σ(l_j/L)²: the 9 inner bushings span a
///   segment, the two end ones half of one.
///
/// Catches: the load's heave drag or the axial dashpot with the wrong sign,
/// size or missing. Tolerance 5 %: the rope's mass (m·L/3 is the DNV lumping;
/// 8 % of M_eff) makes the mode not exactly one oscillator.
#[test]
fn axial_mode_decays_as_its_quadratic_and_linear_damping_predict() {
    let (length, n) = (200.0, 10usize);
    let mut bad = vec![];
    for (name, solver) in solvers() {
        let dir = tempfile::tempdir().unwrap();
        let ea = 1.4e11 * 8.0425e-4;
        let k = ea / length;
        let m_eff = M + 4.1 * length / 3.0;
        let period = 2.0 * PI * (m_eff / k).sqrt();
        let run = |edit: &dyn Fn(&mut Scene)| {
            let mut s = line(dir.path(), length, n, "top_motion = \"still\"");
            s.simulation.line_solver = solver;
            edit(&mut s);
            let kick = |sim: &mut FlexibleSim| {
                let load = sim.rig.load;
                sim.rig.world.bodies[load].set_linvel(Vector::new(0.0, 0.0, -0.2), true);
            };
            let heave = |sim: &FlexibleSim| {
                sim.rig.world.bodies[sim.rig.load].translation().z - sim.rig.load_static_z
            };
            peaks(&kicked(&s, 8.0 * period, kick, heave).1)
        };
        let log_decrement = |p: &[f64]| -slope(&p.iter().map(|a| a.ln()).collect::<Vec<_>>());
        let delta0 = log_decrement(&run(&|_| {}));

        // Quadratic: the load's heave drag.
        let p = run(&|s| s.load.drag_coefficient_z = 1.0);
        let kappa = p
            .windows(2)
            .map(|w| 1.0 / w[1] - 1.0 / w[0] - delta0 * (1.0 / w[0] + 1.0 / w[1]) / 2.0)
            .sum::<f64>()
            / (p.len() - 1) as f64;
        let expect = 8.0 / 3.0 * 0.5 * RHO * 1.0 * 7.07 / m_eff;
        eprintln!(
            "heave drag ({name}): Δ(1/a) − δ₀/a {kappa:.4} /m per cycle vs {expect:.4} (δ₀ {delta0:.4}, {} peaks)",
            p.len()
        );
        if p.len() < 6 || rel(kappa, expect) > 0.05 {
            bad.push(format!("{name}, heave drag: {kappa} vs {expect}"));
        }

        // Linear: the bushings' axial dashpots.
        let c = setting("AHCSIM_TEST_AXIAL_DAMPING", 2.0e4);
        let seg = length / n as f64;
        let c_eff = c * ((n - 1) as f64 * seg * seg + 2.0 * (seg / 2.0).powi(2)) / length.powi(2);
        let zeta = c_eff / (2.0 * (k * m_eff).sqrt());
        let p = run(&|s| s.rope.damping.axial_n_s_m = Some(c));
        let measured = log_decrement(&p) - delta0;
        let expect = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
        eprintln!(
            "axial dashpots ({name}): log decrement − δ₀ {measured:.4} vs {expect:.4} (ζ {zeta:.4}, {} peaks)",
            p.len()
        );
        if p.len() < 6 || rel(measured, expect) > 0.05 {
            bad.push(format!("{name}, dashpots: {measured} vs {expect}"));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Lateral drag on a swinging line. A 100 m line (10 segments) is set turning
/// as a rigid rod about its top (0.01 rad amplitude at the load): a pendulum of
/// inertia I = (M + A)·L_G² + m·L³/3 and restoring moment
/// K = W·L_G + w·L²/2 per radian (L_G to the load's centre, w the rope's wet
/// weight per metre), whose period is 2π√(I/K) and whose quadratic damping
/// c·|θ̇|θ̇ decays the amplitude per cycle as Δ(1/θ) = (8/3)·c/I:
/// - the load's lateral drag only (C_x = 0.1): c = ½ρC_xS_x·L_G³;
/// - the rope's normal drag only (C_n = 0.4): c = ½ρC_n·d·L⁴/4 (the drag of
///   each element s·θ̇ at arm s, integrated).
///
/// Catches: lateral Morison drag on the load or the rope (the x coefficients,
/// the normal drag) missing, with the wrong sign or size; the lateral mass or
/// restoring moment wrong (the period, 1 %). Tolerance 5 % on the decay: the
/// line bends a little under its own drag.
#[test]
fn swinging_line_decays_as_its_lateral_drag_predicts() {
    let (length, n) = (100.0, 10usize);
    for (name, solver) in solvers() {
        let dir = tempfile::tempdir().unwrap();
        let lg = length + 0.75;
        let w_rope = (4.1 - RHO * PI * 0.032f64.powi(2) / 4.0) * G;
        let inertia = M * lg * lg + 4.1 * length.powi(3) / 3.0;
        let restoring = (M - RHO * V) * G * lg + w_rope * length * length / 2.0;
        let period = 2.0 * PI * (inertia / restoring).sqrt();
        let theta0 = 0.01;
        let omega0 = theta0 * 2.0 * PI / period;
        // Turning as a rigid rod about the top.
        let kick = |sim: &mut FlexibleSim| kick_sideways(sim, |depth| (omega0 * depth, omega0));
        let angle = |sim: &FlexibleSim| sim.rig.world.bodies[sim.rig.load].translation().x / lg;
        for (what, cx, cn, c) in [
            ("load drag", 0.1, 0.0, 0.5 * RHO * 0.1 * 7.07 * lg.powi(3)),
            (
                "rope drag",
                0.0,
                0.4,
                0.5 * RHO * 0.4 * 0.032 * length.powi(4) / 4.0,
            ),
        ] {
            let mut s = line(dir.path(), length, n, "top_motion = \"still\"");
            s.simulation.line_solver = solver;
            s.load.drag_coefficient_x = cx;
            s.rope.normal_drag_coefficient = cn;
            let (t, th) = kicked(&s, 4.5 * period, kick, angle);
            let p = peaks(&th);
            let (measured_period, _) = mean_period(&t, &th);
            let inv: Vec<f64> = p.iter().map(|a| 1.0 / a).collect();
            let measured = slope(&inv);
            let expect = 8.0 / 3.0 * c / inertia;
            eprintln!(
                "swing, {what} ({name}): Δ(1/θ) {measured:.3} vs {expect:.3} per cycle; period {measured_period:.3} s vs {period:.3} s ({} peaks)",
                p.len()
            );
            assert!(p.len() >= 4, "{name}, {what}: {} peaks", p.len());
            assert!(
                rel(measured_period, period) < 0.01,
                "{name}, {what}: period"
            );
            assert!(
                rel(measured, expect) < 0.05,
                "{name}, {what}: {measured} vs {expect}"
            );
        }
    }
}

/// Statics and the axial natural period with added mass and a metallic area
/// that is not the nominal circle (a 6×36 IWRC fill factor, 0.58·πd²/4).
/// The rope's buoyancy is its nominal displacement ρg·πd²/4 per metre and its
/// stiffness E·A_metallic (the project's convention, `physics.md`), and the
/// load's added mass adds inertia, not weight: top tension (m − ρV)·g +
/// (μ − ρπd²/4)·g·L (0.5 %) and T0 = 2π√((M + A33 + μL/3)/(E·A/L)) (DNV-RP-H103,
/// 1 %: the 1/3 lumping of the line's mass is what DNV gives; measured 0.14 %).
///
/// Catches: buoyancy from the metallic area or stiffness from the nominal one,
/// the added mass's gravity term (+A·g) missing or doubled (a statics shift of
/// A·g = 2.4 t), the added mass left out of the inertia. Both line solvers.
#[test]
fn statics_and_period_with_added_mass_and_a_metallic_area() {
    let length = 1000.0;
    let ca = 0.69;
    let area = 0.58 * PI * 0.032f64.powi(2) / 4.0;
    for (name, solver) in solvers() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = line(dir.path(), length, 50, "top_motion = \"still\"");
        s.simulation.line_solver = solver;
        s.simulation.duration_s = 20.0;
        s.load.added_mass_coefficient = ca;
        s.rope.area_m2 = area;
        s.rope.damping.axial_n_s_m = Some(1000.0);
        let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::calm());
        assert!(err.is_none(), "{name}: {err:?}");
        let expect = static_top_n(&s);
        let top = series.column("rope_tension_n").unwrap();
        let half = top.len() / 2;
        let mean = top[half..].iter().sum::<f64>() / (top.len() - half) as f64;
        eprintln!("statics, C_A {ca}, A {area:.3e} m² ({name}): {mean:.0} N vs {expect:.0} N");
        assert!(rel(mean, expect) < 0.005, "{name}: {mean} vs {expect}");

        let t0 =
            2.0 * PI * ((M + ca * RHO * V + 4.1 * length / 3.0) / (1.4e11 * area / length)).sqrt();
        let kick = |sim: &mut FlexibleSim| {
            let load = sim.rig.load;
            sim.rig.world.bodies[load].set_linvel(Vector::new(0.0, 0.0, -0.05), true);
        };
        let heave = |sim: &FlexibleSim| {
            sim.rig.world.bodies[sim.rig.load].translation().z - sim.rig.load_static_z
        };
        let (t, z) = kicked(&s, 6.0 * t0, kick, heave);
        let (period, _) = mean_period(&t, &z);
        eprintln!("period ({name}): {period:.3} s vs T0 {t0:.3} s");
        assert!(rel(period, t0) < 0.01, "{name}: {period} vs {t0}");
    }
}

/// Torsion: the load spinning on the wire. A 50 m line (5 segments) with the
/// load given a yaw rate rings as a torsion pendulum: the bushings' torsion
/// springs in series are the wire's G·J/L (J = πR⁴/2; the elastic lengths add
/// up to L), the load's yaw inertia is that of the 1.5 m box, M·(a² + b²)/12,
/// so T = 2π√(I/(G·J/L)) = 28.5 s. The rope's own polar inertia (m·R²/2 per
/// metre) is 3e-6 of the load's, and the rotational dashpots in series give
/// ζ ≈ 1e-4, so 1 % bounds what the test leaves out (measured: 0.00 % direct,
/// 0.04 % rapier's joints at 8 substeps × 4 iterations).
///
/// Catches: the torsion stiffness K44 with E for G, R⁴/4 for R⁴/2, or the
/// wrong joint axis; the load's inertia tensor wrong about the rope's axis.
#[test]
fn load_spins_on_the_wire_at_its_torsion_period() {
    let (length, n) = (50.0, 5usize);
    let r4 = 0.016f64.powi(4);
    let k = 8.0e10 * PI * r4 / 2.0 / length;
    let inertia = M * (1.5f64.powi(2) + 1.5f64.powi(2)) / 12.0;
    let period = 2.0 * PI * (inertia / k).sqrt();
    let mut bad = vec![];
    for (name, solver) in solvers() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = line(dir.path(), length, n, "top_motion = \"still\"");
        s.simulation.line_solver = solver;
        // Rapier's joints at the default 8 substeps × 1 iteration leave this
        // soft torsion spring unconverged (period 4.1 % long, docs/testing.md);
        // at 4 iterations they converge (0.04 %).
        s.simulation.pgs_iterations = setting("AHCSIM_TEST_PGS", 4.0) as u32;
        s.simulation.substeps = setting("AHCSIM_TEST_SUBSTEPS", 8.0) as u32;
        let kick = |sim: &mut FlexibleSim| {
            let load = sim.rig.load;
            sim.rig.world.bodies[load].set_angvel(Vector::new(0.0, 0.0, 0.02), true);
        };
        let yaw = |sim: &FlexibleSim| {
            let x = sim.rig.world.bodies[sim.rig.load].rotation() * Vector::X;
            x.y.atan2(x.x)
        };
        let (t, y) = kicked(&s, 3.2 * period, kick, yaw);
        let (measured, crossings) = mean_period(&t, &y);
        let amp = y.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "torsion ({name}): period {measured:.3} s vs {period:.3} s, amplitude {amp:.4} rad"
        );
        if crossings < 3 || rel(measured, period) > 0.01 {
            bad.push(format!("{name}: {measured} vs {period}"));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The first cantilever mode of φ(x) (x from the clamp, over L): the
/// Euler–Bernoulli shape cosh βx − cos βx − σ(sinh βx − sin βx), βL = 1.8751,
/// and its first two derivatives.
fn cantilever_mode(x: f64, l: f64) -> [f64; 3] {
    let b = 1.875_104_068_711_961 / l;
    let sigma = ((b * l).cosh() + (b * l).cos()) / ((b * l).sinh() + (b * l).sin());
    let (s, c, sh, ch) = ((b * x).sin(), (b * x).cos(), (b * x).sinh(), (b * x).cosh());
    [
        ch - c - sigma * (sh - s),
        b * (sh + s - sigma * (ch - c)),
        b * b * (ch + c - sigma * (sh + s)),
    ]
}

/// Bending: a 2 m wire hanging from a clamped top (20 segments of 0.1 m, a
/// 5 cm cube at its end) set moving in its first cantilever mode. Beam theory:
/// Rayleigh's quotient with the Euler–Bernoulli mode φ,
/// ω² = (∫EI·φ''² + ∫N·φ'²) / (∫μ·φ² + M_tip·φ(L)²), N(x) = w·(L − x) + W_tip
/// the tension of the hanging wire (its own weight stiffens it by 2 % here),
/// EI = E·πR⁴/4, integrated here by the midpoint rule (4000 points). Rayleigh
/// with the exact unloaded mode is first-order exact in the tension's share;
/// the 20 rigid segments stand for the beam within 0.5 %; 2 % bounds both
/// (measured 0.34 %).
///
/// Catches: the bending stiffness K55/K66 with G for E or R⁴/2 for R⁴/4, bending
/// on the wrong joint axes, a joint that does not clamp the wire's top. The
/// shear springs G·A/l add the Timoshenko compliance L/(G·A), 1e-4 of the
/// bending's L³/(3EI) for a wire this slender: the test sees shear only when
/// it is wrong by orders of magnitude (a factor 1e-3 moves the period 6 %),
/// which is also all that shear can change in a wire's results.
#[test]
fn hanging_cantilever_rings_at_its_beam_frequency() {
    let (length, n) = (2.0, 20usize);
    let ei = 1.4e11 * PI * 0.016f64.powi(4) / 4.0;
    let mu = 4.1;
    let w = (mu - RHO * PI * 0.032f64.powi(2) / 4.0) * G;
    let (tip_m, tip_v) = (2.0 * RHO * 0.05f64.powi(3), 0.05f64.powi(3));
    let tip_w = (tip_m - RHO * tip_v) * G;
    let steps = 4000;
    let (mut top, mut bottom) = (0.0, tip_m * cantilever_mode(length, length)[0].powi(2));
    for i in 0..steps {
        let x = (i as f64 + 0.5) * length / steps as f64;
        let [f, f1, f2] = cantilever_mode(x, length);
        let dx = length / steps as f64;
        top += (ei * f2 * f2 + (w * (length - x) + tip_w) * f1 * f1) * dx;
        bottom += mu * f * f * dx;
    }
    let period = 2.0 * PI / (top / bottom).sqrt();
    let mut bad = vec![];
    // The direct solve only: rapier's joints do not hold this light, short
    // line at rest (its start-up check stops them after one step: top tension
    // 0.4 kN against 0.1 kN static, 0.2 kN at 4 iterations), which is the check
    // working. AHCSIM_TEST_CANTILEVER_RAPIER=1 shows it (docs/testing.md).
    let with_rapier = setting("AHCSIM_TEST_CANTILEVER_RAPIER", 0.0) != 0.0;
    for (name, solver) in solvers()
        .into_iter()
        .filter(|(n, _)| with_rapier || *n != "rapier")
    {
        let dir = tempfile::tempdir().unwrap();
        let mut s = line(dir.path(), length, n, "top_motion = \"still\"");
        s.simulation.line_solver = solver;
        s.simulation.dt_s = 0.0005;
        s.simulation.pgs_iterations = setting("AHCSIM_TEST_PGS", 1.0) as u32;
        s.rope.damping.shear_n_s_m = 0.0;
        s.rope.damping.rotational_n_m_s_rad = 0.0;
        s.load.mass_kg = tip_m;
        s.load.volume_m3 = tip_v;
        s.load.size_m = [0.05; 3];
        let v0 = 0.01;
        // In the first mode's shape, v0 at the tip.
        let tip = cantilever_mode(length, length)[0];
        let kick = |sim: &mut FlexibleSim| {
            kick_sideways(sim, |depth| {
                let [f, f1, _] = cantilever_mode(depth.min(length), length);
                (v0 * f / tip, v0 * f1 / tip)
            })
        };
        let tip_x = |sim: &FlexibleSim| sim.rig.world.bodies[sim.rig.load].translation().x;
        let (t, x) = kicked(&s, 10.0 * period, kick, tip_x);
        let (measured, crossings) = mean_period(&t, &x);
        let euler = 2.0 * PI / (3.516_015 * (ei / (mu * length.powi(4))).sqrt());
        eprintln!(
            "cantilever ({name}): period {measured:.5} s vs {period:.5} s (bare beam, no tip or tension: {euler:.5} s; {} crossings)",
            crossings
        );
        if crossings < 5 || rel(measured, period) > 0.02 {
            bad.push(format!("{name}: {measured} vs {period}"));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}
