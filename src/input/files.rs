//! Input files: a file's kind, the files a scene reads, and the scene's hash.

use std::path::PathBuf;

use sha2::{Digest, Sha256};

use crate::error::{Error, Result};

use super::Scene;

/// What kind of input file a text is, by its top-level keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A scene (`model`, `[simulation]`).
    Scene,
    /// A sweep or escape-study file (`base`, `[[axis]]`).
    Sweep,
    /// Neither, or not TOML.
    Unknown,
}

/// The kind of an input file's text.
pub fn file_kind(text: &str) -> FileKind {
    match toml::from_str::<toml::Table>(text) {
        Ok(t) if t.contains_key("base") || t.contains_key("axis") => FileKind::Sweep,
        Ok(t) if t.contains_key("model") || t.contains_key("simulation") => FileKind::Scene,
        Ok(_) => FileKind::Unknown,
        // Not TOML this parser takes: tell by the top-level keys' lines.
        Err(_) => {
            let has = |k: &str| {
                text.lines().any(|l| {
                    let l = l.trim_start();
                    l.starts_with(k) && l[k.len()..].trim_start().starts_with(['=', ']'])
                })
            };
            if has("base") || text.contains("[[axis]]") {
                FileKind::Sweep
            } else {
                FileKind::Unknown
            }
        }
    }
}

/// The files a scene reads: motion records (sea or bare-line top) and RAO tables.
pub fn files_read(scene: &Scene) -> Vec<PathBuf> {
    [
        scene.sea.record.clone(),
        scene.vessel.rao_file.clone(),
        scene.bare_line.as_ref().and_then(|b| b.record.clone()),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// SHA-256 over the canonical scene (file paths left out) and the bytes of the
/// files it reads, so the hash does not depend on the working directory.
pub fn scene_hash(scene: &Scene) -> Result<String> {
    let files = files_read(scene);
    let mut canon = scene.clone();
    canon.sea.record = None;
    canon.vessel.rao_file = None;
    if let Some(b) = &mut canon.bare_line {
        b.record = None;
    }
    canon.output.dir = None;
    let mut h = Sha256::new();
    h.update(serde_json::to_vec(&canon).map_err(|e| Error::Other(e.to_string()))?);
    for f in files {
        h.update(std::fs::read(&f).map_err(|e| Error::io(&f, e))?);
    }
    Ok(format!("{:x}", h.finalize()))
}
