//! The rapier rig against statics, the axial natural period of a load on a long
//! wire (DNV-RP-H103), and AHC (slack and snap: `line_cases.rs`).

use std::f64::consts::PI;

use ahcsim::Scene;
use ahcsim::env::vessel::ShipMotion;
use ahcsim::model::flexible::FlexibleSim;
use rapier3d_f64::math::Vector;

use crate::common::{mean_period, range, rel, root, scene, wet_load_n, wet_rope_n_m};

fn bare(length_m: f64, edit: impl FnOnce(&mut Scene)) -> Scene {
    let mut s = scene("scenes/bare/line-1000m-still.toml");
    s.rope.length_m = length_m;
    edit(&mut s);
    s
}

/// Kicks the load down at 5 cm/s and returns the period of its free axial
/// oscillation over the next `steps` steps (mean of the up-crossing intervals).
fn free_period(sim: &mut FlexibleSim, steps: usize) -> f64 {
    let load = sim.rig.load;
    sim.rig.world.bodies[load].set_linvel(Vector::new(0.0, 0.0, -0.05), true);
    let (mut t, mut z) = (vec![], vec![]);
    for _ in 0..steps {
        sim.step().unwrap();
        t.push(sim.time());
        z.push(sim.rig.world.bodies[load].translation().z - sim.rig.load_static_z);
    }
    mean_period(&t, &z).0
}

/// DNV-RP-H103's axial natural period of the load on `length` of wire:
/// T0 = 2π√((M + A33 + m·L/3)/(EA/L)).
fn t0(s: &Scene, length: f64) -> f64 {
    let ea = s.rope.youngs_modulus_pa * s.rope.area_m2;
    let m = s.load.mass_kg + s.load_added_mass_kg() + s.rope.mass_per_length_kg_m * length / 3.0;
    2.0 * PI * (m / (ea / length)).sqrt()
}

/// Top tension = submerged load + submerged rope weight (0.5 %), held over 20 s of
/// rapier dynamics with gravity, buoyancy and the bushing springs.
#[test]
fn statics_1000_and_3000_m() {
    for length in [1000.0, 3000.0] {
        let s = bare(length, |_| {});
        let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::calm());
        assert!(err.is_none(), "{err:?}");
        let expect = wet_load_n(&s) + wet_rope_n_m(&s) * length;
        let top = series.column("rope_tension_n").unwrap();
        let load = series.column("load_tension_n").unwrap();
        let half = top.len() / 2;
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        assert!(
            rel(mean(&top[half..]), expect) < 0.005,
            "{length} m: top {} vs {expect}",
            mean(&top[half..])
        );
        assert!(
            rel(mean(&load[half..]), wet_load_n(&s)) < 0.005,
            "{length} m: load"
        );
    }
}

/// Free axial oscillation after a small kick: T0 = 2π√((M + A33 + m·L/3)/(EA/L))
/// within 3 % (the θ = 1/3 rope-mass rule itself is within 1 % for these mass ratios).
#[test]
fn natural_period_1000_and_3000_m() {
    for (length, ca) in [(1000.0, 0.0), (3000.0, 0.69)] {
        let s = bare(length, |s| {
            s.load.added_mass_coefficient = ca;
            s.simulation.duration_s = 30.0;
        });
        let motion = ShipMotion::calm();
        let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
        let period = free_period(&mut sim, 6000);
        let t0 = t0(&s, length);
        assert!(
            rel(period, t0) < 0.03,
            "{length} m: {period} s vs T0 {t0} s"
        );
    }
}

/// The taut-line setting of docs/convergence.md (dt 5 ms, 2 substeps, 5 PGS
/// iterations instead of 2 ms × 8 × 1): statics within 0.5 % and the natural period
/// within 3 % of T0, the same references and tolerances as above, on 1000 m.
#[test]
fn taut_line_setting_holds_statics_and_natural_period() {
    let s = bare(1000.0, |s| {
        s.simulation.dt_s = 0.005;
        s.simulation.output_interval_s = 0.05;
        s.simulation.substeps = 2;
        s.simulation.pgs_iterations = 5;
        s.simulation.duration_s = 30.0;
    });
    let motion = ShipMotion::calm();
    let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
    let expect = wet_load_n(&s) + wet_rope_n_m(&s) * 1000.0;
    let mut top = vec![];
    for _ in 0..2000 {
        sim.step().unwrap();
        top.push(sim.rig.axial(0).tension_n);
    }
    let mean = top[1000..].iter().sum::<f64>() / 1000.0;
    assert!(rel(mean, expect) < 0.005, "top {mean} vs {expect}");
    let period = free_period(&mut sim, 4000);
    let t0 = t0(&s, 1000.0);
    eprintln!(
        "taut-line setting: top {mean:.0} N (static {expect:.0} N), period {period:.4} s (T0 {t0:.4} s)"
    );
    assert!(rel(period, t0) < 0.03, "{period} s vs T0 {t0} s");
}

/// The direct solve of the bushings (`line_solver = "direct"`, backward Euler, one
/// block-tridiagonal solve per step) at its speed setting, dt 20 ms: statics within
/// 0.5 % and the natural period within 3 % of T0 on 1000 m and 3000 m (50 and 150
/// segments); and on 2000 segments of 0.5 m at dt 2 ms (the longest step the scene
/// check allows them is 3.4 ms), which rapier's PGS only holds at 16 substeps × 16
/// iterations (tests/reliability.rs). The references and tolerances are those of
/// the tests above.
#[test]
fn direct_solver_holds_statics_and_natural_period() {
    // (length, segments, dt, seconds held, seconds of free oscillation)
    for (length, segments, dt, held, free) in [
        (1000.0, 50usize, 0.02, 10.0, 40.0),
        (3000.0, 150, 0.02, 10.0, 40.0),
        (1000.0, 2000, 0.002, 4.0, 12.0),
    ] {
        let s = bare(length, |s| {
            s.simulation.line_solver = ahcsim::input::LineSolver::Direct;
            s.simulation.dt_s = dt;
            s.simulation.output_interval_s = dt;
            s.simulation.substeps = 1;
            s.simulation.duration_s = 60.0;
            let seg = length / segments as f64;
            s.rope.segments.fine_length_m = seg;
            s.rope.segments.coarse_length_m = seg;
        });
        let motion = ShipMotion::calm();
        let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
        assert_eq!(sim.rig.segments.len(), segments);
        let expect = wet_load_n(&s) + wet_rope_n_m(&s) * length;
        let mut top = vec![];
        let steps = (held / dt).round() as usize;
        for _ in 0..steps {
            sim.step().unwrap();
            top.push(sim.rig.axial(0).tension_n);
        }
        let mean = top[steps / 2..].iter().sum::<f64>() / (steps - steps / 2) as f64;
        let period = free_period(&mut sim, (free / dt).round() as usize);
        let t0 = t0(&s, length);
        eprintln!(
            "direct, dt {dt} s, {length} m in {segments} segments: top {mean:.0} N (static \
             {expect:.0} N), period {period:.4} s (T0 {t0:.4} s)"
        );
        assert!(
            rel(mean, expect) < 0.005,
            "{segments}: top {mean} vs {expect}"
        );
        assert!(
            rel(period, t0) < 0.03,
            "{segments}: {period} s vs T0 {t0} s"
        );
    }
}

fn paper_55kn(ahc: &str, secs: f64) -> Scene {
    let mut s = scene(&format!(
        "scenes/paper/table5-level3-55kN-1000m-ahc-{ahc}.toml"
    ));
    s.simulation.duration_s = secs;
    s
}

/// Ideal AHC on the 55 kN / 1000 m line with the ship in a sea state 3 P–M sea
/// at 135° (quartering: it heaves, pitches and rolls through the closed-form
/// RAOs, so B surges, sways and heaves, and its heave is not the ship's): the
/// payout follows B's heave, which removes the top's vertical motion, and the
/// load's heave range falls below 10 % of AHC off (measured in the eprintln).
///
/// Catches: a payout that follows the ship's heave at O rather than B's (the
/// pitch and roll lever of the A-frame tip, 25 m aft of O, left in), a flipped
/// payout sign, a payout at the wrong time (the mutation table in
/// docs/testing.md). The 10 % bound: what is left is the line's response to
/// B's horizontal motion and the payout's own inertia forces, second order.
#[test]
fn ideal_ahc_cuts_load_heave_by_90_percent_in_a_pitching_rolling_ship() {
    let ex = scene("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml");
    let ship = |ahc: &str| {
        let mut s = paper_55kn(ahc, 60.0);
        s.sea = ex.sea.clone();
        s.sea.heading_deg = 135.0;
        s.vessel = ex.vessel.clone();
        s
    };
    let (on, off) = (ship("on"), ship("off"));
    let motion = ShipMotion::from_scene(&on).unwrap();
    let (s_on, e1) = ahcsim::model::run::run(&on, &motion);
    let (s_off, e2) = ahcsim::model::run::run(&off, &motion);
    assert!(e1.is_none() && e2.is_none(), "{e1:?} {e2:?}");
    let (r_on, r_off) = (
        range(&s_on, "load_displacement_z_m"),
        range(&s_off, "load_displacement_z_m"),
    );
    let (b, heave) = (range(&s_on, "b_heave_m"), range(&s_on, "ship_heave_m"));
    eprintln!(
        "ideal AHC, quartering sea: load heave {r_on:.4} m on, {r_off:.4} m off; B heave {b:.3} m, ship heave {heave:.3} m"
    );
    assert!(r_on < 0.1 * r_off, "on {r_on} m, off {r_off} m");
}

/// The realistic controller (delay, noise, bias, PID + feed-forward) stays within
/// its speed, acceleration and torque limits at every sample, and its payout
/// still removes most of B's heave from the top of the wire. (What the load does
/// with the residual depends on damping: with the paper's C_z = 0.02 the axial
/// resonance near 1.9 s amplifies it.)
#[test]
fn realistic_ahc_respects_winch_limits() {
    let mut s = paper_55kn("on", 60.0);
    s.ahc.mode = ahcsim::input::AhcMode::Realistic;
    s.ahc.sensor_delay_s = 0.05;
    s.ahc.sensor_noise_m = 0.005;
    s.ahc.max_speed_m_s = 0.8;
    s.ahc.max_accel_m_s2 = 2.0;
    let motion = ShipMotion::from_scene(&s).unwrap();
    let (series, err) = ahcsim::model::run::run(&s, &motion);
    assert!(err.is_none(), "{err:?}");
    let c = |n| series.column(n).unwrap();
    for i in 0..series.len() {
        assert!(c("payout_speed_m_s")[i].abs() <= 0.8 + 1e-9);
        assert!(c("payout_acceleration_m_s2")[i].abs() <= 2.0 + 1e-9);
        assert!(c("drum_torque_n_m")[i].abs() <= s.ahc.max_torque_n_m + 1e-6);
    }
    // B's heave speed reaches 0.96 m/s here, so the 0.8 m/s limit binds sometimes.
    let v = c("payout_speed_m_s");
    assert!(v.iter().any(|x| x.abs() > 0.79), "limit never reached");
    let (b, p) = (c("b_heave_m"), c("payout_m"));
    let rms = |x: &mut dyn Iterator<Item = f64>| {
        let v: Vec<f64> = x.collect();
        (v.iter().map(|e| e * e).sum::<f64>() / v.len() as f64).sqrt()
    };
    let residual = rms(&mut b.iter().zip(p).map(|(b, p)| b - p));
    let heave = rms(&mut b.iter().copied());
    eprintln!("realistic AHC: residual {residual:.4} m rms of B's {heave:.4} m rms");
    assert!(
        residual < 0.2 * heave,
        "residual {residual} m rms vs heave {heave} m rms"
    );
}

/// The ideal winch on the paper's level 3 record, which starts with B already
/// moving (0.67 m/s at t = 0): it starts at B's speed, so the first row's line
/// acceleration is 0 and every later row's is B's heave acceleration (from the
/// ship's motion at the row's time, within 2 % of its largest: the step's
/// backward difference lags dt/2), not the 333 m/s² of a drum
/// that went from rest to B's speed in one step (stop 37's build); and the drum
/// torque is what follows the payout against the wire's pull, J·a/r − T·r, from
/// the row's own acceleration and top tension (1e-9 relative: the same sum), with
/// AHC off the brake's −T·r.
#[test]
fn the_ideal_winch_starts_with_b_and_its_torque_follows_the_payout() {
    for ahc in ["on", "off"] {
        let s = paper_55kn(ahc, 20.0);
        let motion = ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "{err:?}");
        let c = |n| series.column(n).unwrap();
        let (acc, torque, top) = (
            c("payout_acceleration_m_s2"),
            c("drum_torque_n_m"),
            c("rope_tension_n"),
        );
        let (r, j) = (s.drum.barrel_diameter_m / 2.0, s.drum.inertia_kg_m2);
        for i in 0..series.len() {
            let want = j * acc[i] / r - top[i] * r;
            assert!(
                (torque[i] - want).abs() <= 1e-9 * want.abs(),
                "{ahc}, row {i}: torque {} against J·a/r − T·r {want}",
                torque[i]
            );
        }
        if ahc == "off" {
            assert!(acc.iter().all(|a| *a == 0.0));
            continue;
        }
        let speed = c("payout_speed_m_s");
        assert!(speed[0].abs() > 0.5, "B at t = 0: {}", speed[0]);
        assert_eq!(acc[0], 0.0);
        // B's heave acceleration from the ship's motion at each row's time.
        let b = ahcsim::input::a_frame_points(&s.a_frame).1;
        let b_acc: Vec<f64> = c("time_s")[1..]
            .iter()
            .map(|&t| motion.state(t).point(&b).a.z)
            .collect();
        let peak = b_acc.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let worst = acc[1..]
            .iter()
            .zip(&b_acc)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        eprintln!("ideal winch: line acceleration within {worst:.3} m/s² of B's (peak {peak:.3})");
        assert!(worst <= 0.02 * peak, "{worst} against {peak}");
    }
}

/// The winch drum as a body (`drum.body`, in the generalized-α solve), AHC off,
/// ship still: the motor holds the line's pull, torque = T·r (statics, 1 %), and
/// the drum pays out the speed and payout loops' steady error T·r²/(G·K_p)
/// (their closed form, 2 %; about 0.2 mm) and no more.
#[test]
fn drum_body_holds_the_line_with_torque_t_r() {
    let mut s = paper_55kn("off", 10.0);
    s.drum.body = true;
    let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::calm());
    assert!(err.is_none(), "{err:?}");
    let c = |n| series.column(n).unwrap();
    let half = series.len() / 2;
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let torque = mean(&c("drum_torque_n_m")[half..]);
    let tension = mean(&c("rope_tension_n")[half..]);
    let r = s.drum.barrel_diameter_m / 2.0;
    let creep = c("payout_m").iter().fold(0.0f64, |m, p| m.max(p.abs()));
    eprintln!(
        "drum body: motor torque {torque:.0} N·m, T·r {:.0} N·m, creep {creep:.2e} m",
        tension * r
    );
    assert!(
        rel(-torque, tension * r) < 0.01,
        "torque {torque} N·m, T·r {}",
        tension * r
    );
    assert!(creep < 1e-3, "creep {creep} m");
    let gains = ahcsim::rig::drum::SPEED_GAIN_N_M_S_RAD * ahcsim::rig::drum::POSITION_GAIN;
    let (last, want) = (*c("payout_m").last().unwrap(), tension * r * r / gains);
    eprintln!("drum body: payout at 10 s {last:.4e} m, T·r²/(G·K_p) {want:.4e} m");
    assert!(
        rel(last, want) < 0.02,
        "payout {last} m, closed form {want} m"
    );
}

/// With the drum body, ideal AHC still cuts the load heave range by 90 % (the
/// drum's motor follows the command), and the drum's payout tracks B's heave.
#[test]
fn drum_body_follows_ideal_ahc() {
    let mut on = paper_55kn("on", 60.0);
    on.drum.body = true;
    let off = paper_55kn("off", 60.0);
    let motion = ShipMotion::from_scene(&on).unwrap();
    let (s_on, e1) = ahcsim::model::run::run(&on, &motion);
    let (s_off, e2) = ahcsim::model::run::run(&off, &motion);
    assert!(e1.is_none() && e2.is_none(), "{e1:?} {e2:?}");
    let (r_on, r_off) = (
        range(&s_on, "load_displacement_z_m"),
        range(&s_off, "load_displacement_z_m"),
    );
    let (b, p) = (
        s_on.column("b_heave_m").unwrap(),
        s_on.column("payout_m").unwrap(),
    );
    let err = b
        .iter()
        .zip(p.iter())
        .fold(0.0f64, |m, (b, p)| m.max((b - p).abs()));
    eprintln!(
        "drum body, ideal AHC: load heave range {r_on:.4} m (off {r_off:.4} m), payout error max {err:.4} m"
    );
    assert!(r_on < 0.1 * r_off, "on {r_on} m, off {r_off} m");
    assert!(err < 0.02, "payout off B's heave by {err} m");
}

/// A drum motor weaker than the line's pull renders: with the torque limit at
/// half of T·r the drum pays out under the load, its motor at the limit.
#[test]
fn drum_body_renders_beyond_its_torque_limit() {
    let mut s = paper_55kn("on", 3.0);
    s.drum.body = true;
    s.ahc.mode = ahcsim::input::AhcMode::Realistic;
    let r = s.drum.barrel_diameter_m / 2.0;
    s.ahc.max_torque_n_m = 0.5 * s.static_top_tension_n() * r;
    let (series, err) = ahcsim::model::run::run(&s, &ShipMotion::calm());
    let c = |n| series.column(n).unwrap();
    let paid = *c("payout_m").last().unwrap();
    let worst = c("drum_torque_n_m")
        .iter()
        .fold(0.0f64, |m, t| m.max(t.abs()));
    eprintln!(
        "drum body, weak motor: paid out {paid:.3} m in 3 s, |torque| max {worst:.0} N·m (limit {:.0}); {err:?}",
        s.ahc.max_torque_n_m
    );
    assert!(paid > 0.5, "paid out only {paid} m");
    assert!(
        worst <= s.ahc.max_torque_n_m * 1.001,
        "torque {worst} over the limit"
    );
}

#[test]
fn bundled_bare_scene_exists() {
    assert!(root().join("scenes/bare/line-1000m-still.toml").is_file());
}

/// Convergence on the paper baseline (55 kN, 1000 m, level 3, realistic AHC, 60 s,
/// the generalized-α solve): halving the segment length from 20 m to 10 m
/// changes the top tension's maximum and the load's heave std by less than 2 %
/// (measured 0.5 % and 0.7 %), its minimum by less than 5 % (measured 4.4 %;
/// 10 to 5 m: 3.5 %). The minimum is a trough 0.1 s wide (a wave returning from
/// the load, 26 segments long at 20 m) whose depth the chain's dispersion sets:
/// it deepens by about 1.2 kN at each halving. rapier's joints and backward
/// Euler damp that trough, and held it within 2 % (docs/convergence.md).
#[test]
fn halving_segment_length_moves_the_paper_baseline_little() {
    let extremes = |seg: f64| {
        let mut s = paper_55kn("on", 60.0);
        s.ahc.mode = ahcsim::input::AhcMode::Realistic;
        s.rope.segments.fine_length_m = seg;
        s.rope.segments.coarse_length_m = seg;
        let motion = ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "{err:?}");
        let t = series.column("rope_tension_n").unwrap();
        (
            t.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            t.iter().cloned().fold(f64::INFINITY, f64::min),
            series.stats()["load_displacement_z_m"].std,
        )
    };
    let (max20, min20, z20) = extremes(20.0);
    let (max10, min10, z10) = extremes(10.0);
    eprintln!(
        "segments 20 / 10 m: top max {max20:.0} / {max10:.0} N, min {min20:.0} / {min10:.0} N, \
         load heave std {z20:.5} / {z10:.5} m"
    );
    assert!(rel(max20, max10) < 0.02, "max {max20} vs {max10}");
    assert!(rel(z20, z10) < 0.02, "load heave std {z20} vs {z10}");
    assert!(rel(min20, min10) < 0.05, "min {min20} vs {min10}");
}

/// A realistic winch whose torque limit only just holds the load at rest
/// renders in a level 4 sea (the load runs off the command by metres) and the
/// summary says so: `drum_torque_limit_reached`; with a limit far above the
/// load's, it is not reached.
#[test]
fn the_summary_flags_a_drum_at_its_torque_limit() {
    let base = scene("scenes/paper/table5-level4-55kN-1000m-ahc-on.toml");
    let flag = |limit: f64| {
        let mut s = base.clone();
        s.simulation.duration_s = 30.0;
        s.ahc.mode = ahcsim::input::AhcMode::Realistic;
        s.ahc.max_torque_n_m = limit;
        let motion = ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "{err:?}");
        let sum = ahcsim::model::summary::summarize(&s, &series, "", None);
        let payout = series.stats()["payout_m"].clone();
        eprintln!(
            "torque limit {limit} N·m: payout {:.2} to {:.2} m",
            payout.min, payout.max
        );
        match sum.metrics.get("drum_torque_limit_reached") {
            Some(ahcsim::observe::Metric::Flag(b)) => *b,
            m => panic!("no flag: {m:?}"),
        }
    };
    // The statics need 41.8 kN·m on the 0.76 m drum radius (the preflight's).
    assert!(
        flag(42_000.0),
        "a limit 0.5 % above the static need not reached"
    );
    assert!(!flag(1.0e8), "a limit of 100 MN·m reached");
}

/// A slack line at a fixed step above 2.5 ms gets a note in its summary: its
/// snaps and tension dips are not resolved there (fresh MoorDyn cases at
/// 20 ms: the minimum top tension off by up to 10 kN where 2 ms agrees); at
/// 2 ms, or with the step chosen to a tolerance, none.
#[test]
fn a_slack_line_at_a_coarse_fixed_step_is_noted() {
    let base = scene("scenes/paper/table5-level4-55kN-1000m-ahc-off.toml");
    let notes = |dt: f64, tol: Option<f64>| {
        let mut s = base.clone();
        s.simulation.duration_s = 20.0;
        s.simulation.dt_s = dt;
        s.simulation.output_interval_s = 0.02;
        s.simulation.step_tolerance_m = tol;
        let motion = ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "{err:?}");
        assert!(series.slack().unwrap().events > 0, "dt {dt}: no slack");
        ahcsim::model::summary::summarize(&s, &series, "", None).notes
    };
    let coarse = notes(0.02, None);
    assert!(
        coarse.len() == 1 && coarse[0].contains("went slack"),
        "{coarse:?}"
    );
    assert!(notes(0.002, None).is_empty());
    assert!(notes(0.02, Some(1e-4)).is_empty());
}
