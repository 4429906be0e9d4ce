//! Lift-analysis statistics of a run (docs/statistics.md): taken over the
//! analysis window only, recomputed here from the run's own timeseries.csv;
//! the lift figures from their formulas; JSON types that mean what they say.

use crate::common::{ahcsim, assert_ok, root, scene_from, up_crossings};

/// The Table 2 rigid scene over 120 s with a sea record of its own: a 6 s
/// heave whose amplitude falls smoothly from 2.5 m to 0.3 m over the first
/// 18 s (a raised cosine), then stays at 0.3 m.
fn spiked_scene(dir: &std::path::Path, extra: &str) -> std::path::PathBuf {
    let mut rec = String::from("time_s,heave_m\n");
    for i in 0..=1300 {
        let t = i as f64 * 0.1;
        let a = if t < 18.0 {
            0.3 + 1.1 * (1.0 + (std::f64::consts::PI * t / 18.0).cos())
        } else {
            0.3
        };
        rec.push_str(&format!(
            "{t:.1},{:.6}\n",
            a * (2.0 * std::f64::consts::PI * t / 6.0).sin()
        ));
    }
    std::fs::write(dir.join("spike.csv"), rec).unwrap();
    let text = std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml"))
        .unwrap()
        .replace("duration_s = 600.0", "duration_s = 120.0")
        .replace("../../assets/sea/level3.csv", "spike.csv");
    let p = dir.join("spiked.toml");
    std::fs::write(&p, format!("{text}\n{extra}")).unwrap();
    p
}

/// Runs `scene` into `out`: the CSV's header and rows.
fn run_rows(scene: &std::path::Path, out: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    assert_ok(&ahcsim(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

fn read_json(p: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// The window is honoured: with `start_s = 30` the statistics of the top
/// tension are those of the rows of timeseries.csv (one every step) with
/// 30 ≤ t ≤ 120 s,
/// recomputed here (mean, population std, min, max, sample count, Tz from
/// the up-crossings of the mean by this file's own crossing finder; 1e-9
/// relative: the same sums in the same order), and the start's spike, in the
/// whole-run maximum, is not in the window's. The Rayleigh MPM, DAFs and
/// utilisation follow from the figures by their formulas (1e-12 relative).
#[test]
fn window_statistics_are_over_the_window_only() {
    let dir = tempfile::tempdir().unwrap();
    let extra = "[analysis]\nstart_s = 30.0\nreference_duration_s = 3600.0\ndesign_factor = 2.5\n";
    let scene = spiked_scene(dir.path(), extra);
    // A row every step (dt 10 ms), so that the CSV holds every step the
    // extremes are taken over.
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace(
            "normal_drag_coefficient = 0.4  # Eq 8: C_n",
            "normal_drag_coefficient = 0.4\nminimum_breaking_load_n = 6.0e5",
        )
        .replace("output_interval_s = 0.05", "output_interval_s = 0.01");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("run");
    let (head, rows) = run_rows(&scene, &out);
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (it, ix) = (col("time_s"), col("rope_tension_n"));
    let (mut t, mut x) = (vec![], vec![]);
    for v in rows {
        if v[it] >= 30.0 - 1e-9 && v[it] <= 120.0 + 1e-9 && t.last() != Some(&v[it]) {
            t.push(v[it]);
            x.push(v[ix]);
        }
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let max = x.iter().cloned().fold(f64::MIN, f64::max);
    let min = x.iter().cloned().fold(f64::MAX, f64::min);
    let dev: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let up = up_crossings(&t, &dev);
    let tz = (up[up.len() - 1] - up[0]) / (up.len() - 1) as f64;

    let s = read_json(&out.join("summary.json"));
    let a = &s["analysis"];
    assert_eq!(a["start_s"], 30.0);
    assert_eq!(a["end_s"], 120.0);
    let q = &a["quantities"]["rope_tension_n"];
    let close = |k: &str, want: f64| {
        let got = q[k].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.abs(),
            "{k}: {got} vs {want}"
        );
    };
    close("mean", mean);
    close("std", std);
    close("max", max);
    close("min", min);
    close("tz_s", tz);
    assert_eq!(q["samples"].as_u64(), Some(x.len() as u64));
    assert_eq!(q["peaks"].as_u64(), Some(up.len() as u64 - 1));
    // The spike: the whole run's maximum is far above the window's.
    let whole_max = s["quantities"]["rope_tension_n"]["max"].as_f64().unwrap();
    assert!(
        whole_max > max * 1.2,
        "whole run {whole_max} vs window {max}"
    );

    let rayleigh = mean + std * (2.0 * (3600.0 / tz).ln()).sqrt();
    let mpm = q["mpm_rayleigh"]["mpm"].as_f64().unwrap();
    assert!((mpm / rayleigh - 1.0).abs() < 1e-9, "{mpm} vs {rayleigh}");
    let f = &a["figures"];
    let fig = |k: &str| f[k].as_f64().unwrap_or_else(|| panic!("{k}: {}", f[k]));
    let top = s["metrics"]["static_top_tension_n"].as_f64().unwrap();
    for (k, want) in [
        ("daf_mpm_rayleigh", mpm / top),
        ("daf_sample_max", max / top),
        ("utilisation_mpm_rayleigh", mpm * 2.5 / 6.0e5),
        ("utilisation_sample_max", max * 2.5 / 6.0e5),
        ("slack_margin_load", min / top),
    ] {
        assert!(
            (fig(k) / want - 1.0).abs() < 1e-12,
            "{k}: {} vs {want}",
            fig(k)
        );
    }
    // Typed JSON: a count is an integer, a flag a boolean, an undefined figure
    // null with its reason.
    assert!(s["metrics"]["slack_events"].is_u64());
    assert!(s["metrics"]["dnv_slack_criterion_breached"].is_boolean());
    assert!(f["dnv_slack_criterion_breached"].is_boolean());
    assert!(s["metrics"]["compensation_efficiency_std"].is_null());
    assert!(s["metrics_undefined"]["compensation_efficiency_std"].is_string());
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.starts_with("# table2-level3-rigid: Table 2"), "{md}");
    assert!(md.contains("## Lift analysis over 30 to 120 s"), "{md}");
}

/// The default window: the sea ramp plus the 60 s start-up allowance, at most
/// half the run; the reference duration 3 h.
#[test]
fn default_window() {
    let dir = root().join("scenes/paper");
    let text = std::fs::read_to_string(dir.join("table2-level3-rigid.toml")).unwrap();
    let w = scene_from(&text, &dir).unwrap().analysis_window();
    assert_eq!(
        (w.start_s, w.end_s, w.reference_duration_s),
        (60.0, 600.0, 10_800.0)
    );
    let ramped = text.replace("[vessel]", "ramp_s = 20.0\n\n[vessel]");
    let w = scene_from(&ramped, &dir).unwrap().analysis_window();
    assert_eq!(w.start_s, 80.0);
    let short = ramped.replace("duration_s = 600.0", "duration_s = 100.0");
    let w = scene_from(&short, &dir).unwrap().analysis_window();
    assert_eq!((w.start_s, w.end_s), (50.0, 100.0));
    assert!(w.start_from.contains("clamped"), "{}", w.start_from);
    let ended = text.replace("[ahc]", "[analysis]\nend_s = 300.0\n\n[ahc]");
    let w = scene_from(&ended, &dir).unwrap().analysis_window();
    assert_eq!((w.start_s, w.end_s), (60.0, 300.0));
}

/// The extremes are over every step, not only the rows written: the bundled
/// heaving bare line (generalized-α, dt 10 ms, the top 1 m at 3.3 s) with a
/// row every 40 ms (4 steps): the summary's top-tension
/// min and max, whole run and window, the DAF and the load's slack margin are
/// those of the same run written every step (bit for bit: the same dynamics),
/// which the 40 ms rows alone miss (their max strictly lower: the peak, at
/// 9.15 s, falls between them); the mean and the sample count are the 40 ms
/// rows'. Measured on a 200 s copy of
/// `table5-level4-55kN-3000m-ahc-off` (slack, snaps): peak top tension 358.0
/// kN from 50 ms rows against 370.1 kN over every 2 ms step (docs/statistics.md).
#[test]
fn extremes_are_over_every_step_not_only_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    let base =
        std::fs::read_to_string(root().join("scenes/bare/line-1000m-heave-direct.toml")).unwrap();
    let mut text = base.clone();
    for (a, b) in [
        ("duration_s = 120.0", "duration_s = 40.0"),
        ("dt_s = 0.02", "dt_s = 0.01"),
        (
            "line_solver = \"direct\"",
            "line_solver = \"generalized-alpha\"",
        ),
        ("amplitude_m = 0.5", "amplitude_m = 1.0"),
        ("period_s = 5.0", "period_s = 3.3"),
    ] {
        assert!(text.contains(a), "no `{a}`");
        text = text.replacen(a, b, 1);
    }
    text.push_str("\n[analysis]\nstart_s = 20.0\n");
    let run = |interval: &str, name: &str| {
        let scene = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &scene,
            text.replace(
                "output_interval_s = 0.02",
                &format!("output_interval_s = {interval}"),
            ),
        )
        .unwrap();
        let out = dir.path().join(name);
        let (head, rows) = run_rows(&scene, &out);
        let ix = head.iter().position(|h| h == "rope_tension_n").unwrap();
        let x: Vec<f64> = rows.iter().map(|v| v[ix]).collect();
        (read_json(&out.join("summary.json")), x)
    };
    let (coarse, xc) = run("0.04", "coarse");
    let (every, xf) = run("0.01", "every");
    assert_eq!(xf.len(), 4 * (xc.len() - 1) + 1, "rows");
    let max = |x: &[f64]| x.iter().cloned().fold(f64::MIN, f64::max);
    assert!(max(&xc) < max(&xf), "{} vs {}", max(&xc), max(&xf));
    let q = |s: &serde_json::Value, path: &[&str]| {
        let mut v = s;
        for k in path {
            v = &v[*k];
        }
        v.as_f64().unwrap_or_else(|| panic!("{path:?}: {v}"))
    };
    for path in [
        &["quantities", "rope_tension_n", "max"][..],
        &["quantities", "rope_tension_n", "min"],
        &["quantities", "load_tension_n", "min"],
        &["analysis", "quantities", "rope_tension_n", "max"],
        &["analysis", "quantities", "rope_tension_n", "min"],
        &["analysis", "figures", "daf_sample_max"],
        &["analysis", "figures", "slack_margin_load"],
        &["metrics", "dynamic_amplification_factor"],
    ] {
        assert_eq!(q(&coarse, path), q(&every, path), "{path:?}");
    }
    assert_eq!(
        q(&coarse, &["quantities", "rope_tension_n", "max"]),
        max(&xf)
    );
    let mean = xc.iter().sum::<f64>() / xc.len() as f64;
    let got = q(&coarse, &["quantities", "rope_tension_n", "mean"]);
    assert!((got - mean).abs() <= 1e-9 * mean, "mean {got} vs {mean}");
    assert_eq!(
        q(&coarse, &["analysis", "samples"]) * 4.0 - 3.0,
        q(&every, &["analysis", "samples"]),
        "window samples"
    );
}

/// The slack figures are over every step too: a slack line (the level 4
/// paper scene without AHC, 55 kN, 1000 m, 40 s; dt 2 ms) written every
/// 50 ms and every step has the same slack events, snap peak, lowest load
/// tension (the DNV slack criterion) and top tension extremes, bit for bit;
/// only the slack fraction (over the rows) may differ.
#[test]
fn slack_figures_are_over_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let rel = "scenes/paper/table5-level4-55kN-1000m-ahc-off.toml";
    let text = std::fs::read_to_string(root().join(rel))
        .unwrap()
        .replace("duration_s = 600.0", "duration_s = 40.0")
        .replace("../../assets", root().join("assets").to_str().unwrap());
    assert!(text.contains("duration_s = 40.0") && text.contains("output_interval_s = 0.05"));
    let summary = |interval: &str| {
        let scene = dir.path().join(format!("s{interval}.toml"));
        let t = text.replace(
            "output_interval_s = 0.05",
            &format!("output_interval_s = {interval}"),
        );
        std::fs::write(&scene, t).unwrap();
        let out = dir.path().join(format!("r{interval}"));
        run_rows(&scene, &out);
        read_json(&out.join("summary.json"))
    };
    let (coarse, every) = (summary("0.05"), summary("0.002"));
    assert!(
        coarse["metrics"]["slack_events"].as_u64().unwrap() > 0,
        "no slack"
    );
    for k in [
        "slack_events",
        "snap_peak_n",
        "dnv_slack_criterion_breached",
    ] {
        assert_eq!(coarse["metrics"][k], every["metrics"][k], "{k}");
    }
    for q in ["rope_tension_n", "load_tension_n"] {
        for k in ["min", "max"] {
            assert_eq!(
                coarse["quantities"][q][k], every["quantities"][q][k],
                "{q} {k}"
            );
        }
    }
}

/// A default analysis window of fewer than 100 output samples (an explicit
/// one is refused) is noted in the summary: the Table 2 rigid scene over 4 s
/// (its default window 2 to 4 s, 41 rows of 50 ms) has the note, over 10 s (5
/// to 10 s, 101 rows) none.
#[test]
fn a_default_window_of_few_samples_is_noted() {
    let dir = tempfile::tempdir().unwrap();
    let notes = |duration: &str| {
        let scene = spiked_scene(dir.path(), "");
        let text = std::fs::read_to_string(&scene)
            .unwrap()
            .replace("duration_s = 120.0", &format!("duration_s = {duration}"));
        std::fs::write(&scene, text).unwrap();
        let out = dir.path().join(format!("r{duration}"));
        run_rows(&scene, &out);
        let s = read_json(&out.join("summary.json"));
        s["notes"].as_array().cloned().unwrap_or_default()
    };
    let few = notes("4.0");
    assert!(
        few.len() == 1 && few[0].as_str().unwrap().contains("holds 41 output samples"),
        "{few:?}"
    );
    assert!(notes("10.0").is_empty());
}

/// A wire loaded to its breaking load in the run (the static check passes: 55 kN
/// under an MBL of 80 kN) is flagged: `mbl_exceeded` true where the peak top
/// tension (Table 2 level 3: 83.0 kN) reaches it, and a note says the wire would
/// have parted; false under a 32 mm wire's 800 kN.
#[test]
fn a_wire_past_its_breaking_load_is_flagged() {
    let dir = tempfile::tempdir().unwrap();
    let base =
        std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml")).unwrap();
    assert!(base.contains("[rope]\n"), "the scene changed");
    for (mbl, broken) in [(8.0e4, true), (8.0e5, false)] {
        let scene = dir.path().join(format!("mbl-{mbl}.toml"));
        let text =
            base.replace(
                "../../assets/sea/level3.csv",
                root().join("assets/sea/level3.csv").to_str().unwrap(),
            )
            .replace(
                "[rope]\n",
                &format!("[rope]\nminimum_breaking_load_n = {mbl:.1}\n"),
            ) + "\n[analysis]\ndesign_factor = 2.5\n";
        std::fs::write(&scene, text).unwrap();
        let out = dir.path().join(format!("run-{mbl}"));
        let run = ahcsim(&[
            "run".as_ref(),
            scene.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let s = read_json(&out.join("summary.json"));
        let peak = s["quantities"]["rope_tension_n"]["max"].as_f64().unwrap();
        assert_eq!(peak >= mbl, broken, "peak {peak} N");
        assert_eq!(s["metrics"]["mbl_exceeded"], broken);
        let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
        assert_eq!(md.contains("would have parted"), broken, "{md}");
    }
}
