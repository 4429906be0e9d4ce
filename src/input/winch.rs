//! The `[sheave]`, `[drum]` and `[ahc]` sections.

use serde::{Deserialize, Serialize};

/// Hoisting sheave at B.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sheave {
    /// Pitch (rope-centre) diameter; 0 means 40·d.
    #[serde(default)]
    pub diameter_m: f64,
    /// Mass of the wheel.
    #[serde(default = "default_sheave_mass")]
    pub mass_kg: f64,
    /// Groove radius as a multiple of the rope diameter (0.53–0.56).
    #[serde(default = "default_groove_radius")]
    pub groove_radius_ratio: f64,
    /// Groove depth as a multiple of the rope diameter (≈ 1.5).
    #[serde(default = "default_groove_depth")]
    pub groove_depth_ratio: f64,
    /// Throat (opening) angle between the flanks.
    #[serde(default = "default_throat")]
    pub throat_angle_deg: f64,
}

fn default_sheave_mass() -> f64 {
    350.0
}
fn default_groove_radius() -> f64 {
    0.53
}
fn default_groove_depth() -> f64 {
    1.5
}
fn default_throat() -> f64 {
    45.0
}

impl Default for Sheave {
    fn default() -> Self {
        Sheave {
            diameter_m: 0.0,
            mass_kg: default_sheave_mass(),
            groove_radius_ratio: default_groove_radius(),
            groove_depth_ratio: default_groove_depth(),
            throat_angle_deg: default_throat(),
        }
    }
}

/// Winch drum on deck.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drum {
    /// Barrel diameter; 0 means 30·d.
    #[serde(default)]
    pub barrel_diameter_m: f64,
    /// Width between flanges.
    #[serde(default = "default_drum_width")]
    pub width_m: f64,
    /// Drum axis position in the ship frame [x, y, z].
    #[serde(default = "default_drum_pos")]
    pub position_m: [f64; 3],
    /// Rotational inertia of drum and drive about its axis.
    #[serde(default = "default_drum_inertia")]
    pub inertia_kg_m2: f64,
    /// Model the drum as a rapier body (flexible model): a revolute joint with
    /// this inertia, turned by a speed-controlled motor limited to
    /// `ahc.max_torque_n_m` (realistic AHC) and pulled by the line's tension; the
    /// payout is its rotation. Without it the payout is the controller's.
    #[serde(default)]
    pub body: bool,
}

fn default_drum_width() -> f64 {
    1.5
}
fn default_drum_pos() -> [f64; 3] {
    [25.0, 0.0, 1.5]
}
fn default_drum_inertia() -> f64 {
    2000.0
}

impl Default for Drum {
    fn default() -> Self {
        Drum {
            barrel_diameter_m: 0.0,
            width_m: default_drum_width(),
            position_m: default_drum_pos(),
            inertia_kg_m2: default_drum_inertia(),
            body: false,
        }
    }
}

/// AHC mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AhcMode {
    /// Drum held.
    Off,
    /// The paper's ideal compensation: payout cancels the vertical motion of B.
    Ideal,
    /// Sensor + PID + feed-forward + winch limits (flexible model).
    Realistic,
}

/// Active heave compensation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ahc {
    /// Mode.
    #[serde(default = "default_ahc_mode")]
    pub mode: AhcMode,
    /// Motion sensor delay.
    #[serde(default = "default_delay")]
    pub sensor_delay_s: f64,
    /// Motion sensor white noise (standard deviation) on heave.
    #[serde(default)]
    pub sensor_noise_m: f64,
    /// Motion sensor bias on heave.
    #[serde(default)]
    pub sensor_bias_m: f64,
    /// Proportional gain on payout error (1/s: m/s per m).
    #[serde(default = "default_kp")]
    pub kp_per_s: f64,
    /// Integral gain (1/s²).
    #[serde(default)]
    pub ki_per_s2: f64,
    /// Derivative gain (dimensionless).
    #[serde(default)]
    pub kd: f64,
    /// Feed-forward of measured heave velocity (0–1).
    #[serde(default = "default_ff")]
    pub feedforward_gain: f64,
    /// Winch line-speed limit.
    #[serde(default = "default_vmax")]
    pub max_speed_m_s: f64,
    /// Winch line-acceleration limit.
    #[serde(default = "default_amax")]
    pub max_accel_m_s2: f64,
    /// Drum torque limit.
    #[serde(default = "default_tmax")]
    pub max_torque_n_m: f64,
}

fn default_ahc_mode() -> AhcMode {
    AhcMode::Off
}
fn default_delay() -> f64 {
    0.05
}
fn default_kp() -> f64 {
    2.0
}
fn default_ff() -> f64 {
    1.0
}
fn default_vmax() -> f64 {
    2.0
}
fn default_amax() -> f64 {
    2.0
}
fn default_tmax() -> f64 {
    2.0e5
}

impl Default for Ahc {
    fn default() -> Self {
        Ahc {
            mode: default_ahc_mode(),
            sensor_delay_s: default_delay(),
            sensor_noise_m: 0.0,
            sensor_bias_m: 0.0,
            kp_per_s: default_kp(),
            ki_per_s2: 0.0,
            kd: 0.0,
            feedforward_gain: default_ff(),
            max_speed_m_s: default_vmax(),
            max_accel_m_s2: default_amax(),
            max_torque_n_m: default_tmax(),
        }
    }
}
