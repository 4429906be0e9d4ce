//! The trends Xie et al. (2023) state, checked on 60 s of the paper scenes
//! (flexible rope, realistic AHC unless said): a heavier load gives a larger rope
//! tension; the level 4 sea moves the load more than level 3; AHC cuts the load's
//! displacement.

use ahcsim::Scene;
use ahcsim::env::vessel::ShipMotion;
use ahcsim::input::AhcMode;

use crate::common::{range, scene};

fn run(level: u8, mass_kg: f64, ahc: AhcMode) -> ahcsim::observe::TimeSeries {
    let mut s: Scene = scene(&format!(
        "scenes/paper/table5-level{level}-55kN-1000m-ahc-on.toml"
    ));
    s.simulation.duration_s = 60.0;
    s.load.mass_kg = mass_kg;
    s.ahc.mode = ahc;
    let motion = ShipMotion::from_scene(&s).unwrap();
    let (series, err) = ahcsim::model::run::run(&s, &motion);
    assert!(err.is_none(), "{err:?}");
    series
}

#[test]
fn heavier_load_larger_tension() {
    let t: Vec<f64> = [6010.4, 9071.62, 12132.84]
        .iter()
        .map(|&m| run(3, m, AhcMode::Realistic).stats()["rope_tension_n"].max)
        .collect();
    assert!(t[0] < t[1] && t[1] < t[2], "peak tensions {t:?}");
}

#[test]
fn level_4_sea_moves_the_load_more_than_level_3() {
    let l3 = run(3, 9071.62, AhcMode::Realistic);
    let l4 = run(4, 9071.62, AhcMode::Realistic);
    for q in ["load_displacement_z_m", "load_velocity_z_m_s"] {
        assert!(
            range(&l4, q) > range(&l3, q),
            "{q}: level 4 {} vs level 3 {}",
            range(&l4, q),
            range(&l3, q)
        );
    }
}

#[test]
fn ahc_cuts_load_displacement() {
    for level in [3, 4] {
        let on = run(level, 9071.62, AhcMode::Realistic);
        let off = run(level, 9071.62, AhcMode::Off);
        let (r_on, r_off) = (
            range(&on, "load_displacement_z_m"),
            range(&off, "load_displacement_z_m"),
        );
        assert!(
            r_on < r_off,
            "level {level}: with AHC {r_on} m, without {r_off} m"
        );
    }
}
