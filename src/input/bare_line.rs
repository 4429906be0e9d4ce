//! The `[bare_line]` section: a vertical line with a prescribed top motion.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// Prescribed motion of a bare line's top point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TopMotion {
    /// Held still.
    Still,
    /// z = A·sin(2πt/T).
    Sinusoid,
    /// Heave column of a motion record.
    Record,
}

/// A bare vertical line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BareLine {
    /// How the top point moves.
    pub top_motion: TopMotion,
    /// Sinusoid amplitude.
    #[serde(default)]
    pub amplitude_m: f64,
    /// Sinusoid amplitude across the line (world x, m), with the same period and
    /// ramp: a small lateral seed such as line-dynamics cross-checks give both
    /// codes (a vertical line's lateral modes otherwise grow from round-off).
    #[serde(default)]
    pub lateral_amplitude_m: f64,
    /// Sinusoid period.
    #[serde(default = "default_period")]
    pub period_s: f64,
    /// Record CSV (`top_motion = "record"`), relative to the scene file.
    pub record: Option<PathBuf>,
    /// Height of the top point at rest (0 = sea surface).
    #[serde(default)]
    pub top_z_m: f64,
    /// Ramp of the sinusoid's amplitude from 0 over this time (smoothstep), so a
    /// run starts without the transient of a sudden start.
    #[serde(default)]
    pub ramp_s: f64,
}

fn default_period() -> f64 {
    5.0
}
