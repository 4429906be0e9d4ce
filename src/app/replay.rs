//! `replay` and `rao`: a recording in the rerun viewer, a ship's RAO table.

use std::path::Path;

use crate::env::rao::RaoTable;
use crate::error::{Error, InputErrors, Result};
use crate::input::Scene;
use crate::model::lower::hull_of;

/// Opens a recording in the rerun viewer (`rerun FILE`), which must be on PATH:
/// the PyPI package `rerun-sdk` at the version of the crate that wrote it.
pub fn replay(path: &Path) -> Result<()> {
    if !path.is_file() {
        return Err(InputErrors::single(path, "(file)", "no such recording").into());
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
/// table file).
pub fn rao_csv(path: &Path) -> Result<String> {
    let scene = Scene::load(path)?;
    let table = match &scene.vessel.rao_file {
        Some(p) => RaoTable::from_csv(p)?,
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
