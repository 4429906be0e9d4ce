//! Scene files: plain, validated data describing one run.
//!
//! A scene is TOML with SI units, the unit in each field name (`mass_kg`,
//! `length_m`). Unknown keys are rejected. [`Scene::load`] parses, fills
//! documented defaults, and validates every field before anything runs; every
//! problem is reported with file, line, column and dotted field path.

mod analysis;
mod bare_line;
mod contact;
mod derived;
mod files;
mod load;
mod output;
mod rope;
mod ship;
mod simulation;
mod text;
mod validate;
mod winch;

pub mod source;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use crate::control::{Ahc, AhcMode};
pub use analysis::{
    Analysis, AnalysisWindow, DEFAULT_REFERENCE_DURATION_S, MIN_WINDOW_SAMPLES,
    START_UP_ALLOWANCE_S,
};
pub use bare_line::{BareLine, TopMotion};
pub use contact::{Contact, OnEscape};
pub use files::{FileKind, file_kind, files_read, scene_hash};
pub use output::{Output, SeriesFormat};
pub use rope::{BushingDamping, Load, Rope, SegmentPlan};
pub use ship::{
    AFrame, MotionModel, RaoFormat, Sea, SeaSource, SeaStatePreset, SpectrumKind, Vessel,
    a_frame_points, sea_state_preset,
};
pub use simulation::{LineSolver, Simulation};
pub(crate) use text::locate;
pub(crate) use validate::number;
pub use winch::{Drum, Sheave};

/// Which dynamic model a scene runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// The paper's §2 rigid-rope pendulum model (Eq 3–10).
    Rigid,
    /// The rapier multibody rig with a flexible rope (Eq 11–15).
    Flexible,
}

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name; also the default run folder name.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Dynamic model.
    pub model: Model,
    /// Time stepping and environment constants.
    pub simulation: Simulation,
    /// Sea state or motion record (required unless `[bare_line]` is given).
    #[serde(default)]
    pub sea: Sea,
    /// Ship dimensions and motion model (required unless `[bare_line]` is given).
    #[serde(default)]
    pub vessel: Vessel,
    /// A-frame geometry (paper Fig 3, Table 1; required unless `[bare_line]`).
    #[serde(default)]
    pub a_frame: AFrame,
    /// A bare vertical line whose top follows a prescribed motion, with no ship,
    /// A-frame, sheave or drum (flexible model): the set-up of the cross-check
    /// against MoorDyn and of the benchmarks.
    pub bare_line: Option<BareLine>,
    /// Hoisting sheave at the A-frame tip B.
    #[serde(default)]
    pub sheave: Sheave,
    /// Winch drum on deck.
    #[serde(default)]
    pub drum: Drum,
    /// Rope–sheave contact model (flexible model with a ship): the local model of
    /// the rope over the grooved sheave, for wrap, slip and sheave escape.
    pub contact: Option<Contact>,
    /// The wire rope.
    pub rope: Rope,
    /// The underwater load.
    pub load: Load,
    /// Active heave compensation.
    #[serde(default)]
    pub ahc: Ahc,
    /// What to write.
    #[serde(default)]
    pub output: Output,
    /// The window and settings of the lift-analysis statistics.
    #[serde(default, skip_serializing_if = "Analysis::is_default")]
    pub analysis: Analysis,
}

impl Scene {
    /// The run folder: `--out` if given, else `output.dir`, else `runs/<name>`.
    pub fn run_dir(&self, out: Option<&Path>) -> PathBuf {
        self.run_dir_from(out).0
    }

    /// The run folder and what set it: `--out`, `output.dir` or `name`.
    pub fn run_dir_from(&self, out: Option<&Path>) -> (PathBuf, &'static str) {
        // `DIR/.` is `DIR`: the components drop the inner `.`.
        let clean = |p: &Path| -> PathBuf { p.components().collect() };
        match (out, &self.output.dir) {
            (Some(o), _) => (clean(o), "--out"),
            (None, Some(d)) => (clean(d), "output.dir"),
            (None, None) => (PathBuf::from("runs").join(&self.name), "name"),
        }
    }

    /// Load submerged weight (N).
    pub fn load_submerged_weight_n(&self) -> f64 {
        (self.load.mass_kg - self.simulation.water_density_kg_m3 * self.load.volume_m3)
            * self.simulation.gravity_m_s2
    }

    /// Load added mass (kg): C_A·ρ·V.
    pub fn load_added_mass_kg(&self) -> f64 {
        self.load.added_mass_coefficient * self.simulation.water_density_kg_m3 * self.load.volume_m3
    }

    /// Speed of a transverse wave, √(T/m′), at the static top tension on a rope
    /// of `mass_per_m_kg` per metre (its inertia: scaled, over the sheave).
    fn transverse_wave_speed_m_s(&self, mass_per_m_kg: f64) -> f64 {
        (self.static_top_tension_n() / mass_per_m_kg).sqrt()
    }

    /// The load's axial (heave) period on the elastic line (s):
    /// T0 = 2π·√((m + C_A·ρ·V + m′L/3)/(EA/L)), a third of the line's mass
    /// with the load's (Rayleigh).
    pub fn load_axial_period_s(&self) -> f64 {
        let r = &self.rope;
        let mass = self.load.mass_kg
            + self.load_added_mass_kg()
            + r.mass_per_length_kg_m * r.length_m / 3.0;
        let k = r.youngs_modulus_pa * r.area_m2 / r.length_m;
        2.0 * std::f64::consts::PI * (mass / k).sqrt()
    }

    /// The drum motor's torque limit (N·m): the winch's under the realistic
    /// controller, none under ideal AHC or AHC off.
    pub fn drum_torque_limit_n_m(&self) -> f64 {
        if self.ahc.mode == AhcMode::Realistic {
            self.ahc.max_torque_n_m
        } else {
            f64::MAX
        }
    }
}
