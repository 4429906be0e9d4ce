//! Rigid-rope model (§2) against pendulum theory, statics and energy.

use std::f64::consts::PI;

use ahcsim::env::vessel::ShipMotion;

use crate::common::{CALM_RIGID, rel, scene, scene_from, up_crossings};

fn with(edits: &[(&str, &str)]) -> ahcsim::Scene {
    let mut text = CALM_RIGID.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let dir = tempfile::tempdir().unwrap();
    scene_from(&text, dir.path()).unwrap()
}

fn swing_period(s: &ahcsim::Scene) -> f64 {
    let (series, err) = ahcsim::model::run::run(s, &ShipMotion::calm());
    assert!(err.is_none());
    let t = series.column("time_s").unwrap();
    let b = series.column("swing_angle_rad").unwrap();
    let ups = up_crossings(t, b);
    assert!(ups.len() >= 3, "{} crossings", ups.len());
    (ups.last().unwrap() - ups[0]) / (ups.len() - 1) as f64
}

/// No buoyancy, no added mass, no drag: the simple pendulum, T = 2π√(l/g); 0.5 %
/// is the tolerance (the amplitude correction at 2° is 8e-5).
#[test]
fn small_swing_period_is_simple_pendulum() {
    let s = with(&[
        ("duration_s = 10.0", "duration_s = 400.0"),
        ("volume_m3 = 3.375", "volume_m3 = 0.0"),
        ("drag_coefficient_x = 1.53", "drag_coefficient_x = 0.0"),
        ("dt_s = 0.01", "dt_s = 0.01\ninitial_swing_deg = 2.0"),
        ("[rope]", "[rope]\nnormal_drag_coefficient = 0.0"),
    ]);
    let t = swing_period(&s);
    let expect = 2.0 * PI * (1000.0f64 / 9.81).sqrt();
    assert!(rel(t, expect) < 0.005, "{t} vs {expect}");
}

/// With buoyancy and added mass: T = 2π√((m+A)·l / ((m − ρV)·g)).
#[test]
fn swing_period_with_buoyancy_and_added_mass() {
    let s = with(&[
        ("duration_s = 10.0", "duration_s = 600.0"),
        ("drag_coefficient_x = 1.53", "drag_coefficient_x = 0.0"),
        (
            "drag_area_z_m2 = 7.07",
            "drag_area_z_m2 = 7.07\nadded_mass_coefficient = 0.69",
        ),
        ("dt_s = 0.01", "dt_s = 0.01\ninitial_swing_deg = 2.0"),
        ("[rope]", "[rope]\nnormal_drag_coefficient = 0.0"),
    ]);
    let (m, a, d): (f64, f64, f64) = (9071.62, 0.69 * 1025.0 * 3.375, 1025.0 * 3.375);
    let expect = 2.0 * PI * ((m + a) * 1000.0 / ((m - d) * 9.81)).sqrt();
    let t = swing_period(&s);
    assert!(rel(t, expect) < 0.005, "{t} vs {expect}");
}

/// At rest the tension is the submerged weight (m − ρV)·g (0.1 %).
#[test]
fn static_tension_is_submerged_weight() {
    let s = with(&[]);
    let (series, _) = ahcsim::model::run::run(&s, &ShipMotion::calm());
    let w = (9071.62 - 1025.0 * 3.375) * 9.81;
    for &f in series.column("rope_tension_n").unwrap() {
        assert!(rel(f, w) < 1e-3, "{f} vs {w}");
    }
}

/// Mechanical energy ½(m+A)|v|² + (m − ρV)g·z of a swinging load in still water
/// never grows, and drag removes most of it.
#[test]
fn drag_dissipates_energy() {
    let s = with(&[
        ("duration_s = 10.0", "duration_s = 300.0"),
        ("dt_s = 0.01", "dt_s = 0.01\ninitial_swing_deg = 10.0"),
    ]);
    let (series, _) = ahcsim::model::run::run(&s, &ShipMotion::calm());
    let c = |n| series.column(n).unwrap();
    let (vx, vz, z) = (
        c("load_velocity_x_m_s"),
        c("load_velocity_z_m_s"),
        c("load_displacement_z_m"),
    );
    let wet = (9071.62 - 1025.0 * 3.375) * 9.81;
    let e: Vec<f64> = (0..vx.len())
        .map(|i| 0.5 * 9071.62 * (vx[i] * vx[i] + vz[i] * vz[i]) + wet * z[i])
        .collect();
    for i in 1..e.len() {
        assert!(
            e[i] <= e[i - 1] + 1e-6 * e[0].abs(),
            "energy grew at sample {i}"
        );
    }
    assert!(
        e[e.len() - 1] < 0.5 * e[0],
        "{} of {}",
        e[e.len() - 1],
        e[0]
    );
}

/// The paper's level-3 Table 2 scene: the load follows B on the rigid rope, and
/// ideal AHC cancels the load's heave.
#[test]
fn ideal_ahc_cancels_load_heave_in_the_rigid_model() {
    let off = scene("scenes/paper/table2-level3-rigid.toml");
    let mut on = off.clone();
    on.ahc.mode = ahcsim::input::AhcMode::Ideal;
    on.simulation.duration_s = 120.0;
    let mut off = off;
    off.simulation.duration_s = 120.0;
    let m = ShipMotion::from_scene(&off).unwrap();
    let range = |s: &ahcsim::Scene| {
        let (series, err) = ahcsim::model::run::run(s, &m);
        assert!(err.is_none());
        let z = series.column("load_displacement_z_m").unwrap();
        z.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - z.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let (r_off, r_on) = (range(&off), range(&on));
    assert!(r_off > 0.5, "{r_off}");
    assert!(r_on < 0.01 * r_off, "{r_on} vs {r_off}");
}
