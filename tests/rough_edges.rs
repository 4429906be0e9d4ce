//! What a new user hits first (issue 19): the run's progress bar, `rao` on scenes
//! that use no RAO, `sea-record`'s band, `merge` without a shard, the scene
//! headers, and one dependency tree for `cargo build` and `cargo test`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{ahcsim, assert_ok, bin, root};

/// The bundled RAO scene cut to `duration_s`, written into `dir`.
fn rao_scene(dir: &Path, duration_s: f64, edit: impl Fn(String) -> String) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap();
    let cut = text.replacen(
        "duration_s = 600.0",
        &format!("duration_s = {duration_s:.1}"),
        1,
    );
    assert_ne!(cut, text, "the example scene's duration moved");
    let p = dir.join("scene.toml");
    std::fs::write(&p, edit(cut)).unwrap();
    p
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// On a terminal `run` draws a bar with the simulated time and an ETA; with
/// stderr not a terminal (tests, CI, a pipe) it writes nothing there; and the
/// run folder is byte for byte the same either way. The terminal is a pty from
/// util-linux `script` (in every Debian: package bsdutils).
#[test]
fn run_shows_progress_on_a_terminal_only_and_changes_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = rao_scene(tmp.path(), 20.0, |t| t);
    let plain = tmp.path().join("plain");
    let out = ahcsim(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        plain.as_os_str(),
    ]);
    assert_ok(&out);
    assert_eq!(stderr(&out), "", "a bar or a note on a non-terminal stderr");

    let tty = tmp.path().join("tty");
    let cmd = format!(
        "'{}' run '{}' --out '{}'",
        bin().display(),
        scene.display(),
        tty.display()
    );
    let typescript = tmp.path().join("typescript");
    let out = Command::new("script")
        .args(["-q", "-e", "-c", &cmd])
        .arg(&typescript)
        .output()
        .expect("util-linux `script` runs the command on a pty");
    assert_ok(&out);
    let seen = String::from_utf8_lossy(&out.stdout);
    assert!(
        seen.contains("ETA") && seen.contains("/20.0 s"),
        "no progress bar on the terminal: {seen}"
    );
    for f in ["timeseries.csv", "summary.json", "summary.md"] {
        assert_eq!(
            std::fs::read(plain.join(f)).unwrap(),
            std::fs::read(tty.join(f)).unwrap(),
            "{f} differs with the progress bar"
        );
    }
}

/// `rao` refuses, with the field that says why, a scene whose run uses no RAO;
/// it prints nothing on stdout then.
#[test]
fn rao_refuses_scenes_that_use_no_rao() {
    let tmp = tempfile::tempdir().unwrap();
    let follow = rao_scene(tmp.path(), 20.0, |t| {
        let e = t.replacen("motion = \"rao\"", "motion = \"follow-wave\"", 1);
        assert_ne!(e, t);
        e
    });
    let cases = [
        (follow, "vessel.motion", "follow-wave"),
        (
            root().join("scenes/paper/table2-level3-rigid.toml"),
            "sea.source",
            "record",
        ),
        (
            root().join("scenes/bare/line-1000m-still.toml"),
            "bare_line",
            "no ship",
        ),
    ];
    for (scene, field, why) in cases {
        let out = ahcsim(&["rao".as_ref(), scene.as_os_str()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", scene.display());
        assert!(
            err.starts_with("error: ")
                && err.contains(&*scene.to_string_lossy())
                && err.contains(&format!("field `{field}`"))
                && err.contains(why)
                && err.contains("uses no RAO"),
            "{err}"
        );
        assert!(out.stdout.is_empty());
    }
}

/// Where an amplitude prints as 0 its phase is undefined and printed 0 (roll in
/// head seas used to come with 86.9°); elsewhere the phase is the RAO's
/// argument, the closed form's to the printed precision (0.0005°: the CSV
/// rounds to 0.001°).
#[test]
fn rao_prints_no_phase_for_a_zero_amplitude() {
    let tmp = tempfile::tempdir().unwrap();
    for heading in [180.0, 150.0] {
        let scene = rao_scene(tmp.path(), 20.0, |t| {
            t.replacen(
                "heading_deg = 180.0",
                &format!("heading_deg = {heading:.1}"),
                1,
            )
        });
        let out = ahcsim(&["rao".as_ref(), scene.as_os_str()]);
        assert_ok(&out);
        let s = ahcsim::input::Scene::load(&scene).unwrap();
        let hull = ahcsim::model::lower::hull_of(&s);
        let text = String::from_utf8(out.stdout).unwrap();
        let (lo, hi) = (s.sea.omega_min_rad_s, s.sea.omega_max_rad_s);
        let mut rows = 0;
        for (i, line) in text.lines().skip(1).enumerate() {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            // The table's grid: 60 frequencies over the sea's band.
            let w = lo + (hi - lo) * i as f64 / 59.0;
            assert!((v[0] - w).abs() <= 5e-5, "{line}");
            let rao = ahcsim::env::rao::closed_form_rao(&hull, heading, w);
            for (amp, phase, z) in [(v[3], v[4], rao[1]), (v[5], v[6], rao[2])] {
                if amp == 0.0 {
                    assert_eq!(phase, 0.0, "{line}");
                } else {
                    assert!((phase - z.arg().to_degrees()).abs() <= 5e-4, "{line}");
                }
            }
            rows += 1;
        }
        assert_eq!(rows, 60);
        let roll_zero = text.lines().skip(1).all(|l| l.ends_with(",0.000000,0.000"));
        assert_eq!(roll_zero, heading == 180.0, "{text}");
    }
}

/// `sea-record` holds its band to what a scene's sea.omega_* is held to: a band
/// that misses the spectrum is refused, naming the end to move, and nothing is
/// written. The share the message gives is checked against Eq 2's closed-form
/// cumulative variance, ∫₀^ω S = (A/4B)·exp(−B/ω⁴) with B = 3.11/Hs², so the
/// band's share is exp(−B/hi⁴) − exp(−B/lo⁴) (to the percent it prints).
#[test]
fn sea_record_refuses_a_band_that_misses_the_spectrum() {
    let tmp = tempfile::tempdir().unwrap();
    let hs: f64 = 2.0;
    let b = 3.11 / (hs * hs);
    let share = |lo: f64, hi: f64| (-b / hi.powi(4)).exp() - (-b / lo.powi(4)).exp();
    // The peak is at 0.888 rad/s: a band from 0.95 misses the part below it,
    // a band to 0.85 the part above.
    for (lo, hi, field) in [(0.95, 4.0, "--omega-min"), (0.2, 0.85, "--omega-max")] {
        let csv = tmp.path().join(format!("rec-{lo}-{hi}.csv"));
        let (lo_s, hi_s) = (lo.to_string(), hi.to_string());
        let out = sea_record(
            &csv,
            &[
                "--hs",
                "2",
                "--duration",
                "10",
                "--omega-min",
                &lo_s,
                "--omega-max",
                &hi_s,
            ],
        );
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        let pct = format!("holds {:.0} %", 100.0 * share(lo, hi));
        assert!(
            err.starts_with("error: ")
                && err.contains(&*csv.to_string_lossy())
                && err.contains(&format!("field `{field}`"))
                && err.contains(&pct),
            "{err} (expected {field}, {pct})"
        );
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
    }
    // The default band holds Hs 20 m (99 %, 1 − exp(−B/0.2⁴)·… by the same
    // formula), so the top of the accepted range is a sea that can be written.
    let b20 = 3.11 / 400.0;
    assert!((-b20 / 4.0_f64.powi(4)).exp() - (-b20 / 0.2_f64.powi(4)).exp() > 0.99);
    let csv = tmp.path().join("hs20.csv");
    let out = sea_record(&csv, &["--hs", "20", "--duration", "10"]);
    assert_ok(&out);
    // Sampled every 1 s, the default band's top (4 rad/s) is above the Nyquist
    // frequency π rad/s: refused, as aliased; at 0.5 s (2π rad/s) written.
    for (dt, ok) in [("1", false), ("0.5", true)] {
        let csv = tmp.path().join(format!("dt-{dt}.csv"));
        let out = sea_record(&csv, &["--hs", "2", "--duration", "60", "--dt", dt]);
        let err = stderr(&out);
        if ok {
            assert_ok(&out);
        } else {
            assert_eq!(out.status.code(), Some(2), "{err}");
            assert!(
                err.contains("field `--omega-max`") && err.contains("Nyquist"),
                "{err}"
            );
            assert!(!csv.exists());
        }
    }
}

/// `ahcsim sea-record --out csv args…`.
fn sea_record(csv: &Path, args: &[&str]) -> std::process::Output {
    Command::new(bin())
        .arg("sea-record")
        .arg("--out")
        .arg(csv)
        .args(args)
        .output()
        .unwrap()
}

/// `merge` without one of the shards is bad input: exit 2, `error:` naming the
/// sweep file and `shards`, and no merged folder.
#[test]
fn merge_with_a_shard_missing_is_an_input_error() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = tmp.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "name = \"two\"\nbase = \"{}\"\nduration_s = 2.0\nseeds = [1, 2]\n",
            root()
                .join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml")
                .display()
        ),
    )
    .unwrap();
    let shard = tmp.path().join("shard1");
    let out = ahcsim(&[
        "sweep".as_ref(),
        sweep.as_os_str(),
        "--out".as_ref(),
        shard.as_os_str(),
        "--shard".as_ref(),
        "1/2".as_ref(),
    ]);
    assert_ok(&out);
    let merged = tmp.path().join("merged");
    for shards in [
        vec![shard.clone()],
        vec![shard.clone(), tmp.path().join("nonexistent")],
    ] {
        let mut args: Vec<std::ffi::OsString> = vec!["merge".into(), sweep.clone().into()];
        args.extend(shards.iter().map(|p| p.clone().into_os_string()));
        args.extend(["--out".into(), merged.clone().into_os_string()]);
        let out = ahcsim(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.starts_with("error: "), "{err}");
        assert!(
            err.contains("field `shards`") || err.contains("nonexistent"),
            "{err}"
        );
        assert!(!merged.exists());
    }
}

/// The hand-written scenes say so and claim nothing of make-scenes.sh, which
/// writes only scenes/paper (each file of it says "Generated by make-scenes.sh").
#[test]
fn scene_headers_say_who_wrote_them() {
    let script = std::fs::read_to_string(root().join("scenes/paper/make-scenes.sh")).unwrap();
    assert!(script.contains("# Generated by make-scenes.sh"));
    for (sub, p) in crate::common::bundled_scenes() {
        {
            let text = std::fs::read_to_string(&p).unwrap();
            let generated = text.starts_with("# Generated by make-scenes.sh");
            assert_eq!(generated, sub == "paper", "{}", p.display());
            if !generated {
                assert!(
                    !text.contains("Generated") && !text.contains("see make-scenes.sh"),
                    "{} is written by hand but cites make-scenes.sh as its source",
                    p.display()
                );
            }
        }
    }
}

/// `cargo build` and `cargo test` resolve one feature set for every package
/// they share (Cargo.toml turns on the dev-dependencies' extra features), so
/// the second build compiles only ahcsim. `cargo tree` over normal and build
/// edges, with and without the dev-dependencies: the same features wherever a
/// package is in both.
#[test]
fn build_and_test_share_one_dependency_tree() {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let tree = |edges: &str| {
        let out = Command::new(&cargo)
            .current_dir(root())
            .args(["tree", "--offline", "--locked", "--prefix", "none"])
            .args(["-f", "{p} {f}", "-e", edges])
            .output()
            .unwrap();
        assert_ok(&out);
        let mut map =
            std::collections::BTreeMap::<String, std::collections::BTreeSet<String>>::new();
        for line in String::from_utf8(out.stdout).unwrap().lines() {
            let mut w = line.trim_end_matches(" (*)").split(' ');
            let key = format!("{} {}", w.next().unwrap(), w.next().unwrap_or(""));
            let feats = map.entry(key).or_default();
            feats.extend(
                w.flat_map(|f| f.split(','))
                    .filter(|f| !f.is_empty())
                    .map(String::from),
            );
        }
        map
    };
    let build = tree("normal,build");
    let test = tree("normal,build,dev");
    assert!(build.len() > 100, "{build:?}");
    let differ: Vec<String> = build
        .iter()
        .filter(|(k, f)| test.get(*k) != Some(f))
        .map(|(k, f)| format!("{k}: build {f:?}, test {:?}", test.get(k)))
        .collect();
    assert!(differ.is_empty(), "{differ:#?}");
}

/// Under `[contact]` the defaults pass their own validation: the sea state 4
/// contact scene with no segment plan, no line solver and an empty `[contact]`
/// checks. With `line_solver = "direct"` the default plan's 0.1 m segments are
/// too short for the paper's 2 ms step, and the message names the field to
/// change.
#[test]
fn contact_defaults_pass_their_own_validation() {
    let text = std::fs::read_to_string(root().join("scenes/contact/ss4-55kN-no-ahc-contact.toml"))
        .unwrap();
    let plan = "[rope.segments]\nfine_length_m = 20.0\nfine_span_m = 0.0\ngrowth_ratio = 1.0\n\
                coarse_length_m = 20.0\n";
    let solver = "line_solver = \"generalized-alpha\"";
    let contact = text.find("[contact]").expect("a [contact] section");
    assert!(text.contains(plan) && text.contains(solver));
    let bare = format!("{}[contact]\n", &text[..contact])
        .replacen(plan, "", 1)
        .replacen(solver, "", 1);
    let tmp = tempfile::tempdir().unwrap();
    let defaults = tmp.path().join("defaults.toml");
    std::fs::write(&defaults, &bare).unwrap();
    let out = ahcsim(&["check".as_ref(), defaults.as_os_str()]);
    assert_ok(&out);

    let direct = tmp.path().join("direct.toml");
    std::fs::write(
        &direct,
        bare.replacen(
            "[simulation]\n",
            "[simulation]\nline_solver = \"direct\"\n",
            1,
        ),
    )
    .unwrap();
    let out = ahcsim(&["check".as_ref(), direct.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: ")
            && err.contains("direct.toml")
            && err.contains("simulation.dt_s")
            && err.contains("rope.segments.fine_length_m"),
        "{err}"
    );
}

/// `sea-record`'s options are checked as a scene's sea is, each error naming
/// its option, and nothing is written: a negative `--hs` is a value (not
/// "unexpected argument"), an Hs above the scenes' 20 m is refused, and `--tp`
/// with the one-parameter P–M spectrum is refused rather than ignored.
#[test]
fn sea_record_options_are_checked_not_ignored() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("rec.csv");
    let cases: [(&[&str], &str, &str); 5] = [
        (
            &["--hs", "0.9", "--spectrum", "jonswap"],
            "--tp",
            "is required with --spectrum jonswap",
        ),
        (&["--hs", "-1"], "--hs", "-1 is outside 0.01 to 20 m"),
        (
            &["--hs", "0.9", "--duration", "-5"],
            "--duration",
            "-5 is outside 1 to 86400 s",
        ),
        (&["--hs", "25"], "--hs", "25 is outside 0.01 to 20 m"),
        (&["--hs", "0.9", "--tp", "8"], "--tp", "--spectrum jonswap"),
    ];
    for (args, field, why) in cases {
        let mut all: Vec<std::ffi::OsString> =
            vec!["sea-record".into(), "--out".into(), csv.clone().into()];
        all.extend(args.iter().map(|a| a.into()));
        let out = ahcsim(&all);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ")
                && err.contains("rec.csv")
                && err.contains(&format!("field `{field}`"))
                && err.contains(why),
            "{args:?}: {err}"
        );
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
    }
}

/// A device or a pipe given as an input file is refused before it is read
/// (`/dev/zero` was read without end until the machine ran out of memory), and
/// a record naming one says what it is, not that it does not exist.
#[test]
fn a_device_as_an_input_file_is_refused() {
    for dev in ["/dev/zero", "/dev/null"] {
        let out = ahcsim(&["check", dev]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{dev}: {err}");
        assert!(err.contains("not a regular file"), "{dev}: {err}");
    }
    // Nor as sea-record's output: it is not read to see whose it is.
    let out = ahcsim(&["sea-record", "--out", "/dev/zero", "--hs", "0.9"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("not a regular file"));
    let tmp = tempfile::tempdir().unwrap();
    let scene = rao_scene(tmp.path(), 2.0, |t| {
        t.replacen(
            "source = \"spectrum\"",
            "source = \"record\"\nrecord = \"/dev/null\"",
            1,
        )
    });
    let out = ahcsim(&["check".as_ref(), scene.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("field `sea.record`") && err.contains("not a regular file"),
        "{err}"
    );
}

/// `rao` on a sweep file says what the file is, as `run` does (it said
/// "unknown field `axis`").
#[test]
fn rao_on_a_sweep_file_says_it_is_one() {
    let sweep = root().join("scenes/sweeps/paper-table2.toml");
    let out = ahcsim(&["rao".as_ref(), sweep.as_os_str()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("is a sweep or study file"), "{err}");
    assert!(out.stdout.is_empty());
}
