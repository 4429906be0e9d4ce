//! Sweeps: sharding, resume and thread counts give the same results.

use std::process::Command;

use crate::common::{ahcsim, assert_ok, bin, root};

fn sweep_cmd(args: &[&str]) -> std::process::Output {
    Command::new(bin())
        .arg("sweep")
        .args(args)
        .output()
        .unwrap()
}

fn file(dir: &std::path::Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

#[test]
fn sharded_resumed_and_threaded_sweeps_equal_the_plain_one() {
    let spec = root().join("scenes/sweeps/rigid-ahc-load-seeds.toml");
    let spec = spec.to_str().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let d = |n: &str| tmp.path().join(n);
    let s = |p: std::path::PathBuf| p.to_str().unwrap().to_string();

    let out = sweep_cmd(&[spec, "--out", &s(d("plain")), "--threads", "2"]);
    assert_ok(&out);
    let summary = file(&d("plain"), "summary.csv");
    assert_eq!(String::from_utf8_lossy(&summary).lines().count(), 1 + 12);

    // Three shards, merged.
    for k in 1..=3 {
        let out = sweep_cmd(&[
            spec,
            "--out",
            &s(d(&format!("shard{k}"))),
            "--shard",
            &format!("{k}/3"),
        ]);
        assert!(out.status.success());
    }
    let out = ahcsim(&[
        "merge",
        spec,
        &s(d("shard1")),
        &s(d("shard2")),
        &s(d("shard3")),
        "--out",
        &s(d("merged")),
    ]);
    assert_ok(&out);
    assert_eq!(file(&d("merged"), "summary.csv"), summary);
    assert_eq!(
        file(&d("merged"), "summary.md"),
        file(&d("plain"), "summary.md")
    );
    // Every result at full precision: merge reads the shards' results.jsonl and
    // writes them again, so each f64 must come back bit for bit (it came back one
    // ulp off now and then before serde_json's float_roundtrip). The lines are
    // compared as a set: a sweep appends each run's line as it finishes.
    let lines = |dir: &str| {
        let mut l: Vec<String> = String::from_utf8(file(&d(dir), "results.jsonl"))
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect();
        l.sort();
        l
    };
    assert_eq!(lines("merged"), lines("plain"));

    // Not merged onto another sweep's results (they were replaced): a folder
    // whose results.jsonl names another sweep's hash is refused and kept.
    let other = d("other");
    std::fs::create_dir(&other).unwrap();
    let line = String::from_utf8(file(&d("plain"), "results.jsonl")).unwrap();
    let line = line.lines().next().unwrap();
    let hash = line.split("\"sweep_sha256\":\"").nth(1).unwrap()[..64].to_string();
    let foreign = format!("{}\n", line.replace(&hash, &"0".repeat(64)));
    std::fs::write(other.join("results.jsonl"), &foreign).unwrap();
    let out = ahcsim(&[
        "merge",
        spec,
        &s(d("shard1")),
        &s(d("shard2")),
        &s(d("shard3")),
        "--out",
        &s(other.clone()),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("another sweep"));
    assert_eq!(file(&other, "results.jsonl"), foreign.as_bytes());

    // A shard given twice, or a shard missing, is refused.
    let merge_into = |shards: &[&str], out: &str| {
        let mut args = vec!["merge".to_string(), spec.to_string()];
        args.extend(shards.iter().map(|n| s(d(n))));
        args.extend(["--out".to_string(), s(d(out))]);
        ahcsim(&args)
    };
    let out = merge_into(&["shard1", "shard1", "shard3"], "bad");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("is given twice (shards 1 and 2)"), "{err}");
    // A copy of a shard under another name: its runs are in two shards.
    let copy = d("shard1-copy");
    std::fs::create_dir_all(&copy).unwrap();
    for f in std::fs::read_dir(d("shard1")).unwrap() {
        let f = f.unwrap().path();
        if f.is_file() {
            std::fs::copy(&f, copy.join(f.file_name().unwrap())).unwrap();
        }
    }
    let out = merge_into(&["shard1", "shard1-copy", "shard3"], "bad");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("more than one shard"));
    let out = merge_into(&["shard1", "shard2"], "bad2");
    assert!(!out.status.success());

    // One thread gives the same numbers as two, and the same bytes: the
    // results are put in run order once the sweep is done (they are appended
    // as the threads finish them).
    let out = sweep_cmd(&[spec, "--out", &s(d("one")), "--threads", "1"]);
    assert!(out.status.success());
    assert_eq!(file(&d("one"), "summary.csv"), summary);
    let plain = file(&d("plain"), "results.jsonl");
    assert_eq!(file(&d("one"), "results.jsonl"), plain);
    let runs: Vec<u64> = String::from_utf8(plain)
        .unwrap()
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["run"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(runs, (0..12).collect::<Vec<u64>>());

    // A killed sweep: keep three results and half a line, then resume.
    let lines: Vec<String> = String::from_utf8(file(&d("plain"), "results.jsonl"))
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    std::fs::create_dir_all(d("killed")).unwrap();
    let mut partial = lines[..3].join("\n");
    partial.push('\n');
    partial.push_str(&lines[3][..lines[3].len() / 2]);
    std::fs::write(d("killed").join("results.jsonl"), partial).unwrap();
    let out = sweep_cmd(&[spec, "--out", &s(d("killed")), "--resume"]);
    assert_ok(&out);
    assert_eq!(file(&d("killed"), "summary.csv"), summary);
}

#[test]
fn a_bad_sweep_value_is_an_input_error_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("bad.toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"bad\"\nbase = \"{}\"\n[[axis]]\nfield = \"load.mass_kg\"\nvalues = [9071.62, -5.0]\n",
            root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml").display()
        ),
    )
    .unwrap();
    let out_dir = tmp.path().join("out");
    let out = sweep_cmd(&[spec.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("load.mass_kg") && err.contains("run 1"),
        "{err}"
    );
    assert!(!out_dir.exists());
}

/// Wilson 95 % intervals against values computed by hand from the formula
/// (p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n), z = 1.96.
#[test]
fn wilson_interval_known_values() {
    use ahcsim::study::sweep::wilson_interval;
    let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 5e-4 && (a.1 - b.1).abs() < 5e-4;
    assert!(
        close(wilson_interval(0, 20, 1.96), (0.0, 0.1611)),
        "{:?}",
        wilson_interval(0, 20, 1.96)
    );
    assert!(
        close(wilson_interval(5, 20, 1.96), (0.1119, 0.4687)),
        "{:?}",
        wilson_interval(5, 20, 1.96)
    );
    assert!(
        close(wilson_interval(20, 20, 1.96), (0.8389, 1.0)),
        "{:?}",
        wilson_interval(20, 20, 1.96)
    );
    assert_eq!(wilson_interval(0, 0, 1.96), (0.0, 1.0));
}

/// A sweep whose run stops early (its load reaches the seabed) says so when it
/// ends, with the first such run's error, not only in results.jsonl.
#[test]
fn a_sweep_names_its_runs_that_did_not_complete() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("depths.toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"depths\"\nbase = \"{}\"\nduration_s = 12.0\n[[axis]]\n\
             field = \"simulation.water_depth_m\"\nvalues = [997.0, 1500.0]\n",
            root()
                .join("scenes/paper/table2-level3-rigid.toml")
                .display()
        ),
    )
    .unwrap();
    let out_dir = tmp.path().join("out");
    let out = sweep_cmd(&[spec.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("1 of 2 runs did not complete") && err.contains("seabed"),
        "{err}"
    );
    // Its tables say why, in the `error` column: one line, the ran run's empty.
    let mut csv = csv::Reader::from_path(out_dir.join("summary.csv")).unwrap();
    let col = csv.headers().unwrap().iter().position(|h| h == "error");
    let errors: Vec<String> = csv
        .records()
        .map(|r| r.unwrap()[col.expect("an error column")].to_string())
        .collect();
    assert!(
        errors[0].contains("seabed") && errors[1].is_empty(),
        "{errors:?}"
    );
    let md = std::fs::read_to_string(out_dir.join("summary.md")).unwrap();
    let row = md.lines().find(|l| l.starts_with("| 0 |")).unwrap();
    assert!(row.ends_with(" |") && row.contains("seabed"), "{md}");
}

/// A shard that holds no run (K/N with N above the runs, as a job array may
/// give) can be run again and resumed: its empty results.jsonl and tables are
/// this program's.
#[test]
fn a_shard_with_no_runs_can_be_run_again() {
    let spec = root().join("scenes/sweeps/paper-table2.toml");
    let tmp = tempfile::tempdir().unwrap();
    let out_dir = tmp.path().join("empty-shard");
    for extra in [None, Some("--resume")] {
        let mut args = vec![
            spec.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
            "--shard",
            "40/40",
        ];
        args.extend(extra);
        let out = sweep_cmd(&args);
        assert_ok(&out);
    }
    assert!(out_dir.join("summary.md").is_file());
    assert_eq!(std::fs::read(out_dir.join("results.jsonl")).unwrap(), b"");
}

/// A base scene's `[output]` (a recording, a run folder) is not what a sweep's
/// runs write: the sweep says so on stderr and writes no recording.
#[test]
fn a_sweep_says_the_base_scenes_output_is_not_used() {
    let tmp = tempfile::tempdir().unwrap();
    let scenes = tmp.path().join("scenes/paper");
    std::fs::create_dir_all(&scenes).unwrap();
    let sea = root().join("assets/sea");
    let text = std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml"))
        .unwrap()
        .replace("../../assets/sea/", &format!("{}/", sea.display()));
    let base = scenes.join("base.toml");
    std::fs::write(
        &base,
        format!(
            "{text}\n[output]\nrecord = true\ndir = \"{}\"\n",
            tmp.path().join("elsewhere").display()
        ),
    )
    .unwrap();
    let spec = tmp.path().join("s.toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"s\"\nbase = \"{}\"\nduration_s = 2.0\n[[axis]]\n\
             field = \"simulation.dt_s\"\nvalues = [0.002]\n",
            base.display()
        ),
    )
    .unwrap();
    let out_dir = tmp.path().join("out");
    let out = sweep_cmd(&[spec.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("output.dir, output.record of the base scene are not used"),
        "{err}"
    );
    assert!(!tmp.path().join("elsewhere").exists());
    let files: Vec<_> = walk(&out_dir);
    assert!(
        files
            .iter()
            .all(|f| f.extension().is_none_or(|e| e != "rrd")),
        "{files:?}"
    );
    // Without [output] there is no note.
    std::fs::write(&base, &text).unwrap();
    let out = sweep_cmd(&[
        spec.to_str().unwrap(),
        "--out",
        tmp.path().join("out2").to_str().unwrap(),
    ]);
    assert_ok(&out);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("not used"));
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut all = vec![];
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            all.extend(walk(&p));
        } else {
            all.push(p);
        }
    }
    all
}
