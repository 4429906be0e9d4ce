//! The contact model: the rope over the sheave, the drum, the winch stroke.

use crate::contact::SheaveGeometry;
use crate::env::vessel::ShipMotion;
use crate::input::a_frame_points;
use crate::input::{AhcMode, Scene};

use super::Problems;

/// Fewest contact-model segments on each leg beside the wheel: two are kept
/// clear of either end, so a leg of fewer has no stroke.
pub const MIN_LEG_SEGMENTS: f64 = 5.0;
/// Largest contact segment as a fraction of the sheave's pitch radius (about
/// 29° of arc per segment): coarser segments cannot follow the groove
/// (measured: docs/preflight.md).
pub const MAX_SEGMENT_PER_RADIUS: f64 = 0.5;

/// Smallest sheave pitch diameter over rope diameter taken for a steel wire.
pub const MIN_SHEAVE_D_OVER_D: f64 = 10.0;

/// The sheave's proportions, on every scene with a ship (the recording draws
/// it; the contact model rolls the rope over it): a wheel under its groove,
/// and D/d in wire-rope practice. False where there is no wheel to go on with.
pub(super) fn sheave_proportions(s: &Scene, p: &mut Problems) -> bool {
    let g = s.sheave_geometry();
    let mut bad = |field: &str, msg: String| p.push((field.into(), msg));
    // The groove is cut into the wheel: there must be wheel under it.
    if g.root_radius_m <= g.depth_m {
        bad(
            "sheave.diameter_m",
            format!(
                "a pitch diameter of {} m is smaller than its own groove: the groove bottom \
                 (radius {:.4} m) is not above the groove depth ({:.4} m, \
                 sheave.groove_depth_ratio × rope.diameter_m); wire-rope sheaves are 18–40 rope \
                 diameters",
                s.sheave.diameter_m, g.root_radius_m, g.depth_m
            ),
        );
        return false;
    }
    if let Some(d_over_d) = small_d_over_d(s, 2.0 * g.pitch_radius_m) {
        bad(
            "sheave.diameter_m",
            format!(
                "a pitch diameter of {:.3} m is {d_over_d:.1} rope diameters: below \
                 {MIN_SHEAVE_D_OVER_D}, far outside wire-rope practice (running ropes over \
                 sheaves are specified at D/d 16–40; the default is 40)",
                2.0 * g.pitch_radius_m
            ),
        );
    }
    true
}

/// A wheel of `diameter_m` under the steel wire of `s`, in rope diameters,
/// where below [`MIN_SHEAVE_D_OVER_D`] (steel: E ≥ 50 GPa; fibre ropes run over
/// smaller wheels, D/d ≈ 8).
fn small_d_over_d(s: &Scene, diameter_m: f64) -> Option<f64> {
    let d_over_d = diameter_m / s.rope.diameter_m;
    (d_over_d < MIN_SHEAVE_D_OVER_D && s.rope.youngs_modulus_pa >= 5e10).then_some(d_over_d)
}

/// The drum's proportions, on every scene with a ship (the recording draws it,
/// the realistic winch turns it, the contact model winds the rope on it): a
/// barrel of wire-rope D/d and a width that holds a turn.
pub(super) fn drum_proportions(s: &Scene, p: &mut Problems) {
    let (d, dr) = (s.rope.diameter_m, &s.drum);
    if let Some(d_over_d) = small_d_over_d(s, dr.barrel_diameter_m) {
        p.push((
            "drum.barrel_diameter_m".into(),
            format!(
                "a barrel of {} m is {d_over_d:.1} rope diameters (rope.diameter_m = {d} m): \
                 below {MIN_SHEAVE_D_OVER_D}, far outside wire-rope practice (winch drums are \
                 specified at D/d 18–30; the default is 30)",
                dr.barrel_diameter_m
            ),
        ));
    }
    if dr.width_m < d {
        p.push((
            "drum.width_m".into(),
            format!(
                "{} m is narrower than the rope (rope.diameter_m = {d} m): the drum holds no \
                 turn between its flanges",
                dr.width_m
            ),
        ));
    }
}

/// The rope over the sheave, its legs, the drum and the free span between them
/// (after [`sheave_proportions`]).
pub(super) fn contact_geometry(s: &Scene, p: &mut Problems) {
    let c = s.contact.as_ref().expect("contact scene");
    let g = s.sheave_geometry();
    let mut bad = |field: &str, msg: String| p.push((field.into(), msg));
    let max_seg = MAX_SEGMENT_PER_RADIUS * g.pitch_radius_m;
    if c.segment_length_m > max_seg {
        bad(
            "contact.segment_length_m",
            format!(
                "{} m segments cannot follow a sheave of pitch radius {:.3} m (at most {:.3} m, \
                 {:.0}° of arc a segment)",
                c.segment_length_m,
                g.pitch_radius_m,
                max_seg,
                MAX_SEGMENT_PER_RADIUS.to_degrees()
            ),
        );
    }
    let min_leg = MIN_LEG_SEGMENTS * c.segment_length_m;
    for (field, leg) in [
        ("contact.load_side_length_m", c.load_side_length_m),
        ("contact.drum_side_length_m", c.drum_side_length_m),
    ] {
        if leg < min_leg {
            bad(
                field,
                format!(
                    "{leg} m holds fewer than {MIN_LEG_SEGMENTS} segments of \
                     contact.segment_length_m = {} m (at least {min_leg} m)",
                    c.segment_length_m
                ),
            );
        }
    }
    let line = s.rope.length_m - c.load_side_length_m;
    if line < 2.0 * s.rope.segments.fine_length_m {
        bad(
            "rope.length_m",
            format!(
                "{} m of rope is not longer than the contact model's load-side leg \
                 (contact.load_side_length_m = {} m) plus two line segments \
                 (rope.segments.fine_length_m = {} m): no line is left to hang the load",
                s.rope.length_m, c.load_side_length_m, s.rope.segments.fine_length_m
            ),
        );
    }
    // Drum and sheave in the sheave plane (x aft, z up), as the contact model lays
    // them: the wheel's centre one pitch radius forward of B, the rope arriving
    // over its top from the drum forward of it.
    let d = s.drum.position_m;
    if d[1] != 0.0 {
        bad(
            "drum.position_m",
            format!(
                "y = {} m: the contact model lays drum and sheave in one vertical plane (no \
                 fleet angle); use y = 0",
                d[1]
            ),
        );
    }
    let rb = s.drum.barrel_diameter_m / 2.0;
    let sheave = sheave_centre(s, &g);
    let dist = ((d[0] - sheave[0]).powi(2) + (d[2] - sheave[1]).powi(2)).sqrt();
    let flange = rb + crate::rig::sheave::DRUM_FLANGE_HEIGHT_M;
    let clear = flange + g.flange_radius_m() + 2.0 * s.rope.diameter_m;
    if d[0] >= sheave[0] {
        bad(
            "drum.position_m",
            format!(
                "x = {} m is not forward of the sheave's axle (x = {:.3} m): the rope comes \
                 from the drum forward of the sheave, over its top, and down to the load",
                d[0], sheave[0]
            ),
        );
        return;
    }
    if dist < clear {
        bad(
            "drum.position_m",
            format!(
                "the drum's axis is {dist:.3} m from the sheave's, so drum and sheave overlap \
                 (they need {clear:.3} m: barrel and flange radius {flange:.3} m, sheave flange \
                 radius {:.3} m and the rope between)",
                g.flange_radius_m()
            ),
        );
        return;
    }
    // The drum stands on the ship's deck: on the hull, its flanges above the
    // waterline at O.
    if d[0].abs() > s.vessel.length_m / 2.0 {
        bad(
            "drum.position_m",
            format!(
                "x = {} m puts the drum off the ship: O is amidships and the hull is \
                 vessel.length_m = {} m long (|x| at most {})",
                d[0],
                s.vessel.length_m,
                s.vessel.length_m / 2.0
            ),
        );
        return;
    }
    if d[2] - flange <= 0.0 {
        bad(
            "drum.position_m",
            format!(
                "z = {} m puts the drum's flanges (radius {flange:.3} m about its axis) at or \
                 below the waterline at O (z = 0): the drum stands on deck; raise its axis \
                 above {flange:.3} m",
                d[2]
            ),
        );
        return;
    }
    let span = free_span_m(s, &g);
    let need = if c.drum { 2.0 * min_leg } else { min_leg };
    if span < need {
        bad(
            "drum.position_m",
            format!(
                "the free span from the drum to the sheave is {span:.3} m, too short to lay \
                 the rope from one to the other (at least {need:.3} m); move the drum away \
                 from the sheave"
            ),
        );
    } else if !c.drum && c.drum_side_length_m > span - c.segment_length_m {
        // The leg is laid from the sheave along the lead to the drum (cut at the
        // barrel): its end on the barrel, the statics do not settle (measured:
        // 13.77 m runs on the bundled scene's 13.775 m span, 14 m stops at t = 0).
        bad(
            "contact.drum_side_length_m",
            format!(
                "{} m reaches the drum: the free span from the sheave to the drum is \
                 {span:.3} m (from drum.position_m and the A-frame), and the leg's end keeps \
                 a segment ({} m) off the barrel; at most {:.3} m, or model the drum \
                 (contact.drum = true)",
                c.drum_side_length_m,
                c.segment_length_m,
                span - c.segment_length_m
            ),
        );
    }
    if c.drum {
        let rd = rb + s.rope.diameter_m / 2.0;
        let layer = std::f64::consts::TAU * rd;
        let room = layer - 2.0 * MIN_LEG_SEGMENTS * c.segment_length_m;
        if room <= 0.0 {
            bad(
                "drum.barrel_diameter_m",
                format!(
                    "a {} m barrel holds {layer:.3} m of rope a turn, less than the {:.3} m the \
                     model keeps free to haul in ({MIN_LEG_SEGMENTS} segments each way): no rope \
                     can be wound; use a larger barrel",
                    s.drum.barrel_diameter_m,
                    layer - room
                ),
            );
        } else if c.drum_wound_m > room {
            bad(
                "contact.drum_wound_m",
                format!(
                    "{} m does not fit on the drum: the model winds one turn (not a layer \
                     across the barrel), {layer:.3} m on the {:.3} m barrel \
                     (drum.barrel_diameter_m), and keeps {:.3} m of it free to haul in; at \
                     most {room:.3} m",
                    c.drum_wound_m,
                    s.drum.barrel_diameter_m,
                    layer - room
                ),
            );
        }
    }
}

/// The sheave's axle in the ship's x–z plane: one pitch radius forward of B.
fn sheave_centre(s: &Scene, g: &SheaveGeometry) -> [f64; 2] {
    let b = a_frame_points(&s.a_frame).1;
    [b.x - g.pitch_radius_m, b.z]
}

/// Length of the free span from the top of the drum's barrel to where it meets
/// the sheave's pitch circle (the contact model's drum-side direction).
fn free_span_m(s: &Scene, g: &SheaveGeometry) -> f64 {
    let c = sheave_centre(s, g);
    let d = s.drum.position_m;
    let top = [d[0] - c[0], d[2] + s.drum.barrel_diameter_m / 2.0 - c[1]];
    (top[0] * top[0] + top[1] * top[1] - g.pitch_radius_m.powi(2))
        .max(0.0)
        .sqrt()
}

/// The winch stroke the compensator asks for against what the contact model
/// holds: ideal AHC pays out B's heave, which the ship motion gives before the
/// dynamics. Realistic AHC tracks it within its limits, so its stroke is taken as
/// B's heave with 10 % allowance before a scene is refused.
pub(super) fn stroke(s: &Scene, motion: &ShipMotion, p: &mut Problems) {
    let c = s.contact.as_ref().expect("contact scene");
    let allowance = match s.ahc.mode {
        // The caller's payout is not known before the run.
        AhcMode::Off | AhcMode::External => return,
        AhcMode::Ideal => 1.0,
        AhcMode::Realistic => 1.1,
    };
    let b = a_frame_points(&s.a_frame).1;
    let rest = b.z;
    let dt = s.simulation.output_interval_s.min(0.05);
    let n = (s.simulation.duration_s / dt).ceil() as usize;
    let (mut lo, mut hi) = ((0.0, 0.0), (0.0, 0.0));
    for (t, st) in motion.sampled(dt, n, s.simulation.duration_s) {
        let z = st.point(&b).p.z - rest;
        if z > hi.0 {
            hi = (z, t);
        }
        if z < lo.0 {
            lo = (z, t);
        }
    }
    // As the contact model keeps them: two segments short of either end.
    let margin = 2.0 * c.segment_length_m;
    let g = s.sheave_geometry();
    let (pay_out, pay_field) = if c.drum {
        (c.drum_wound_m - margin, "contact.drum_wound_m")
    } else {
        (
            c.drum_side_length_m.min(free_span_m(s, &g)) - margin,
            "contact.drum_side_length_m",
        )
    };
    let turn = std::f64::consts::TAU * (s.drum.barrel_diameter_m + s.rope.diameter_m) / 2.0;
    let (haul_in, haul_field) = if c.drum && turn - c.drum_wound_m < c.load_side_length_m {
        (turn - c.drum_wound_m - margin, "contact.drum_wound_m")
    } else {
        (c.load_side_length_m - margin, "contact.load_side_length_m")
    };
    // A constant sensor bias shifts the realistic compensator's payout by itself.
    if s.ahc.mode == AhcMode::Realistic {
        hi.0 = (hi.0 + s.ahc.sensor_bias_m).max(0.0);
        lo.0 = (lo.0 + s.ahc.sensor_bias_m).min(0.0);
    }
    if hi.0 > allowance * pay_out {
        p.push((
            pay_field.into(),
            format!(
                "the compensator pays out {:.3} m at t = {:.2} s (B's heave above rest), more \
                 than the contact model holds ({pay_out:.3} m); raise {pay_field}",
                hi.0, hi.1
            ),
        ));
    }
    if -lo.0 > allowance * haul_in {
        p.push((
            haul_field.into(),
            format!(
                "the compensator hauls in {:.3} m at t = {:.2} s (B's heave below rest), more \
                 than the contact model holds ({haul_in:.3} m); {}",
                -lo.0,
                lo.1,
                if haul_field == "contact.drum_wound_m" {
                    "lower contact.drum_wound_m or use a larger drum.barrel_diameter_m"
                } else {
                    "raise contact.load_side_length_m"
                }
            ),
        ));
    }
}
