//! Helpers shared by the test modules.

use std::path::{Path, PathBuf};

use ahcsim::Scene;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The ahcsim binary built for these tests.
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

/// Range (max − min) of a run's column.
pub fn range(series: &ahcsim::observe::TimeSeries, name: &str) -> f64 {
    let st = &series.stats()[name];
    st.max - st.min
}
