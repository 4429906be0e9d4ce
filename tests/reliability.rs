//! Runs that cannot finish: numerical blow-up, injected NaN, Ctrl-C. Each stops
//! with a diagnostic, keeps what it wrote (valid, marked incomplete) and never
//! writes non-finite numbers as results.

use std::process::{Command, Stdio};
use std::time::Duration;

use ahcsim::env::vessel::ShipMotion;
use ahcsim::model::flexible::FlexibleSim;
use rapier3d_f64::math::Vector;

use crate::common::{bin, root, scene};

fn check_incomplete(dir: &std::path::Path, want: &str) {
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "incomplete");
    assert!(
        json["error"].as_str().unwrap().contains(want),
        "{}",
        json["error"]
    );
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("time_s,"));
    let mut rows = 0;
    for l in lines {
        rows += 1;
        for v in l.split(',') {
            let x: f64 = v.parse().unwrap();
            assert!(x.is_finite(), "non-finite value in the written series: {l}");
        }
    }
    assert!(rows >= 1);
}

/// A chain rapier's joints cannot hold (50 segments, dt 0.05 s, one substep: within
/// the preflight's segments-per-iteration rule, so only the dynamics show it) stops
/// at once with exit code 3 and a diagnostic naming time, body and remedy.
#[test]
fn a_run_that_goes_unstable_stops_with_a_diagnostic() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenes/bare/line-1000m-still.toml"))
        .unwrap()
        .replace(
            "dt_s = 0.002",
            "dt_s = 0.05\nline_solver = \"rapier\"\nsubsteps = 1",
        );
    assert!(text.contains("dt_s = 0.05") && text.contains("substeps = 1"));
    let scene = dir.path().join("unstable.toml");
    std::fs::write(&scene, text).unwrap();
    let out_dir = dir.path().join("run");
    let out = Command::new(bin())
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    for want in [
        "numerical trouble at t =",
        "rope joint",
        "increase simulation.substeps",
    ] {
        assert!(err.contains(want), "{err}");
    }
    assert!(
        out.stdout.is_empty(),
        "printed results: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    check_incomplete(&out_dir, "numerical trouble");
}

/// A NaN injected into one segment is caught in the same step, naming it.
#[test]
fn injected_nan_is_caught_within_one_step() {
    let s = scene("scenes/bare/line-1000m-still.toml");
    let motion = ShipMotion::calm();
    let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let body = sim.rig.segments[7].body;
    let p = sim.rig.world.bodies[body].translation();
    sim.rig.world.bodies[body].set_translation(Vector::new(f64::NAN, p.y, p.z), true);
    let e = sim.step().unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 3);
    let t = format!("t = {:.4} s", 11.0 * s.simulation.dt_s);
    assert!(msg.contains(&t), "{msg} (want {t})");
    assert!(msg.contains("rope segment"), "{msg}");
}

/// The diagnostic names the solver the scene uses and that solver's settings:
/// a NaN in a line solved by the implicit chain or the generalized-α solve
/// does not send the user to rapier's substeps (it used to), and one in
/// rapier's joints does.
#[test]
fn a_stop_names_the_solver_in_use() {
    use ahcsim::input::LineSolver;
    for (rel, solver, want, not) in [
        (
            "scenes/bare/line-1000m-heave-direct.toml",
            None,
            "implicit line solve",
            "substeps",
        ),
        (
            "scenes/bare/line-1000m-still.toml",
            None,
            "generalized-α line solve",
            "substeps",
        ),
        (
            "scenes/bare/line-1000m-still.toml",
            Some(LineSolver::Rapier),
            "increase simulation.substeps",
            "implicit",
        ),
    ] {
        let mut s = scene(rel);
        if let Some(l) = solver {
            s.simulation.line_solver = l;
        }
        let motion = ShipMotion::calm();
        let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let body = sim.rig.segments[3].body;
        let p = sim.rig.world.bodies[body].translation();
        sim.rig.world.bodies[body].set_translation(Vector::new(p.x, f64::NAN, p.z), true);
        let msg = sim.step().unwrap_err().to_string();
        assert!(msg.contains(want) && !msg.contains(not), "{rel}: {msg}");
    }
}

/// SIGINT to a running `ahcsim run`: it finishes the step, writes the CSV, the
/// summary (incomplete) and the recording, and exits 130.
#[test]
fn sigint_stops_a_run_and_keeps_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("run");
    let rrd = dir.path().join("run.rrd");
    let child = Command::new(bin())
        .arg("run")
        .arg(root().join("scenes/paper/table5-level3-55kN-1000m-ahc-off.toml"))
        .arg("--out")
        .arg(&out_dir)
        .arg("--record")
        .arg(&rrd)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(2500));
    let out = crate::common::signal_and_wait(child, "INT");
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted at t ="));
    check_incomplete(&out_dir, "interrupted");
    assert!(std::fs::metadata(&rrd).unwrap().len() > 10_000);
    assert!(!rrd.with_extension("rrd.partial").exists());
}

/// SIGINT to a long `sea-record --search`: it stops between seeds, exits 130
/// and writes nothing (the search had no check of Ctrl-C and ran on).
#[test]
fn sigint_stops_a_seed_search_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sea.csv");
    let child = Command::new(bin())
        .args(["sea-record", "--hs", "1", "--search", "100000000"])
        .args(["--target-min", "-0.8", "--target-max", "0.7", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let done = crate::common::signal_and_wait(child, "INT");
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(
        err.contains("seed search stopped") && err.contains("nothing was written"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// The converged tension as the chain gets long with rapier's joints: a still
/// 1000 m line cut into 50 and 200 segments holds its static top tension
/// within 2 % at 8 substeps; cut into 1000 the solver cannot hold it, and the run stops within its
/// first steps saying so instead of reporting the unconverged tension (it used to
/// finish 2000 segments "complete" at 13× the static tension). With 16 substeps
/// × 4 PGS iterations (the bench's setting) 1000 segments hold it within 2 %.
#[test]
fn converged_tension_or_a_stop_as_the_chain_gets_long() {
    for (n, pgs) in [(50usize, 1u32), (200, 1), (1000, 1), (1000, 4)] {
        let mut s = scene("scenes/bare/line-1000m-still.toml");
        s.simulation.line_solver = ahcsim::input::LineSolver::Rapier;
        s.simulation.substeps = 8;
        if pgs > 1 {
            s.simulation.substeps = 16;
            s.simulation.pgs_iterations = pgs;
        }
        let seg = s.rope.length_m / n as f64;
        s.rope.segments.fine_length_m = seg;
        s.rope.segments.coarse_length_m = seg;
        s.simulation.duration_s = 1.0;
        let motion = ShipMotion::calm();
        let mut sim = FlexibleSim::from_scene(&s, &motion).unwrap();
        // Independent of the rig's prestretch numbers.
        let statics = crate::common::static_top_n(&s);
        let mut mean = 0.0;
        let mut result = Ok(());
        for k in 0..500 {
            result = sim.step();
            if result.is_err() {
                break;
            }
            if k >= 400 {
                mean += sim.rig.axial(0).tension_n / 100.0;
            }
        }
        if n <= 200 || pgs > 1 {
            assert!(result.is_ok(), "{n} segments: {result:?}");
            assert!(
                (mean / statics - 1.0).abs() < 0.02,
                "{n}: {mean} vs {statics}"
            );
        } else {
            let e = result
                .expect_err("1000 segments at 8 substeps ran on")
                .to_string();
            assert!(
                e.contains("not converging") && e.contains("1000 segments"),
                "{e}"
            );
            assert!(sim.steps <= 25, "stopped only at step {}", sim.steps);
        }
    }
}

/// The seabed (`simulation.water_depth_m`) on both models: the preflight's
/// refusal of a seabed above the load at rest names the load's bottom there
/// (exit 2); a seabed 0.3 m below it, which the load heaves through, stops the
/// run (exit 3) naming the seabed, its files kept and marked incomplete; one
/// 20 m below it, which the load never reaches, changes nothing: the same
/// timeseries.csv byte for byte as without a depth. The heaving bare line
/// (flexible, generalized-α, 0.5 m at 5 s) and the Table 2 rigid scene (the
/// ship heaving about ±1 m under B).
#[test]
fn a_load_that_reaches_the_seabed_stops_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let assets = root().join("assets");
    for (rel, cut) in [
        (
            "scenes/bare/line-1000m-heave-direct.toml",
            ("duration_s = 120.0", "duration_s = 30.0"),
        ),
        (
            "scenes/paper/table2-level3-rigid.toml",
            ("duration_s = 600.0", "duration_s = 120.0"),
        ),
    ] {
        let base = std::fs::read_to_string(root().join(rel))
            .unwrap()
            .replace("../../assets", assets.to_str().unwrap())
            .replace(cut.0, cut.1)
            .replace(
                "line_solver = \"direct\"",
                "line_solver = \"generalized-alpha\"",
            );
        assert!(base.contains(cut.1), "{rel}");
        let with_depth = |d: f64| {
            base.replace(
                "water_density_kg_m3 = 1025.0",
                &format!("water_density_kg_m3 = 1025.0\nwater_depth_m = {d}"),
            )
        };
        let run = |name: &str, text: &str| {
            let scene = dir.path().join(format!("{name}.toml"));
            std::fs::write(&scene, text).unwrap();
            let out = dir.path().join(name);
            let o = Command::new(bin())
                .arg("run")
                .arg(&scene)
                .arg("--out")
                .arg(&out)
                .output()
                .unwrap();
            (o, out)
        };
        // The load's bottom at rest, from the preflight's refusal of a 1 m deep sea.
        let (o, out) = run("shallow", &with_depth(1.0));
        assert_eq!(o.status.code(), Some(2), "{rel}");
        assert!(!out.exists(), "{rel}: wrote {}", out.display());
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        let at = err
            .find("load's bottom at rest (z = ")
            .unwrap_or_else(|| panic!("{rel}: {err}"));
        let bottom: f64 = err[at + 27..].split(" m").next().unwrap().parse().unwrap();
        assert!(bottom < -990.0 && bottom > -1010.0, "{rel}: {bottom}");

        let (o, out) = run("reached", &with_depth(-bottom + 0.3));
        assert_eq!(
            o.status.code(),
            Some(3),
            "{rel}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("the load reached the seabed"), "{rel}: {err}");
        // In the run, not at its start (which the preflight checks).
        let at = err.find("at t = ").expect("a time");
        let t: f64 = err[at + 7..].split(' ').next().unwrap().parse().unwrap();
        assert!(t > 0.5, "{rel}: stopped at {t} s");
        check_incomplete(&out, "reached the seabed");

        let (o, clear) = run("clear", &with_depth(-bottom + 20.0));
        assert!(
            o.status.success(),
            "{rel}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let (o, none) = run("none", &base);
        assert!(o.status.success(), "{rel}");
        let csv = |d: &std::path::Path| std::fs::read(d.join("timeseries.csv")).unwrap();
        assert!(
            csv(&clear) == csv(&none),
            "{rel}: the depth changed the run"
        );
    }
}
