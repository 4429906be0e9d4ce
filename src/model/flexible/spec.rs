//! What a flexible run is built from: plain parameters, lowered from a scene by
//! [`crate::model::lower::flexible`].

use nalgebra::Vector3;

use super::sheave::SheaveStationSpec;
use crate::control::Ahc;
use crate::env::sea::MotionRecord;
use crate::rig::drum::DrumBodySpec;
use crate::rig::line::LineSpec;

/// Where the top of the rope is driven from.
#[derive(Debug, Clone)]
pub enum TopSpec {
    /// The ship's point B (ship frame, m), moved by the ship's motion.
    Ship {
        /// B in the ship frame.
        b_local: Vector3<f64>,
    },
    /// A bare line's top heaving z = A·g(t)·sin ωt about `top_z_m`, g ramping from
    /// 0 to 1 over `ramp_s`.
    Sinusoid {
        /// Amplitude A (m).
        amplitude_m: f64,
        /// Lateral (world x) amplitude with the same g(t)·sin ωt (m).
        lateral_amplitude_m: f64,
        /// Angular frequency ω (rad/s).
        omega_rad_s: f64,
        /// Ramp time (s).
        ramp_s: f64,
        /// Height of the top at rest (m).
        top_z_m: f64,
    },
    /// A bare line's top following a recorded heave about `top_z_m`.
    Record {
        /// The record.
        record: MotionRecord,
        /// Height of the top at rest (m).
        top_z_m: f64,
    },
    /// A bare line's top held still at `top_z_m`.
    Still {
        /// Height of the top (m).
        top_z_m: f64,
    },
}

/// The AHC controller's parameters.
#[derive(Debug, Clone)]
pub struct AhcSpec {
    /// The controller's settings.
    pub settings: Ahc,
    /// Radius the rope runs at on the drum (m).
    pub drum_radius_m: f64,
    /// The drum's rotational inertia (kg·m²).
    pub drum_inertia_kg_m2: f64,
    /// `ahc.mode = "external"`: the payout (m) and line speed (m/s) at t = 0,
    /// the rope laid out under it (0, 0: the drum held).
    pub start_command: (f64, f64),
}

/// A flexible run.
#[derive(Debug, Clone)]
pub struct FlexibleSpec {
    /// Time step (s).
    pub dt_s: f64,
    /// Where the top is driven from.
    pub top: TopSpec,
    /// The AHC controller.
    pub ahc: AhcSpec,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Static tension at the top of the line (N).
    pub static_top_n: f64,
    /// The line.
    pub line: LineSpec,
    /// The sheave contact model, if any.
    pub sheave: Option<SheaveStationSpec>,
    /// The winch drum as a body, if modelled so.
    pub drum_body: Option<DrumBodySpec>,
    /// √(EA·m) of the rope (N·s/m): the line's impedance to a moving top.
    pub impedance_n_s_m: f64,
    /// Output columns (name, unit).
    pub columns: Vec<(&'static str, &'static str)>,
    /// The seabed's height (m, z up from the mean free surface), if the site
    /// has one: a load that reaches it stops the run.
    pub seabed_z_m: Option<f64>,
}
