//! `ahcsim plot`: every figure draws its data (checked on the decoded pixels, not
//! the file size), a categorical first axis is plotted at its categories, a
//! figure with nothing to draw is an input error (exit 2) that writes no file,
//! and a study folder among run folders is refused.

use std::path::{Path, PathBuf};

use crate::common::{ahcsim, assert_ok, root};

/// A short rigid run of the RAO example into `dir/name` (`mode` for `ahc.mode`).
fn short_run(dir: &Path, name: &str, mode: &str) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap()
            .replace("duration_s = 600.0", "duration_s = 10.0")
            .replace("mode = \"ideal\"", &format!("mode = \"{mode}\""));
    let scene = dir.join(format!("{name}.toml"));
    std::fs::write(&scene, text).unwrap();
    let out = dir.join(name);
    assert_ok(&ahcsim(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]));
    out
}

/// A sweep of `ahc.mode` (a first axis that is not a number) over 10 s runs.
fn mode_sweep(dir: &Path) -> PathBuf {
    let base = root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml");
    let spec = dir.join("modes.toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"modes\"\nbase = \"{}\"\nduration_s = 10.0\n\n[[axis]]\nfield = \
             \"ahc.mode\"\nvalues = [\"off\", \"ideal\"]\n",
            base.display()
        ),
    )
    .unwrap();
    let out = dir.join("modes");
    assert_ok(&ahcsim(&[
        "sweep".as_ref(),
        spec.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]));
    out
}

fn plot(args: &[&Path], out: &Path) -> std::process::Output {
    let mut a: Vec<&std::ffi::OsStr> = vec!["plot".as_ref()];
    a.extend(args.iter().map(|p| p.as_os_str()));
    a.extend(["--out".as_ref(), out.as_os_str()]);
    ahcsim(&a)
}

/// Pixels of colour `c` in rows `y0..y1` and columns `x0..x1` of a PNG.
fn count(png: &Path, c: [u8; 3], (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> usize {
    let img = image::open(png).unwrap().to_rgb8();
    (y0..y1.min(img.height()))
        .flat_map(|y| (x0..x1.min(img.width())).map(move |x| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0 == c)
        .count()
}

const BLUE: [u8; 3] = [0, 0, 255];
const RED: [u8; 3] = [255, 0, 0];

fn assert_input_error(out: &std::process::Output, names: &[&str], png: &Path) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    for n in names {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
    assert!(!png.exists(), "an error left {}", png.display());
    let left: Vec<_> = std::fs::read_dir(png.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// A sweep whose first axis is `ahc.mode` draws markers at both categories in
/// both panels (1000×900 figure: the header is 92 px, each panel half the rest;
/// the plot spans x −0.5…1.5, so "off" sits left of the middle, "ideal" right).
#[test]
fn plot_draws_a_categorical_sweep_axis_at_its_categories() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = mode_sweep(dir.path());
    let png = dir.path().join("modes.png");
    assert_ok(&plot(&[&sweep], &png));
    let panel = (900 - 92) / 2;
    for k in 0..2 {
        let rows = (92 + k * panel, 92 + (k + 1) * panel);
        let left = count(&png, BLUE, (90, 545), rows);
        let right = count(&png, BLUE, (545, 1000), rows);
        // A filled circle of radius 5 has about 80 pixels.
        assert!(
            left > 40 && right > 40,
            "panel {k}: {left} and {right} marker pixels"
        );
    }
}

/// A sweep with no complete run (its extremes empty) is an input error naming
/// the file and the column; no PNG is written.
#[test]
fn plot_of_a_sweep_without_values_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = mode_sweep(dir.path());
    let csv = std::fs::read_to_string(sweep.join("summary.csv")).unwrap();
    let mut lines = csv.lines();
    let head = lines.next().unwrap();
    let cols: Vec<&str> = head.split(',').collect();
    let blank: Vec<String> = lines
        .map(|l| {
            l.split(',')
                .zip(&cols)
                .map(|(v, c)| if c.starts_with("tension_") { "" } else { v })
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    std::fs::write(
        sweep.join("summary.csv"),
        format!("{head}\n{}\n", blank.join("\n")),
    )
    .unwrap();
    let png = dir.path().join("none.png");
    let out = plot(&[&sweep], &png);
    assert_input_error(
        &out,
        &["summary.csv", "tension_max_kN", "nothing to plot"],
        &png,
    );
}

/// A sweep folder given with a run folder is refused (exit 2, naming the sweep
/// folder), whichever comes first, and nothing is written.
#[test]
fn plot_refuses_a_study_folder_among_run_folders() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = mode_sweep(dir.path());
    let run = short_run(dir.path(), "on", "ideal");
    let png = dir.path().join("mixed.png");
    for args in [[&run, &sweep], [&sweep, &run]] {
        let out = plot(&[args[0], args[1]], &png);
        assert_input_error(&out, &["modes", "a sweep folder", "one at a time"], &png);
    }
}

/// Time histories: each run's curve in each of the four panels (1200×1400, a
/// header of 70 + 22 px per run above them), its legend line in the header
/// (off the data), and summary.json's `case` as the scene says: the sea, the
/// AHC mode and the requested length.
#[test]
fn time_histories_draw_every_run_with_its_case_above_the_panels() {
    let dir = tempfile::tempdir().unwrap();
    let on = short_run(dir.path(), "on", "ideal");
    let off = short_run(dir.path(), "off", "off");
    let png = dir.path().join("th.png");
    assert_ok(&plot(&[&on, &off], &png));
    let header = 70 + 2 * 22;
    assert!(count(&png, BLUE, (0, 80), (0, header)) > 20);
    assert!(count(&png, RED, (0, 80), (0, header)) > 20);
    let panel = (1400 - header) / 4;
    for k in 0..4 {
        let rows = (header + k * panel, header + (k + 1) * panel);
        let (b, r) = (
            count(&png, BLUE, (0, 1200), rows),
            count(&png, RED, (0, 1200), rows),
        );
        assert!(b > 200 && r > 200, "panel {k}: {b} blue, {r} red pixels");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(off.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["case"]["ahc_mode"], "off");
    assert_eq!(s["case"]["duration_s"], 10.0);
    let sea = s["case"]["sea"].as_str().unwrap();
    // The example's [sea]: sea state 3, P–M, heading 180°.
    let scene =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap();
    assert!(scene.contains("sea_state = 3"), "the example changed");
    assert!(sea.contains("sea state 3") && sea.contains("P–M"), "{sea}");
}

/// A run folder without one of the panels' columns is an input error naming the
/// file and the column, and writes nothing.
#[test]
fn time_histories_without_a_column_are_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let run = short_run(dir.path(), "on", "ideal");
    let csv = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    std::fs::write(
        run.join("timeseries.csv"),
        csv.replacen("rope_tension_n", "rope_tension_renamed", 1),
    )
    .unwrap();
    let png = dir.path().join("th.png");
    let out = plot(&[&run], &png);
    assert_input_error(&out, &["timeseries.csv", "rope_tension_n"], &png);
}

/// The escape plot draws each condition's interval and names the sea and run
/// length from results.jsonl (here a hand-written folder); a table without any
/// probability is an input error.
#[test]
fn escape_plot_draws_its_conditions_or_refuses_an_empty_table() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("study");
    std::fs::create_dir(&study).unwrap();
    let head = "sheave.groove_depth_ratio,runs,failed,escaped,probability,wilson95_low,\
                wilson95_high";
    std::fs::write(
        study.join("escape_study.csv"),
        format!("{head}\n0.3,8,0,3,0.3750,0.1368,0.6943\n1.5,8,0,0,0.0000,0.0000,0.3244\n"),
    )
    .unwrap();
    std::fs::write(
        study.join("results.jsonl"),
        "{\"run\":0,\"case\":{\"sea\":\"sea state 4\",\"ahc_mode\":\"off\",\"duration_s\":60.0}}\n",
    )
    .unwrap();
    let png = dir.path().join("esc.png");
    assert_ok(&plot(&[&study], &png));
    // Two error bars: blue in the left and in the right half of the plot.
    assert!(count(&png, BLUE, (80, 540), (70, 640)) > 50);
    assert!(count(&png, BLUE, (540, 1000), (70, 640)) > 50);
    std::fs::write(
        study.join("escape_study.csv"),
        format!("{head}\n0.3,0,0,0,,,\n"),
    )
    .unwrap();
    let png = dir.path().join("esc2.png");
    let out = plot(&[&study], &png);
    assert_input_error(
        &out,
        &["escape_study.csv", "probability", "nothing to plot"],
        &png,
    );
}
