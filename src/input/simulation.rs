//! The `[simulation]` section: time stepping, environment and line solver.

use serde::{Deserialize, Serialize};

pub use crate::rig::LineSolver;

/// Time stepping and environment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated duration.
    pub duration_s: f64,
    /// Integration time step.
    pub dt_s: f64,
    /// Interval between output samples; a whole multiple of `dt_s`.
    #[serde(default = "default_output_interval")]
    pub output_interval_s: f64,
    /// Gravitational acceleration (the paper uses 9.8).
    #[serde(default = "default_g")]
    pub gravity_m_s2: f64,
    /// Seawater density (Table 1: 1.025 g/cm³).
    #[serde(default = "default_rho")]
    pub water_density_kg_m3: f64,
    /// Water depth at the site: the seabed lies at z = −water_depth_m below
    /// the mean free surface. The model has no seabed contact: a load that
    /// would rest on or below it is refused before the run, one that reaches
    /// it stops the run. Unset: no seabed (deep water).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub water_depth_m: Option<f64>,
    /// Initial swing angle β of the load (rigid model).
    #[serde(default)]
    pub initial_swing_deg: f64,
    /// rapier substeps per step (flexible model; the rope's own with
    /// `line_solver = "rapier"`).
    #[serde(default = "default_substeps")]
    pub substeps: u32,
    /// rapier PGS iterations per substep (flexible model). Iterations are cheaper
    /// than substeps and converge the chain as well on a taut line; substeps add
    /// time resolution, which snap loads need (docs/convergence.md).
    #[serde(default = "default_pgs")]
    pub pgs_iterations: u32,
    /// rapier stabilization (bias-free) iterations per substep (flexible model).
    #[serde(default = "default_stabilization")]
    pub stabilization_iterations: u32,
    /// How the line's bushings are solved (flexible model); default
    /// "generalized-alpha".
    #[serde(default)]
    pub line_solver: LineSolver,
    /// Spectral radius at infinite frequency ρ∞ of the generalized-α solve
    /// (`line_solver = "generalized-alpha"`), in [0, 1]: 1 dissipates nothing
    /// (the trapezoidal rule), lower values damp the modes that the step does
    /// not resolve (ωh ≫ 1) and leave the resolved ones (dissipation of order
    /// (ωh)³).
    #[serde(default = "default_rho_infinity")]
    pub rho_infinity: f64,
    /// The local error allowed per step on any rope body's position (m) with
    /// `line_solver = "generalized-alpha"`: the solve then chooses its own
    /// step, dt_s/2^k (k ≤ 10), one to three levels finer where the local
    /// error estimate is above it, one coarser where it is well below; `dt_s`
    /// stays the step of everything else (ship, controller, output). Unset:
    /// every step is dt_s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_tolerance_m: Option<f64>,
}

/// ρ∞ = 0.8: the rope's resolved modes (the load's axial mode, ωh ≈ 0.007 at
/// 2 ms) lose under 1e-7 per cycle, the 20 m segments' unresolved axial and
/// bending modes are damped within a few steps (as Chrono's HHT default α = −0.2
/// ≈ ρ∞ 0.67, and Chung & Hulbert's examples at 0.8).
fn default_rho_infinity() -> f64 {
    0.8
}

fn default_output_interval() -> f64 {
    0.05
}
fn default_g() -> f64 {
    9.81
}
fn default_rho() -> f64 {
    1025.0
}
fn default_substeps() -> u32 {
    4
}
fn default_pgs() -> u32 {
    1
}
fn default_stabilization() -> u32 {
    1
}
