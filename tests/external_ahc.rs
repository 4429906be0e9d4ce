//! `ahc.mode = "external"` (the Python package's controller coupling): a run
//! stepped with the payout and speed the controller is given (what ideal AHC
//! pays out) gives ideal AHC's rows bit for bit; the command line refuses it.

use ahcsim::control::AhcMode;
use ahcsim::model::stepper::Stepper;

use crate::common::{root, scene};

const SCENE: &str = "scenes/paper/table5-level3-25kN-1000m-ahc-on.toml";

#[test]
fn external_command_of_b_heave_gives_ideal_ahc_rows_bit_for_bit() {
    let mut ideal = scene(SCENE);
    ideal.simulation.duration_s = 4.0;
    assert_eq!(ideal.ahc.mode, AhcMode::Ideal);
    let mut ext = ideal.clone();
    ext.ahc.mode = AhcMode::External;
    let mut a = Stepper::new(&ideal).unwrap();
    let mut b = Stepper::new(&ext).unwrap();
    let col = |s: &Stepper, name: &str| s.columns().iter().position(|c| c.0 == name).unwrap();
    let (zc, vc, pc) = (
        col(&a, "b_heave_m"),
        col(&a, "b_heave_velocity_m_s"),
        col(&a, "payout_m"),
    );
    // Held at 0 (the drum held) until commanded: the rope hangs under B's heave.
    let r0 = b.row();
    assert_eq!((r0[pc], r0[col(&b, "payout_speed_m_s")]), (0.0, 0.0));
    assert!(r0[zc].abs() > 1e-3, "B does not heave at t = 0: {}", r0[zc]);
    // The payout at t = 0: B's heave then, as ideal AHC's start.
    b.set_ahc_start(r0[zc], r0[vc]).unwrap();
    let (mut moved, mut steps) = (0.0f64, 0);
    while b.steps() < 2000 {
        let (ra, rb) = (a.row(), b.row());
        let same = ra.iter().zip(&rb).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same, "step {}: ideal {ra:?}\nexternal {rb:?}", b.steps());
        moved = moved.max(ra[pc].abs());
        let inp = b.ahc_input().unwrap();
        assert_eq!(
            inp.time_s,
            ahcsim::observe::output_time((b.steps() + 1) as f64 * b.dt_s())
        );
        b.set_ahc_command(inp.b_heave_m, inp.b_heave_rate_m_s)
            .unwrap();
        a.step().unwrap();
        b.step().unwrap();
        // The input was B's heave where the step ended.
        let r = b.row();
        assert_eq!(
            (r[0], r[zc], r[vc]),
            (inp.time_s, inp.b_heave_m, inp.b_heave_rate_m_s)
        );
        steps += 1;
    }
    assert_eq!(steps, 2000);
    assert!(moved > 0.05, "the payout hardly moves: {moved} m");
}

#[test]
fn external_command_is_held_and_refused_in_other_modes() {
    let mut s = scene(SCENE);
    s.simulation.duration_s = 1.0;
    let mut ideal = Stepper::new(&s).unwrap();
    let e = ideal.set_ahc_command(0.1, 0.0).unwrap_err().to_string();
    assert!(e.contains("ahc.mode = \"external\""), "{e}");
    s.ahc.mode = AhcMode::External;
    let mut ext = Stepper::new(&s).unwrap();
    let p = ext
        .columns()
        .iter()
        .position(|c| c.0 == "payout_m")
        .unwrap();
    ext.step().unwrap();
    assert!(
        ext.set_ahc_start(0.1, 0.0).is_err(),
        "only before the first step"
    );
    ext.set_ahc_command(0.25, 0.5).unwrap();
    assert!(ext.set_ahc_command(f64::NAN, 0.0).is_err());
    ext.advance_to(0.01).unwrap();
    let r = ext.row();
    // Held over the steps; the acceleration is the speed's jump over the step it took.
    assert_eq!((r[p], r[p + 1]), (0.25, 0.5));
    assert_eq!(r[p + 2], 0.0);
    let rigid = scene("scenes/paper/table2-level3-rigid.toml");
    assert!(Stepper::new(&rigid).unwrap().ahc_input().is_none());
}

#[test]
fn the_command_line_refuses_an_external_mode_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = root().join("tests/fixtures/ahc-external-flexible.toml");
    let out_dir = dir.path().join("run");
    for args in [
        vec!["check".as_ref(), scene.as_os_str()],
        vec![
            "run".as_ref(),
            scene.as_os_str(),
            "--out".as_ref(),
            out_dir.as_os_str(),
        ],
    ] {
        let out = crate::common::ahcsim(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("ahc.mode") && err.contains("a command-line run has none"),
            "{err}"
        );
    }
    assert!(!out_dir.exists());
}

#[test]
fn a_sweep_of_an_external_mode_scene_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let base = root().join(SCENE);
    let sweep = dir.path().join("sweep.toml");
    let text = format!(
        "name = \"ext\"\nbase = {:?}\nduration_s = 1.0\n\n[[axis]]\nfield = \"ahc.mode\"\n\
         values = [\"ideal\", \"external\"]\n",
        base.display().to_string()
    );
    std::fs::write(&sweep, text).unwrap();
    let out_dir = dir.path().join("out");
    let out = crate::common::ahcsim(&[
        "sweep".as_ref(),
        sweep.as_os_str(),
        "--out".as_ref(),
        out_dir.as_os_str(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("ahc.mode") && err.contains("command-line run"),
        "{err}"
    );
    assert!(!out_dir.exists());
}
