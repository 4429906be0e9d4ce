//! Data safety: no user file is moved or overwritten, no output folder is lost,
//! an interrupted or killed run is never counted as done, and what a killed run
//! leaves is cleaned up by the next one (README, "What survives an interrupt").

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{assert_ok, bin, root};

/// A short, valid rigid scene (2 s at the paper's step).
fn short_scene(dir: &Path) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml"))
            .unwrap();
    let text = text.replacen("duration_s = 600.0", "duration_s = 2.0", 1);
    assert!(text.contains("duration_s = 2.0"));
    let p = dir.join("short.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run_in(cwd: &Path, args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(bin())
        .current_dir(cwd)
        .args(args)
        .output()
        .unwrap()
}

/// `ahcsim run SCENE --out OUT` in `cwd`.
fn run_to(cwd: &Path, scene: &Path, out: &Path) -> std::process::Output {
    run_in(
        cwd,
        &[
            "run".as_ref(),
            scene.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
    )
}

/// Names in `dir` that start with a dot (hidden temporary folders).
fn hidden(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn out_onto_an_existing_file_is_refused_and_the_file_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = short_scene(tmp.path());
    let file = tmp.path().join("notes.txt");
    std::fs::write(&file, "my notes").unwrap();
    let out = run_to(tmp.path(), &scene, &file);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("field `--out`") && err.contains("existing file"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "my notes");
    assert!(hidden(tmp.path()).is_empty(), "{:?}", hidden(tmp.path()));
}

#[test]
fn out_into_a_folder_of_other_files_is_refused_and_they_are_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = short_scene(tmp.path());
    let dir = tmp.path().join("project");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("report.docx"), "draft").unwrap();
    let out = run_to(tmp.path(), &scene, &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("report.docx"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("report.docx")).unwrap(),
        "draft"
    );
    // A user's own files under the names a run writes (a measured
    // timeseries.csv, notes in summary.md) are not an earlier run: kept.
    for name in ["timeseries.csv", "summary.md"] {
        let mine = tmp.path().join(format!("mine-{name}"));
        std::fs::create_dir(&mine).unwrap();
        std::fs::write(mine.join(name), "time_s,heave_m\n0,1\n").unwrap();
        let out = run_to(tmp.path(), &scene, &mine);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains(name) && err.contains("no summary.json"),
            "{err}"
        );
        assert_eq!(
            std::fs::read_to_string(mine.join(name)).unwrap(),
            "time_s,heave_m\n0,1\n"
        );
        assert_eq!(std::fs::read_dir(&mine).unwrap().count(), 1);
    }
    // An earlier run folder is replaced, as the README says.
    let run = tmp.path().join("run");
    for _ in 0..2 {
        let out = run_to(tmp.path(), &scene, &run);
        assert_ok(&out);
    }
    assert!(run.join("summary.json").is_file());
}

#[test]
fn out_dot_and_dotdot_are_refused_before_running() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("work");
    std::fs::create_dir(&work).unwrap();
    let scene = short_scene(tmp.path());
    for out_arg in [".", "..", "../work", "sub/.."] {
        let t0 = Instant::now();
        let out = run_in(
            &work,
            &[
                "run".as_ref(),
                scene.as_os_str(),
                "--out".as_ref(),
                out_arg.as_ref(),
            ],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--out {out_arg}: {err}");
        assert!(err.contains("field `--out`"), "--out {out_arg}: {err}");
        assert!(out.stdout.is_empty(), "--out {out_arg}: printed results");
        // Refused before the dynamics: nothing in the work folder.
        assert_eq!(
            std::fs::read_dir(&work).unwrap().count(),
            0,
            "--out {out_arg}"
        );
        assert!(t0.elapsed() < Duration::from_secs(30));
    }
}

/// A scene refused at input (here its record is only a header) leaves no
/// `runs/` folder behind when the run folder is the default one.
#[test]
fn a_refused_scene_leaves_no_default_runs_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = root().join("tests/bad_scenes/bare-record-header-only.toml");
    let out = run_in(tmp.path(), &["run".as_ref(), bad.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

/// Polls until `cond` holds (at most 120 s).
fn wait_for(what: &str, cond: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !cond() {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// SIGKILL during `run` keeps the earlier run folder whole; the hidden folder the
/// killed run was writing is removed by the next run of the same folder.
#[test]
fn a_killed_run_keeps_the_earlier_folder_and_its_leftovers_are_removed() {
    let tmp = tempfile::tempdir().unwrap();
    let short = short_scene(tmp.path());
    let out_dir = tmp.path().join("out");
    assert_ok(&run_to(tmp.path(), &short, &out_dir));
    let before = std::fs::read(out_dir.join("timeseries.csv")).unwrap();
    let long = root().join("scenes/paper/table5-level3-55kN-1000m-ahc-off.toml");
    let mut child = Command::new(bin())
        .current_dir(tmp.path())
        .arg("run")
        .arg(&long)
        .arg("--out")
        .arg(&out_dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let tmp_dir = tmp.path().join(format!(".out.tmp-{}", child.id()));
    wait_for("the run's hidden folder", || {
        tmp_dir
            .join("timeseries.csv")
            .metadata()
            .is_ok_and(|m| m.len() > 1000)
    });
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(tmp_dir.is_dir(), "the killed run left nothing to clean");
    assert_eq!(
        std::fs::read(out_dir.join("timeseries.csv")).unwrap(),
        before
    );
    assert_ok(&run_to(tmp.path(), &short, &out_dir));
    assert!(hidden(tmp.path()).is_empty(), "{:?}", hidden(tmp.path()));
}

/// A sweep of three rigid runs of 300 s, one thread, in `dir`.
fn sweep_file(dir: &Path) -> PathBuf {
    let p = dir.join("sweep.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"safety\"\nbase = \"{}\"\nduration_s = 300.0\nseeds = [1, 2, 3]\n",
            root()
                .join("scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml")
                .display()
        ),
    )
    .unwrap();
    p
}

fn result_lines(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("results.jsonl"))
        .unwrap_or_default()
        .lines()
        .filter(|l| l.ends_with('}'))
        .map(str::to_string)
        .collect()
}

/// Ctrl-C (SIGINT) and SIGKILL in the middle of a sweep: the run in flight is
/// not written as a result (it used to be, "incomplete", and `--resume` then
/// counted it as done with a truncated tension maximum); the summary tables are
/// not left beside partial results; `--resume` runs what is missing and gives
/// the same bytes as the uninterrupted sweep.
#[test]
fn an_interrupted_sweep_resumes_to_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = sweep_file(tmp.path());
    let plain = tmp.path().join("plain");
    let sweep = |out: &Path, extra: &[&str]| {
        let mut c = Command::new(bin());
        c.arg("sweep")
            .arg(&spec)
            .arg("--out")
            .arg(out)
            .args(["--threads", "1"]);
        c.args(extra);
        c
    };
    assert_ok(&sweep(&plain, &[]).output().unwrap());
    let reference = std::fs::read(plain.join("summary.csv")).unwrap();
    for signal in ["INT", "KILL"] {
        let out = tmp.path().join(signal);
        let child = sweep(&out, &[])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        wait_for("the first result", || !result_lines(&out).is_empty());
        let sent = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let done = child.wait_with_output().unwrap();
        let lines = result_lines(&out);
        assert!(
            lines.len() < 3,
            "{signal}: the sweep finished before the signal"
        );
        for l in &lines {
            assert!(l.contains("\"status\":\"complete\""), "{signal}: {l}");
        }
        if signal == "INT" {
            let err = String::from_utf8_lossy(&done.stderr);
            assert_eq!(done.status.code(), Some(130), "{err}");
            assert!(err.contains("--resume"), "{err}");
        }
        assert!(
            !out.join("summary.csv").exists(),
            "{signal}: a summary of partial results"
        );
        let resumed = sweep(&out, &["--resume"]).output().unwrap();
        assert_ok(&resumed);
        assert_eq!(
            std::fs::read(out.join("summary.csv")).unwrap(),
            reference,
            "{signal}: the resumed sweep differs"
        );
        assert_eq!(result_lines(&out).len(), 3);
    }
}

/// `--resume` on a results file an earlier version wrote with an interrupted run
/// in it runs that run again instead of counting it.
#[test]
fn resume_reruns_a_run_recorded_as_interrupted() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = sweep_file(tmp.path());
    let std_text = std::fs::read_to_string(&spec)
        .unwrap()
        .replace("duration_s = 300.0", "duration_s = 5.0");
    std::fs::write(&spec, std_text).unwrap();
    let a = tmp.path().join("a");
    let run = |out: &Path, resume: bool| {
        let mut c = Command::new(bin());
        c.arg("sweep").arg(&spec).arg("--out").arg(out);
        if resume {
            c.arg("--resume");
        }
        c.output().unwrap()
    };
    assert_ok(&run(&a, false));
    let reference = std::fs::read(a.join("summary.csv")).unwrap();
    // Mark run 1 as an old build's interrupted, truncated result.
    let lines: Vec<String> = result_lines(&a)
        .into_iter()
        .map(|l| {
            if l.starts_with("{\"run\":1,") {
                l.replace("\"status\":\"complete\"", "\"status\":\"incomplete\"")
                    .replace(
                        "\"error\":null",
                        "\"error\":\"interrupted at t = 1.0000 s; the outputs so far are written and marked incomplete\"",
                    )
            } else {
                l
            }
        })
        .collect();
    assert!(lines.iter().any(|l| l.contains("interrupted at t")));
    std::fs::write(a.join("results.jsonl"), lines.join("\n") + "\n").unwrap();
    let out = run(&a, true);
    assert_ok(&out);
    assert!(String::from_utf8_lossy(&out.stderr).contains("was interrupted; it runs again"));
    assert_eq!(std::fs::read(a.join("summary.csv")).unwrap(), reference);
}

/// Files other commands write are not overwritten either: `plot --out` onto a
/// file that is not one of its plots (a plot of ours, whatever its name, may be
/// drawn again), `sea-record --out` onto a file it did not
/// write; `--record` into a folder that does not exist or into the run folder
/// (which the run replaces) is refused before the run; `--out DIR/.` is `DIR`.
#[test]
fn other_outputs_overwrite_nothing_of_the_users() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = short_scene(tmp.path());
    let run = tmp.path().join("run");
    assert_ok(&run_to(tmp.path(), &scene, &run));
    let photo = tmp.path().join("photo.png");
    std::fs::write(&photo, "not a plot").unwrap();
    let out = run_in(
        tmp.path(),
        &[
            "plot".as_ref(),
            run.as_os_str(),
            "--out".as_ref(),
            photo.as_os_str(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&photo).unwrap(), "not a plot");
    // A PNG of another program is refused and kept, a folder named as a PNG too;
    // a plot of ours under the user's own name is drawn over (its Software text).
    let other = tmp.path().join("other.png");
    image::RgbImage::new(2, 2).save(&other).unwrap();
    let kept = std::fs::read(&other).unwrap();
    let folder = tmp.path().join("folder.png");
    std::fs::create_dir(&folder).unwrap();
    let mine = tmp.path().join("mine.png");
    for (target, code) in [(&other, 2), (&folder, 2), (&mine, 0), (&mine, 0)] {
        let out = run_in(
            tmp.path(),
            &[
                "plot".as_ref(),
                run.as_os_str(),
                "--out".as_ref(),
                target.as_os_str(),
            ],
        );
        assert_eq!(
            out.status.code(),
            Some(code),
            "{}: {out:?}",
            target.display()
        );
    }
    assert_eq!(std::fs::read(&other).unwrap(), kept);
    // Into a folder that does not exist: an input error before any work (it
    // was an I/O error, exit 1, after the drawing or the record).
    let nowhere = tmp.path().join("no-such-folder");
    let plot_there = nowhere.join("x.png");
    let record_there = nowhere.join("sea.csv");
    for args in [
        vec![
            "plot".as_ref(),
            run.as_os_str(),
            "--out".as_ref(),
            plot_there.as_os_str(),
        ],
        vec![
            "sea-record".as_ref(),
            "--hs".as_ref(),
            "1".as_ref(),
            "--out".as_ref(),
            record_there.as_os_str(),
        ],
    ] {
        let out = run_in(tmp.path(), &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("--out") && err.contains("does not exist"),
            "{err}"
        );
    }
    assert!(!nowhere.exists());
    // A user's own file under the default plot's name in a folder that is not an
    // output of ours is refused (the default path was not checked).
    let theirs = tmp.path().join("measured");
    std::fs::create_dir(&theirs).unwrap();
    std::fs::copy(run.join("timeseries.csv"), theirs.join("timeseries.csv")).unwrap();
    std::fs::write(theirs.join("time_histories.png"), "my notes").unwrap();
    let out = run_in(tmp.path(), &["plot".as_ref(), theirs.as_os_str()]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert_eq!(
        std::fs::read_to_string(theirs.join("time_histories.png")).unwrap(),
        "my notes"
    );
    assert!(folder.is_dir() && image::open(&mine).is_ok());
    // The default plot lands in the run folder, and the folder can be run again.
    assert_ok(&run_in(tmp.path(), &["plot".as_ref(), run.as_os_str()]));
    assert!(run.join("time_histories.png").is_file());
    assert_ok(&run_to(tmp.path(), &scene, &run));

    let mine = tmp.path().join("mine.csv");
    std::fs::write(&mine, "time_s,heave_m\n0,0\n").unwrap();
    let out = run_in(
        tmp.path(),
        &[
            "sea-record".as_ref(),
            "--out".as_ref(),
            mine.as_os_str(),
            "--hs".as_ref(),
            "0.9".as_ref(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&mine).unwrap(),
        "time_s,heave_m\n0,0\n"
    );
    let made = tmp.path().join("gen.csv");
    for _ in 0..2 {
        let out = run_in(
            tmp.path(),
            &[
                "sea-record".as_ref(),
                "--out".as_ref(),
                made.as_os_str(),
                "--hs".as_ref(),
                "0.9".as_ref(),
            ],
        );
        assert_ok(&out);
    }

    // The recording named as the run folder itself is refused before the run
    // (it was written, then the folder refused, exit 1).
    let same = tmp.path().join("same.rrd");
    for rrd in [
        tmp.path().join("no/such/dir/x.rrd"),
        run.join("x.rrd"),
        same.clone(),
    ] {
        let other = tmp.path().join("other");
        let out_dir = if rrd.starts_with(&run) {
            run.clone()
        } else if rrd == same {
            same.clone()
        } else {
            other.clone()
        };
        let out = run_in(
            tmp.path(),
            &[
                "run".as_ref(),
                scene.as_os_str(),
                "--out".as_ref(),
                out_dir.as_os_str(),
                "--record".as_ref(),
                rrd.as_os_str(),
            ],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", rrd.display());
        assert!(err.contains("field `--record`"), "{err}");
        assert!(!other.exists() && !same.exists());
    }
    let dotted = tmp.path().join("run/.");
    assert_ok(&run_to(tmp.path(), &scene, &dotted));
    assert!(hidden(tmp.path()).is_empty() && hidden(&run).is_empty());
}

/// SIGTERM (a batch system's time limit, `timeout`) stops a run as Ctrl-C does:
/// the step finishes, the folder is written marked incomplete, exit 130, and no
/// hidden folder is left.
#[test]
fn sigterm_stops_a_run_like_ctrl_c() {
    let tmp = tempfile::tempdir().unwrap();
    let out_dir = tmp.path().join("run");
    let child = Command::new(bin())
        .current_dir(tmp.path())
        .arg("run")
        .arg(root().join("scenes/paper/table5-level3-55kN-1000m-ahc-off.toml"))
        .arg("--out")
        .arg(&out_dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let tmp_dir = tmp.path().join(format!(".run.tmp-{}", child.id()));
    wait_for("the run's hidden folder", || {
        tmp_dir
            .join("timeseries.csv")
            .metadata()
            .is_ok_and(|m| m.len() > 1000)
    });
    let out = crate::common::signal_and_wait(child, "TERM");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    let json = std::fs::read_to_string(out_dir.join("summary.json")).unwrap();
    assert!(json.contains("\"status\": \"incomplete\""), "{json}");
    assert!(hidden(tmp.path()).is_empty(), "{:?}", hidden(tmp.path()));
}
