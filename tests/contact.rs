//! Rope–sheave contact on the local sheave model, against closed-form mechanics:
//! the capstan equation, the force balance of the wrap, rolling without slip, and
//! the escape criterion.

use ahcsim::contact::{GrooveProfile, ImpactLaw, hertz_stiffness};
use ahcsim::input::LineSolver;
use ahcsim::model::IsolatedSheave;
use ahcsim::rig::sheave::{End, SheaveRopeSpec};
use rapier3d_f64::math::Vector;

use crate::common::{range, root};

const DT: f64 = 0.002;

/// Tests of one check: `$rapier` with rapier's solve, `$direct` with the
/// direct solve, and (where given) `$galpha` with the generalized-α solve.
macro_rules! both_solvers {
    ($rapier:ident, $direct:ident, $check:ident) => {
        #[test]
        fn $rapier() {
            $check(Solver::Rapier);
        }

        #[test]
        fn $direct() {
            $check(Solver::Direct);
        }
    };
    ($rapier:ident, $direct:ident, $galpha:ident, $check:ident) => {
        both_solvers!($rapier, $direct, $check);

        #[test]
        fn $galpha() {
            $check(Solver::GenAlpha);
        }
    };
}

/// Which solve a test runs: rapier's joints and contacts, or the direct solve with
/// Eq 13's contact force.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Solver {
    Rapier,
    Direct,
    GenAlpha,
}

/// 0.1 m segments (the paper's length) of the 32 mm wire over the default
/// D/d = 40 sheave; 200 kg hangs on end A, end B is held kinematically at
/// `end_b` = [x beyond the rim, z] from the wheel's centre.
fn spec_for(solver: Solver, friction: f64, free_wheel: bool, end_b: [f64; 2]) -> SheaveRopeSpec {
    let scene = ahcsim::Scene::load(&root().join("scenes/bare/line-1000m-still.toml")).unwrap();
    let g = scene.sheave_geometry();
    let rp = g.pitch_radius_m;
    let rope = scene.rope_props();
    let law = ImpactLaw::standard(
        scene.rope.diameter_m,
        scene.rope.youngs_modulus_pa,
        rope.mass_per_m * 0.1,
        friction,
    );
    SheaveRopeSpec {
        geometry: g,
        rope: scene.rope_props(),
        // The capstan law is for a perfectly flexible rope: bending stiffness off.
        bending_scale: 1e-3,
        axial_scale: 1.0,
        mass_scale: 1.0,
        segment_length_m: 0.1,
        end_a: ([-rp, -1.5], End::Mass { mass_kg: 200.0 }),
        end_b: ([rp + end_b[0], end_b[1]], End::Kinematic),
        free_wheel,
        friction,
        dt_s: DT,
        substeps: 32,
        pgs_iterations: 4,
        gravity_m_s2: 9.81,
        initial_tension_n: 200.0 * 9.81,
        origin: rapier3d_f64::math::Pose::IDENTITY,
        mount_kinematic: false,
        drum: None,
        solver: match solver {
            Solver::Direct => LineSolver::Direct,
            Solver::Rapier => LineSolver::Rapier,
            Solver::GenAlpha => LineSolver::GeneralizedAlpha,
        },
        law,
    }
}

/// Runs `steps`, moving end B from its start by `path(t)`, and returns the means
/// of `probe` over the last `window` steps.
fn run<const N: usize>(
    rig: &mut IsolatedSheave,
    steps: usize,
    window: usize,
    path: impl Fn(f64) -> [f64; 3],
    probe: impl Fn(&IsolatedSheave) -> [f64; N],
) -> [f64; N] {
    let b0 = rig.end_position(1);
    let mut acc = [0.0; N];
    for k in 0..steps {
        let t = (k + 1) as f64 * DT;
        let d = path(t);
        rig.set_end_target(1, b0 + Vector::new(d[0], d[1], d[2]));
        rig.step();
        if k >= steps - window {
            for (a, v) in acc.iter_mut().zip(probe(rig)) {
                *a += v / window as f64;
            }
        }
    }
    acc
}

both_solvers!(
    capstan_ratio_at_the_slip_limit,
    direct_capstan_ratio_at_the_slip_limit,
    galpha_capstan_ratio_at_the_slip_limit,
    capstan
);

/// Fixed sheave, μ = 0.2, half a turn of wrap; end B rises slowly so the 200 kg
/// on end A drags the rope over the sheave: sliding friction at the limit, so
/// T_A / T_B = e^(μθ) (Euler–Eytelwein). The tensions are read on the straight
/// legs, five joints (0.5 m) beyond the geometric tangent points: the segments
/// next to those points still press on the wheel (about 8 % of the normal load
/// lies outside them), so reading at the tangent joints misses that friction.
fn capstan(solver: Solver) {
    let mu = 0.2;
    let s = spec_for(solver, mu, false, [0.0, -1.5]);
    let mut rig = IsolatedSheave::build(&s);
    let theta = rig.rig.initial_wrap_rad;
    assert!((theta - std::f64::consts::PI).abs() < 1e-6);
    let [ka, kb] = rig.rig.tangent_joints;
    let (ja, jb) = (ka - 5, kb + 5);
    let [ta, tb, at_a, at_b] = run(
        &mut rig,
        3000,
        1000,
        |t| [0.0, 0.0, 0.05 * (t - 1.0).max(0.0)],
        |r| {
            [
                r.tension_n(ja),
                r.tension_n(jb),
                r.tension_n(ka),
                r.tension_n(kb),
            ]
        },
    );
    let ratio = ta / tb;
    let exact = (mu * theta).exp();
    // Coulomb at the slip limit, point by point (from the solver's manifolds, or
    // the direct solve's contacts); and the share of the normal load on segments
    // outside the tangent joints.
    let mut points: Vec<(usize, f64, f64)> = vec![];
    let w = &rig.world;
    match rig.contact_forces() {
        Some(p) => points = p,
        None => {
            for pair in w.narrow_phase.contact_pairs_with(rig.rig.wheel_collider) {
                let rapier3d_f64::prelude::PairContacts::Rigid(rc) = &pair.contacts else {
                    continue;
                };
                let other = if pair.collider1 == rig.rig.wheel_collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let body = w.colliders[other].parent().unwrap();
                let k = rig.rig.segments.iter().position(|&b| b == body).unwrap();
                for p in rc.solver_manifolds().iter().flat_map(|m| m.points.iter()) {
                    points.push((k, p.data.impulse, p.data.tangent_impulse.norm()));
                }
            }
        }
    }
    // rapier's friction cone is exact; the direct solve's friction is
    // regularised below 1 mm/s and lagged by one solve, at 50 mm/s of sliding;
    // the generalized-α solve's μN·v_t/√(v_t² + v_s²) is short of μN by
    // ½·(v_s/v_t)² = 2·10⁻⁴ there.
    let tol = match solver {
        Solver::Rapier => 1e-6,
        Solver::GenAlpha => 1e-3,
        Solver::Direct => 0.02,
    };
    let (mut saturated, mut total, mut outside, mut worst) = (0.0, 0.0, 0.0, 1.0f64);
    for (k, n, t) in points {
        if n <= 0.0 {
            continue;
        }
        let f = t / (mu * n);
        worst = worst.min(f);
        total += n;
        if (f - 1.0).abs() < tol {
            saturated += n;
        }
        if k < ka || k >= kb {
            outside += n;
        }
    }
    eprintln!(
        "capstan ({solver:?}): on the legs T_A {ta:.1} N, T_B {tb:.1} N, ratio {ratio:.4}, e^(μθ) {exact:.4}; \
         at the tangent joints {:.4}; normal load outside them {:.1} %; friction/(μN) at least {worst:.6}",
        at_a / at_b,
        100.0 * outside / total
    );
    assert!(
        (ratio / exact - 1.0).abs() < 0.05,
        "T_A/T_B = {ratio:.4}, e^(μθ) = {exact:.4} (T_A {ta:.0} N, T_B {tb:.0} N)"
    );
    assert!(
        saturated > 0.99 * total,
        "only {:.1} % of the normal load slides at μ",
        100.0 * saturated / total
    );
}

both_solvers!(
    normal_force_balances_the_tension_resultant,
    direct_normal_force_balances_the_tension_resultant,
    galpha_normal_force_balances_the_tension_resultant,
    wrap_balance
);

/// Frictionless fixed sheave, end B held off to the side: the rope is in
/// equilibrium with equal tension T on both legs, and the contact forces on the
/// wheel sum to the resultant of the two leg pulls, 2·T·sin(θ/2) along the
/// bisector, plus the weight of the rope between the cuts (3 % of the
/// resultant here, so it is added rather than ignored).
fn wrap_balance(solver: Solver) {
    let mut s = spec_for(solver, 0.0, false, [1.2, -1.0]);
    // Near-zero bending stiffness: a bent rope's shear force at the tangent points
    // (dM/ds with M = EI/r) would otherwise add to the leg pulls.
    s.bending_scale = 1e-5;
    let mut rig = IsolatedSheave::build(&s);
    let theta = rig.rig.initial_wrap_rad;
    assert!(theta > 2.0 && theta < 3.2, "wrap {theta}");
    // Cut the rope five joints (0.5 m) down each leg from the tangent points, so
    // that every segment touching the wheel lies between the cuts.
    let [ja, jb] = rig.rig.tangent_joints;
    let (ja, jb) = (ja - 5, jb + 5);
    let [ta, tb, fx, fz] = run(
        &mut rig,
        2000,
        500,
        |_| [0.0; 3],
        |r| {
            let c = r.contact();
            [r.tension_n(ja), r.tension_n(jb), c.force_n.x, c.force_n.z]
        },
    );
    let t = 0.5 * (ta + tb);
    // Equal tension over a frictionless wheel, less the legs' weight below the cuts.
    assert!((ta / tb - 1.0).abs() < 0.03, "legs {ta:.0} / {tb:.0} N");
    // Leg A hangs straight down; leg B leaves at the tangent angle φ_B = π − θ.
    let phi_b = std::f64::consts::PI - theta;
    let leg_b = [phi_b.sin(), -phi_b.cos()];
    let weight = s.rope.mass_per_m * 9.81 * rig.rig.segment_length_m * (jb - ja) as f64;
    let ex = tb * leg_b[0];
    let ez = -ta + tb * leg_b[1] - weight;
    let exact = (ex * ex + ez * ez).sqrt();
    let f = (fx * fx + fz * fz).sqrt();
    let resultant = 2.0 * t * (theta / 2.0).sin();
    eprintln!(
        "wrap balance ({solver:?}): F ({fx:.1}, {fz:.1}) expected ({ex:.1}, {ez:.1}); |F| {f:.1} N, expected {exact:.1} N, 2T·sin(θ/2) {resultant:.1} N, θ {theta:.4}"
    );
    assert!(
        (f / exact - 1.0).abs() < 0.03,
        "contact resultant {f:.1} N, expected {exact:.1} N (2T·sin(θ/2) = {resultant:.1} N, \
         T {t:.0} N, θ {theta:.3}, rope weight on the wheel {weight:.1} N)"
    );
    let angle = (fx * ez - fz * ex).atan2(fx * ex + fz * ez);
    assert!(angle.abs() < 0.03, "direction off by {angle:.3} rad");
}

both_solvers!(
    free_sheave_turns_without_slip,
    direct_free_sheave_turns_without_slip,
    galpha_free_sheave_turns_without_slip,
    free_sheave
);

/// Free sheave (its inertia on a revolute joint), μ = 0.3: end B is pulled down at
/// 0.2 m/s, lifting the 200 kg; at steady state the rim moves with the rope.
fn free_sheave(solver: Solver) {
    let s = spec_for(solver, 0.3, true, [0.0, -1.5]);
    let rp = s.geometry.pitch_radius_m;
    let mut rig = IsolatedSheave::build(&s);
    let v = 0.2;
    let [rim, slip] = run(
        &mut rig,
        2500,
        500,
        |t| {
            // Smooth start over 1 s, then constant speed.
            let u = (t / 1.0).min(1.0);
            let ramp = if t < 1.0 { t * u / 2.0 } else { t - 0.5 };
            [0.0, 0.0, -v * ramp]
        },
        |r| [-r.wheel_speed_rad_s() * rp, r.contact().slip_m_s],
    );
    eprintln!("free sheave ({solver:?}): rim {rim:.5} m/s, rope {v} m/s, slip {slip:.6} m/s");
    assert!(
        (rim.abs() / v - 1.0).abs() < 0.02,
        "rim speed {rim:.4} m/s for rope speed {v} m/s (mean slip {slip:.5} m/s)"
    );
}

both_solvers!(
    lateral_offset_beyond_the_flange_is_an_escape_and_none_without_it,
    direct_lateral_offset_beyond_the_flange_is_an_escape_and_none_without_it,
    galpha_lateral_offset_beyond_the_flange_is_an_escape_and_none_without_it,
    forced_escape
);

/// The escape criterion on a rope pulled out of the groove. Held still, the rope
/// stays in the groove (within half the lip's offset). End B then pulled along
/// the axle by 1 m over 2 s leans the leg 34°, far past what the throat holds,
/// and the rope climbs out over the flange.
/// Reference: the lip's offset b + depth·tan h from the scene's groove dimensions
/// (`groove_by_hand`), not the code's geometry; the criterion fires on the first
/// step a rope centre near the wheel is past it, so the offset it reports lies
/// just beyond that lip.
/// Bug caught: an escape criterion or a groove with the lip in the wrong place
/// (a lip 1 mm off fails), or a criterion that fires on the still rope.
/// Tolerance 1 mm: one step's lateral travel of the rope near the lip (measured:
/// 0.1 mm past it in both solves).
fn forced_escape(solver: Solver) {
    let s = spec_for(solver, 0.2, true, [0.0, -1.5]);
    let scene = ahcsim::Scene::load(&root().join("scenes/bare/line-1000m-still.toml")).unwrap();
    let lip = groove_by_hand(&scene).lip;
    // Held still: the rope stays in the groove.
    let mut rig = IsolatedSheave::build(&s);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        rig.step();
        assert!(rig.escape().is_none());
        worst = worst.max(rig.max_lateral_on_wheel_m());
    }
    assert!(worst < 0.5 * lip, "drifted {worst} m");
    let mut rig = IsolatedSheave::build(&s);
    let b0 = rig.end_position(1);
    let mut first = None;
    for k in 0..2000 {
        let t = (k + 1) as f64 * DT;
        rig.set_end_target(1, b0 + Vector::new(0.0, 0.5 * t.min(2.0), 0.0));
        rig.step();
        if let Some(e) = rig.escape() {
            first = Some((t, e));
            break;
        }
    }
    let (t, e) = first.expect("no escape under a 1 m sideways pull");
    eprintln!(
        "escape ({solver:?}): t {t:.3} s, segment {}, lateral {:.4} m (lip {:.4} m); still: max lateral {worst:.5} m",
        e.segment, e.lateral_m, lip
    );
    assert!(
        e.lateral_m > lip && e.lateral_m < lip + 1e-3,
        "escape reported at {} m off the mid-plane, the lip is at {lip} m",
        e.lateral_m
    );
    assert!(
        t > 0.05,
        "escaped at once (t = {t} s): the criterion fires on the initial state"
    );
}

/// A contact scene with the given solve.
fn contact_scene(rel: &str, solver: Solver) -> ahcsim::Scene {
    let mut s = crate::common::scene(rel);
    s.simulation.line_solver = match solver {
        Solver::Rapier => LineSolver::Rapier,
        Solver::Direct => LineSolver::Direct,
        Solver::GenAlpha => LineSolver::GeneralizedAlpha,
    };
    s
}

both_solvers!(
    coupled_still_ship_wrap_force_and_no_escape,
    direct_coupled_still_ship_wrap_force_and_no_escape,
    galpha_coupled_still_ship_wrap_force_and_no_escape,
    coupled_still
);

/// The contact model in a flexible run, ship still: the line hangs from the rope
/// over the sheave in the same world (one chain), the rope lies over the arc that
/// the A-frame and drum geometry give (the tangent from the drum barrel's top to
/// the pitch circle, and the vertical line), the statics hold through the whole
/// chain, and nothing escapes.
fn coupled_still(solver: Solver) {
    let mut s = contact_scene("scenes/contact/ss3-55kN-ahc-contact.toml", solver);
    s.ahc.mode = ahcsim::input::AhcMode::Off;
    let motion = ahcsim::env::vessel::ShipMotion::calm();
    let mut sim = ahcsim::model::flexible::FlexibleSim::from_scene(&s, &motion).unwrap();
    {
        let c = sim.contact.as_ref().unwrap();
        assert_eq!(
            sim.rig.joints[0].bushing.upper, c.rig.ends[1],
            "the line does not hang from the rope over the sheave"
        );
    }
    let (mut wrap, mut tension, mut drum_side, mut n) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..1500 {
        sim.step().unwrap();
        assert!(
            sim.new_escape.is_none(),
            "escape in a still sea at step {k}"
        );
        if k >= 1000 {
            let c = sim.contact.as_ref().unwrap();
            wrap += c.rig.contact(&sim.rig.world).wrap_rad;
            tension += sim.rig.axial(0).tension_n;
            drum_side += c.rig.tension_n(&sim.rig.world, 0);
            n += 1.0;
        }
    }
    let c = sim.contact.as_ref().unwrap();
    let world = &sim.rig.world;
    let (wrap, tension, drum_side) = (wrap / n, tension / n, drum_side / n);
    let theta = c.geometric_wrap_rad;
    // Resolution: rapier's report, the span of the touching segments, to one
    // segment's angle on the pitch circle; the line solves' report, the turn
    // between the legs, to 0.01 rad (their sag and the bend's transition).
    let seg = match solver {
        Solver::Rapier => {
            s.contact.as_ref().unwrap().segment_length_m / c.rig.geometry.pitch_radius_m
        }
        _ => 0.01,
    };
    // Statics of a flexible rope over frictionless supports (the free wheel):
    // T − w·z is the same all along it, w its weight per metre (in air here).
    let w = s.rope.mass_per_length_kg_m * s.simulation.gravity_m_s2;
    let z_a = world.bodies[c.rig.ends[0]].translation().z;
    let z_j = world.bodies[c.rig.ends[1]].translation().z;
    let expected_drum_side = tension + w * (z_a - z_j);
    // Submerged load plus submerged rope below B, from the scene's values.
    let static_top = crate::common::static_top_n(&s);
    eprintln!(
        "coupled still ({solver:?}): wrap {wrap:.4} rad (geometry {theta:.4}, ±{seg:.3}); line top {tension:.0} N \
         (static {static_top:.0} N); drum side {drum_side:.0} N, expected {expected_drum_side:.0} N"
    );
    assert!(
        (wrap - theta).abs() <= seg,
        "wrap {wrap} rad, geometry {theta} rad"
    );
    // The line's top carries the load and the line below it (its static tension
    // is computed for the whole length below B; the 2 m leg in air is 0.1 % of it).
    assert!(
        (tension / static_top - 1.0).abs() < 0.005,
        "line top {tension:.0} N against static {static_top:.0} N"
    );
    // The drum-side end carries the same, less the rope's weight between heights:
    // to within the bending stiffness's shear at the clamped end (0.5 %).
    assert!(
        (drum_side / expected_drum_side - 1.0).abs() < 0.005,
        "drum side {drum_side:.0} N, expected {expected_drum_side:.0} N"
    );
    assert!(c.rig.max_lateral_on_wheel_m(world) < 0.1 * c.rig.geometry.lip_offset_m());
}

/// A bundled contact scene on the generalized-α solve with AHC off (run in a
/// calm sea by the statics tests below).
fn still_without_ahc(path: &str) -> ahcsim::Scene {
    let mut s = contact_scene(path, Solver::GenAlpha);
    s.ahc.mode = ahcsim::input::AhcMode::Off;
    s
}

/// The line-top tension (N), the sheave's contact resultant (N) and its wrap
/// (rad).
fn top_and_contact(sim: &ahcsim::model::flexible::FlexibleSim) -> (f64, f64, f64) {
    let c = sim.contact.as_ref().unwrap();
    let report = c.rig.contact(&sim.rig.world);
    (
        sim.rig.axial(0).tension_n,
        report.force_n.length(),
        report.wrap_rad,
    )
}

/// The generalized-α solve starts the rope over the sheave from its statics
/// (src/solver/galpha/statics.rs), not from the rig's layout: in a still sea
/// nothing moves after t = 0. The layout alone (the rope on the groove but not
/// pressed into it) gave no contact at t = 0, a line-top tension 1.0 % above
/// its t = 0 value 2 ms later, and a wave down the line that set the 20 s
/// sea state 3 run's load-tension extremes (measured on the build before).
/// Tolerances: the reported wrap (the turn between the legs) against the
/// A-frame and drum geometry's to 0.01 rad (the legs' sag and the bend's
/// transition; the span of touching segments it replaced read 1.716 against
/// 1.782 rad, a segment's 0.156 rad resolution); the contact resultant against
/// the wrap's tension formula 2·T·sin(θ/2) to 1 % (0.4 % measured; 3.2 % on the
/// segment span); nothing changes by more than 0.02 % over the first 0.2 s,
/// the time the line's axial wave takes to the load and back (0.19 s).
#[test]
fn galpha_contact_run_starts_in_static_equilibrium() {
    let s = still_without_ahc("scenes/contact/ss3-55kN-ahc-contact.toml");
    let motion = ahcsim::env::vessel::ShipMotion::calm();
    let mut sim = ahcsim::model::flexible::FlexibleSim::from_scene(&s, &motion).unwrap();
    let (t0, f0, wrap0) = top_and_contact(&sim);
    let resultant = 2.0 * t0 * (wrap0 / 2.0).sin();
    eprintln!(
        "at t = 0: line top {t0:.0} N, contact {f0:.0} N over {wrap0:.4} rad (2·T·sin(θ/2) {resultant:.0} N)"
    );
    let theta = sim.contact.as_ref().unwrap().geometric_wrap_rad;
    assert!(
        (wrap0 - theta).abs() < 0.01,
        "wrap {wrap0:.4} rad at t = 0 against the geometry's {theta:.4} rad"
    );
    assert!(
        (f0 / resultant - 1.0).abs() < 0.01,
        "contact {f0:.0} N at t = 0 against 2·T·sin(θ/2) = {resultant:.0} N"
    );
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        sim.step().unwrap();
        let (t, f, _) = top_and_contact(&sim);
        worst = worst.max((t / t0 - 1.0).abs()).max((f / f0 - 1.0).abs());
    }
    eprintln!("largest change of the line-top tension or the contact over 0.2 s: {worst:.2e}");
    assert!(worst < 2e-4, "the rope moved after t = 0: {worst:.2e}");
}

/// The drum scene starts from its statics too (the drum held at its angle, as
/// a braked wheel's spin, in src/solver/galpha/statics.rs), not from 0.2 s of
/// relaxation: ship still, AHC off, the contact resultant on the sheave is
/// the pull of the free rope on either side of it and 2·T·sin(θ/2) with the
/// reported wrap (each to 1 %; the span of touching segments the wrap was
/// before read 12 % low here); T − w·z is the same along the free
/// span and the leg as at the line's top (frictionless supports; to 0.5 %, the
/// bending's shear, as `coupled_still`); and nothing moves over the first
/// 0.2 s (as for the sheave scene).
#[test]
fn galpha_drum_contact_run_starts_in_static_equilibrium() {
    drum_starts_in_static_equilibrium(None);
}

/// The same at ρ∞ = 0 and 1: the statics' steps take their own ρ∞ (0.8),
/// whatever the scene's. Before, at the scene's ρ∞ = 0 the drum scene's
/// statics did not settle in 200 rounds, and the run started from 0.2 s of
/// relaxation instead (and 1 s later: stop 36).
#[test]
fn galpha_drum_contact_starts_from_its_statics_at_any_rho_infinity() {
    drum_starts_in_static_equilibrium(Some(0.0));
    drum_starts_in_static_equilibrium(Some(1.0));
}

fn drum_starts_in_static_equilibrium(rho_infinity: Option<f64>) {
    let mut s = still_without_ahc("scenes/contact/ss3-55kN-ahc-drum-contact.toml");
    if let Some(r) = rho_infinity {
        s.simulation.rho_infinity = r;
    }
    let motion = ahcsim::env::vessel::ShipMotion::calm();
    let mut sim = ahcsim::model::flexible::FlexibleSim::from_scene(&s, &motion).unwrap();
    let (t0, f0, wrap0) = top_and_contact(&sim);
    let (c, world) = (sim.contact.as_ref().unwrap(), &sim.rig.world);
    assert!(
        c.from_statics,
        "ρ∞ {rho_infinity:?}: the statics did not settle (the rope was relaxed instead)"
    );
    // The free rope: the span from 3 joints past where it leaves the barrel
    // to 3 joints before the sheave's tangent point (as laid out), and the
    // leg from 3 joints past the other one.
    let drum = c.rig.drum.as_ref().unwrap();
    let [ta, tb] = c.rig.tangent_joints;
    let span: Vec<usize> = (drum.span_start_joint + 3..ta.saturating_sub(3)).collect();
    let leg: Vec<usize> = (tb + 3..c.rig.joints.len()).collect();
    assert!(
        span.len() > 5 && leg.len() > 5,
        "span {span:?}, leg {leg:?}"
    );
    let pos = |h: rapier3d_f64::prelude::RigidBodyHandle| {
        let t = world.bodies[h].translation();
        nalgebra::Vector3::new(t.x, t.y, t.z)
    };
    // T − w·z is the same along the free rope, over the free sheave (no
    // friction at rest) and the frictionless barrel: against the line's top.
    let w = s.rope.mass_per_length_kg_m * s.simulation.gravity_m_s2;
    let z_b = pos(c.rig.ends[1]).z;
    let mut worst_span: f64 = 0.0;
    for &k in span.iter().chain(&leg) {
        let j = &c.rig.joints[k];
        let z = 0.5 * (pos(j.bushing.upper).z + pos(j.bushing.lower).z);
        let expected = t0 + w * (z - z_b);
        worst_span = worst_span.max((c.rig.tension_n(world, k) / expected - 1.0).abs());
    }
    // The contact resultant on the sheave against the pull of the rope's two
    // free ends next to it: T·u on each side (u along the rope, away from the
    // wheel), less the weight of the rope in between.
    let pull = |k: usize, toward_upper: bool| {
        let j = &c.rig.joints[k];
        let d = pos(j.bushing.upper) - pos(j.bushing.lower);
        let u = if toward_upper { d } else { -d }.normalize();
        u * c.rig.tension_n(world, k)
    };
    let (ka, kb) = (span[span.len() - 1], leg[0]);
    let arc = (kb - ka) as f64 * s.contact.as_ref().unwrap().segment_length_m;
    let weight = nalgebra::Vector3::new(0.0, 0.0, -w * arc);
    let balance = (pull(ka, true) + pull(kb, false) + weight).norm();
    let resultant = 2.0 * t0 * (wrap0 / 2.0).sin();
    eprintln!(
        "at t = 0: line top {t0:.0} N, contact {f0:.0} N over {wrap0:.4} rad (2·T·sin(θ/2) \
         {resultant:.0} N, the free ends' pull {balance:.0} N); T − w·z along the free rope \
         within {worst_span:.2e} of the line top's"
    );
    assert!(
        (f0 / balance - 1.0).abs() < 0.01,
        "contact {f0:.0} N at t = 0 against the free ends' pull {balance:.0} N"
    );
    let theta = c.geometric_wrap_rad;
    assert!(
        (wrap0 - theta).abs() < 0.01,
        "wrap {wrap0:.4} rad at t = 0 against the geometry's {theta:.4} rad"
    );
    // The reported wrap (the turn between the legs) gives the same to 1 %:
    // the tension differs across the wheel by the weight between (0.1 %).
    assert!(
        (f0 / resultant - 1.0).abs() < 0.01,
        "contact {f0:.0} N at t = 0 against 2·T·sin(θ/2) = {resultant:.0} N (θ {wrap0:.4} rad)"
    );
    assert!(worst_span < 5e-3, "T − w·z off by {worst_span:.2e}");
    // After t = 0 the drum, held in the statics, is driven by its motor,
    // whose speed and payout loops give no torque at rest: it pays out until
    // the payout loop's error carries the rope's moment, the droop
    // M·r/(G·K_p), and the rope then rests again. The rope follows that
    // droop (its measure over the first 0.1 s, 0.25 % in the line-top
    // tension), and from 0.1 s to 0.2 s moves no more than 5·10⁻⁴.
    let (mut worst, mut late): (f64, f64) = (0.0, 0.0);
    let mut row = [0.0; 4];
    for k in 0..100 {
        sim.step().unwrap();
        let (t, f, _) = top_and_contact(&sim);
        let change = (t / t0 - 1.0).abs().max((f / f0 - 1.0).abs());
        worst = worst.max(change);
        if k >= 50 {
            late = late.max(change);
        }
        row = sim
            .contact
            .as_ref()
            .unwrap()
            .drum_row(&sim.rig.world)
            .unwrap();
    }
    let drum = sim.contact.as_ref().unwrap().rig.drum.as_ref().unwrap();
    let [_, payout, torque, _] = row;
    let droop = torque * drum.pitch_radius_m
        / (drum.spec.speed_gain_n_m_s * ahcsim::rig::drum::POSITION_GAIN);
    eprintln!(
        "over 0.2 s: the drum paid out {payout:.3e} m (droop {droop:.3e} m at {torque:.0} N·m); \
         the line-top tension or the contact changed by at most {worst:.2e}, {late:.2e} after 0.1 s"
    );
    assert!(
        (payout / droop - 1.0).abs() < 0.02,
        "payout {payout} m, droop {droop} m"
    );
    assert!(worst < 5e-3, "the rope moved after t = 0: {worst:.2e}");
    assert!(late < 5e-4, "the rope moved after 0.1 s: {late:.2e}");
}

/// A winch stroke beyond the rope the contact model holds stops the run with a
/// model-limit error (exit code 3), not with a rope run off the wheel.
#[test]
fn payout_beyond_the_local_rope_stops_the_run() {
    payout_beyond(Solver::Direct);
}

#[test]
fn galpha_payout_beyond_the_local_rope_stops_the_run() {
    payout_beyond(Solver::GenAlpha);
}

fn payout_beyond(solver: Solver) {
    let mut s = contact_scene("scenes/contact/ss3-55kN-ahc-contact.toml", solver);
    s.contact.as_mut().unwrap().drum_side_length_m = 0.3;
    s.simulation.duration_s = 20.0;
    let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
    let (_, err) = ahcsim::model::run::run(&s, &motion);
    let err = err.expect("ran on with 0.3 m of drum-side rope");
    assert_eq!(err.exit_code(), 3);
    let msg = err.to_string();
    assert!(
        msg.contains("model limit") && msg.contains("contact.drum_side_length_m"),
        "{msg}"
    );
}

both_solvers!(
    coupled_ahc_run_does_not_escape,
    direct_coupled_ahc_run_does_not_escape,
    galpha_coupled_ahc_run_does_not_escape,
    coupled_ahc
);

/// The paper baseline with ideal AHC in sea state 3 (ship heaving, pitching and
/// rolling): the rope stays in the groove and turns the sheave with the payout.
fn coupled_ahc(solver: Solver) {
    let mut s = contact_scene("scenes/contact/ss3-55kN-ahc-contact.toml", solver);
    s.simulation.duration_s = 20.0;
    let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
    let (series, err) = ahcsim::model::run::run(&s, &motion);
    assert!(err.is_none(), "{err:?}");
    assert_eq!(series.events.get("escape_events"), Some(&0.0));
    let lat = series.column("rope_lateral_offset_m").unwrap();
    let lip = s.sheave_geometry().lip_offset_m();
    let worst = lat.iter().cloned().fold(0.0, f64::max);
    eprintln!("coupled AHC ({solver:?}): max lateral offset {worst:.5} m (lip {lip:.4} m)");
    assert!(worst < 0.5 * lip);
}

both_solvers!(
    shallow_groove_escapes_where_the_standard_groove_holds,
    direct_shallow_groove_escapes_where_the_standard_groove_holds,
    galpha_shallow_groove_escapes_where_the_standard_groove_holds,
    groove_escapes
);

/// Same sea state 4 (seas 20° off the beam, the ship rolling 7.3° at t = 11.6 s
/// after a 5 s start-up ramp), same seed, no AHC, 13 s: the worn groove (0.3·d
/// deep, lip 15.3 mm from the mid-plane) lets the rope out, the standard one (lip
/// 31.2 mm) holds it.
fn groove_escapes(solver: Solver) {
    let run = |rel: &str| {
        let mut s = contact_scene(rel, solver);
        s.simulation.duration_s = 13.0;
        let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "{rel}: {err:?}");
        let lat = series.column("rope_lateral_offset_m").unwrap();
        let worst = lat.iter().cloned().fold(0.0, f64::max);
        (series.events.clone(), worst)
    };
    let (shallow, lat_s) = run("scenes/contact/ss4-55kN-no-ahc-shallow-groove.toml");
    let (standard, lat_n) = run("scenes/contact/ss4-55kN-no-ahc-contact.toml");
    eprintln!(
        "escape ({solver:?}): shallow {shallow:?} (max lateral {lat_s:.4} m); standard {standard:?} (max lateral {lat_n:.4} m)"
    );
    assert!(shallow["escape_events"] >= 1.0);
    // The criterion fires on the first step past the lip, computed here from the
    // worn groove's dimensions: within one step's lateral travel (1 mm) of it.
    let s = crate::common::scene("scenes/contact/ss4-55kN-no-ahc-shallow-groove.toml");
    let lip = groove_by_hand(&s).lip;
    let at = shallow["first_escape_lateral_offset_m"].abs();
    assert!(
        at > lip && at < lip + 1e-3,
        "escape reported at {at} m off the mid-plane, the lip is at {lip} m"
    );
    // The standard groove holds with a margin: the rope stays below 80 % of its
    // lip (measured 19.3 and 19.5 mm, 62 %).
    let std_lip = groove_by_hand(&crate::common::scene(
        "scenes/contact/ss4-55kN-no-ahc-contact.toml",
    ))
    .lip;
    assert!(
        lat_n < 0.8 * std_lip,
        "standard groove: {lat_n} m, lip {std_lip} m"
    );
    assert!(shallow["first_escape_tension_before_n"] > 0.0);
    assert!(
        shallow["first_escape_time_s"] > 1.0,
        "an escape in the start-up ramp"
    );
    // The line stays taut: no escape comes with slack.
    assert_eq!(shallow["escape_events_near_slack"], 0.0);
    assert_eq!(standard["escape_events"], 0.0);
}

/// An escape study run in two shards and merged (`ahcsim escape-study --shard`,
/// `ahcsim merge`) gives the same escape tables, byte for byte, as the study run
/// on one machine (the merge wrote only the sweep's tables before stop 38).
#[test]
fn a_merged_escape_study_equals_the_one_machine_study() {
    let dir = tempfile::tempdir().unwrap();
    let base = crate::common::root().join("scenes/contact/ss4-55kN-no-ahc-shallow-groove.toml");
    let study = dir.path().join("study.toml");
    std::fs::write(
        &study,
        format!(
            "name = \"t\"\nbase = \"{}\"\nseeds = [4, 5]\nduration_s = 3.0\n\
             [[axis]]\nfield = \"sheave.groove_depth_ratio\"\nvalues = [0.3, 1.5]\n",
            base.display()
        ),
    )
    .unwrap();
    let sw = ahcsim::study::sweep::Sweep::load(&study).unwrap();
    let d = |n: &str| dir.path().join(n);
    let plain = ahcsim::study::escape::run(&sw, &d("plain"), None, false, false).unwrap();
    let mut shards = vec![];
    for k in 1..=2 {
        let shard = ahcsim::study::sweep::Shard { k, n: 2 };
        let out = d(&format!("shard{k}"));
        ahcsim::study::escape::run(&sw, &out, Some(shard), false, false).unwrap();
        shards.push(out);
    }
    ahcsim::study::sweep::merge(&sw, &shards, &d("merged")).unwrap();
    for f in ["escape_study.csv", "escape_study.md", "summary.csv"] {
        let (a, b) = (d("plain").join(f), d("merged").join(f));
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap_or_else(|e| panic!("{}: {e}", b.display())),
            "{f}"
        );
    }
    assert_eq!(plain.iter().map(|c| c.runs).sum::<usize>(), 4);
}

/// An escape study with a stopping rule: two groove depths over seeds, one seed
/// per batch, stop once the Wilson 95 % interval is narrower than 0.75. Checks
/// the bookkeeping against the per-run results: counts, intervals, and that every
/// condition stopped for a reason the rule allows.
#[test]
fn escape_study_stops_on_the_interval_width() {
    let dir = tempfile::tempdir().unwrap();
    let base = crate::common::root().join("scenes/contact/ss4-55kN-no-ahc-shallow-groove.toml");
    let study = dir.path().join("study.toml");
    std::fs::write(
        &study,
        format!(
            "name = \"t\"\nbase = \"{}\"\nseeds = [4, 5, 6]\nduration_s = 6.0\n\
             [[axis]]\nfield = \"sheave.groove_depth_ratio\"\nvalues = [0.3, 1.5]\n\
             [stop]\ninterval_width = 0.75\nbatch = 1\n",
            base.display()
        ),
    )
    .unwrap();
    let sw = ahcsim::study::sweep::Sweep::load(&study).unwrap();
    let out = dir.path().join("out");
    let table = ahcsim::study::escape::run(&sw, &out, None, false, false).unwrap();
    assert_eq!(table.len(), 2);
    let lines = std::fs::read_to_string(out.join("results.jsonl")).unwrap();
    let results: Vec<ahcsim::study::sweep::RunResult> = lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for c in &table {
        let mine: Vec<_> = results.iter().filter(|r| r.params == c.params).collect();
        assert_eq!(mine.len(), c.runs);
        let k = mine
            .iter()
            .filter(|r| matches!(r.metrics["escape_events"], ahcsim::observe::Metric::Count(n) if n > 0))
            .count();
        assert_eq!(k, c.escaped);
        let (lo, hi) =
            ahcsim::study::sweep::wilson_interval(k as u64, c.runs as u64, 1.959963984540054);
        assert!((c.interval.0 - lo).abs() < 1e-12 && (c.interval.1 - hi).abs() < 1e-12);
        // One run never settles it (n = 1 gives a width of 0.79); all three seeds
        // run only if the first two disagree.
        assert!(c.runs >= 2);
        if c.stopped_by == "interval" {
            assert!(hi - lo < 0.75);
        } else {
            assert_eq!(c.runs, 3);
        }
        eprintln!(
            "study: {:?}: {}/{} escaped, ({lo:.3}, {hi:.3}), {}",
            c.params, k, c.runs, c.stopped_by
        );
    }
    assert!(out.join("escape_study.md").is_file() && out.join("escape_study.csv").is_file());
}

/// The drum as a body of its own (`drum.body`) driving the rope's drum-side end
/// over the sheave, in the generalized-α solve: the sea state 3 contact scene
/// with realistic AHC at its own sample period (4 ms), 30 s at dt 2 and 1 ms.
/// The drum's angle is an unknown of the solve, its speed and payout loops
/// closed on the iterate: the load heave std at 2 ms is within 0.5 % of the
/// 1 ms one (measured 0.004747 m at both, and at 0.5 ms). And the AHC through
/// the drum holds the load: its heave std under 10 % of B's.
///
/// Catches: the drum stepped by rapier apart from the solve, pulled by the last
/// step's tension and its payout loop read at the step's start (2.0 % apart on
/// the previous build: 0.004561 / 0.004654 m), a contact model's own drum
/// command overwriting the drum body's (the payout drifted at the motor's
/// steady speed error, 10 mm/s, on a development build).
#[test]
fn galpha_drum_body_over_the_sheave_converges() {
    let figures = |dt: f64| {
        let mut s = contact_scene("scenes/contact/ss3-55kN-ahc-contact.toml", Solver::GenAlpha);
        s.simulation.duration_s = 30.0;
        s.simulation.dt_s = dt;
        s.ahc.mode = ahcsim::input::AhcMode::Realistic;
        s.ahc.sample_period_s = 0.004;
        s.drum.body = true;
        let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "dt {dt}: {err:?}");
        let std = |n: &str| {
            let x = series.column(n).unwrap();
            let m = x.iter().sum::<f64>() / x.len() as f64;
            (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
        };
        (std("load_displacement_z_m"), std("b_heave_m"))
    };
    let ((z2, b), (z1, _)) = (figures(0.002), figures(0.001));
    eprintln!(
        "drum body over the sheave: load heave std {z2:.6} / {z1:.6} m at dt 2 / 1 ms (B's {b:.4} m)"
    );
    assert!(
        (z2 / z1 - 1.0).abs() < 0.005,
        "{z2} m at 2 ms, {z1} m at 1 ms"
    );
    assert!(z1 < 0.1 * b, "load heave std {z1} m, B's {b} m");
}

/// The drum scene's start is alike whatever the scene's dt: its statics on the
/// generalized-α solve since stop 33 (before: 0.2 s of dynamic relaxation,
/// wheel braked, drum held, 100 steps of the scene's dt; the relaxation, which
/// the direct solve and statics that do not settle still take, now in steps
/// of at most 2 ms). Reference: the same scene at half the step, over its
/// first 3 s: the load tension's extremes within 0.5 % (half the 1 % issue 18
/// asks of a 2 ms run against 1 ms; measured +0.014 % on the minimum, +0.007 %
/// on the maximum; 0.19 % on the minimum with the relaxation in 2 ms steps).
/// And a scene's dt of 10 ms starts (its 0.5 s run completes); with rapier's
/// joints, which relax at the scene's dt, so does 5 ms.
///
/// Catches: a relaxation of 100 steps of the scene's dt (0.1 s at 1 ms: the
/// 1 ms run's minimum 0.67 % below the 2 ms run's), and its first step at
/// 10 ms, where Newton failed at t = 0 on the cold layout (both with no
/// statics for the drum); rapier's joints
/// relaxed at 2 ms and run at 5 ms (the start's convergence check stopped
/// the run in its first step: top tension 76.8 against 87.0 kN).
#[test]
fn galpha_drum_scene_starts_alike_at_every_step() {
    let run_with = |solver: Solver, dt: f64, duration: f64| {
        let mut s = contact_scene("scenes/contact/ss3-55kN-ahc-drum-contact.toml", solver);
        s.simulation.duration_s = duration;
        s.simulation.dt_s = dt;
        s.simulation.output_interval_s = 0.05;
        let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "dt {dt}: {err:?}");
        let st = &series.stats()["load_tension_n"];
        (st.min, st.max)
    };
    let run = |dt: f64, duration: f64| run_with(Solver::GenAlpha, dt, duration);
    let ((min2, max2), (min1, max1)) = (run(0.002, 3.0), run(0.001, 3.0));
    eprintln!(
        "drum scene, first 3 s: load tension {min2:.1}-{max2:.1} N at dt 2 ms, \
         {min1:.1}-{max1:.1} N at 1 ms ({:+.3} %, {:+.3} %)",
        (min2 / min1 - 1.0) * 100.0,
        (max2 / max1 - 1.0) * 100.0
    );
    assert!(
        (min2 / min1 - 1.0).abs() < 0.005,
        "minimum {min2} / {min1} N"
    );
    assert!(
        (max2 / max1 - 1.0).abs() < 0.005,
        "maximum {max2} / {max1} N"
    );
    run(0.01, 0.5);
    run_with(Solver::Rapier, 0.005, 0.2);
}

both_solvers!(
    drum_winds_and_unwinds_over_the_ahc_stroke,
    direct_drum_winds_and_unwinds_over_the_ahc_stroke,
    galpha_drum_winds_and_unwinds_over_the_ahc_stroke,
    drum_winds
);

/// The rope wound on the winch drum (`contact.drum`) over the compensation stroke:
/// 12 s of the sea state 4 contact scene (roll to 9.2°) with ideal AHC, in which
/// the drum pays out and hauls in about 2.4 m, close to the single layer it holds.
/// References: the drum's payout is its rotation × pitch radius, so the rope's wrap
/// on the barrel must change by −Δpayout / r; the AHC through the drum still holds
/// the load (heave range under 2 % of B's); no escape.
/// Tolerance of the wrap: one 0.1 m segment (0.2016 rad), the wrap's resolution,
/// as README and docs/contact.md state: the wrap is read as the span of the
/// centres of the segments touching the barrel plus one segment, a sawtooth one
/// segment high as segments come on and off it (measured 0.993 and 0.992 of a
/// segment; the wound rope's stretch under the changing tension adds about 0.003).
/// A drum whose payout is read 1 % short of its rotation (radius × 0.99) adds
/// about 0.05 rad over the stroke: 1.05 and 1.13 segments (direct, rapier's),
/// which the 1.25 segments this test allowed before let through.
fn drum_winds(solver: Solver) {
    let mut s = contact_scene("scenes/contact/ss4-55kN-no-ahc-contact.toml", solver);
    s.simulation.duration_s = 12.0;
    s.ahc.mode = ahcsim::input::AhcMode::Ideal;
    s.contact.as_mut().unwrap().drum = true;
    let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
    let (series, err) = ahcsim::model::run::run(&s, &motion);
    assert!(err.is_none(), "{err:?}");
    let col = |n: &str| series.column(n).unwrap();
    let (pay, wrap, cmd) = (col("drum_payout_m"), col("drum_wrap_rad"), col("payout_m"));
    // The rope's centre on the barrel (the scene fills in the default diameter).
    let r = (s.drum.barrel_diameter_m + s.rope.diameter_m) / 2.0;
    let stroke = range(&series, "drum_payout_m");
    let wrap_err = pay
        .iter()
        .zip(wrap.iter())
        .map(|(p, w)| ((w - wrap[0]) + (p - pay[0]) / r).abs())
        .fold(0.0, f64::max);
    let track = pay
        .iter()
        .zip(cmd.iter())
        .map(|(p, c)| (p - c).abs())
        .fold(0.0, f64::max);
    let (load, b) = (
        range(&series, "load_displacement_z_m"),
        range(&series, "b_heave_m"),
    );
    let segment = s.contact.as_ref().unwrap().segment_length_m / r;
    eprintln!(
        "drum ({solver:?}): stroke {stroke:.3} m, wrap error {wrap_err:.5} rad (segment {segment:.5} rad, ratio {:.4}), \
         payout tracking {track:.4} m, load heave range {load:.4} m against B's {b:.3} m",
        wrap_err / segment
    );
    assert!(stroke > 2.0, "stroke {stroke} m");
    assert!(
        wrap_err < segment,
        "wrap error {wrap_err} rad, one segment {segment} rad"
    );
    assert!(track < 0.005, "payout tracking {track}");
    assert!(load < 0.02 * b, "load {load} vs B {b}");
    assert_eq!(series.events.get("escape_events"), Some(&0.0));
}

/// Eq 14 against a hand calculation: a 10 mm steel ball on a flat steel face
/// (E = 210 GPa, ν = 0.3): E* = E / (2·(1 − ν²)) = 115.38 GPa, K_c = 4/3·√R·E*
/// = 1.5385·10¹⁰ N/m^1.5. And the defaults for the 32 mm wire sink a 0.1 m
/// segment under the 87 kN line's wrap load (T·Δθ, Δθ = 0.1 m / 0.64 m) by about
/// Table 4's 0.1 mm.
#[test]
fn hertz_stiffness_and_the_default_penetration() {
    let k = hertz_stiffness(0.010, f64::INFINITY, 2.1e11, 0.3, 2.1e11, 0.3);
    assert!((k / 1.5385e10 - 1.0).abs() < 1e-4, "K_c {k:e}");
    let s = crate::common::scene("scenes/contact/ss3-55kN-ahc-contact.toml");
    let law = ImpactLaw::standard(s.rope.diameter_m, s.rope.youngs_modulus_pa, 41.0, 0.15);
    let g = s.sheave_geometry();
    let load = s.static_top_tension_n() * 0.1 / g.pitch_radius_m;
    let x = law.depth_for(load);
    eprintln!(
        "Eq 14: K_c {:.4e} N/m^1.5; {load:.0} N sinks a segment {:.4} mm",
        law.stiffness,
        x * 1e3
    );
    assert!(x > 0.05e-3 && x < 0.2e-3, "{x} m");
}

/// The direct solve's narrow phase (the groove's profile in the meridional
/// plane) against parry's contact query on the wheel's compound shape, for balls
/// of the rope's radius at 400 pseudo-random points over the groove and flanges
/// (centres outside the wheel).
/// parry's flanks are 96-gon hulls inscribed in the true cones: the depths agree
/// to their chord sag (R·(1 − cos(π/96)) = 0.36 mm at the flange tips), the
/// normals to one facet's half-angle (1.9°) away from the profile's corners (near
/// one, the two surfaces' nearest points can lie on either side of it); over the
/// groove bottom (an exact cylinder in parry) both to rounding.
#[test]
fn direct_narrow_phase_matches_parry() {
    use rapier3d_f64::math::Pose;
    use rapier3d_f64::parry::query;
    use rapier3d_f64::parry::shape::Ball;
    let s = crate::common::scene("scenes/contact/ss3-55kN-ahc-contact.toml");
    let g = s.sheave_geometry();
    let shape = g.shape();
    let profile = GrooveProfile::new(&g);
    let a = g.rope_radius_m;
    let ball = Ball::new(a);
    let sag = g.flange_radius_m() * (1.0 - (std::f64::consts::PI / 96.0).cos());
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut n_bottom, mut n_flank, mut worst_depth, mut worst_angle) = (0, 0, 0.0f64, 0.0f64);
    // The wheel's surface radius at lateral offset y (groove bottom, flank,
    // flange top): ball centres are drawn outside the wheel, up to a + 4 mm off it.
    let (b, lip) = (g.bottom_half_width_m, g.lip_offset_m());
    let surface = |y: f64| match y.abs() {
        u if u <= b => g.root_radius_m,
        u if u <= lip => g.root_radius_m + (u - b) / (lip - b) * g.depth_m,
        _ => g.flange_radius_m(),
    };
    for _ in 0..400 {
        let y = (rnd() - 0.5) * 2.0 * (lip + g.flange_thickness_m);
        let rho = surface(y) + rnd() * (a + 0.004);
        let phi = rnd() * std::f64::consts::TAU;
        let local = Vector::new(rho * phi.cos(), y, rho * phi.sin());
        let mut ours: Option<(f64, [f64; 2])> = None;
        profile.touches(y, rho, a, a + 0.01, |t| {
            if ours.is_none_or(|o| t.depth_m > o.0) {
                ours = Some((t.depth_m, t.normal));
            }
        });
        let theirs = query::contact(
            &Pose::IDENTITY,
            &*shape,
            &Pose::from_translation(local),
            &ball,
            0.01,
        )
        .unwrap();
        let (Some((depth, nrm)), Some(c)) = (ours, theirs) else {
            continue;
        };
        if depth < -0.005 || -c.dist < -0.005 {
            continue;
        }
        let bottom = y.abs() < g.bottom_half_width_m && nrm[0].abs() < 1e-9;
        let err = (depth - (-c.dist)).abs();
        let radial = Vector::new(phi.cos(), 0.0, phi.sin());
        let n3 = radial * nrm[1] + Vector::Y * nrm[0];
        let angle = n3.dot(c.normal1).clamp(-1.0, 1.0).acos();
        // Round a corner of the profile the nearest points of the two surfaces
        // (0.36 mm apart) can lie on different sides: normals compared off them.
        let corners = [
            [b, g.root_radius_m],
            [lip, g.flange_radius_m()],
            [lip + g.flange_thickness_m, g.flange_radius_m()],
        ];
        let near_corner = corners
            .iter()
            .any(|k| ((y.abs() - k[0]).powi(2) + (rho - k[1]).powi(2)).sqrt() < a + 0.003);
        let angle = if near_corner { 0.0 } else { angle };
        if bottom {
            n_bottom += 1;
            assert!(
                err < 1e-9,
                "groove bottom at ({y}, {rho}): {depth} vs {}",
                -c.dist
            );
        } else {
            n_flank += 1;
            worst_depth = worst_depth.max(err);
            worst_angle = worst_angle.max(angle);
        }
    }
    eprintln!(
        "narrow phase: {n_bottom} points over the groove bottom exact; {n_flank} elsewhere: \
         depth within {:.3} mm (sag {:.3} mm), normal within {:.2}°",
        worst_depth * 1e3,
        sag * 1e3,
        worst_angle.to_degrees()
    );
    assert!(n_bottom > 10 && n_flank > 100);
    assert!(worst_depth <= sag * 1.01, "depth off by {worst_depth} m");
    assert!(
        worst_angle < (std::f64::consts::PI / 96.0) * 1.01,
        "normal off by {worst_angle} rad"
    );
}

/// At the top of sea state 4 (Hs 2.5 m) with the seas on the beam, no AHC, the
/// ship rolls to 14° while the line unloads to about 40 kN as it heaves up; 30 s
/// of seeds 1–4 (after a 5 s start-up ramp), with each solve.
/// Statement over seeds: the worn groove (0.3·d, lip 15.3 mm) lets the rope go
/// on at least 3 of the 4 seeds, not only near slack; the standard
/// groove (1.5·d, lip 31.2 mm) holds it on at least 3 of 4, and on every seed
/// the roll carries the rope past half its lip.
/// Reference: an escape study of this sea, 12 seeds × 60 s (docs/contact.md):
/// with the generalized-α solve the worn groove let go on 11 of 12 (Wilson 95 %
/// 0.65–0.99; the direct solve 12 of 12), the standard one on 1 of 12 (seed 7
/// in both; 0.015–0.35), whose rope rose to 18–35 mm (0.58–1.12 of its lip;
/// direct 20–37 mm). One seed's outcome is itself a knife-edge (seed 9 came to
/// 1 mm of the worn lip, 0.4 mm past it in the direct solve): the bounds of
/// 3 of 4 let any one seed flip either way, and fail only if the escape
/// probability leaves its measured interval (a worn groove that holds on 2 of 4,
/// a standard one that lets go on 2 of 4). Half the lip: the smallest rise of
/// the 12 seeds was 0.58 of it.
/// Bug caught: a roll that does not reach the rope on the wheel (no climb), a
/// groove depth that does not set the lip, an escape criterion that never fires
/// or fires on a rope that stays in the groove.
#[test]
fn direct_top_of_sea_state_4_on_the_beam_takes_the_rope_out_of_a_worn_groove_not_the_standard_one()
{
    top_of_sea_state_4(Solver::Direct);
}

#[test]
fn galpha_top_of_sea_state_4_on_the_beam_takes_the_rope_out_of_a_worn_groove_not_the_standard_one()
{
    top_of_sea_state_4(Solver::GenAlpha);
}

fn top_of_sea_state_4(solver: Solver) {
    let rel = "scenes/contact/ss4-hs2.5-beam-55kN-no-ahc-contact.toml";
    assert_eq!(
        crate::common::scene(rel).simulation.line_solver,
        LineSolver::GeneralizedAlpha
    );
    let base = contact_scene(rel, solver);
    assert_eq!(base.sheave.groove_depth_ratio, 1.5, "the standard groove");
    let seeds = [1u64, 2, 3, 4];
    let run = |depth: f64, seed: u64| {
        let mut s = base.clone();
        s.simulation.duration_s = 30.0;
        s.sheave.groove_depth_ratio = depth;
        s.sea.seed = seed;
        let motion = ahcsim::env::vessel::ShipMotion::from_scene(&s).unwrap();
        let (series, err) = ahcsim::model::run::run(&s, &motion);
        assert!(err.is_none(), "depth {depth}, seed {seed}: {err:?}");
        let lat = series.column("rope_lateral_offset_m").unwrap();
        let worst = lat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        (series.events.clone(), worst, groove_by_hand(&s).lip)
    };
    let (mut worn_out, mut standard_out) = (0, 0);
    for &seed in &seeds {
        let (e, worst, lip) = run(0.3, seed);
        eprintln!(
            "Hs 2.5 m beam ({solver:?}), worn groove, seed {seed}: {e:?}, max lateral {worst:.4} m (lip {lip:.4} m)"
        );
        if e["escape_events"] >= 1.0 {
            worn_out += 1;
            assert!(
                e["escape_events_near_slack"] < e["escape_events"],
                "seed {seed}: every escape near slack"
            );
        }
        let (e, worst, lip) = run(1.5, seed);
        eprintln!(
            "Hs 2.5 m beam ({solver:?}), standard groove, seed {seed}: {e:?}, max lateral {worst:.4} m (lip {lip:.4} m)"
        );
        if e["escape_events"] >= 1.0 {
            standard_out += 1;
        }
        assert!(
            worst > 0.5 * lip,
            "seed {seed}: the rope rose only to {worst} m in the standard groove (lip {lip} m)"
        );
    }
    eprintln!(
        "{solver:?}: worn groove let go on {worn_out} of 4 seeds, the standard one on {standard_out} of 4"
    );
    assert!(
        worn_out >= 3,
        "the worn groove let go on {worn_out} of 4 seeds"
    );
    assert!(
        standard_out <= 1,
        "the standard groove let go on {standard_out} of 4 seeds"
    );
}

/// One step with the [`End::Force`] ends pulled by `fa` (end A) and `fb` (end
/// B) and the forces `extra` on rope bodies; `IsolatedSheave::step` would clear
/// the forces before the direct solve.
fn step_pulled(rig: &mut IsolatedSheave, fa: Vector, fb: Vector, extra: &[(usize, Vector)]) {
    rig.rig.clear_forces(&mut rig.world);
    rig.rig.set_end_force(&mut rig.world, 0, fa);
    rig.rig.set_end_force(&mut rig.world, 1, fb);
    for &(k, f) in extra {
        rig.world.bodies[rig.rig.segments[k]].add_force(f, false);
    }
    rig.step_with_forces();
}

/// The test rig's sheave from the scene's own numbers, not the code's
/// [`ahcsim::contact::SheaveGeometry`]. The groove circle of radius r_g·d touches
/// the bottom and both flanks, so the flat bottom is b = r_g·d·(1 − sin h)/cos h
/// wide each side, and the flanks rise depth_ratio·d at h (half the throat angle)
/// from the radial to the lips.
struct GrooveByHand {
    /// Pitch radius (the rope's centre on the groove bottom).
    rp: f64,
    /// Flank half angle.
    h: f64,
    /// Lateral offset of the lips from the mid-plane.
    lip: f64,
    /// Flange tip radius.
    rf: f64,
    /// Rope radius.
    a: f64,
    /// Lateral offset of a rope centre on the groove bottom against a flank.
    corner_y: f64,
}

fn groove_by_hand(scene: &ahcsim::Scene) -> GrooveByHand {
    let d = scene.rope.diameter_m;
    let sh = &scene.sheave;
    let rp = if sh.diameter_m > 0.0 {
        sh.diameter_m / 2.0
    } else {
        20.0 * d
    };
    let h = (sh.throat_angle_deg / 2.0).to_radians();
    let a = d / 2.0;
    let b = sh.groove_radius_ratio * d * (1.0 - h.sin()) / h.cos();
    let depth = sh.groove_depth_ratio * d;
    GrooveByHand {
        rp,
        h,
        lip: b + depth * h.tan(),
        rf: rp - a + depth,
        a,
        // On the bottom (centre at ρ = r_0 + a), at distance a from the flank's
        // line through (b, r_0) along (sin h, cos h).
        corner_y: b - a * (1.0 - h.sin()) / h.cos(),
    }
}

/// The rig of `spec_for` without gravity, with both ends free bodies of 1 kg
/// (pulled by [`step_pulled`]) `leg` below the wheel's centre, and the rope laid
/// at `tension`.
fn pulled_spec(
    solver: Solver,
    friction: f64,
    free_wheel: bool,
    leg: f64,
    tension: f64,
) -> SheaveRopeSpec {
    let mut s = spec_for(solver, friction, free_wheel, [0.0, -leg]);
    s.gravity_m_s2 = 0.0;
    let rp = s.geometry.pitch_radius_m;
    s.end_a = ([-rp, -leg], End::Force { mass_kg: 1.0 });
    s.end_b = ([rp, -leg], End::Force { mass_kg: 1.0 });
    s.initial_tension_n = tension;
    s
}

both_solvers!(
    sheave_spun_up_by_unequal_tensions_follows_its_inertia,
    direct_sheave_spun_up_by_unequal_tensions_follows_its_inertia,
    galpha_sheave_spun_up_by_unequal_tensions_follows_its_inertia,
    spin_up
);

/// The wheel's inertia. Free wheel, no gravity, μ = 0.3, half a turn of wrap;
/// the two legs (1.5 m) are pulled down by T_A = 2050 N and T_B = 1950 N (the
/// difference ramped in over 50 ms), far inside the capstan limit (1.05 against
/// e^(μπ) = 2.57), so the rope rolls with the rim. Everything then turns as one
/// body on the axle: ΔT·r = (I + (m_rope + m_ends)·r²)·α, with r the pitch radius
/// (the rope's centre, where the segments' centres are laid) and the rope's mass
/// μ_r·(2·1.5 m + π·r): the legs translate at α·r and the wrap turns with the
/// wheel (the segments' own rotation adds 0.01 %, left out).
/// Reference: I = ½·m·(R_f² + R_hub²) from the scene's sheave (350 kg, D/d = 40,
/// flange tips at r − d/2 + 1.5·d, hub at half the groove bottom's radius), the
/// wheel docs/contact.md declares, computed here from the scene's numbers.
/// Bug caught: a wrong wheel inertia in either solve (×2 is 50 % off), or a wheel
/// whose spin does not carry the rope (the rope is 8.8 % of the total inertia).
/// Tolerance 1.5 %: α is the slope of the spin over 0.15–0.6 s, after the start's
/// ringing; measured +0.2 % (direct) and +0.8 % (rapier's joints). The ringing
/// (the legs' axial modes on the 1 kg ends) biases so short a fit: the
/// generalized-α solve, which does not damp it, gives +1.51 % over 0.15–0.6 s
/// (+1.49 % at dt 0.5 ms: not the step), +0.05 % over 0.15–1.2 s and −0.07 %
/// over 0.15–2.4 s; so it is fitted over 0.15–2.4 s, to 0.5 %. (Over 2.4 s the
/// direct solve gives −4.86 % and rapier's −2.47 %: the losses below grow with
/// the rope's speed.) The test prints every solve's three fits. Three losses
/// that are not inertia are kept out:
/// - the bending springs' energy, stored where the rope bends onto the wheel and
///   shed where it leaves as a straight chain (measured: 4–5 N of the 100 N at
///   bending_scale 1e-3; 1e-5 here, as in `wrap_balance`);
/// - Table 3's rotational damping, 10 N·m·s/rad on each joint's bend there
///   (estimated: about 49 N per m/s of rope speed; off here);
/// - backward Euler's damping of the segments turning at the tangent points in the
///   direct solve, first order in the step: 2.7 %, 1.3 % and 0.6 % of α at dt 2, 1
///   and 0.5 ms with 400 N of ΔT; so dt 1 ms and 100 N here (0.22 m/s at the end).
fn spin_up(solver: Solver) {
    // The fit's end and the tolerance asserted (see above); every solve is run
    // to 2.4 s and its fits over 0.15–0.6, –1.2 and –2.4 s printed.
    let (asserted, tol) = match solver {
        Solver::GenAlpha => (2.4, 0.005),
        _ => (0.6, 0.015),
    };
    let (exact, fits) = spin_up_fits(solver, 0.001);
    let pct = |a: f64| 100.0 * (a / exact - 1.0);
    let shown: Vec<String> = fits
        .iter()
        .map(|(end, a)| format!("0.15–{end} s {a:.5} ({:+.2} %)", pct(*a)))
        .collect();
    eprintln!(
        "spin-up ({solver:?}, dt 1 ms): α expected {exact:.5} rad/s²; fitted over {}",
        shown.join(", ")
    );
    if solver == Solver::GenAlpha {
        // The short window's bias is the ringing's, not the step's.
        let (_, fine) = spin_up_fits(solver, 0.0005);
        eprintln!(
            "spin-up ({solver:?}, dt 0.5 ms): over 0.15–0.6 s {:+.2} %, over 0.15–2.4 s {:+.2} %",
            pct(fine[0].1),
            pct(fine[2].1)
        );
    }
    let alpha = fits.iter().find(|(end, _)| *end == asserted).unwrap().1;
    assert!(
        (alpha / exact - 1.0).abs() < tol,
        "α {alpha:.5} rad/s², expected {exact:.5} rad/s² (ratio {:.4})",
        alpha / exact
    );
}

/// The spin-up of `spin_up` at step `h`: the expected α and the slopes of the
/// spin fitted from 0.15 s to 0.6, 1.2 and 2.4 s.
fn spin_up_fits(solver: Solver, h: f64) -> (f64, Vec<(f64, f64)>) {
    let (t, pull) = (2000.0, 100.0);
    let mut s = pulled_spec(solver, 0.3, true, 1.5, t);
    s.bending_scale = 1e-5;
    s.rope.rotational_damping_n_m_s_rad = 0.0;
    s.dt_s = h;
    let scene = ahcsim::Scene::load(&root().join("scenes/bare/line-1000m-still.toml")).unwrap();
    let hand = groove_by_hand(&scene);
    let r = hand.rp;
    let hub = 0.5 * (r - hand.a);
    let i_wheel = 0.5 * scene.sheave.mass_kg * (hand.rf * hand.rf + hub * hub);
    let m_rope = scene.rope.mass_per_length_kg_m * (2.0 * 1.5 + std::f64::consts::PI * r);
    let m_ends = 2.0;
    let exact = pull * r / (i_wheel + (m_rope + m_ends) * r * r);
    let mut rig = IsolatedSheave::build(&s);
    let ends = [0.6, 1.2, 2.4];
    let mut fits = vec![];
    let (mut st, mut sw, mut stt, mut stw, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let steps = (ends[2] / h).round() as usize;
    for k in 0..steps {
        let time = (k + 1) as f64 * h;
        let u = (time / 0.05).min(1.0);
        let d = pull * u * u * (3.0 - 2.0 * u);
        let fa = Vector::new(0.0, 0.0, -(t + d / 2.0));
        let fb = Vector::new(0.0, 0.0, -(t - d / 2.0));
        step_pulled(&mut rig, fa, fb, &[]);
        if time >= 0.15 {
            // About the axle (world +y): the top of the rim moving towards end A
            // (−x), the way the larger pull drags the rope, is a negative spin.
            let w = -rig.wheel_speed_rad_s();
            st += time;
            sw += w;
            stt += time * time;
            stw += time * w;
            n += 1.0;
        }
        if let Some(&end) = ends.iter().find(|&&e| k + 1 == (e / h).round() as usize) {
            fits.push((end, (n * stw - st * sw) / (n * stt - st * st)));
        }
    }
    (exact, fits)
}

both_solvers!(
    groove_wall_holds_the_lateral_load_its_angle_allows,
    direct_groove_wall_holds_the_lateral_load_its_angle_allows,
    galpha_groove_wall_holds_the_lateral_load_its_angle_allows,
    groove_wall
);

/// What the groove's wall can hold, and the escape criterion against the
/// groove's geometry. Fixed wheel, frictionless, no gravity, half a turn of wrap,
/// both legs pulled down by T = 2000 N; every segment wholly on the wrap (not
/// the two that bend only at one end onto it, which carry less radial load) is
/// pushed along the axle by k·cot h times its radial load T·L/r (L the segment
/// length), k
/// brought to 0.8 over 0.2 s, then raised by 0.2 per second to 1.3.
/// Reference (the wall's statics): a frictionless flank leaning h = 22.5° (half
/// the 45° throat) from the radial pushes along its normal, (−cos h, sin h) in
/// (lateral, radial), so on it alone a rope is in equilibrium only if its
/// lateral load is exactly cot h times its radial load. Below that (k < 1) the
/// rope rests on the groove bottom against the flank, its centre
/// b − a·(1 − sin h)/cos h = 0.64 mm off the mid-plane; above it (k > 1) nothing
/// between the groove bottom and the lip holds it (the lip's corner pushes less
/// sideways still), and it climbs out. The geometry (h, b, lip, flange radius)
/// is computed here from the scene's dimensions, not the code's.
/// Bugs caught: a wall that pushes the wrong way or at the wrong angle (the rope
/// leaves below k = 1 or rests elsewhere), a groove or lip in the wrong place, and
/// an escape criterion at the wrong lip or radius (checked every step against the
/// definition evaluated on the hand geometry: a rope centre within the flange
/// radius plus one rope diameter of the axle, farther out than the lip).
/// Tolerances: the rope rests within 0.25 mm of its seat from 0.3 s to k = 0.9
/// (measured: 0.11 mm direct, 0.18 mm with rapier's 0.1 mm contact slop); it
/// leaves at k between 0.98 (2 % for the flanks' 96-gon facets in rapier's
/// contacts) and 1.1, the climb's lag while the excess grows at the ramp's 0.2
/// per second (measured: k = 1.059 direct, 1.030 rapier's).
fn groove_wall(solver: Solver) {
    let t = 2000.0;
    let s = pulled_spec(solver, 0.0, false, 1.0, t);
    let scene = ahcsim::Scene::load(&root().join("scenes/bare/line-1000m-still.toml")).unwrap();
    let hand = groove_by_hand(&scene);
    let mut rig = IsolatedSheave::build(&s);
    let [ka, kb] = rig.rig.tangent_joints;
    let per = t * rig.rig.segment_length_m / hand.rp / hand.h.tan();
    let down = Vector::new(0.0, 0.0, -t);
    let mut seat: f64 = 0.0;
    let mut first = None;
    for k in 0..1350 {
        let time = (k + 1) as f64 * DT;
        let u = (time / 0.2).min(1.0);
        let load = 0.8 * u * u * (3.0 - 2.0 * u) + 0.2 * (time - 0.2).max(0.0);
        let push: Vec<(usize, Vector)> = (ka + 1..kb)
            .map(|j| (j, Vector::new(0.0, load * per, 0.0)))
            .collect();
        step_pulled(&mut rig, down, down, &push);
        let w = &rig.world;
        let centres: Vec<(f64, f64)> = rig
            .rig
            .segments
            .iter()
            .map(|&b| {
                let p = w.bodies[b].translation();
                (p.y, (p.x * p.x + p.z * p.z).sqrt())
            })
            .collect();
        let out_by_hand = centres
            .iter()
            .any(|&(y, rho)| rho < hand.rf + 2.0 * hand.a && y.abs() > hand.lip);
        let e = rig.escape();
        assert_eq!(
            e.is_some(),
            out_by_hand,
            "t {time:.3} s: escape criterion {e:?}, by the groove's geometry {out_by_hand}"
        );
        if time > 0.3 && load <= 0.9 {
            for &(y, _) in &centres[ka + 1..kb] {
                seat = seat.max((y - hand.corner_y).abs());
            }
        }
        if let Some(e) = e {
            first = Some((load, e));
            break;
        }
    }
    let (load, e) = first.expect("the rope held at 1.3 times what the wall holds");
    eprintln!(
        "groove wall ({solver:?}): rests within {:.3} mm of its seat ({:.3} mm) up to k = 0.9; \
         leaves at k = {load:.3} (segment {}, lateral {:.4} m, lip {:.4} m)",
        seat * 1e3,
        hand.corner_y * 1e3,
        e.segment,
        e.lateral_m,
        hand.lip
    );
    assert!(
        seat < 0.25e-3,
        "the rope moved {seat} m from its seat on the groove bottom against the flank"
    );
    assert!(
        load > 0.98 && load < 1.1,
        "the rope left at {load:.3} times the lateral load the wall holds"
    );
}
