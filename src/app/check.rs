//! `check`: a scene, sweep or study file checked without running it.

use std::path::Path;

use crate::error::{InputErrors, Result};
use crate::input::{FileKind, Scene, file_kind};

/// Validates a scene file and everything it refers to (records, RAO tables),
/// without running it.
pub fn check(path: &Path) -> Result<Scene> {
    // One read: the file's kind is told before it is parsed as a scene.
    let bytes = crate::text::read_input(path).map_err(|e| {
        InputErrors::single(path, "(file)", format!("cannot read the scene file: {e}"))
    })?;
    let text = crate::text::utf8_text(bytes, path, "a scene is TOML text")?;
    check_text(&text, path)
}

/// As [`check`], for scene text that `path` names in errors (the base of its
/// relative paths; the file itself need not exist).
pub fn check_text(text: &str, path: &Path) -> Result<Scene> {
    not_a_scene(text, path)?;
    let scene = Scene::from_toml_str(text, path)?;
    // Statics, geometry, capacities, and the records and RAO tables read whole.
    crate::model::preflight::check(&scene, path, text)?;
    Ok(scene)
}

/// The file `path` holding `text` read as a scene: refused where it is a CSV
/// table or a sweep or study file, saying which.
pub(crate) fn scene_text(text: &str, path: &Path) -> Result<Scene> {
    not_a_scene(text, path)?;
    Ok(Scene::from_toml_str(text, path)?)
}

/// Refuses a CSV table or a sweep or study file given where a scene is asked.
fn not_a_scene(text: &str, path: &Path) -> Result<()> {
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    if first.contains(',') && !first.contains('=') && !first.starts_with('[') {
        return Err(InputErrors::single(
            path,
            "(file)",
            "looks like a CSV table (a record or RAO table), not a scene; a scene names it \
             in sea.record, bare_line.record or vessel.rao_file",
        )
        .into());
    }
    if file_kind(text) == FileKind::Sweep {
        return Err(InputErrors::single(
            path,
            "(file)",
            "is a sweep or study file, not a scene: run it with `ahcsim sweep` or \
             `ahcsim escape-study`",
        )
        .into());
    }
    Ok(())
}

/// Checks a scene, sweep or study file as `run`, `sweep` or `escape-study`
/// would before running anything (a sweep's every run), and says what it holds.
pub fn check_file(path: &Path) -> Result<String> {
    let kind = crate::text::read_input(path)
        .map(|b| file_kind(&String::from_utf8_lossy(&b)))
        .unwrap_or(FileKind::Unknown);
    if kind == FileKind::Sweep {
        let sw = crate::study::sweep::Sweep::load(path)?;
        crate::study::sweep::check_fresh_dir(&sw, &sw.out_dir(None))?;
        let contact = match sw.runs.first() {
            Some(r) => sw.scene(r)?.contact.is_some(),
            None => false,
        };
        // As the commands read it: `sweep` runs every seed of a [stop] file
        // (and says so), `escape-study` refuses a base without [contact].
        let what = match (sw.spec.stop.is_some(), contact) {
            (true, true) => "escape study with a stopping rule",
            (true, false) => {
                "sweep; its [stop] is for `ahcsim escape-study`, which needs [contact] in the \
                 base, so `ahcsim sweep` runs every seed"
            }
            (false, true) => "sweep or escape study",
            (false, false) => "sweep; no [contact], so not an escape study",
        };
        return Ok(format!(
            "ok ({}: {what}; {} runs checked)",
            sw.spec.name,
            sw.runs.len()
        ));
    }
    let scene = check(path)?;
    crate::model::preflight::command_line_run(&scene, path)?;
    // The run folder the scene names, as `run` without `--out` checks it.
    let (dir, field) = scene.run_dir_from(None);
    crate::observe::check_out_dir(&dir, crate::observe::RUN_FILES)
        .map_err(|m| InputErrors::single(path, field, m))?;
    Ok(format!(
        "ok ({}, {} model)",
        scene.name,
        format!("{:?}", scene.model).to_lowercase()
    ))
}
