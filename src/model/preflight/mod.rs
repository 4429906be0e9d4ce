//! Preflight: what can be known about a validated scene before the dynamics —
//! statics, geometry, capacities, the records it reads, and settings the chosen
//! model would ignore. `ahcsim check` and every run call it, so a scene that
//! passes `check` does not fail on input at `run` (exit 2), and a run that stops
//! with exit 3 stopped for a reason only the dynamics could show. Each rule's
//! reference or measurement: docs/preflight.md.

mod contact;
mod geometry;
mod ignored;
mod motion;
mod seabed;
mod spectrum;
mod statics;

use std::path::Path;

use crate::env::sea::MotionRecord;
use crate::env::vessel::ShipMotion;
use crate::error::{InputErrors, Result};
use crate::input::source::SourceMap;
use crate::input::{Scene, SeaSource, TopMotion, locate};

use contact::{contact_geometry, drum_proportions, sheave_proportions, stroke};
use geometry::geometry;
use ignored::ignored_settings;
use motion::{ramp_shock, ship_bounds};
use seabed::{seabed, seabed_at_start};
use spectrum::spectrum;
use statics::statics;

pub use contact::{MAX_SEGMENT_PER_RADIUS, MIN_LEG_SEGMENTS};
pub use geometry::{MAX_SEGMENTS_PER_ITERATION, MAX_TOP_ACCEL_M_S2};
pub use motion::{MAX_SHIP_ACCEL_M_S2, MIN_SHOCK_M_S2, RAMP_SHOCK_FACTOR};
pub use spectrum::{MIN_BAND_ENERGY, MIN_COMPONENTS, band_shortfall, limiting_steepness};
pub use statics::{FIBRE_STRAIN_LIMIT, STEEL_STRAIN_LIMIT};

/// Problems of one scene: (dotted field, message).
type Problems = Vec<(String, String)>;

/// Runs every preflight check on a validated scene read from `path`, whose text
/// is `text` (it tells which fields the file sets). Errors in a record file name
/// that file; all others name the scene's field with its line and column.
pub fn check(scene: &Scene, path: &Path, text: &str) -> Result<ShipMotion> {
    check_varied(scene, path, text, &[])
}

/// Fields that choose what the model uses: a sweep that varies one of them
/// shares its base's settings between runs that use them and runs that do not.
pub const SELECTORS: &[&str] = &[
    "model",
    "ahc.mode",
    "sea.source",
    "vessel.motion",
    "simulation.line_solver",
    "contact.drum",
    "drum.body",
    "bare_line.top_motion",
];

/// As [`check`], for a run of a sweep whose axes vary `varied`: if one of them is
/// a [`SELECTORS`] field, settings unused by this run are not refused.
pub fn check_varied(scene: &Scene, path: &Path, text: &str, varied: &[&str]) -> Result<ShipMotion> {
    let map = SourceMap::new(text);
    let doc: toml::Table = toml::from_str(text).unwrap_or_default();
    let mut p = Problems::new();
    if !varied.iter().any(|f| SELECTORS.contains(f)) {
        ignored_settings(scene, &doc, &mut p);
    }
    statics(scene, &mut p, written(&doc, "rope.shear_modulus_pa"));
    geometry(scene, &mut p);
    seabed(scene, &mut p);
    if scene.bare_line.is_none() && scene.sea.source == SeaSource::Spectrum {
        spectrum(scene, &mut p);
    }
    // The default frame rate is met as nearly as the step allows; a rate the
    // file asks for is met or refused.
    if written(&doc, "output.record_fps")
        && scene.output.record_fps * scene.simulation.dt_s > 1.0 + 1e-9
    {
        p.push((
            "output.record_fps".into(),
            format!(
                "{} frames per simulated second is more than one a step (simulation.dt_s = \
                 {} s gives at most {:.0})",
                scene.output.record_fps,
                scene.simulation.dt_s,
                1.0 / scene.simulation.dt_s
            ),
        ));
    }
    if scene.bare_line.is_none() {
        drum_proportions(scene, &mut p);
        if sheave_proportions(scene, &mut p) && scene.contact.is_some() {
            contact_geometry(scene, &mut p);
        }
    }
    statics::direct_step(scene, &mut p);
    // Records and RAO tables: read whole, so what `run` would refuse `check`
    // refuses; their problems given with the fields' at once.
    let motion = ShipMotion::from_scene(scene);
    let top_record = scene
        .bare_line
        .as_ref()
        .filter(|b| b.top_motion == TopMotion::Record)
        .map(|b| {
            let file = b.record.as_deref().expect("validated");
            MotionRecord::from_csv(file).map(|r| (file, r))
        });
    if !p.is_empty() {
        let mut errors = locate(&map, path, p);
        if let Err(e) = motion {
            errors.0.extend(e.0);
        }
        if let Some(Err(e)) = top_record {
            errors.0.extend(e.0);
        }
        return Err(errors.into());
    }
    let motion = motion?;
    // The top's height at t = 0 above its rest.
    let mut start_heave_m = match &scene.bare_line {
        None => {
            let b = crate::input::a_frame_points(&scene.a_frame).1;
            motion.state(0.0).point(&b).p.z - b.z
        }
        Some(_) => 0.0,
    };
    if let Some(top_record) = top_record {
        let (file, rec) = top_record?;
        start_heave_m = rec.heave.eval(0.0)[0];
        if rec.pitch.is_some() || rec.roll.is_some() {
            return Err(InputErrors::single(
                file,
                "(header)",
                "has pitch or roll columns, which a bare line does not use (its top follows \
                 heave_m only); remove them or drive a ship with [sea] source = \"record\"",
            )
            .into());
        }
        if rec.duration_s + 1e-9 < scene.simulation.duration_s {
            return Err(InputErrors::single(
                file,
                "time_s",
                format!(
                    "the record lasts {} s but simulation.duration_s is {} s (the top would be \
                     held still for the rest)",
                    rec.duration_s, scene.simulation.duration_s
                ),
            )
            .into());
        }
    }
    seabed_at_start(scene, start_heave_m, &mut p);
    ramp_shock(scene, &motion, &mut p);
    if scene.bare_line.is_none() {
        ship_bounds(scene, &motion, &mut p);
    }
    if scene.bare_line.is_none() && scene.contact.is_some() {
        stroke(scene, &motion, &mut p);
    }
    if !p.is_empty() {
        return Err(locate(&map, path, p).into());
    }
    Ok(motion)
}

/// Whether the file sets the dotted `field` (a key or a table).
/// The fields of `doc`, a scene written out in full, that [`check`] would refuse
/// as settings the scene's model does not use.
pub fn unused_fields(scene: &Scene, doc: &toml::Table) -> Vec<String> {
    let mut p = Problems::new();
    ignored_settings(scene, doc, &mut p);
    p.into_iter().map(|(f, _)| f).collect()
}

fn written(doc: &toml::Table, field: &str) -> bool {
    let mut t = doc;
    let parts: Vec<&str> = field.split('.').collect();
    for (i, k) in parts.iter().enumerate() {
        match t.get(*k) {
            None => return false,
            Some(_) if i + 1 == parts.len() => return true,
            Some(toml::Value::Table(sub)) => t = sub,
            Some(_) => return false,
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A field is written when its key or its table is in the file, not when a
    /// default fills it.
    #[test]
    fn written_tells_set_fields_from_defaults() {
        let doc: toml::Table =
            toml::from_str("[sea]\nsource = \"record\"\n[rope.segments]\nfine_length_m = 1.0\n")
                .unwrap();
        assert!(written(&doc, "sea"));
        assert!(written(&doc, "sea.source"));
        assert!(!written(&doc, "sea.hs_m"));
        assert!(written(&doc, "rope.segments"));
        assert!(written(&doc, "rope.segments.fine_length_m"));
        assert!(!written(&doc, "rope.damping"));
        assert!(!written(&doc, "sea.source.x"));
    }
}

/// Refuses, for a run from the command line (`run`, `check`, a sweep), a scene
/// whose AHC command comes from its caller (`ahc.mode = "external"`): nothing
/// there would set it. The Python package's `Simulation` sets it.
pub fn command_line_run(scene: &Scene, path: &Path) -> Result<()> {
    if scene.ahc.mode == crate::control::AhcMode::External {
        return Err(InputErrors::single(
            path,
            "ahc.mode",
            "\"external\" takes its payout from a caller stepping the run (the Python \
             package's ahcsim.Simulation.set_ahc_command); a command-line run has none: use \
             \"off\", \"ideal\" or \"realistic\"",
        )
        .into());
    }
    Ok(())
}
