//! `replay` and `rao`: a recording in the rerun viewer, a ship's RAO table.

use std::path::Path;

use crate::env::rao::RaoTable;
use crate::error::{Error, InputErrors, Result};
use crate::input::Scene;
use crate::model::lower::hull_of;

/// Opens a recording in the rerun viewer (`rerun FILE`), which must be on PATH:
/// the PyPI package `rerun-sdk` at the version of the crate that wrote it.
pub fn replay(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(InputErrors::single(
            path,
            "(file)",
            "is a folder; give the recording's file (a run folder's run.rrd, or the --record path)",
        )
        .into());
    }
    if !path.is_file() {
        return Err(InputErrors::single(path, "(file)", "no such recording").into());
    }
    if !super::run::is_recording(path) {
        return Err(InputErrors::single(
            path,
            "(file)",
            "is not a rerun recording (.rrd, as `ahcsim run --record` writes)",
        )
        .into());
    }
    match std::process::Command::new("rerun").arg(path).status() {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(Error::Other(format!("the rerun viewer exited with {s}"))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(Error::Other(format!(
            "the rerun viewer is not installed (no `rerun` on PATH). Install the version that \
             matches this build with: python3 -m pip install rerun-sdk=={}",
            RERUN_VERSION
        ))),
        Err(e) => Err(Error::Other(format!("cannot start the rerun viewer: {e}"))),
    }
}

/// The rerun SDK version this build writes (pinned in Cargo.toml).
pub const RERUN_VERSION: &str = "0.36.3";

/// The RAO table a scene's ship uses, as CSV (closed form unless the scene names a
/// table file). A scene whose run uses no RAO (a bare line, a motion record, a
/// calm sea, `vessel.motion = "follow-wave"`) is refused: there is no table to show.
pub fn rao_csv(path: &Path) -> Result<String> {
    let bytes = crate::text::read_input(path).map_err(|e| {
        InputErrors::single(path, "(file)", format!("cannot read the scene file: {e}"))
    })?;
    let text = crate::text::utf8_text(bytes, path, "a scene is TOML text")?;
    let scene = super::check::scene_text(&text, path)?;
    if let Some((field, why)) = rao_unused(&scene) {
        return Err(InputErrors::single(
            path,
            field,
            format!("{why}, so the run uses no RAO and there is no table to print"),
        )
        .into());
    }
    let table = match &scene.vessel.rao_file {
        Some(p) => crate::model::lower::rao_file_table(&scene, p)?,
        None => RaoTable::closed_form(
            &hull_of(&scene),
            scene.sea.heading_deg,
            scene.sea.omega_min_rad_s,
            scene.sea.omega_max_rad_s,
            60,
        ),
    };
    Ok(table.to_csv())
}

/// Why a scene's run uses no RAO, with the field that says so; `None` if it uses one.
fn rao_unused(scene: &Scene) -> Option<(&'static str, &'static str)> {
    use crate::input::{MotionModel, SeaSource};
    if scene.bare_line.is_some() {
        return Some(("bare_line", "a bare line has no ship"));
    }
    match scene.sea.source {
        SeaSource::Record => Some((
            "sea.source",
            "sea.source = \"record\" moves the ship by the record itself",
        )),
        SeaSource::Calm => Some(("sea.source", "sea.source = \"calm\" has no waves")),
        SeaSource::Spectrum if scene.vessel.motion == MotionModel::FollowWave => Some((
            "vessel.motion",
            "vessel.motion = \"follow-wave\" heaves the ship with the wave, with no pitch or roll",
        )),
        SeaSource::Spectrum => None,
    }
}
