//! The scene reference (docs/scene-reference.md) is generated from the scene
//! types and the validator, and the run folder holds the scene as it ran.

use std::path::Path;

use ahcsim::input::Scene;

use crate::common::{ahcsim, assert_ok, root};

fn reference() -> String {
    ahcsim::app::reference::scene_reference_from(&root().join("scenes")).expect("reference")
}

/// The committed reference is what the code generates now (rewritten with
/// AHCSIM_WRITE_REFERENCE=1).
#[test]
fn scene_reference_is_current() {
    let text = reference();
    let doc = root().join("docs/scene-reference.md");
    if std::env::var_os("AHCSIM_WRITE_REFERENCE").is_some() {
        std::fs::write(&doc, &text).expect("write the reference");
    }
    let have = std::fs::read_to_string(&doc).unwrap_or_default();
    assert!(
        have == text,
        "docs/scene-reference.md is stale: run `AHCSIM_WRITE_REFERENCE=1 cargo test --release \
         scene_reference_is_current` and commit it"
    );
}

/// Every field has a meaning (a doc comment), and every field the validator
/// checks a range on is a field of the reference (a check under a name that is
/// no field would be a message naming nothing the user can change).
#[test]
fn scene_reference_documents_every_field_and_every_checked_range() {
    let text = reference();
    let mut rows = 0;
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        rows += 1;
        let cells: Vec<&str> = line.split(" | ").collect();
        let meaning = cells.last().unwrap().trim_end_matches('|').trim();
        assert!(!meaning.is_empty(), "a field without a meaning: {line}");
    }
    assert!(rows > 100, "only {rows} fields");
    // Sections, as headings, and each field's row in its section.
    let mut fields = std::collections::BTreeSet::new();
    let mut section = String::new();
    for line in text.lines() {
        if let Some(s) = line
            .strip_prefix("## `[")
            .and_then(|s| s.strip_suffix("]`"))
        {
            section = format!("{s}.");
        } else if line.ends_with(": top level") {
            section.clear();
        } else if let Some(rest) = line.strip_prefix("| `") {
            let name = rest.split('`').next().unwrap();
            fields.insert(format!("{section}{name}"));
        }
    }
    let ranges =
        ahcsim::app::reference::checked_ranges_under(&root().join("scenes")).expect("ranges");
    let checked = ranges.len();
    for field in ranges.keys() {
        assert!(
            fields.contains(field),
            "range checked on `{field}`, no such field"
        );
    }
    assert!(checked > 50, "only {checked} range checks seen");
}

/// `scene.resolved.toml` in the run folder loads back to the same scene: the
/// same hash, and a run of it gives the same series.
#[test]
fn run_folder_holds_the_resolved_scene() {
    let dir = tempfile::tempdir().unwrap();
    let src = root().join("scenes/paper/table2-level3-rigid.toml");
    let text = std::fs::read_to_string(&src)
        .unwrap()
        .replace("duration_s = 600.0", "duration_s = 20.0");
    let scene_path = dir.path().join("s.toml");
    std::fs::write(
        &scene_path,
        text.replace("../../assets", &root().join("assets").display().to_string()),
    )
    .unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert_ok(&ahcsim(&[
        Path::new("run"),
        &scene_path,
        Path::new("--out"),
        &a,
    ]));
    let resolved = a.join("scene.resolved.toml");
    let again = Scene::load(&resolved).expect("the resolved scene loads");
    let first = Scene::load(&scene_path).unwrap();
    assert_eq!(
        ahcsim::input::scene_hash(&again).unwrap(),
        ahcsim::input::scene_hash(&first).unwrap()
    );
    assert_ok(&ahcsim(&[
        Path::new("run"),
        &resolved,
        Path::new("--out"),
        &b,
    ]));
    for f in ["timeseries.csv", "summary.json"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between the scene and its resolved copy"
        );
    }
    // Defaults are written out: a field the scene leaves out is there.
    let r = std::fs::read_to_string(&resolved).unwrap();
    assert!(
        !text.contains("rho_infinity") && r.contains("rho_infinity"),
        "{r}"
    );
}
