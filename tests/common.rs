//! Helpers shared by the test modules.

use std::path::{Path, PathBuf};

use ahcsim::Scene;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The ahcsim binary built for these tests.
/// The bundled scene files (`scenes/{paper,contact,bare,examples}/*.toml`;
/// the sweeps are apart), with their folder's name, sorted.
pub fn bundled_scenes() -> Vec<(&'static str, PathBuf)> {
    let mut files = vec![];
    for sub in ["paper", "contact", "bare", "examples"] {
        for e in std::fs::read_dir(root().join("scenes").join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push((sub, p));
            }
        }
    }
    files.sort();
    files
}

pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_ahcsim"))
}

/// A bundled scene, loaded and validated.
pub fn scene(rel: &str) -> Scene {
    Scene::load(&root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// A scene from text, as if it were a file in `dir`.
pub fn scene_from(text: &str, dir: &Path) -> Result<Scene, ahcsim::InputErrors> {
    Scene::from_toml_str(text, &dir.join("test.toml"))
}

/// A minimal valid rigid scene in a calm sea, for tests to edit.
pub const CALM_RIGID: &str = r#"
name = "calm"
model = "rigid"
[simulation]
duration_s = 10.0
dt_s = 0.01
gravity_m_s2 = 9.81
[sea]
source = "calm"
[vessel]
length_m = 73.3
beam_m = 10.2
[a_frame]
l_oa_m = 35.0
l_ab_m = 6.0
alpha_deg = 45.0
[rope]
diameter_m = 0.032
youngs_modulus_pa = 1.4e11
mass_per_length_kg_m = 4.1
length_m = 1000.0
[load]
mass_kg = 9071.62
volume_m3 = 3.375
drag_coefficient_x = 1.53
drag_area_x_m2 = 7.07
drag_coefficient_z = 0.02
drag_area_z_m2 = 7.07
"#;

/// Linear-interpolated times where `y` crosses zero upwards.
pub fn up_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&i| y[i - 1] < 0.0 && y[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]))
        .collect()
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Runs the ahcsim binary with `args`.
pub fn ahcsim<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> std::process::Output {
    std::process::Command::new(bin())
        .args(args)
        .output()
        .unwrap()
}

/// Asserts that a command succeeded, showing its stderr if not.
pub fn assert_ok(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Asserts that a command was refused as bad input (exit 2); its stderr.
pub fn refused(out: &std::process::Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    err
}

/// Range (max − min) of a run's column.
pub fn range(series: &ahcsim::observe::TimeSeries, name: &str) -> f64 {
    let st = &series.stats()[name];
    st.max - st.min
}

/// Mean period of `y` from its upward zero crossings (the mean of their
/// intervals), and the number of crossings; NaN with fewer than two.
pub fn mean_period(t: &[f64], y: &[f64]) -> (f64, usize) {
    let ups = up_crossings(t, y);
    let n = ups.len();
    if n < 2 {
        return (f64::NAN, n);
    }
    ((ups[n - 1] - ups[0]) / (n - 1) as f64, n)
}

/// Least-squares slope of `y` against `x`.
pub fn fit_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// The load's submerged weight (m − ρV)·g, from the scene's values (not the
/// crate's derived figure, which tests check).
pub fn wet_load_n(s: &Scene) -> f64 {
    (s.load.mass_kg - s.simulation.water_density_kg_m3 * s.load.volume_m3)
        * s.simulation.gravity_m_s2
}

/// The rope's submerged weight per metre (μ − ρπd²/4)·g (its buoyancy on the
/// nominal circle), from the scene's values.
pub fn wet_rope_n_m(s: &Scene) -> f64 {
    let d = s.rope.diameter_m;
    (s.rope.mass_per_length_kg_m
        - s.simulation.water_density_kg_m3 * std::f64::consts::PI * d * d / 4.0)
        * s.simulation.gravity_m_s2
}

/// Static top tension of the scene's line hanging straight: submerged load plus
/// submerged rope, from the scene's values.
pub fn static_top_n(s: &Scene) -> f64 {
    wet_load_n(s) + wet_rope_n_m(s) * s.rope.length_m
}

/// A test setting that a measurement may override from the environment (the
/// commands in docs/testing.md): `default` unless `var` holds a number. With an
/// override a test measures another case and may fail; CI sets none.
pub fn setting(var: &str, default: f64) -> f64 {
    std::env::var(var).map_or(default, |v| {
        v.parse()
            .unwrap_or_else(|_| panic!("{var} = {v:?} is not a number"))
    })
}

/// The line's free bodies, top to bottom: the segments, then the load.
pub(crate) fn line_bodies(
    sim: &ahcsim::model::flexible::FlexibleSim,
) -> Vec<rapier3d_f64::prelude::RigidBodyHandle> {
    let rig = &sim.rig;
    rig.segments
        .iter()
        .map(|s| s.body)
        .chain([rig.load])
        .collect()
}

/// Sends `signal` (`INT`, `TERM`) to `child` and waits for its output.
pub fn signal_and_wait(child: std::process::Child, signal: &str) -> std::process::Output {
    let sent = std::process::Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    child.wait_with_output().unwrap()
}
