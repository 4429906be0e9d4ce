//! Ship and top motion: start-up ramp shocks and the ship's bounds.

use crate::env::vessel::ShipMotion;
use crate::input::a_frame_points;
use crate::input::{Scene, SeaSource, TopMotion};

use super::Problems;

/// How much harder than the motion's own peak a start-up ramp may accelerate the
/// driven point before it counts as a shock.
pub const RAMP_SHOCK_FACTOR: f64 = 2.0;
/// Floor on the motion's peak acceleration in that comparison (m/s²): a ramp
/// that accelerates the driven point by no more than twice 0.1 g is no shock to
/// a LARS whatever the motion.
pub const MIN_SHOCK_M_S2: f64 = 0.981;

/// A start-up ramp (smoothstep 3u² − 2u³ on the motion, u = t/T) adds x·6/T² of
/// acceleration to a motion that is at x when the run starts: a short ramp is a
/// shock, not a gentle start. Refused where the ramp accelerates the driven point
/// harder than the motion itself ever does ([`RAMP_SHOCK_FACTOR`] times its peak).
pub(super) fn ramp_shock(s: &Scene, motion: &ShipMotion, p: &mut Problems) {
    let (field, ramp) = match &s.bare_line {
        Some(b) if b.top_motion != TopMotion::Sinusoid => return,
        Some(b) => ("bare_line.ramp_s", b.ramp_s),
        None => ("sea.ramp_s", s.sea.ramp_s),
    };
    if ramp <= 0.0 {
        return;
    }
    let duration = s.simulation.duration_s;
    let b = a_frame_points(&s.a_frame).1;
    let full = motion.clone().with_ramp(0.0);
    // The vertical acceleration of the driven point (B, or the bare line's top)
    // at t = 0, h, … k·h, with or without the ramp.
    let accel = |ramped: bool, h: f64, k: usize| -> Box<dyn Iterator<Item = (f64, f64)> + '_> {
        match &s.bare_line {
            Some(l) => Box::new((0..=k).map(move |i| {
                let t = i as f64 * h;
                let r = ramped.then_some(ramp);
                (t, sinusoid_accel(l.amplitude_m, l.period_s, r, t))
            })),
            None => {
                let m = if ramped { motion } else { &full };
                Box::new(
                    m.sampled(h, k, f64::INFINITY)
                        .map(|(t, st)| (t, st.point(&b).a.z)),
                )
            }
        }
    };
    // The motion's own peak over the run, or over 10 minutes of a sea for a shorter
    // run (a short run need not show the sea's character); the ramp's at each step.
    let window = match (&s.bare_line, s.sea.source) {
        (None, SeaSource::Spectrum) => duration.max(600.0),
        _ => duration,
    };
    let n = ((window / 0.05).ceil() as usize).min(200_000);
    let peak = accel(false, window / n as f64, n).fold(0.0f64, |m, (_, a)| m.max(a.abs()));
    let m = ((ramp.min(duration) / s.simulation.dt_s).ceil() as usize).clamp(10, 20_000);
    let worst = accel(true, ramp.min(duration) / m as f64, m).fold((0.0f64, 0.0), |w, (t, a)| {
        if a.abs() > w.0 { (a.abs(), t) } else { w }
    });
    let limit = RAMP_SHOCK_FACTOR * peak.max(MIN_SHOCK_M_S2);
    if worst.0 > limit {
        p.push((
            field.into(),
            format!(
                "a ramp of {ramp} s accelerates the driven point at {:.2} m/s² (t = {:.3} s), \
                 more than {RAMP_SHOCK_FACTOR} times what the motion itself reaches ({:.2} m/s² \
                 over {window:.0} s; 0.1 g at least): a shock the rope meets as an impact; use 0 \
                 (start at full motion) or a ramp of a wave period or more",
                worst.0, worst.1, peak
            ),
        ));
    }
}

/// The vertical acceleration at `t` of a top heaving `amplitude` m at
/// `period` s, grown over `ramp` s by the smoothstep 3u² − 2u³ (none: at full
/// amplitude from t = 0).
fn sinusoid_accel(amplitude: f64, period: f64, ramp: Option<f64>, t: f64) -> f64 {
    let w = std::f64::consts::TAU / period;
    let x = w * t;
    match ramp {
        Some(r) if t < r => {
            let u = t / r;
            let g = 3.0 * u * u - 2.0 * u * u * u;
            let gd = (6.0 * u - 6.0 * u * u) / r;
            let gdd = (6.0 - 12.0 * u) / (r * r);
            amplitude * (gdd * x.sin() + 2.0 * gd * w * x.cos() - g * w * w * x.sin())
        }
        _ => -amplitude * w * w * x.sin(),
    }
}

/// The most the ship may accelerate the A-frame tip B (2 g): no ship moves
/// harder.
pub const MAX_SHIP_ACCEL_M_S2: f64 = 2.0 * 9.81;

/// Most a ship may pitch or roll (45°), heave (±30 m, as records) or accelerate
/// B (2 g) in a run: beyond them the motion is a unit slip (an RAO in rad typed
/// as deg, a record in cm) or a sea no LARS works in.
pub(super) fn ship_bounds(s: &Scene, motion: &ShipMotion, p: &mut Problems) {
    let b = a_frame_points(&s.a_frame).1;
    let dt = s.simulation.output_interval_s.min(0.05);
    let n = ((s.simulation.duration_s / dt).ceil() as usize).min(2_000_000);
    let (mut angle, mut heave, mut accel) = ((0.0f64, 0.0, ""), (0.0f64, 0.0), (0.0f64, 0.0));
    for (t, st) in motion.sampled(dt, n, s.simulation.duration_s) {
        for (x, name) in [
            (st.pitch[0], "pitch"),
            (st.roll[0], "roll"),
            (st.yaw[0], "yaw"),
        ] {
            if x.abs() > angle.0 {
                angle = (x.abs(), t, name);
            }
        }
        if st.heave[0].abs() > heave.0 {
            heave = (st.heave[0].abs(), t);
        }
        let a = st.point(&b).a.z.abs();
        if a > accel.0 {
            accel = (a, t);
        }
    }
    let source = match (s.sea.source, &s.vessel.rao_file) {
        (SeaSource::Record, _) => "sea.record",
        (_, Some(_)) => "vessel.rao_file",
        _ => "sea.hs_m",
    };
    if angle.0 > crate::env::sea::MAX_RECORD_ANGLE_RAD {
        p.push((
            if s.sea.source == SeaSource::Spectrum && s.vessel.rao_file.is_none() {
                "vessel.roll_damping_ratio"
            } else {
                source
            }
            .into(),
            format!(
                "the ship would {} {:.0}° (t = {:.1} s): beyond 45° no LARS works (an RAO in rad \
                 typed as deg, or a roll resonance with little damping)",
                angle.2,
                angle.0.to_degrees(),
                angle.1
            ),
        ));
    }
    if heave.0 > 30.0 {
        p.push((
            source.into(),
            format!(
                "the ship would heave {:.1} m (t = {:.1} s): beyond ±30 m (heave in cm?)",
                heave.0, heave.1
            ),
        ));
    }
    if accel.0 > MAX_SHIP_ACCEL_M_S2 {
        p.push((
            source.into(),
            format!(
                "the A-frame tip B would accelerate at {:.1} m/s² ({:.1} g, t = {:.1} s): beyond \
                 2 g no ship moves (a record in cm, or RAOs far too large?)",
                accel.0,
                accel.0 / 9.81,
                accel.1
            ),
        ));
    }
}
