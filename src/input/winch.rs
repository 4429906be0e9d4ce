//! The `[sheave]`, `[drum]` and `[ahc]` sections.

use serde::{Deserialize, Serialize};

/// Hoisting sheave at B.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
