//! The scene as it runs, written into its run folder.

use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::input::Scene;

/// The scene with every default filled in, as TOML: the run folder's
/// `scene.resolved.toml`. Settings the scene's model does not use are left
/// out (as `check` refuses them), file paths are absolute and `output.dir` is
/// left out, so that `ahcsim run` on it runs the same scene (the same
/// `scene_sha256`) from anywhere.
pub fn resolved_toml(scene: &Scene) -> Result<String> {
    let mut s = scene.clone();
    let abs = |p: &mut Option<PathBuf>| {
        if let Some(q) = p {
            *q = std::fs::canonicalize(&*q)
                .or_else(|_| std::path::absolute(&*q))
                .unwrap_or_else(|_| q.clone());
        }
    };
    abs(&mut s.sea.record);
    abs(&mut s.vessel.rao_file);
    if let Some(b) = &mut s.bare_line {
        abs(&mut b.record);
    }
    s.output.dir = None;
    let err = |e: &dyn std::fmt::Display| Error::Other(format!("the resolved scene: {e}"));
    let mut doc = toml::Table::try_from(&s).map_err(|e| err(&e))?;
    for field in crate::model::preflight::unused_fields(&s, &doc) {
        remove(&mut doc, &field);
    }
    let body = toml::to_string(&doc).map_err(|e| err(&e))?;
    // The analysis window's defaults follow from the other fields; written out
    // they would change how the summary names them, so they are comments.
    let w = scene.analysis_window();
    let window = [
        (
            "start_s",
            scene.analysis.start_s,
            w.start_s,
            w.start_from.clone(),
        ),
        (
            "end_s",
            scene.analysis.end_s,
            w.end_s,
            "default: the run's end".to_string(),
        ),
        (
            "reference_duration_s",
            scene.analysis.reference_duration_s,
            w.reference_duration_s,
            "default: 3 h".to_string(),
        ),
    ]
    .into_iter()
    .filter(|(_, given, ..)| given.is_none())
    .map(|(k, _, v, why)| format!("# analysis.{k} = {v}  ({why})\n"))
    .collect::<String>();
    Ok(format!(
        "# The scene `{}` as run by ahcsim {}: every default filled in (the analysis \
         window's as comments below). Its hash is summary.json's scene_sha256.\n{window}{body}",
        scene.name,
        env!("CARGO_PKG_VERSION")
    ))
}

/// Removes the dotted `field` from `doc`.
fn remove(doc: &mut toml::Table, field: &str) {
    match field.split_once('.') {
        None => {
            doc.remove(field);
        }
        Some((head, rest)) => {
            if let Some(toml::Value::Table(t)) = doc.get_mut(head) {
                remove(t, rest);
            }
        }
    }
}
