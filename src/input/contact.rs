//! The `[contact]` section: the rope–sheave contact model.

use serde::{Deserialize, Serialize};

/// What a run does when the rope leaves the sheave groove.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum OnEscape {
    /// Record the event and go on.
    #[default]
    Continue,
    /// Record the event and end the run there.
    Stop,
}

/// The rope–sheave contact model: the rope over the grooved sheave as short
/// capsule segments touching the wheel through rapier contacts, moved by the ship
/// and the winch payout, with the line hanging from it in the same world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Segment length over the sheave (paper: 0.1 m).
    #[serde(default = "default_contact_segment")]
    pub segment_length_m: f64,
    /// Coulomb friction coefficient rope–sheave.
    #[serde(default = "default_contact_friction")]
    pub friction: f64,
    /// Length of rope modelled from the sheave towards the drum.
    #[serde(default = "default_contact_leg")]
    pub drum_side_length_m: f64,
    /// Length of rope modelled below the sheave, towards the load.
    #[serde(default = "default_contact_leg")]
    pub load_side_length_m: f64,
    /// Multiplier on Eq 12's solid-section bending stiffness (a stranded rope
    /// bends at a fraction of it; 1 is the paper's value).
    #[serde(default = "default_bending_scale")]
    pub bending_scale: f64,
    /// Multiplier on the segments' inertia, not their weight (mass scaling, as in
    /// explicit finite elements: docs/contact.md); `line_solver` "direct" and
    /// "rapier" only (refused on the default generalized-α solve).
    #[serde(default = "default_mass_scale")]
    pub mass_scale: f64,
    /// rapier substeps per step of the whole rig (the line hangs from the contact
    /// model in one world, so `simulation.substeps` does not apply);
    /// `line_solver = "rapier"` only.
    #[serde(default = "default_contact_substeps")]
    pub substeps: u32,
    /// PGS iterations per substep; `line_solver = "rapier"` only.
    #[serde(default = "default_contact_pgs")]
    pub pgs_iterations: u32,
    /// Whether an escape ends the run.
    #[serde(default)]
    pub on_escape: OnEscape,
    /// Model the winch drum: the rope wound on a barrel with flanges, turned by a
    /// speed-controlled motor (torque-limited by `ahc.max_torque_n_m` under the
    /// realistic controller), and the free span to the sheave. Without it the
    /// drum-side end is moved along the span by the payout.
    #[serde(default)]
    pub drum: bool,
    /// Rope wound on the drum at t = 0 (the most it can pay out). The model winds
    /// one turn in the sheave's plane: at most 2π·(r_barrel + d/2) less 10 contact
    /// segments (2.1 m on the default drum), checked before the run.
    #[serde(default = "default_drum_wound")]
    pub drum_wound_m: f64,
    /// Longest segment of the free span between drum and sheave.
    #[serde(default = "default_span_segment")]
    pub span_segment_length_m: f64,
}

fn default_drum_wound() -> f64 {
    1.5
}
fn default_span_segment() -> f64 {
    1.0
}

fn default_contact_segment() -> f64 {
    0.1
}
fn default_contact_friction() -> f64 {
    0.15
}
fn default_contact_leg() -> f64 {
    2.0
}
fn default_bending_scale() -> f64 {
    0.1
}
fn default_mass_scale() -> f64 {
    100.0
}
fn default_contact_substeps() -> u32 {
    8
}
fn default_contact_pgs() -> u32 {
    4
}
