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

/// The seabed below the load at rest, and deep water for the waves.
pub(super) fn seabed(s: &Scene, p: &mut Problems) {
    let Some(depth) = s.simulation.water_depth_m else {
        return;
    };
    let bottom = static_load_bottom_z(s);
    if bottom <= -depth {
        p.push((
            "simulation.water_depth_m".into(),
            format!(
                "{depth} m puts the seabed at z = {:.2} m, above the load's bottom at rest (z = \
                 {bottom:.2} m: {} m of rope, stretched by its static tension, and the load's \
                 box below it); ahcsim has no seabed contact: give the site's true depth or a \
                 shorter rope.length_m",
                -depth, s.rope.length_m
            ),
        ));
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
                     {:.2} s): the waves feel the seabed there (kh = {:.2} < π), and ahcsim's \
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
