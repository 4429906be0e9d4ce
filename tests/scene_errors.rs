//! Bad input: every file in tests/bad_scenes states the field and message fragment
//! it must produce (`# expect-field:` and `# expect:` lines, and `# expect-file:` where
//! the error is in a record file the scene names); `ahcsim check` and
//! `ahcsim run` must exit 2 with that message and write nothing.

use std::process::Command;

use crate::common::{bin, refused, root};

fn lookup(bytes: &[u8], key: &str) -> Option<String> {
    let text = String::from_utf8_lossy(bytes);
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("# {key}: ")).map(str::to_string))
}

fn expectation(bytes: &[u8], key: &str) -> String {
    lookup(bytes, key).unwrap_or_else(|| panic!("no `# {key}:` line"))
}

#[test]
fn every_bad_scene_fails_with_its_message_and_exit_code_2() {
    let dir = root().join("tests/bad_scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 60, "only {} bad scenes", files.len());
    let out_root = tempfile::tempdir().unwrap();
    for f in &files {
        // A file that cannot hold its expectations as text (UTF-16) has them in
        // `<stem>.expect` beside it.
        let sidecar = f.with_extension("expect");
        let bytes = if sidecar.is_file() {
            std::fs::read(&sidecar).unwrap()
        } else {
            std::fs::read(f).unwrap()
        };
        let field = expectation(&bytes, "expect-field");
        let frag = expectation(&bytes, "expect");
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        // The file the message must name: the scene, or the record it points to.
        let named = lookup(&bytes, "expect-file").unwrap_or_else(|| name.clone());
        for verb in ["check", "run"] {
            let out_dir = out_root.path().join(&name);
            let mut cmd = Command::new(bin());
            cmd.arg(verb).arg(f);
            if verb == "run" {
                cmd.arg("--out").arg(&out_dir);
            }
            let out = cmd.output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{name} ({verb}): {err}");
            assert!(
                err.contains(&named),
                "{name}: message does not name {named}: {err}"
            );
            assert!(
                err.contains(&format!("field `{field}`")),
                "{name}: wants field `{field}`: {err}"
            );
            assert!(err.contains(&frag), "{name}: wants `{frag}`: {err}");
            assert!(out.stdout.is_empty(), "{name}: printed results");
            assert!(!out_dir.exists(), "{name}: left output behind");
        }
    }
    // Nothing, not even a temporary folder, was left in the output root.
    assert_eq!(std::fs::read_dir(out_root.path()).unwrap().count(), 0);
}

#[test]
fn errors_carry_line_and_column() {
    let f = root().join("tests/bad_scenes/negative-mass.toml");
    let text = std::fs::read_to_string(&f).unwrap();
    let line = text.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1;
    let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("negative-mass.toml:{line}:11:")),
        "{err}"
    );
}

#[test]
fn a_missing_scene_file_is_an_input_error() {
    let out = Command::new(bin())
        .args(["check", "no/such/scene.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the scene file"));
}

#[test]
fn all_problems_are_reported_at_once_in_file_order() {
    let dir = tempfile::tempdir().unwrap();
    let text = crate::common::CALM_RIGID
        .replace("dt_s = 0.01", "dt_s = -1.0")
        .replace("mass_kg = 9071.62", "mass_kg = nan");
    let e = crate::common::scene_from(&text, dir.path()).unwrap_err();
    let fields: Vec<&str> = e.0.iter().map(|e| e.field.as_str()).collect();
    assert!(fields.starts_with(&["simulation.dt_s"]), "{fields:?}");
    assert!(fields.contains(&"load.mass_kg"), "{fields:?}");
}

/// A value outside its range is reported once, its own follow-on dropped (a
/// negative duration is not also "shorter than one step"), and every other
/// problem kept: the interval longer than that run, a P–M sea given a peak
/// period beside its out-of-range value, a long value in exponent form.
#[test]
fn a_value_out_of_range_is_reported_once_and_the_rest_kept() {
    let dir = tempfile::tempdir().unwrap();
    let text = crate::common::CALM_RIGID.replacen("\nduration_s = ", "\nduration_s = -5.0 #", 1);
    assert_ne!(text, crate::common::CALM_RIGID);
    let e = crate::common::scene_from(&text, dir.path()).unwrap_err();
    let of = |f: &str| e.0.iter().filter(|x| x.field == f).count();
    assert_eq!(of("simulation.duration_s"), 1, "{e}");
    assert!(
        e.to_string().contains("-5 is outside the allowed range"),
        "{e}"
    );

    let scene = root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    let text = text.replacen("[sea]", "[sea]\ntp_s = 50.0", 1);
    let e = crate::common::scene_from(&text, dir.path()).unwrap_err();
    let tp: Vec<&str> =
        e.0.iter()
            .filter(|x| x.field == "sea.tp_s")
            .map(|x| x.message.as_str())
            .collect();
    assert!(tp.len() >= 2, "{tp:?}");

    let paper = root().join("scenes/paper");
    let text = std::fs::read_to_string(paper.join("table5-level3-55kN-1000m-ahc-on.toml"))
        .unwrap()
        .replacen("length_m = 1000.0", "length_m = 1e300", 1);
    let e = crate::common::scene_from(&text, &paper).unwrap_err();
    assert!(e.to_string().contains("1e300 is outside"), "{e}");
    assert!(!e.to_string().contains("segments"), "{e}");
}

/// A bad file the scene names is reported with the scene's own problems, not
/// only once those are mended: an empty RAO table beside three closed-form RAO
/// settings it makes unused (a new user's try found the table's error only after
/// removing the three).
#[test]
fn a_bad_file_is_reported_with_the_fields_problems() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("empty.4"), "").unwrap();
    let text =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap();
    let text = text.replacen(
        "motion = \"rao\"",
        "motion = \"rao\"\nrao_file = \"empty.4\"\nrao_format = \"wamit\"",
        1,
    );
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, text).unwrap();
    let out = Command::new(bin())
        .args(["check".as_ref(), scene.as_os_str()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("field `vessel.draft_m`: is not used"), "{err}");
    assert!(err.contains("empty.4: field `(file)`"), "{err}");
}

/// `check` takes sweep and study files too, validating every run of the cross
/// product; it reports every file it is given, good and bad, and exits 2 if any
/// is bad. A sweep file given to `run` and a scene given to `sweep` say which
/// kind of file they are.
#[test]
fn check_takes_sweeps_and_reports_every_file() {
    let sweeps: Vec<String> = std::fs::read_dir(root().join("scenes/sweeps"))
        .unwrap()
        .map(|e| e.unwrap().path().to_string_lossy().to_string())
        .filter(|p| p.ends_with(".toml"))
        .collect();
    assert!(sweeps.len() >= 5);
    let out = Command::new(bin())
        .arg("check")
        .args(&sweeps)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        text.lines().filter(|l| l.contains(": ok (")).count(),
        sweeps.len(),
        "{text}"
    );
    assert!(text.contains("160 runs checked"), "{text}");

    // A sweep with a bad axis value among good files: each file reported, exit 2.
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad-sweep.toml");
    std::fs::write(
        &bad,
        format!(
            "name = \"bad\"\nbase = \"{}\"\n[[axis]]\nfield = \"contact.drum_wound_m\"\nvalues = [1.0, 40.0]\n",
            root().join("scenes/contact/ss3-55kN-ahc-drum-contact.toml").display()
        ),
    )
    .unwrap();
    let good = root().join("scenes/paper/table2-level3-rigid.toml");
    let bad_scene = root().join("tests/bad_scenes/negative-mass.toml");
    let out = Command::new(bin())
        .arg("check")
        .arg(&good)
        .arg(&bad)
        .arg(&bad_scene)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(String::from_utf8_lossy(&out.stdout).contains("table2-level3-rigid.toml: ok"));
    assert!(
        err.contains("bad-sweep.toml")
            && err.contains("contact.drum_wound_m")
            && err.contains("run 1"),
        "{err}"
    );
    assert!(err.contains("negative-mass.toml"), "{err}");

    // The wrong verb for the file.
    let out = Command::new(bin()).arg("run").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a sweep or study file"));
    let out = Command::new(bin())
        .arg("sweep")
        .arg(&good)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a scene file"));
}

/// An escape study on a base scene without the contact model cannot see an
/// escape: refused (it used to report "0/2 escaped" and exit 0).
#[test]
fn an_escape_study_without_contact_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let study = tmp.path().join("study.toml");
    std::fs::write(
        &study,
        format!(
            "name = \"nocontact\"\nbase = \"{}\"\nseeds = [1, 2]\nduration_s = 5.0\n",
            root()
                .join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml")
                .display()
        ),
    )
    .unwrap();
    let out_dir = tmp.path().join("out");
    let out = Command::new(bin())
        .arg("escape-study")
        .arg(&study)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [contact] section"));
    assert!(!out_dir.exists());
}

/// The preflight refuses nothing the project ships: every bundled scene passes
/// `check` (the sweeps are checked above).
#[test]
fn every_bundled_scene_passes_check() {
    let files: Vec<_> = crate::common::bundled_scenes()
        .into_iter()
        .map(|(_, p)| p)
        .collect();
    assert!(files.len() >= 30);
    let out = Command::new(bin())
        .arg("check")
        .args(&files)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Sweep files that cannot mean what they say are refused before anything runs:
/// a field on two axes, an axis that fights `seeds` or `duration_s`, a stopping
/// rule without seeds; `--threads 0` and 99 999; `merge` into one of its shards.
#[test]
fn contradictory_sweeps_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let base = root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml");
    let head = format!(
        "name = \"s\"\nbase = \"{}\"\nduration_s = 2.0\n",
        base.display()
    );
    let axis = |f: &str, v: &str| format!("[[axis]]\nfield = \"{f}\"\nvalues = [{v}]\n");
    for (name, body, field, frag) in [
        (
            "twice",
            axis("load.mass_kg", "9071.62") + &axis("load.mass_kg", "6010.4"),
            "axis.field",
            "swept by two axes",
        ),
        (
            "same-number",
            axis("load.mass_kg", "9000, 9000.0"),
            "axis.values",
            "takes 9000.0 twice",
        ),
        (
            "seed",
            "seeds = [1, 2]\n".to_string() + &axis("sea.seed", "3, 4"),
            "axis.field",
            "set for every run by `seeds`",
        ),
        (
            "stop",
            "[stop]\ninterval_width = 0.3\n".to_string(),
            "seeds",
            "at least two seeds",
        ),
    ] {
        let f = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&f, format!("{head}{body}")).unwrap();
        let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(&format!("field `{field}`")) && err.contains(frag),
            "{name}: {err}"
        );
        let out = Command::new(bin())
            .arg("sweep")
            .arg(&f)
            .arg("--out")
            .arg(tmp.path().join("out"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}: sweep");
        assert!(!tmp.path().join("out").exists(), "{name}: wrote output");
    }
    let good = tmp.path().join("good.toml");
    std::fs::write(&good, format!("{head}seeds = [1, 2]\n")).unwrap();
    let out = Command::new(bin())
        .args(["sweep", good.to_str().unwrap(), "--threads", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--threads"));
    // An absurd thread count is refused before any thread starts (99 999 spawned
    // threads for minutes, deaf to SIGTERM, before the limit).
    let out = Command::new(bin())
        .args(["sweep", good.to_str().unwrap(), "--threads", "99999"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--threads") && err.contains("above 1024"),
        "{err}"
    );
    let shard = tmp.path().join("shard");
    let out = Command::new(bin())
        .args([
            "sweep",
            good.to_str().unwrap(),
            "--out",
            shard.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let before = std::fs::read(shard.join("results.jsonl")).unwrap();
    let out = Command::new(bin())
        .args([
            "merge",
            good.to_str().unwrap(),
            shard.to_str().unwrap(),
            "--out",
        ])
        .arg(&shard)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is one of the shards"));
    assert_eq!(std::fs::read(shard.join("results.jsonl")).unwrap(), before);
}

/// Good controls: a scene saved with a UTF-8 byte-order mark or with CRLF line
/// ends (as Windows editors write them) is the same scene.
#[test]
fn bom_and_crlf_scenes_are_accepted() {
    let tmp = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap();
    let bom = tmp.path().join("bom.toml");
    std::fs::write(&bom, [&[0xEF, 0xBB, 0xBF][..], text.as_bytes()].concat()).unwrap();
    let crlf = tmp.path().join("crlf.toml");
    std::fs::write(&crlf, text.replace('\n', "\r\n")).unwrap();
    let plain =
        ahcsim::Scene::load(&root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap();
    for f in [&bom, &crlf] {
        let out = Command::new(bin()).arg("check").arg(f).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let s = ahcsim::Scene::load(f).unwrap();
        assert_eq!(s.rope, plain.rope);
        assert_eq!(s.sea, plain.sea);
    }
}

/// More sweep files that cannot mean what they say: a name that would put the
/// folder elsewhere, a seed no scene can hold, a seed twice, seeds on a sea they
/// do not change (a record), a batch that runs every seed at once, a base that is
/// itself a sweep; and a stopping rule with `--shard` (exit 2, not 1).
#[test]
fn sweeps_that_cannot_mean_what_they_say_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let spectrum = root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml");
    let record = root().join("scenes/paper/table2-level3-rigid.toml");
    let contact = root().join("scenes/contact/ss3-55kN-ahc-contact.toml");
    let nested = tmp.path().join("nested.toml");
    std::fs::write(
        &nested,
        format!("name = \"n\"\nbase = \"{}\"\n", spectrum.display()),
    )
    .unwrap();
    let cases: Vec<(&str, String, &str, &str)> = vec![
        (
            "name",
            format!("name = \"../../x\"\nbase = \"{}\"\n", spectrum.display()),
            "name",
            "cannot name",
        ),
        (
            "bigseed",
            format!(
                "name = \"s\"\nbase = \"{}\"\nseeds = [18446744073709551615]\n",
                spectrum.display()
            ),
            "seeds",
            "2^63",
        ),
        (
            "twice",
            format!(
                "name = \"s\"\nbase = \"{}\"\nseeds = [1, 2, 1]\n",
                spectrum.display()
            ),
            "seeds",
            "listed twice",
        ),
        (
            "record",
            format!(
                "name = \"s\"\nbase = \"{}\"\nseeds = [1, 2]\n",
                record.display()
            ),
            "seeds",
            "every seed would give the same run",
        ),
        (
            "batch",
            format!(
                "name = \"s\"\nbase = \"{}\"\nseeds = [1, 2]\n[stop]\ninterval_width = 0.3\nbatch = 4\n",
                contact.display()
            ),
            "stop.batch",
            "never acts",
        ),
        (
            "nested",
            format!("name = \"s\"\nbase = \"{}\"\n", nested.display()),
            "base",
            "is a sweep file",
        ),
    ];
    for (name, text, field, frag) in cases {
        let f = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&f, text).unwrap();
        let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(&format!("field `{field}`")) && err.contains(frag),
            "{name}: {err}"
        );
    }
    let study = tmp.path().join("study.toml");
    std::fs::write(
        &study,
        format!(
            "name = \"s\"\nbase = \"{}\"\nduration_s = 2.0\nseeds = [1, 2, 3]\n[stop]\ninterval_width = 0.3\nbatch = 1\n",
            contact.display()
        ),
    )
    .unwrap();
    let out = Command::new(bin())
        .arg("escape-study")
        .arg(&study)
        .args(["--shard", "1/2", "--out"])
        .arg(tmp.path().join("o"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("field `stop`"));
}

/// serde's Rust type names do not reach the user ("expected f64", "expected
/// struct Ahc"), and a key given twice is named (it was "(document)").
#[test]
fn type_errors_speak_of_numbers_and_tables() {
    let base = std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml"))
        .unwrap()
        .replace("../../assets", &root().join("assets").display().to_string());
    let tmp = tempfile::tempdir().unwrap();
    for (name, text, field, frag) in [
        (
            "map-for-number",
            base.replace("mass_kg = 9071.62", "mass_kg = { value = 1 }"),
            "load.mass_kg",
            "invalid type: a table, expected a number",
        ),
        (
            "name-twice",
            base.replacen("model = ", "name = \"again\"\nmodel = ", 1),
            "name",
            "duplicate key",
        ),
        (
            "mass-twice-in-load",
            base.replacen(
                "mass_kg = 9071.62",
                "mass_kg = 9071.62\nmass_kg = 9000.0",
                1,
            ),
            "load.mass_kg",
            "duplicate key",
        ),
    ] {
        let f = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&f, &text).unwrap();
        let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(&format!("field `{field}`")) && err.contains(frag),
            "{name}: {err}"
        );
        assert!(
            !err.contains("f64") && !err.contains("struct "),
            "{name}: {err}"
        );
    }
}

/// Type errors are reported all at once in file order, each at its place
/// (serde stops at the first, which was the only one shown: `load.mass_kg` at
/// line 39 hid `rope.diameter_m` at line 29); a float for a count says to drop
/// the decimal point; a missing field is named with its table (the document's
/// own was named after its first key, `name`).
#[test]
fn every_type_error_is_reported_at_once_in_file_order() {
    let base = std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml"))
        .unwrap()
        .replace("../../assets", &root().join("assets").display().to_string());
    let line_of =
        |text: &str, start: &str| text.lines().position(|l| l.starts_with(start)).unwrap() + 1;
    let text = base
        .replace("mass_kg = 9071.62", "mass_kg = \"heavy\"")
        .replacen("diameter_m = 0.032", "diameter_m = \"big\"", 1)
        .replacen("[simulation]\n", "[simulation]\nsubsteps = 4.0\n", 1);
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("three.toml");
    std::fs::write(&f, &text).unwrap();
    let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    let want = [
        (
            line_of(&text, "substeps"),
            "simulation.substeps",
            "without a decimal point",
        ),
        (
            line_of(&text, "diameter_m = \"big"),
            "rope.diameter_m",
            "expected a number",
        ),
        (
            line_of(&text, "mass_kg"),
            "load.mass_kg",
            "expected a number",
        ),
    ];
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), want.len(), "{err}");
    for (l, (line, field, frag)) in lines.iter().zip(want) {
        assert!(
            l.contains(&format!("three.toml:{line}:"))
                && l.contains(&format!("field `{field}`"))
                && l.contains(frag),
            "{l}"
        );
    }
    for (text, field) in [
        ("name = \"x\"\nmodel = \"rigid\"\n", "simulation"),
        (
            "name = \"x\"\nmodel = \"rigid\"\n[simulation]\ndt_s = 0.01\n[rope]\n",
            "rope.diameter_m",
        ),
    ] {
        std::fs::write(&f, text).unwrap();
        let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("field `{field}`: missing field")),
            "{err}"
        );
    }
    // In a sweep's [[axis]] tables, each error names its axis (it was "(document)").
    let base_scene = root().join("scenes/paper/table2-level3-rigid.toml");
    let sweep = format!(
        "name = \"s\"\nbase = \"{}\"\n[[axis]]\nfield = \"load.mass_kg\"\nvalues = 7000.0\n\
         [[axis]]\nfield = 3\nvalues = [1.0]\n",
        base_scene.display()
    );
    std::fs::write(&f, sweep).unwrap();
    let out = Command::new(bin()).arg("check").arg(&f).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "three.toml:5:10: field `axis[0].values`: invalid type: floating point `7000.0`, \
             expected an array"
        ) && err.contains("three.toml:7:9: field `axis[1].field`"),
        "{err}"
    );
}

/// A sweep's check lists every bad run's problems at once, not the first
/// run's alone: the Table 2 rigid scene with the seabed at 1500 m (fine), 900 m
/// (above the load) and -1 m (out of range) names runs 1 and 2, exit 2.
#[test]
fn a_sweep_check_lists_every_bad_run() {
    let tmp = tempfile::tempdir().unwrap();
    let base = root().join("scenes/paper/table2-level3-rigid.toml");
    let sweep = tmp.path().join("depths.toml");
    std::fs::write(
        &sweep,
        format!(
            "name = \"depths\"\nbase = \"{}\"\n[[axis]]\nfield = \"simulation.water_depth_m\"\n\
             values = [1500.0, 900.0, -1.0]\n",
            base.display()
        ),
    )
    .unwrap();
    let out = crate::common::ahcsim(&["check".as_ref(), sweep.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("(run 1: simulation.water_depth_m = 900"),
        "{err}"
    );
    assert!(
        err.contains("(run 2: simulation.water_depth_m = -1"),
        "{err}"
    );
    assert!(!err.contains("(run 0:"), "{err}");
}

/// A value is spoken of as it is written: a TOML date is not "a table", a
/// section written as an array of tables (`[[ahc]]`) is told to be `[ahc]` (and
/// its inside is not reported as well), an integer past 64 bits is not an
/// "i128"; a sweep's own `duration_s` and `out` are named as the sweep file's
/// fields; `plot` of a folder that is not there says so.
#[test]
fn values_are_named_as_written() {
    let base = std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml"))
        .unwrap()
        .replace("../../assets", &root().join("assets").display().to_string());
    let tmp = tempfile::tempdir().unwrap();
    let check = |name: &str, text: &str| check_refused(&tmp.path().join(name), text);
    let err = check(
        "date.toml",
        &base.replacen("dt_s = 0.01", "dt_s = 1979-05-27", 1),
    );
    assert!(
        err.contains("field `simulation.dt_s`: invalid type: a TOML date or time"),
        "{err}"
    );
    let err = check("array.toml", &base.replacen("[ahc]", "[[ahc]]", 1));
    assert!(
        err.contains("field `ahc`: written as an array of tables ([[ahc]]); it is one table")
            && err.lines().count() == 1,
        "{err}"
    );
    let big = base.replacen("mass_kg = 9071.62", "mass_kg = 99999999999999999999", 1);
    let err = check("big.toml", &big);
    assert!(
        err.contains("field `load.mass_kg`: 99999999999999999999 is beyond a TOML integer")
            && !err.contains("i128"),
        "{err}"
    );
    let scene = tmp.path().join("scene.toml");
    std::fs::write(&scene, &base).unwrap();
    let sweep = |extra: &str| {
        format!(
            "name = \"s\"\nbase = \"{}\"\n{extra}\n[[axis]]\nfield = \"load.mass_kg\"\n\
             values = [9000.0]\n",
            scene.display()
        )
    };
    let err = check("nan.toml", &sweep("duration_s = nan"));
    assert!(
        err.contains("nan.toml: field `duration_s`: NaN is outside"),
        "{err}"
    );
    let err = check(
        "out.toml",
        &sweep(&format!("out = \"{}\"", scene.display())),
    );
    assert!(
        err.contains("field `out`:") && err.contains("is an existing file"),
        "{err}"
    );
    let missing = tmp.path().join("no-such-run");
    let err = refused(
        &Command::new(bin())
            .arg("plot")
            .arg(&missing)
            .output()
            .unwrap(),
    );
    assert!(
        err.contains("no-such-run: field `plot`: does not exist"),
        "{err}"
    );
    assert!(!missing.exists());
}

/// Errors past a missing field or a misspelt variant are reported too (each is
/// stood in for: a value, or the enum's first variant), and an `[[axis]]`
/// missing its values is not taken for a table written as an array; two axes
/// with the same bad values are both named.
#[test]
fn errors_past_a_missing_field_or_a_bad_variant_are_reported() {
    let base = std::fs::read_to_string(root().join("scenes/paper/table2-level3-rigid.toml"))
        .unwrap()
        .replace("../../assets", &root().join("assets").display().to_string());
    let tmp = tempfile::tempdir().unwrap();
    let errors = |name: &str, text: &str| -> Vec<String> {
        check_refused(&tmp.path().join(name), text)
            .lines()
            .map(str::to_string)
            .collect()
    };
    let bad_mass = |t: String| t.replacen("mass_kg = 9071.62", "mass_kg = \"heavy\"", 1);
    let e = errors(
        "missing.toml",
        &bad_mass(base.replacen("diameter_m = 0.032", "", 1)),
    );
    assert!(
        e.len() == 2
            && e[0].contains("field `rope.diameter_m`: missing field")
            && e[1].contains("field `load.mass_kg`"),
        "{e:?}"
    );
    let e = errors(
        "variant.toml",
        &bad_mass(base.replacen("mode = \"off\"", "mode = \"of\"", 1)),
    );
    assert!(
        e.len() == 2
            && e.iter()
                .any(|l| l.contains("field `ahc.mode`: unknown variant")),
        "{e:?}"
    );
    let scene = root().join("scenes/paper/table2-level3-rigid.toml");
    let e = errors(
        "axes.toml",
        &format!(
            "name = \"s\"\nbase = \"{}\"\n[[axis]]\nfield = \"load.mass_kg\"\n\
             values = 7000.0\n[[axis]]\nfield = \"rope.length_m\"\nvalues = 900.0\n",
            scene.display()
        ),
    );
    assert!(
        e.len() == 2
            && e[0].contains("field `axis[0].values`")
            && e[1].contains("field `axis[1].values`"),
        "{e:?}"
    );
    let e = errors(
        "no-values.toml",
        &format!(
            "name = \"s\"\nbase = \"{}\"\n[[axis]]\nfield = \"load.mass_kg\"\n",
            scene.display()
        ),
    );
    assert!(
        e.len() == 1 && e[0].contains("missing field `values`") && !e[0].contains("written as"),
        "{e:?}"
    );
}

/// Writes `text` to `file`, has `ahcsim check` refuse it (exit 2); its stderr.
fn check_refused(file: &std::path::Path, text: &str) -> String {
    std::fs::write(file, text).unwrap();
    refused(&Command::new(bin()).arg("check").arg(file).output().unwrap())
}
