//! The seabed (`simulation.water_depth_m`): the load must hang clear of it at
//! rest, and the sea's waves must not feel it.

use std::f64::consts::PI;

use crate::input::{Model, Scene, SeaSource, a_frame_points};

use super::Problems;

/// The load's lowest point at rest (m, z up from the mean free surface): the
/// rope's end `rope.length_m` below its top (B, or a bare line's top), half
/// the box's height below that on the rigid rope (it ends at the load's
/// centre), and on the flexible rope its static stretch and the box below
/// its attachment.
fn static_load_bottom_z(s: &Scene) -> f64 {
    let top_z = match &s.bare_line {
        Some(b) => b.top_z_m,
        None => a_frame_points(&s.a_frame).1.z,
    };
    let end = top_z - s.rope.length_m;
    let half = s.load.size_m[2] / 2.0;
    match s.model {
        Model::Rigid => end - half,
        // The tension falls linearly from the top to the load: the stretch is
        // the mean of the two over EA.
        Model::Flexible => {
            let (load, top) = crate::model::summary::static_tensions(s);
            let stretch = s.rope.length_m * (load + top) / (2.0 * s.rope_props().ea());
            end - stretch - s.load.attachment_height() - half
        }
    }
}

/// The refusal of a seabed at `depth` (m) at or above the load's bottom at
/// `bottom` (m, z up) when the load is where `when` says.
fn above_the_load(s: &Scene, depth: f64, bottom: f64, when: &str) -> (String, String) {
    let hang = match s.model {
        Model::Rigid => "rigid rope to the load's centre, half its box below that",
        Model::Flexible => "rope stretched by its static tension, the load's box below its end",
    };
    (
        "simulation.water_depth_m".into(),
        format!(
            "{depth} m puts the seabed at z = {:.3} m, at or above the load's bottom {when} (z = \
             {bottom:.3} m: {} m of {hang}); ahcsim has no seabed contact: give the site's true \
             depth or a shorter rope.length_m",
            -depth, s.rope.length_m
        ),
    )
}

/// The seabed below the load at rest, and deep water for the waves.
pub(super) fn seabed(s: &Scene, p: &mut Problems) {
    let Some(depth) = s.simulation.water_depth_m else {
        return;
    };
    let bottom = static_load_bottom_z(s);
    if bottom <= -depth {
        p.push(above_the_load(s, depth, bottom, "at rest"));
    }
    // Deep water (ω² = g·k) holds to 0.4 % in frequency where kh ≥ π, a depth
    // of half the wavelength (deep water for h > λ/2, as DNV-RP-C205 §3.2 classes it).
    if s.bare_line.is_none() && s.sea.source == SeaSource::Spectrum {
        let wp = crate::model::lower::spectrum_of(s).peak_omega();
        let g = s.simulation.gravity_m_s2;
        let half = PI * g / (wp * wp);
        if depth < half {
            p.push((
                "simulation.water_depth_m".into(),
                format!(
                    "{depth} m is shallower than half the peak wave's length ({:.1} m at Tp = \
                     {:.2} s): the waves feel the seabed there (kh = {:.4} < π), and ahcsim's \
                     sea and ship motion are deep-water (ω² = g·k); it models sites at least \
                     {half:.1} m deep for this sea",
                    2.0 * half,
                    2.0 * PI / wp,
                    depth * wp * wp / g
                ),
            ));
        }
    }
}

/// The seabed below the load at t = 0: the run starts with the rope laid out
/// below the top where the motion puts it then (`start_heave_m` above its rest
/// height: B moved by the ship's motion at t = 0, or a bare line's recorded
/// top). Taken as the lower of that and the rest, whatever the AHC pays out.
pub(super) fn seabed_at_start(s: &Scene, start_heave_m: f64, p: &mut Problems) {
    let Some(depth) = s.simulation.water_depth_m else {
        return;
    };
    let rest = static_load_bottom_z(s);
    let bottom = rest + start_heave_m.min(0.0);
    if rest > -depth && bottom <= -depth {
        let when = format!(
            "at t = 0, {:.3} m below its rest with the top when the run starts",
            -start_heave_m
        );
        p.push(above_the_load(s, depth, bottom, &when));
    }
}
