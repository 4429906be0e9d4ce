//! The generalized-α line solve (`line_solver = "generalized-alpha"`) against
//! what a second-order, passive scheme must do, each with an independent
//! reference: an undamped taut line rings at the period of the continuous rod
//! with its tip mass (the frequency equation βL·tan βL = m·L/M) and keeps its
//! amplitude at dt 20 ms; a still line kicked sideways never gains energy (the
//! energy summed here from the bodies' states and the bushings' springs, not
//! from the solver).

use std::f64::consts::PI;

use ahcsim::Scene;
use ahcsim::env::vessel::ShipMotion;
use ahcsim::input::LineSolver;
use ahcsim::model::flexible::FlexibleSim;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rapier3d_f64::math::Vector;

use crate::common::{mean_period, rel};
use crate::line_cases::{G, M, RHO, V, kicked, line, peaks};

/// The first root of βL·tan(βL) = r on (0, π/2), by bisection.
fn first_root(r: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, PI / 2.0 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid * mid.tan() < r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A line with no drag and no damping of any kind.
fn undamped(s: &mut Scene) {
    s.simulation.line_solver = LineSolver::GeneralizedAlpha;
    s.rope.damping.axial_n_s_m = Some(0.0);
    s.rope.damping.shear_n_s_m = 0.0;
    s.rope.damping.rotational_n_m_s_rad = 0.0;
    s.rope.normal_drag_coefficient = 0.0;
    s.rope.tangential_drag_coefficient = 0.0;
    s.load.drag_coefficient_x = 0.0;
    s.load.drag_coefficient_z = 0.0;
}

/// Sets every body of a `length` m line moving in the fixed-top rod's first
/// axial mode, sin βx, `v0` m/s at the load.
fn first_mode_kick(length: f64, beta: f64, v0: f64) -> impl FnOnce(&mut FlexibleSim) {
    move |sim| {
        let top_z = sim.rig.world.bodies[sim.rig.top].translation().z;
        for h in crate::common::line_bodies(sim) {
            let b = &mut sim.rig.world.bodies[h];
            let x = (top_z - b.translation().z).min(length);
            let v = -v0 * (beta * x).sin() / (beta * length).sin();
            b.set_linvel(Vector::new(0.0, 0.0, v), true);
        }
    }
}

/// The load's heave from its static height (m).
fn load_heave(sim: &FlexibleSim) -> f64 {
    sim.rig.world.bodies[sim.rig.load].translation().z - sim.rig.load_static_z
}

/// An undamped taut 1000 m line (50 segments; no drag, no dashpots), ρ∞ = 1
/// (no numerical dissipation), dt 20 ms, set ringing in its first axial mode
/// (every body's velocity in the continuous rod's mode shape sin βx, 5 cm/s at
/// the load). Reference: the fixed-top rod with a tip mass M + A33,
/// βL·tan βL = μL/(M + A33), ω = β·√(EA/μ) (the 20 m segments stand for the rod
/// within 1e-5 of the frequency at βL ≈ 0.6; the load's box is rigid).
/// Tolerances (issue 18): period within 0.5 % and the amplitude down by less
/// than 1 % over 50 periods (mean of the first 5 peaks against the last 5).
///
/// Catches: a first-order or dissipative scheme (backward Euler loses 0.05 per
/// cycle here), a period error of the scheme or of the mass and stiffness the
/// solve sees, and an update of positions inconsistent with the velocities.
#[test]
fn undamped_taut_line_keeps_period_and_amplitude_at_20_ms() {
    let dir = tempfile::tempdir().unwrap();
    let (length, n) = (1000.0, 50usize);
    let mut s = line(dir.path(), length, n, "top_motion = \"still\"");
    undamped(&mut s);
    s.simulation.rho_infinity = 1.0;
    s.simulation.dt_s = 0.02;
    s.simulation.output_interval_s = 0.02;
    let mu = s.rope.mass_per_length_kg_m;
    let ea = s.rope.youngs_modulus_pa * s.rope.area_m2;
    let tip = M + s.load.added_mass_coefficient * RHO * V;
    let beta = first_root(mu * length / tip) / length;
    let period = 2.0 * PI / (beta * (ea / mu).sqrt());
    let (t, z) = kicked(
        &s,
        51.0 * period,
        first_mode_kick(length, beta, 0.05),
        load_heave,
    );
    let (measured, crossings) = mean_period(&t, &z);
    let p: Vec<f64> = peaks(&z.iter().map(|x| -x).collect::<Vec<_>>());
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let (first, last) = (mean(&p[..5]), mean(&p[p.len() - 5..]));
    let decay = 1.0 - last / first;
    eprintln!(
        "undamped taut line, ρ∞ 1, dt 20 ms: period {measured:.4} s vs {period:.4} s ({:+.3} %), \
         amplitude {first:.5} → {last:.5} m over {} peaks ({:.3} % down; {crossings} crossings)",
        100.0 * (measured / period - 1.0),
        p.len(),
        100.0 * decay
    );
    assert!(p.len() >= 50, "{} peaks", p.len());
    assert!(
        rel(measured, period) < 0.005,
        "period {measured} vs {period}"
    );
    assert!(decay.abs() < 0.01, "amplitude {first} → {last}");
}

/// The same line with only the wire's axial dashpot, given as its BA
/// (`rope.damping.axial_n_s`), ρ∞ = 1, dt 2 ms. Each joint's dashpot is then
/// BA/EA times its spring, the half-length end joints included, so the damping
/// is stiffness-proportional and every mode decays at ζ = BA·ω/(2·EA) exactly
/// (Rayleigh), whatever the segments. BA for ζ = 1 % on the first mode;
/// measured by the logarithmic decrement of the load's heave over 12 periods.
/// Tolerance 0.3 % of ζ: the scheme at ρ∞ = 1 dissipates nothing of its own
/// (−0.009 % of amplitude over 51 periods, above) and sampling the peaks at
/// 2 ms changes them by 1e-5; the same BA as one constant per joint (the end
/// joints at half the ratio) gives −0.94 % (run by hand), this +0.00 %.
#[test]
fn axial_dashpot_from_ba_damps_the_first_mode_at_rayleigh_s_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let (length, n) = (1000.0, 50usize);
    let mut s = line(dir.path(), length, n, "top_motion = \"still\"");
    undamped(&mut s);
    let mu = s.rope.mass_per_length_kg_m;
    let ea = s.rope.youngs_modulus_pa * s.rope.area_m2;
    let tip = M + s.load.added_mass_coefficient * RHO * V;
    let beta = first_root(mu * length / tip) / length;
    let omega = beta * (ea / mu).sqrt();
    let zeta = 0.01;
    let ba = 2.0 * zeta * ea / omega;
    s.rope.damping.axial_n_s_m = None;
    s.rope.damping.axial_n_s = Some(ba);
    s.simulation.rho_infinity = 1.0;
    s.simulation.dt_s = 0.002;
    s.simulation.output_interval_s = 0.002;
    let periods = 12.0;
    let (_, z) = kicked(
        &s,
        (periods + 0.5) * 2.0 * PI / omega,
        first_mode_kick(length, beta, 0.05),
        load_heave,
    );
    let p: Vec<f64> = peaks(&z.iter().map(|x| -x).collect::<Vec<_>>());
    let k = p.len() - 1;
    let measured = (p[0] / p[k]).ln() / (2.0 * PI * k as f64);
    eprintln!(
        "BA {ba:.4e} N·s: ζ {measured:.5} from {} peaks vs BA·ω/(2EA) {zeta:.5} ({:+.2} %)",
        p.len(),
        100.0 * (measured / zeta - 1.0)
    );
    assert!(k >= 10, "{} peaks", p.len());
    assert!(rel(measured, zeta) < 0.003, "ζ {measured} vs {zeta}");
}

/// Mechanical energy of the line (J): kinetic (with the load's added mass),
/// the potential of gravity, buoyancy and the added mass's weight given back
/// (constant forces), and the bushings' springs ½·Σk·e² (the axial one only
/// while stretched), each from the world's state and the scene's numbers.
fn energy(sim: &FlexibleSim, s: &Scene) -> f64 {
    let w = &sim.rig.world;
    let d = s.rope.diameter_m;
    let mut e = 0.0;
    for (k, h) in sim
        .rig
        .segments
        .iter()
        .map(|x| x.body)
        .chain([sim.rig.load])
        .enumerate()
    {
        let b = &w.bodies[h];
        let (v, om) = (b.linvel(), b.angvel());
        let ii = b.mass_properties().effective_world_inv_inertia;
        let inv = Matrix3::new(
            ii.m11, ii.m12, ii.m13, ii.m12, ii.m22, ii.m23, ii.m13, ii.m23, ii.m33,
        );
        let om = Vector3::new(om.x, om.y, om.z);
        let m = b.mass();
        e += 0.5 * m * v.dot(v) + 0.5 * om.dot(&(inv.try_inverse().unwrap() * om));
        let up = if k < sim.rig.segments.len() {
            let l = sim.rig.segments[k].length_m;
            -m * G + RHO * G * PI * d * d / 4.0 * l
        } else {
            let a = s.load.added_mass_coefficient * RHO * V;
            -m * G + RHO * G * V + a * G
        };
        e -= up * b.translation().z;
    }
    for jt in &sim.rig.joints {
        let bu = &jt.bushing;
        let (a, b) = (&w.bodies[bu.upper], &w.bodies[bu.lower]);
        let delta = b.position().transform_point(bu.anchor_lower)
            - a.position().transform_point(bu.anchor_upper);
        let x = a.rotation() * bu.axis_upper;
        let s_ax = delta.dot(x);
        let shear = (delta - x * s_ax).length_squared();
        let rel = a.rotation().inverse() * *b.rotation() * bu.rest_rotation.inverse();
        let q =
            UnitQuaternion::new_normalize(nalgebra::Quaternion::new(rel.w, rel.x, rel.y, rel.z));
        let th = q.scaled_axis();
        let th = Vector3::new(th.x, th.y, th.z);
        // In the upper body's frame the axis is axis_upper.
        let ax = Vector3::new(bu.axis_upper.x, bu.axis_upper.y, bu.axis_upper.z);
        let twist = th.dot(&ax);
        let bend = (th - ax * twist).norm_squared();
        let [kx, ks, _, kt, kb, _] = bu.stiffness;
        e += 0.5
            * (if s_ax > 0.0 { kx * s_ax * s_ax } else { 0.0 }
                + ks * shear
                + kt * twist * twist
                + kb * bend);
    }
    e
}

/// A still 1000 m line (50 segments, no drag and no dashpots: nothing physical
/// dissipates) with one segment halfway down pushed 1 mm sideways, for
/// 3600 s at dt 2 and 20 ms at the default ρ∞ = 0.8: the energy must never rise
/// above its value after the kick. An A-stable scheme on a passive system
/// cannot amplify; growth is a non-passive linearisation (the instability that
/// grew a lateral mode from round-off in the first-order chain, issue 18).
/// Tolerance 1e-3 J on a kick of about 3 J (the shear springs' energy): the
/// Newton tolerance (1e-10 m) times the line's tensions over its 51 joints is
/// 5e-4 J.
///
/// Catches: a tangent or update that feeds energy into the lateral or bending
/// modes, and a position update on the rotation group that is not consistent
/// with the angular velocities.
#[test]
fn still_line_kicked_sideways_never_gains_energy() {
    for dt in [0.02, 0.002] {
        let dir = tempfile::tempdir().unwrap();
        let mut s = line(dir.path(), 1000.0, 50, "top_motion = \"still\"");
        undamped(&mut s);
        s.simulation.dt_s = dt;
        s.simulation.output_interval_s = dt;
        let motion = ShipMotion::calm();
        let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
        sim.step().unwrap();
        let mid = sim.rig.segments[25].body;
        let p = sim.rig.world.bodies[mid].translation();
        sim.rig.world.bodies[mid].set_translation(p + Vector::new(0.001, 0.0, 0.0), true);
        let e0 = energy(&sim, &s);
        let steps = (3600.0 / dt).round() as usize;
        let (mut worst, mut at) = (f64::NEG_INFINITY, 0.0);
        let mut lateral: f64 = 0.0;
        for _ in 0..steps {
            sim.step().unwrap();
            let rise = energy(&sim, &s) - e0;
            if rise > worst {
                (worst, at) = (rise, sim.time());
            }
            lateral = lateral.max(sim.rig.world.bodies[sim.rig.load].translation().x.abs());
        }
        let e_end = energy(&sim, &s) - e0;
        eprintln!(
            "still line, 1 mm kick, dt {dt} s: largest rise {worst:.2e} J at {at:.1} s, \
             at 3600 s {e_end:.3} J; load lateral offset up to {lateral:.2e} m"
        );
        assert!(worst < 1e-3, "dt {dt}: energy rose {worst} J at {at} s");
    }
}

/// The paper baseline (55 kN, 1000 m, sea state 3) with realistic AHC run at
/// its own sample period (4 ms) on the generalized-α solve, 60 s at dt 4, 2
/// and 1 ms. A second-order solve of a loop that does not depend on dt
/// converges at second order: the load heave's standard deviation's successive
/// differences shrink 4× (observed order ≥ 1.8, issue 18), and the 2 ms figures
/// (load heave std, top tension extremes, compensation efficiency
/// 1 − std(load)/std(B)) are within 1 % of the 1 ms ones.
///
/// Catches: any first-order part left in the loop (the solve, the top's
/// velocity, the controller's timing, the payout's integral).
#[test]
fn realistic_ahc_baseline_converges_at_second_order() {
    realistic_ahc_converges(false);
}

/// The same with the winch drum as a body (`drum.body`): its angle an unknown
/// of the solve, the motor's speed and payout loops closed on the iterate.
///
/// Catches: the payout loop read at the step's start and held over it (order
/// 1.0: 0.202709 / 0.208427 / 0.211265 m on a development build), the drum
/// stepped by rapier apart from the line, pulled by the last step's tension
/// (order 1.0 on the previous build).
#[test]
fn realistic_ahc_with_the_drum_body_converges_at_second_order() {
    realistic_ahc_converges(true);
}

fn realistic_ahc_converges(drum_body: bool) {
    let figures = |dt: f64| {
        let mut s = crate::common::scene("scenes/paper/table5-level3-55kN-1000m-ahc-on.toml");
        s.simulation.duration_s = 60.0;
        s.simulation.dt_s = dt;
        s.simulation.output_interval_s = 0.02;
        s.simulation.line_solver = LineSolver::GeneralizedAlpha;
        s.ahc.mode = ahcsim::control::AhcMode::Realistic;
        s.ahc.sample_period_s = 0.004;
        s.drum.body = drum_body;
        let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::from_scene(&s).unwrap());
        assert!(err.is_none(), "dt {dt}: {err:?}");
        let col = |n| series.column(n).unwrap();
        let std = |x: &[f64]| {
            let m = x.iter().sum::<f64>() / x.len() as f64;
            (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
        };
        let (z, b, t) = (
            col("load_displacement_z_m"),
            col("b_heave_m"),
            col("rope_tension_n"),
        );
        let (lo, hi) = t
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        [std(z), lo, hi, 1.0 - std(z) / std(b)]
    };
    let f: Vec<[f64; 4]> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&dt| figures(dt))
        .collect();
    let order = ((f[0][0] - f[1][0]) / (f[1][0] - f[2][0])).abs().log2();
    eprintln!(
        "realistic AHC baseline (drum body {drum_body}), dt 4/2/1 ms: load heave std {:.6} / {:.6} / {:.6} m (order {order:.2}); \
         tension {:.1}–{:.1} / {:.1}–{:.1} / {:.1}–{:.1} kN; efficiency {:.4} / {:.4} / {:.4}",
        f[0][0],
        f[1][0],
        f[2][0],
        f[0][1] / 1e3,
        f[0][2] / 1e3,
        f[1][1] / 1e3,
        f[1][2] / 1e3,
        f[2][1] / 1e3,
        f[2][2] / 1e3,
        f[0][3],
        f[1][3],
        f[2][3]
    );
    assert!(order >= 1.8, "observed order {order}");
    for (i, name) in ["load heave std", "min tension", "max tension"]
        .iter()
        .enumerate()
    {
        assert!(
            rel(f[1][i], f[2][i]) < 0.01,
            "{name}: {} vs {}",
            f[1][i],
            f[2][i]
        );
    }
    // The efficiency is near 0 here (the load's axial resonance): held on the
    // scale of the ratio it is made from.
    assert!(
        (f[1][3] - f[2][3]).abs() < 0.01,
        "efficiency {} vs {}",
        f[1][3],
        f[2][3]
    );
}

/// Where the line holds the box (`load.attachment_height_m`): the box's centre
/// hangs the attachment height below the line's end (by default 0.75 m, the top
/// face of the 1.5 m box; 0, its centre; 2 m, a sling above it), and the line's
/// statics do not change. (Its swing against an independent code: the top-hung
/// MoorDyn cases, docs/moordyn-crosscheck.md.)
#[test]
fn the_attachment_height_sets_where_the_box_hangs() {
    let dir = tempfile::tempdir().unwrap();
    let mut top = vec![];
    for h in [None, Some(0.0), Some(2.0)] {
        let mut s = line(dir.path(), 200.0, 10, "top_motion = \"still\"");
        s.simulation.line_solver = LineSolver::GeneralizedAlpha;
        s.simulation.substeps = 1;
        s.load.attachment_height_m = h;
        let motion = ShipMotion::calm();
        let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
        let w = &sim.rig.world;
        let last = sim.rig.segments.last().unwrap();
        let end = w.bodies[last.body].position().transform_point(Vector::new(
            0.0,
            -last.length_m / 2.0,
            0.0,
        ));
        let drop = end.z - w.bodies[sim.rig.load].translation().z;
        // The last joint's static stretch lies between them: 4.9 mm.
        assert!(
            (drop - h.unwrap_or(0.75) - 0.0049).abs() < 2e-4,
            "{h:?}: the centre {drop} m below the line's end"
        );
        for _ in 0..500 {
            sim.step().unwrap();
        }
        top.push(sim.rig.axial(0).tension_n);
    }
    for t in &top[1..] {
        assert!(rel(*t, top[0]) < 1e-6, "top tension {top:?}");
    }
}
