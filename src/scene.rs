//! Scene files: plain, validated data describing one run.
//!
//! A scene is TOML with SI units, the unit in each field name (`mass_kg`,
//! `length_m`). Unknown keys are rejected. [`Scene::load`] parses, fills
//! documented defaults, and validates every field before anything runs; every
//! problem is reported with file, line, column and dotted field path.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{InputError, InputErrors};
use crate::source::SourceMap;

/// Which dynamic model a scene runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// The paper's §2 rigid-rope pendulum model (Eq 3–10).
    Rigid,
    /// The rapier multibody rig with a flexible rope (Eq 11–15).
    Flexible,
}

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
}

/// Time stepping and environment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// Initial swing angle β of the load (rigid model).
    #[serde(default)]
    pub initial_swing_deg: f64,
    /// rapier substeps per step (flexible model).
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
    /// How the line's bushings are solved (flexible model).
    #[serde(default)]
    pub line_solver: LineSolver,
}

/// How the bushings of the line (the rope below the sheave) are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LineSolver {
    /// Each bushing is a rapier joint with six force-based motors, solved by
    /// rapier's PGS with the other constraints.
    #[default]
    Rapier,
    /// The bushings are force elements, linearised and integrated by backward
    /// Euler in one block-tridiagonal solve per step (exact and O(N);
    /// `crate::bushing`); rapier integrates the bodies.
    Direct,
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

/// Where the sea comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SeaSource {
    /// Superposition of components drawn from a spectrum (Eq 1).
    Spectrum,
    /// A measured (or bundled) motion record in CSV.
    Record,
    /// Flat calm: no wave, no ship motion.
    Calm,
}

/// Wave spectrum shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumKind {
    /// The paper's Eq 2 (one-parameter P–M in Hs).
    PiersonMoskowitz,
    /// JONSWAP per DNV-RP-C205 §3.5.5.
    Jonswap,
}

/// The sea.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sea {
    /// Spectrum, record or calm.
    pub source: SeaSource,
    /// Spectrum shape (source = "spectrum").
    #[serde(default = "default_spectrum")]
    pub spectrum: SpectrumKind,
    /// WMO/Douglas sea-state code (3 or 4 have presets); fills `hs_m` and `tp_s`
    /// when they are absent.
    pub sea_state: Option<u8>,
    /// Significant wave height.
    pub hs_m: Option<f64>,
    /// Peak period (JONSWAP; for P–M Eq 2 it follows from Hs).
    pub tp_s: Option<f64>,
    /// JONSWAP peak enhancement; default per DNV from Tp/√Hs.
    pub gamma: Option<f64>,
    /// Seed of the random phases (and frequency jitter).
    #[serde(default)]
    pub seed: u64,
    /// Lower edge of the frequency band.
    #[serde(default = "default_omega_min")]
    pub omega_min_rad_s: f64,
    /// Upper edge of the frequency band.
    #[serde(default = "default_omega_max")]
    pub omega_max_rad_s: f64,
    /// Number of wave components.
    #[serde(default = "default_components")]
    pub components: usize,
    /// Draw each component's frequency uniformly inside its bin (avoids the
    /// record repeating every 2π/Δω); false gives the paper's plain Eq 1–2 grid.
    #[serde(default = "default_true")]
    pub jitter: bool,
    /// Wave heading relative to the ship: 180 = head seas, 90 = beam seas.
    #[serde(default = "default_heading")]
    pub heading_deg: f64,
    /// Motion record CSV (source = "record"), relative to the scene file.
    pub record: Option<PathBuf>,
    /// Start-up ramp: the ship's motion grows from rest over this time
    /// (3u² − 2u³, u = t/ramp_s), so a run does not start with the sea's full
    /// velocity as a shock; 0 starts at full motion.
    #[serde(default)]
    pub ramp_s: f64,
}

impl Default for Sea {
    fn default() -> Self {
        Sea {
            source: SeaSource::Calm,
            spectrum: default_spectrum(),
            sea_state: None,
            hs_m: None,
            tp_s: None,
            gamma: None,
            seed: 0,
            omega_min_rad_s: default_omega_min(),
            omega_max_rad_s: default_omega_max(),
            components: default_components(),
            jitter: true,
            heading_deg: default_heading(),
            record: None,
            ramp_s: 0.0,
        }
    }
}

/// Prescribed motion of a bare line's top point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BareLine {
    /// How the top point moves.
    pub top_motion: TopMotion,
    /// Sinusoid amplitude.
    #[serde(default)]
    pub amplitude_m: f64,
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

fn default_spectrum() -> SpectrumKind {
    SpectrumKind::PiersonMoskowitz
}
fn default_omega_min() -> f64 {
    0.2
}
fn default_omega_max() -> f64 {
    4.0
}
fn default_components() -> usize {
    512
}
fn default_true() -> bool {
    true
}
fn default_heading() -> f64 {
    180.0
}

/// How the ship moves in the sea.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionModel {
    /// Through response amplitude operators (heave, pitch, roll).
    Rao,
    /// The ship heaves with the wave elevation at O; no pitch or roll.
    FollowWave,
}

/// Ship dimensions and motion model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vessel {
    /// Length (Table 1: 73.3 m).
    pub length_m: f64,
    /// Breadth (Table 1: 10.2 m).
    pub beam_m: f64,
    /// Draught (not in the paper).
    #[serde(default = "default_draft")]
    pub draft_m: f64,
    /// Motion model.
    #[serde(default = "default_motion")]
    pub motion: MotionModel,
    /// RAO table CSV, relative to the scene file; default: closed form.
    pub rao_file: Option<PathBuf>,
    /// Natural roll period (closed-form roll RAO).
    #[serde(default = "default_roll_period")]
    pub roll_period_s: f64,
    /// Roll damping ratio (closed-form roll RAO).
    #[serde(default = "default_roll_damping")]
    pub roll_damping_ratio: f64,
    /// Transverse metacentric height (closed-form roll RAO).
    #[serde(default = "default_gm")]
    pub gm_t_m: f64,
}

impl Default for Vessel {
    fn default() -> Self {
        Vessel {
            length_m: 73.3,
            beam_m: 10.2,
            draft_m: default_draft(),
            motion: default_motion(),
            rao_file: None,
            roll_period_s: default_roll_period(),
            roll_damping_ratio: default_roll_damping(),
            gm_t_m: default_gm(),
        }
    }
}

impl Default for AFrame {
    fn default() -> Self {
        AFrame {
            l_oa_m: 35.0,
            l_ab_m: 6.0,
            alpha_deg: 45.0,
        }
    }
}

fn default_draft() -> f64 {
    3.5
}
fn default_motion() -> MotionModel {
    MotionModel::Rao
}
fn default_roll_period() -> f64 {
    8.0
}
fn default_roll_damping() -> f64 {
    0.1
}
fn default_gm() -> f64 {
    1.0
}

/// A-frame geometry in the ship frame (x aft, z up, origin O).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AFrame {
    /// Distance O→A along x (Table 1: 35 m).
    pub l_oa_m: f64,
    /// Length A→B (Table 1: 6 m).
    pub l_ab_m: f64,
    /// Angle of AB to the horizon (Table 1: 45°).
    pub alpha_deg: f64,
}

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

/// What a run does when the rope leaves the sheave groove.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// explicit finite elements: docs/contact.md).
    #[serde(default = "default_mass_scale")]
    pub mass_scale: f64,
    /// rapier substeps per step of the whole rig (the line hangs from the contact
    /// model in one world, so `simulation.substeps` does not apply).
    #[serde(default = "default_contact_substeps")]
    pub substeps: u32,
    /// PGS iterations per substep.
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
    /// Rope wound on the drum at t = 0 (the most it can pay out).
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

/// The wire rope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rope {
    /// Nominal diameter d (paper: 32 mm = 0.032 m).
    pub diameter_m: f64,
    /// Young's modulus E (Table 3: 140 000 N/mm² = 1.4e11 Pa).
    pub youngs_modulus_pa: f64,
    /// Shear modulus G_r (Table 3: 80 GPa).
    #[serde(default = "default_shear_modulus")]
    pub shear_modulus_pa: f64,
    /// Metallic cross-section; 0 means the solid circle πd²/4 (Table 3: 804.25 mm²).
    #[serde(default)]
    pub area_m2: f64,
    /// Mass per metre in air (not in the paper; 6×36 IWRC 32 mm ≈ 4.1 kg/m).
    pub mass_per_length_kg_m: f64,
    /// Paid-out length from the sheave to the load (underwater penetration).
    pub length_m: f64,
    /// Normal drag coefficient C_n (Eq 8: 0.4).
    #[serde(default = "default_cn")]
    pub normal_drag_coefficient: f64,
    /// Tangential drag coefficient.
    #[serde(default = "default_ct")]
    pub tangential_drag_coefficient: f64,
    /// Segment plan (flexible model).
    #[serde(default)]
    pub segments: SegmentPlan,
    /// Bushing damping (Table 3).
    #[serde(default)]
    pub damping: BushingDamping,
    /// Start the flexible rope stretched to static equilibrium (no start transient).
    #[serde(default = "default_true")]
    pub prestretch: bool,
}

fn default_shear_modulus() -> f64 {
    8.0e10
}
fn default_cn() -> f64 {
    0.4
}
fn default_ct() -> f64 {
    0.01
}

/// How the rope is cut into capsule segments: fine near sheave and drum, growing
/// geometrically by `growth_ratio` into the water column up to `coarse_length_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentPlan {
    /// Segment length where the rope touches sheave and drum (paper: 0.1 m).
    pub fine_length_m: f64,
    /// Length of rope, below the sheave, cut into fine segments.
    pub fine_span_m: f64,
    /// Ratio of successive segment lengths in the grading zone (≥ 1).
    pub growth_ratio: f64,
    /// Largest segment length, in the water column.
    pub coarse_length_m: f64,
}

impl Default for SegmentPlan {
    fn default() -> Self {
        SegmentPlan {
            fine_length_m: 0.1,
            fine_span_m: 5.0,
            growth_ratio: 1.2,
            coarse_length_m: 20.0,
        }
    }
}

/// Bushing damping per Table 3, interpreted as physical (force-based) values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BushingDamping {
    /// C11 (Table 3: 1 N·s/mm).
    pub axial_n_s_m: f64,
    /// C22 = C33 (Table 3: 1 N·s/mm).
    pub shear_n_s_m: f64,
    /// C44–C66 (Table 3: "10", unit garbled; read as N·m·s/rad).
    pub rotational_n_m_s_rad: f64,
}

impl Default for BushingDamping {
    fn default() -> Self {
        BushingDamping {
            axial_n_s_m: 1000.0,
            shear_n_s_m: 1000.0,
            rotational_n_m_s_rad: 10.0,
        }
    }
}

/// The underwater load (a box).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Mass in air.
    pub mass_kg: f64,
    /// Displaced volume (Table 1: 3.375 m³).
    pub volume_m3: f64,
    /// Box dimensions [x, y, z], for inertia and display.
    #[serde(default = "default_box")]
    pub size_m: [f64; 3],
    /// Drag coefficient along x, C_x (Table 1: 1.53).
    pub drag_coefficient_x: f64,
    /// Drag area along x, S_x (Table 1: 7.07 m²).
    pub drag_area_x_m2: f64,
    /// Drag coefficient along z, C_z (Table 1: 0.02).
    pub drag_coefficient_z: f64,
    /// Drag area along z, S_z (Table 1: 7.07 m²).
    pub drag_area_z_m2: f64,
    /// Added-mass coefficient C_A on ρ·V (0 reproduces the paper; DNV cube ≈ 0.69).
    #[serde(default)]
    pub added_mass_coefficient: f64,
}

fn default_box() -> [f64; 3] {
    [1.5, 1.5, 1.5]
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

/// Outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Run folder; default `runs/<name>`. Relative to the working directory.
    pub dir: Option<PathBuf>,
    /// Also write a rerun recording `run.rrd` into the run folder.
    #[serde(default)]
    pub record: bool,
    /// Frames per simulated second in the recording.
    #[serde(default = "default_fps")]
    pub record_fps: f64,
}

fn default_fps() -> f64 {
    25.0
}

impl Default for Output {
    fn default() -> Self {
        Output {
            dir: None,
            record: false,
            record_fps: default_fps(),
        }
    }
}

/// WMO/Douglas sea-state preset used when `hs_m`/`tp_s` are absent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaStatePreset {
    /// Code.
    pub code: u8,
    /// Significant wave height band (WMO).
    pub hs_band_m: (f64, f64),
    /// The value used: middle of the band.
    pub hs_m: f64,
    /// Peak period for JONSWAP: that of Eq 2's P–M at this Hs (ω_p = 1.256/√Hs).
    pub tp_s: f64,
}

/// The WMO presets this tool knows (sea states 3 and 4, as in the paper).
pub fn sea_state_preset(code: u8) -> Option<SeaStatePreset> {
    let band = match code {
        3 => (0.5, 1.25),
        4 => (1.25, 2.5),
        _ => return None,
    };
    let hs = 0.5 * (band.0 + band.1);
    Some(SeaStatePreset {
        code,
        hs_band_m: band,
        hs_m: hs,
        tp_s: crate::env::sea::pm_peak_period(hs),
    })
}

impl Scene {
    /// Reads, parses and validates a scene file. Paths inside are resolved
    /// relative to the scene's folder.
    pub fn load(path: &Path) -> Result<Scene, InputErrors> {
        let bytes = std::fs::read(path).map_err(|e| {
            InputErrors::single(path, "(file)", format!("cannot read the scene file: {e}"))
        })?;
        let text = utf8_text(bytes, path, "a scene is TOML text")?;
        Scene::from_toml_str(&text, path)
    }

    /// Parses and validates scene text; `path` names the file in errors and is the
    /// base for relative paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Scene, InputErrors> {
        let map = SourceMap::new(text);
        let has_content = text
            .lines()
            .any(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        if !has_content {
            return Err(InputErrors::single(
                path,
                "(file)",
                "the scene file is empty; it needs at least name, model, [simulation], [sea], \
                 [vessel], [a_frame], [rope] and [load]",
            ));
        }
        let mut scene: Scene = toml::from_str(text).map_err(|e| map.input_error(&e, path))?;
        let base = path.parent().unwrap_or(Path::new("."));
        if let Some(r) = &scene.sea.record {
            scene.sea.record = Some(base.join(r));
        }
        if let Some(r) = &scene.vessel.rao_file {
            scene.vessel.rao_file = Some(base.join(r));
        }
        if let Some(b) = &mut scene.bare_line
            && let Some(r) = &b.record
        {
            b.record = Some(base.join(r));
        }
        let mut problems = scene.validate();
        if scene.bare_line.is_none() {
            for section in ["sea", "vessel", "a_frame"] {
                if map.span_of(section).is_none() {
                    problems.push((
                        section.to_string(),
                        format!(
                            "missing section [{section}] (required unless [bare_line] is given)"
                        ),
                    ));
                }
            }
        }
        if problems.is_empty() {
            scene.fill_defaults();
            Ok(scene)
        } else {
            Err(locate(&map, path, problems))
        }
    }

    /// Replaces "0 means default" values by the derived defaults and applies sea-state
    /// presets. Call only on a validated scene.
    fn fill_defaults(&mut self) {
        let d = self.rope.diameter_m;
        if self.rope.area_m2 == 0.0 {
            self.rope.area_m2 = std::f64::consts::PI * d * d / 4.0;
        }
        if self.sheave.diameter_m == 0.0 {
            self.sheave.diameter_m = 40.0 * d;
        }
        if self.drum.barrel_diameter_m == 0.0 {
            self.drum.barrel_diameter_m = 30.0 * d;
        }
        if let Some(p) = self.sea.sea_state.and_then(sea_state_preset) {
            if self.sea.hs_m.is_none() {
                self.sea.hs_m = Some(p.hs_m);
            }
            if self.sea.tp_s.is_none() && self.sea.spectrum == SpectrumKind::Jonswap {
                self.sea.tp_s = Some(p.tp_s);
            }
        }
        if self.sea.source == SeaSource::Spectrum
            && self.sea.spectrum == SpectrumKind::Jonswap
            && self.sea.gamma.is_none()
        {
            let (hs, tp) = (self.sea.hs_m.unwrap_or(1.0), self.sea.tp_s.unwrap_or(5.0));
            self.sea.gamma = Some(crate::env::sea::dnv_gamma(hs, tp));
        }
    }

    /// Checks every field; returns (field path, message) pairs.
    fn validate(&self) -> Vec<(String, String)> {
        let mut v = Validator::default();
        v.check(!self.name.trim().is_empty(), "name", "must not be empty");
        v.check(
            self.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)),
            "name",
            "may hold only letters, digits, '-', '_' and '.' (it names the run folder)",
        );
        v.check(
            !matches!(self.name.as_str(), "." | ".."),
            "name",
            format!(
                "`{}` cannot name a run folder; give the scene a name",
                self.name
            ),
        );
        v.check(
            self.name.len() <= 100,
            "name",
            format!(
                "is {} characters long; at most 100 (it names the run folder)",
                self.name.len()
            ),
        );

        let s = &self.simulation;
        v.range("simulation.duration_s", s.duration_s, 1e-3, 86_400.0, "s");
        v.range("simulation.dt_s", s.dt_s, 1e-6, 0.1, "s");
        v.range(
            "simulation.output_interval_s",
            s.output_interval_s,
            1e-6,
            60.0,
            "s",
        );
        if s.dt_s.is_finite() && s.output_interval_s.is_finite() && s.dt_s > 0.0 {
            let n = s.output_interval_s / s.dt_s;
            v.check(
                n >= 1.0 - 1e-9 && (n - n.round()).abs() < 1e-6,
                "simulation.output_interval_s",
                format!(
                    "must be a whole multiple of simulation.dt_s = {} s (got {} s, ratio {n:.4})",
                    s.dt_s, s.output_interval_s
                ),
            );
        }
        if s.duration_s.is_finite() && s.dt_s.is_finite() && s.dt_s > 0.0 {
            v.check(
                s.duration_s >= s.dt_s,
                "simulation.duration_s",
                format!(
                    "{} s is shorter than one step (simulation.dt_s = {} s): the run would \
                     take no step",
                    s.duration_s, s.dt_s
                ),
            );
            v.check(
                s.output_interval_s <= s.duration_s || s.output_interval_s.is_nan(),
                "simulation.output_interval_s",
                format!(
                    "{} s is longer than the run (simulation.duration_s = {} s): the series \
                     would hold only its first sample",
                    s.output_interval_s, s.duration_s
                ),
            );
            let n = s.duration_s / s.dt_s;
            v.check(
                n < 1.0 || (n - n.round()).abs() < 1e-6 * n.max(1.0),
                "simulation.duration_s",
                format!(
                    "{} s is not a whole number of steps of simulation.dt_s = {} s ({n:.4}); the \
                     run would end {:.4} s early or late",
                    s.duration_s,
                    s.dt_s,
                    (n - n.round()).abs() * s.dt_s
                ),
            );
            v.check(
                s.duration_s / s.dt_s <= 2.0e8,
                "simulation.dt_s",
                "gives more than 2e8 steps for simulation.duration_s; raise dt_s or shorten the run",
            );
        }
        v.range("simulation.gravity_m_s2", s.gravity_m_s2, 9.7, 9.9, "m/s²");
        v.range(
            "simulation.water_density_kg_m3",
            s.water_density_kg_m3,
            990.0,
            1060.0,
            "kg/m³ (seawater ≈ 1025; a value near 1.025 is g/cm³)",
        );
        v.range(
            "simulation.initial_swing_deg",
            s.initial_swing_deg,
            -60.0,
            60.0,
            "deg",
        );
        v.check(
            (1..=1000).contains(&s.substeps),
            "simulation.substeps",
            format!("must be 1..=1000 (got {})", s.substeps),
        );
        v.check(
            (1..=1000).contains(&s.pgs_iterations),
            "simulation.pgs_iterations",
            format!("must be 1..=1000 (got {})", s.pgs_iterations),
        );
        v.check(
            s.stabilization_iterations <= 100,
            "simulation.stabilization_iterations",
            format!("must be 0..=100 (got {})", s.stabilization_iterations),
        );

        self.validate_sea(&mut v);

        let ve = &self.vessel;
        v.range("vessel.length_m", ve.length_m, 5.0, 500.0, "m");
        v.range("vessel.beam_m", ve.beam_m, 1.0, 100.0, "m");
        v.range("vessel.draft_m", ve.draft_m, 0.3, 30.0, "m");
        v.range("vessel.roll_period_s", ve.roll_period_s, 2.0, 60.0, "s");
        v.range(
            "vessel.roll_damping_ratio",
            ve.roll_damping_ratio,
            0.0,
            1.0,
            "(ratio of critical)",
        );
        v.range("vessel.gm_t_m", ve.gm_t_m, 0.05, 20.0, "m");
        if let Some(p) = &ve.rao_file {
            v.check(p.is_file(), "vessel.rao_file", missing_file(p));
        }

        let a = &self.a_frame;
        v.range("a_frame.l_oa_m", a.l_oa_m, -500.0, 500.0, "m");
        v.range("a_frame.l_ab_m", a.l_ab_m, 0.0, 50.0, "m");
        v.range("a_frame.alpha_deg", a.alpha_deg, -90.0, 180.0, "deg");

        let r = &self.rope;
        v.range_hint(
            "rope.diameter_m",
            r.diameter_m,
            1e-3,
            0.2,
            "m",
            (r.diameter_m > 0.2)
                .then_some("it looks like millimetres or centimetres; 32 mm is 0.032"),
        );
        v.range_hint(
            "rope.youngs_modulus_pa",
            r.youngs_modulus_pa,
            1e9,
            3e11,
            "Pa",
            (r.youngs_modulus_pa > 1e3 && r.youngs_modulus_pa < 1e7)
                .then_some("it looks like N/mm²; 140 000 N/mm² is 1.4e11 Pa"),
        );
        v.range("rope.shear_modulus_pa", r.shear_modulus_pa, 1e8, 2e11, "Pa");
        if r.area_m2 != 0.0 {
            v.range("rope.area_m2", r.area_m2, 1e-7, 0.05, "m² (0 = πd²/4)");
            if r.diameter_m.is_finite() && r.area_m2.is_finite() {
                v.check(
                    r.area_m2 <= std::f64::consts::PI * r.diameter_m.powi(2) / 4.0 * 1.0001,
                    "rope.area_m2",
                    "is larger than the full circle of rope.diameter_m",
                );
            }
        }
        v.range_hint(
            "rope.mass_per_length_kg_m",
            r.mass_per_length_kg_m,
            1e-3,
            500.0,
            "kg/m",
            None,
        );
        v.range("rope.length_m", r.length_m, 1.0, 12_000.0, "m");
        v.range(
            "rope.normal_drag_coefficient",
            r.normal_drag_coefficient,
            0.0,
            3.0,
            "",
        );
        v.range(
            "rope.tangential_drag_coefficient",
            r.tangential_drag_coefficient,
            0.0,
            1.0,
            "",
        );
        let sp = &r.segments;
        v.range(
            "rope.segments.fine_length_m",
            sp.fine_length_m,
            0.01,
            100.0,
            "m",
        );
        v.range(
            "rope.segments.fine_span_m",
            sp.fine_span_m,
            0.0,
            1000.0,
            "m",
        );
        v.range("rope.segments.growth_ratio", sp.growth_ratio, 1.0, 3.0, "");
        v.range(
            "rope.segments.coarse_length_m",
            sp.coarse_length_m,
            0.01,
            1000.0,
            "m",
        );
        if sp.fine_length_m.is_finite() && sp.coarse_length_m.is_finite() {
            v.check(
                sp.coarse_length_m >= sp.fine_length_m,
                "rope.segments.coarse_length_m",
                "must be at least rope.segments.fine_length_m",
            );
        }
        if sp.fine_length_m.is_finite() && r.length_m.is_finite() {
            v.check(
                sp.fine_length_m <= r.length_m,
                "rope.segments.fine_length_m",
                "must not exceed rope.length_m",
            );
        }
        if self.model == Model::Flexible
            && let Some(n) = crate::rope::plan::segment_count(r)
        {
            v.check(
                n <= 20_000,
                "rope.segments",
                format!(
                    "gives {n} segments (more than 20 000): raise fine_length_m or coarse_length_m"
                ),
            );
        }
        // The direct solve linearises about the geometry at the start of the step,
        // so a transverse wave must not cross a segment within a step: dt ≤ L/c
        // with c = √(T/m′) at the static top tension (snap loads raise c; the
        // implicit terms give the margin).
        if self.model == Model::Flexible
            && self.simulation.line_solver == LineSolver::Direct
            && crate::rope::plan::segment_count(r).is_some_and(|n| n <= 20_000)
        {
            let shortest = crate::rope::plan::segment_lengths(r)
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            let c = self.transverse_wave_speed_m_s(r.mass_per_length_kg_m);
            let limit = shortest / c;
            if limit.is_finite() && limit > 0.0 {
                v.check(
                    self.simulation.dt_s <= limit,
                    "simulation.dt_s",
                    format!(
                        "{} s is too long for the direct solve: a transverse wave \
                         (c = {c:.0} m/s at the static tension) crosses the {shortest} m \
                         segments in {limit:.4} s; shorten dt_s or lengthen the segments \
                         (rope.segments.fine_length_m)",
                        self.simulation.dt_s
                    ),
                );
            }
        }
        let dmp = &r.damping;
        v.range(
            "rope.damping.axial_n_s_m",
            dmp.axial_n_s_m,
            0.0,
            1e9,
            "N·s/m",
        );
        v.range(
            "rope.damping.shear_n_s_m",
            dmp.shear_n_s_m,
            0.0,
            1e9,
            "N·s/m",
        );
        v.range(
            "rope.damping.rotational_n_m_s_rad",
            dmp.rotational_n_m_s_rad,
            0.0,
            1e9,
            "N·m·s/rad",
        );

        let sh = &self.sheave;
        if sh.diameter_m != 0.0 {
            v.range(
                "sheave.diameter_m",
                sh.diameter_m,
                0.05,
                10.0,
                "m (0 = 40·d)",
            );
        }
        v.range("sheave.mass_kg", sh.mass_kg, 1.0, 1e5, "kg");
        v.range(
            "sheave.groove_radius_ratio",
            sh.groove_radius_ratio,
            0.5,
            0.7,
            "× rope diameter",
        );
        v.range(
            "sheave.groove_depth_ratio",
            sh.groove_depth_ratio,
            0.1,
            5.0,
            "× rope diameter",
        );
        v.range(
            "sheave.throat_angle_deg",
            sh.throat_angle_deg,
            10.0,
            90.0,
            "deg (wire-rope sheaves: 30–60°)",
        );
        let dr = &self.drum;
        if dr.barrel_diameter_m != 0.0 {
            v.range(
                "drum.barrel_diameter_m",
                dr.barrel_diameter_m,
                0.05,
                10.0,
                "m (0 = 30·d)",
            );
        }
        v.range("drum.width_m", dr.width_m, 0.05, 20.0, "m");
        v.range("drum.inertia_kg_m2", dr.inertia_kg_m2, 0.01, 1e7, "kg·m²");
        for (i, x) in dr.position_m.iter().enumerate() {
            v.range(&format!("drum.position_m[{i}]"), *x, -500.0, 500.0, "m");
        }

        let l = &self.load;
        v.range_hint(
            "load.mass_kg",
            l.mass_kg,
            1.0,
            1e6,
            "kg",
            (l.mass_kg > 1e6).then_some("a mass in kg is expected, not grams or newtons"),
        );
        v.range("load.volume_m3", l.volume_m3, 0.0, 1e4, "m³");
        for (i, x) in l.size_m.iter().enumerate() {
            v.range(&format!("load.size_m[{i}]"), *x, 0.01, 100.0, "m");
        }
        v.range(
            "load.drag_coefficient_x",
            l.drag_coefficient_x,
            0.0,
            10.0,
            "",
        );
        v.range("load.drag_area_x_m2", l.drag_area_x_m2, 0.0, 1e4, "m²");
        v.range(
            "load.drag_coefficient_z",
            l.drag_coefficient_z,
            0.0,
            10.0,
            "",
        );
        v.range("load.drag_area_z_m2", l.drag_area_z_m2, 0.0, 1e4, "m²");
        v.range(
            "load.added_mass_coefficient",
            l.added_mass_coefficient,
            0.0,
            5.0,
            "",
        );
        if [l.mass_kg, l.volume_m3, s.water_density_kg_m3]
            .iter()
            .all(|x| x.is_finite())
        {
            let buoyant = s.water_density_kg_m3 * l.volume_m3;
            v.check(
                l.mass_kg > buoyant,
                "load.mass_kg",
                format!(
                    "the load floats: {} kg in air against {:.1} kg of displaced water \
                     (load.volume_m3 × simulation.water_density_kg_m3); a hanging load must be \
                     heavier than the water it displaces{}",
                    l.mass_kg,
                    buoyant,
                    if l.volume_m3 > 100.0 {
                        " (load.volume_m3 in litres?)"
                    } else {
                        ""
                    }
                ),
            );
        }

        if let Some(c) = &self.contact {
            v.check(
                self.model == Model::Flexible,
                "contact",
                "the contact model needs model = \"flexible\"",
            );
            v.check(
                self.bare_line.is_none(),
                "contact",
                "a bare line has no sheave: remove [contact] or [bare_line]",
            );
            v.range_hint(
                "contact.segment_length_m",
                c.segment_length_m,
                0.02,
                1.0,
                "m",
                Some("shorter than the groove arc it resolves, longer than 2 cm"),
            );
            v.range("contact.friction", c.friction, 0.0, 1.0, "");
            // The direct solve's step limit on the rope over the sheave: its
            // segments carry the line's tension with mass-scaled inertia.
            if self.simulation.line_solver == LineSolver::Direct
                && c.mass_scale > 0.0
                && r.mass_per_length_kg_m > 0.0
            {
                let c_wave = self.transverse_wave_speed_m_s(r.mass_per_length_kg_m * c.mass_scale);
                let limit = c.segment_length_m / c_wave;
                v.check(
                    limit.is_nan() || limit <= 0.0 || self.simulation.dt_s <= limit,
                    "simulation.dt_s",
                    format!(
                        "{} s is too long for the direct solve of the rope over the sheave: \
                         a transverse wave (c = {c_wave:.1} m/s) crosses its {} m segments in \
                         {limit:.4} s; shorten dt_s or raise contact.mass_scale",
                        self.simulation.dt_s, c.segment_length_m
                    ),
                );
            }
            v.range(
                "contact.drum_side_length_m",
                c.drum_side_length_m,
                0.5,
                50.0,
                "m",
            );
            v.range(
                "contact.load_side_length_m",
                c.load_side_length_m,
                0.5,
                50.0,
                "m",
            );
            v.range("contact.bending_scale", c.bending_scale, 0.0, 1.0, "");
            v.range("contact.mass_scale", c.mass_scale, 1.0, 1e4, "");
            v.range("contact.drum_wound_m", c.drum_wound_m, 0.5, 50.0, "m");
            // Bounded below by the contact segment, once that one is valid.
            v.range(
                "contact.span_segment_length_m",
                c.span_segment_length_m,
                if (0.02..=1.0).contains(&c.segment_length_m) {
                    c.segment_length_m
                } else {
                    0.02
                },
                5.0,
                "m",
            );
            v.range("contact.substeps", c.substeps as f64, 1.0, 256.0, "");
            v.range(
                "contact.pgs_iterations",
                c.pgs_iterations as f64,
                1.0,
                64.0,
                "",
            );
        }

        if let Some(b) = &self.bare_line {
            v.check(
                self.model == Model::Flexible,
                "bare_line",
                "a bare line needs model = \"flexible\"",
            );
            v.range("bare_line.amplitude_m", b.amplitude_m, 0.0, 20.0, "m");
            v.range("bare_line.period_s", b.period_s, 0.1, 100.0, "s");
            v.range("bare_line.top_z_m", b.top_z_m, -1000.0, 100.0, "m");
            v.range("bare_line.ramp_s", b.ramp_s, 0.0, 3600.0, "s");
            match (b.top_motion, &b.record) {
                (TopMotion::Record, None) => v.problem(
                    "bare_line.record",
                    "is required with top_motion = \"record\"",
                ),
                (TopMotion::Record, Some(p)) => {
                    v.check(p.is_file(), "bare_line.record", missing_file(p))
                }
                (_, Some(_)) => v.problem(
                    "bare_line.record",
                    "is only used with top_motion = \"record\"",
                ),
                _ => {}
            }
            v.check(
                self.ahc.mode == AhcMode::Off,
                "ahc.mode",
                "a bare line has no winch: use ahc.mode = \"off\"",
            );
        }
        if let Some(d) = &self.output.dir {
            let t = d.to_string_lossy();
            v.check(
                !t.contains('\\'),
                "output.dir",
                format!("`{t}` holds a backslash: paths here are written with `/`"),
            );
            v.check(
                !t.starts_with('~'),
                "output.dir",
                format!("`{t}` starts with `~`, which only a shell expands; write the folder out"),
            );
            v.check(
                matches!(
                    d.components().next_back(),
                    Some(std::path::Component::Normal(_))
                ),
                "output.dir",
                format!("`{t}` does not name a folder of its own"),
            );
        }
        v.range(
            "output.record_fps",
            self.output.record_fps,
            0.1,
            1000.0,
            "frames per simulated second",
        );
        let h = &self.ahc;
        v.range_hint(
            "ahc.sensor_delay_s",
            h.sensor_delay_s,
            0.0,
            1.0,
            "s",
            (h.sensor_delay_s > 1.0).then_some("motion sensors lag by milliseconds: 50 ms is 0.05"),
        );
        v.range("ahc.sensor_noise_m", h.sensor_noise_m, 0.0, 1.0, "m");
        v.range("ahc.sensor_bias_m", h.sensor_bias_m, -1.0, 1.0, "m");
        v.range("ahc.kp_per_s", h.kp_per_s, 0.0, 1e3, "1/s");
        v.range("ahc.ki_per_s2", h.ki_per_s2, 0.0, 1e3, "1/s²");
        v.range("ahc.kd", h.kd, 0.0, 1e3, "");
        v.range("ahc.feedforward_gain", h.feedforward_gain, 0.0, 2.0, "");
        v.range("ahc.max_speed_m_s", h.max_speed_m_s, 1e-3, 20.0, "m/s");
        v.range("ahc.max_accel_m_s2", h.max_accel_m_s2, 1e-3, 50.0, "m/s²");
        v.range("ahc.max_torque_n_m", h.max_torque_n_m, 1.0, 1e8, "N·m");
        if self.model == Model::Rigid {
            v.check(
                h.mode != AhcMode::Realistic,
                "ahc.mode",
                "\"realistic\" needs model = \"flexible\"; the rigid model supports \"off\" and \"ideal\"",
            );
        }
        v.problems
    }

    fn validate_sea(&self, v: &mut Validator) {
        let sea = &self.sea;
        if let Some(code) = sea.sea_state {
            v.check(
                sea_state_preset(code).is_some(),
                "sea.sea_state",
                format!("has no preset for {code}; presets exist for 3 and 4 (or give hs_m)"),
            );
        }
        if let Some(hs) = sea.hs_m {
            v.range("sea.hs_m", hs, 0.01, 20.0, "m");
            if let Some(p) = sea.sea_state.and_then(sea_state_preset)
                && hs.is_finite()
            {
                v.check(
                    hs >= p.hs_band_m.0 - 1e-9 && hs <= p.hs_band_m.1 + 1e-9,
                    "sea.hs_m",
                    format!(
                        "{hs} m is outside WMO sea state {}'s band {}–{} m",
                        p.code, p.hs_band_m.0, p.hs_band_m.1
                    ),
                );
            }
        }
        if let Some(tp) = sea.tp_s {
            v.range("sea.tp_s", tp, 1.0, 30.0, "s");
        }
        if let Some(g) = sea.gamma {
            v.range("sea.gamma", g, 1.0, 10.0, "");
        }
        v.range(
            "sea.omega_min_rad_s",
            sea.omega_min_rad_s,
            0.01,
            10.0,
            "rad/s",
        );
        v.range(
            "sea.omega_max_rad_s",
            sea.omega_max_rad_s,
            0.02,
            20.0,
            "rad/s",
        );
        if sea.omega_min_rad_s.is_finite() && sea.omega_max_rad_s.is_finite() {
            v.check(
                sea.omega_max_rad_s > sea.omega_min_rad_s,
                "sea.omega_max_rad_s",
                "must be greater than sea.omega_min_rad_s",
            );
        }
        v.check(
            (1..=100_000).contains(&sea.components),
            "sea.components",
            format!("must be 1..=100000 (got {})", sea.components),
        );
        v.range("sea.heading_deg", sea.heading_deg, -360.0, 360.0, "deg");
        v.range("sea.ramp_s", sea.ramp_s, 0.0, 3600.0, "s");
        match sea.source {
            SeaSource::Spectrum => {
                v.check(
                    sea.hs_m.is_some() || sea.sea_state.is_some(),
                    "sea.hs_m",
                    "is required with source = \"spectrum\" (or give sea.sea_state = 3 or 4)",
                );
                v.check(
                    sea.record.is_none(),
                    "sea.record",
                    "is only used with source = \"record\"",
                );
                if sea.spectrum == SpectrumKind::PiersonMoskowitz {
                    v.check(
                        sea.tp_s.is_none() && sea.gamma.is_none(),
                        if sea.tp_s.is_some() {
                            "sea.tp_s"
                        } else {
                            "sea.gamma"
                        },
                        "the paper's P–M (Eq 2) has its peak fixed by Hs; use spectrum = \"jonswap\" to set tp_s or gamma",
                    );
                } else {
                    v.check(
                        sea.tp_s.is_some() || sea.sea_state.is_some(),
                        "sea.tp_s",
                        "is required with spectrum = \"jonswap\" (or give sea.sea_state)",
                    );
                }
            }
            SeaSource::Record => match &sea.record {
                None => v.problem("sea.record", "is required with source = \"record\""),
                Some(p) => v.check(p.is_file(), "sea.record", missing_file(p)),
            },
            SeaSource::Calm => {}
        }
    }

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
        (crate::rope::static_top_tension_n(self) / mass_per_m_kg).sqrt()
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

/// (field, message) problems of the scene file `path` as input errors with the
/// line and column of each field in `map`, in file order.
pub(crate) fn locate(map: &SourceMap, path: &Path, problems: Vec<(String, String)>) -> InputErrors {
    let mut errs: Vec<(usize, InputError)> = problems
        .into_iter()
        .map(|(field, message)| {
            let span = map.span_of(&field);
            let (line, column) = match &span {
                Some(s) => {
                    let (l, c) = map.line_col(s.start);
                    (Some(l), Some(c))
                }
                None => (None, None),
            };
            let order = span.map_or(usize::MAX, |s| s.start);
            (
                order,
                InputError {
                    file: path.to_path_buf(),
                    line,
                    column,
                    field,
                    message,
                },
            )
        })
        .collect();
    errs.sort_by_key(|(o, _)| *o);
    InputErrors(errs.into_iter().map(|(_, e)| e).collect())
}

/// Bytes of a text input file as UTF-8, or an error that says what the file is
/// (UTF-16 is named: an editor on Windows may save it so).
pub(crate) fn utf8_text(bytes: Vec<u8>, path: &Path, what: &str) -> Result<String, InputErrors> {
    let utf16 = bytes.starts_with(&[0xFF, 0xFE])
        || bytes.starts_with(&[0xFE, 0xFF])
        || (bytes.len() >= 4 && (bytes[1] == 0 && bytes[3] == 0 || bytes[0] == 0 && bytes[2] == 0));
    if utf16 {
        return Err(InputErrors::single(
            path,
            "(file)",
            format!("the file is UTF-16 text, not UTF-8; save it as UTF-8 ({what})"),
        ));
    }
    if let Some(i) = bytes.iter().position(|&b| b == 0) {
        return Err(InputErrors::single(
            path,
            "(file)",
            format!("not a UTF-8 text file (a zero byte at offset {i}); {what}"),
        ));
    }
    // A UTF-8 byte-order mark (Windows editors write one) is not part of the text.
    let bytes = match bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]) {
        Some(rest) => rest.to_vec(),
        None => bytes,
    };
    String::from_utf8(bytes).map_err(|e| {
        InputErrors::single(
            path,
            "(file)",
            format!(
                "not a UTF-8 text file (invalid byte at offset {}); {what}",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Why a file a scene names cannot be read as one.
fn missing_file(p: &Path) -> String {
    if p.is_dir() {
        format!("{} is a folder, not a file", p.display())
    } else {
        format!("file {} does not exist", p.display())
    }
}

/// Collects validation problems.
#[derive(Default)]
struct Validator {
    problems: Vec<(String, String)>,
}

impl Validator {
    fn problem(&mut self, field: &str, msg: impl Into<String>) {
        self.problems.push((field.to_string(), msg.into()));
    }

    fn check(&mut self, ok: bool, field: &str, msg: impl Into<String>) {
        if !ok {
            self.problem(field, msg);
        }
    }

    fn range(&mut self, field: &str, x: f64, lo: f64, hi: f64, unit: &str) {
        self.range_hint(field, x, lo, hi, unit, None);
    }

    fn range_hint(
        &mut self,
        field: &str,
        x: f64,
        lo: f64,
        hi: f64,
        unit: &str,
        hint: Option<&str>,
    ) {
        if !x.is_finite() {
            self.problem(field, format!("must be a finite number (got {x})"));
        } else if x < lo || x > hi {
            let mut m = format!("{x} is outside the allowed range {lo} to {hi} {unit}");
            if let Some(h) = hint {
                m.push_str(&format!(" ({h})"));
            }
            self.problem(field, m.trim_end().to_string());
        }
    }
}
