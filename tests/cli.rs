//! The command line as a user meets it: check, run, outputs, determinism.

use std::process::Command;

use crate::common::{ahcsim, assert_ok, bin, root};

/// Runs `ahcsim run SCENE --out OUT` from `cwd`.
fn run_in(
    cwd: &std::path::Path,
    scene: &std::path::Path,
    out: &std::path::Path,
) -> std::process::Output {
    Command::new(bin())
        .current_dir(cwd)
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn every_bundled_scene_checks() {
    let mut scenes = vec![];
    for dir in [
        "scenes/paper",
        "scenes/examples",
        "scenes/bare",
        "scenes/contact",
    ] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                scenes.push(p);
            }
        }
    }
    assert!(scenes.len() >= 22, "{} scenes", scenes.len());
    let out = Command::new(bin())
        .arg("check")
        .args(&scenes)
        .output()
        .unwrap();
    assert_ok(&out);
}

#[test]
fn run_writes_csv_json_and_markdown_deterministically() {
    let dir = tempfile::tempdir().unwrap();
    let scene = root().join("scenes/paper/table2-level3-rigid.toml");
    let mut summaries = vec![];
    for k in 0..2 {
        let out_dir = dir.path().join(format!("run{k}"));
        let out = run_in(&root(), &scene, &out_dir);
        assert_ok(&out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("| Rope |"), "{stdout}");
        let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.starts_with("time_s,wave_elevation_m,"), "{header}");
        assert!(header.contains("rope_tension_n"));
        assert_eq!(csv.lines().count(), 1 + 12001);
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(json["status"], "complete");
        assert_eq!(json["scene_sha256"].as_str().unwrap().len(), 64);
        let t = &json["quantities"]["rope_tension_n"];
        assert!(t["max"].as_f64().unwrap() > t["min"].as_f64().unwrap());
        assert!(out_dir.join("summary.md").exists());
        summaries.push(std::fs::read(out_dir.join("summary.json")).unwrap());
    }
    assert_eq!(summaries[0], summaries[1], "two runs of one scene differ");
}

#[test]
fn the_scene_hash_does_not_depend_on_the_working_directory() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    for (cwd, out) in [(root(), &a), (root().join("scenes"), &b)] {
        let scene = root().join("scenes/paper/table2-level4-rigid.toml");
        assert!(run_in(&cwd, &scene, out).status.success());
    }
    assert_eq!(
        std::fs::read(a.join("summary.json")).unwrap(),
        std::fs::read(b.join("summary.json")).unwrap()
    );
}

#[test]
fn a_flexible_scene_runs_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(
        &root(),
        &root().join("scenes/bare/line-1000m-still.toml"),
        &dir.path().join("x"),
    );
    assert_ok(&out);
    let json = std::fs::read_to_string(dir.path().join("x/summary.json")).unwrap();
    assert!(json.contains("\"model\": \"flexible\""));
}

/// Recording is an observer: the same scene gives byte-identical outputs with and
/// without `--record`, for both models; and a recording stays small (a 10-minute
/// run under 100 MB, extrapolated from 20 s at the default 25 frames/s).
#[test]
fn recording_changes_no_result_and_stays_small() {
    let dir = tempfile::tempdir().unwrap();
    for rel in [
        "scenes/paper/table2-level3-rigid.toml",
        "scenes/bare/line-1000m-still.toml",
    ] {
        let scene = root().join(rel);
        let plain = dir.path().join("plain");
        let recorded = dir.path().join("recorded");
        let rrd = dir.path().join("run.rrd");
        assert!(run_in(&root(), &scene, &plain).status.success());
        let out = Command::new(bin())
            .arg("run")
            .arg(&scene)
            .arg("--out")
            .arg(&recorded)
            .arg("--record")
            .arg(&rrd)
            .output()
            .unwrap();
        assert_ok(&out);
        for f in ["timeseries.csv", "summary.json"] {
            assert_eq!(
                std::fs::read(plain.join(f)).unwrap(),
                std::fs::read(recorded.join(f)).unwrap(),
                "{rel}: {f} differs with --record"
            );
        }
        let size = std::fs::metadata(&rrd).unwrap().len();
        assert!(size > 10_000, "{rel}: recording of {size} bytes");
        assert!(!dir.path().join("run.rrd.partial").exists());
        if rel.contains("bare") {
            // 20 s simulated.
            assert!(size * 30 < 100_000_000, "{size} bytes per 20 s");
        }
        std::fs::remove_dir_all(&plain).unwrap();
        std::fs::remove_dir_all(&recorded).unwrap();
    }
}

/// `--record` replaces an earlier recording (the test above writes run.rrd
/// twice) but no other file: a file of the user's at that path is refused
/// with exit 2, left as it was, and no run folder is made.
#[test]
fn record_keeps_a_file_that_is_not_a_recording() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("notes.rrd");
    std::fs::write(&rrd, "precious").unwrap();
    let out = Command::new(bin())
        .arg("run")
        .arg(root().join("scenes/paper/table2-level3-rigid.toml"))
        .arg("--out")
        .arg(dir.path().join("run"))
        .arg("--record")
        .arg(&rrd)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--record") && err.contains("not a rerun recording"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&rrd).unwrap(), "precious");
    assert!(!dir.path().join("run").exists());
}

/// `replay` names a missing recording as an input error, and without a viewer on
/// PATH says how to install the matching one.
#[test]
fn replay_explains_what_is_missing() {
    let out = Command::new(bin())
        .args(["replay", "no/such.rrd"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let dir = tempfile::tempdir().unwrap();
    // A file that is not a recording is named as such (exit 2).
    let notes = dir.path().join("notes.rrd");
    std::fs::write(&notes, b"a note, not a recording").unwrap();
    let out = Command::new(bin())
        .arg("replay")
        .arg(&notes)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is not a rerun recording"));
    // A recording's magic, and no viewer on PATH: how to install it.
    let rrd = dir.path().join("x.rrd");
    std::fs::write(&rrd, b"RRF2, the rest not checked before the viewer starts").unwrap();
    let out = Command::new(bin())
        .arg("replay")
        .arg(&rrd)
        .env("PATH", dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("pip install rerun-sdk==0.36.3"), "{err}");
}

/// `output.record = true` puts run.rrd inside the run folder.
#[test]
fn scene_option_records_into_the_run_folder() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenes/bare/line-1000m-still.toml"))
        .unwrap()
        .replace("duration_s = 20.0", "duration_s = 2.0")
        + "\n[output]\nrecord = true\nrecord_fps = 10.0\n";
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, text).unwrap();
    let out_dir = dir.path().join("run");
    assert!(run_in(dir.path(), &scene, &out_dir).status.success());
    assert!(out_dir.join("run.rrd").metadata().unwrap().len() > 1000);
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// `ahcsim plot` on two run folders writes a PNG of the stated size whose pixels
/// are not all one colour (the PNG's own header and a byte count bound).
#[test]
fn plot_writes_a_png_of_two_runs() {
    let dir = tempfile::tempdir().unwrap();
    let base =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap()
            .replace("duration_s = 600.0", "duration_s = 20.0");
    let mut outs = vec![];
    for (name, mode) in [("on", "ideal"), ("off", "off")] {
        let scene = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &scene,
            base.replace("mode = \"ideal\"", &format!("mode = \"{mode}\"")),
        )
        .unwrap();
        let out = dir.path().join(name);
        assert_ok(&run_in(dir.path(), &scene, &out));
        outs.push(out);
    }
    let png = dir.path().join("th.png");
    assert_ok(&ahcsim(&[
        "plot".as_ref(),
        outs[0].as_os_str(),
        outs[1].as_os_str(),
        "--out".as_ref(),
        png.as_os_str(),
    ]));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), (1200, 1400));
    // A blank 1200×1400 canvas compresses to a few kB; four panels of curves do not.
    assert!(bytes.len() > 50_000, "{} bytes", bytes.len());
}
