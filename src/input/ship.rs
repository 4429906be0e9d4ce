//! The `[sea]`, `[vessel]` and `[a_frame]` sections and the sea-state presets.

use std::path::PathBuf;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Where the sea comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumKind {
    /// The paper's Eq 2 (one-parameter P–M in Hs).
    PiersonMoskowitz,
    /// JONSWAP per DNV-RP-C205 §3.5.5.
    Jonswap,
}

/// The sea.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
pub(super) fn default_true() -> bool {
    true
}
fn default_heading() -> f64 {
    180.0
}

/// How the ship moves in the sea.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum MotionModel {
    /// Through response amplitude operators (heave, pitch, roll; surge, sway and
    /// yaw where the RAO table gives them).
    Rao,
    /// The ship heaves with the wave elevation at O; no pitch or roll.
    FollowWave,
}

/// The format of `vessel.rao_file` (docs/vessel-data.md).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum RaoFormat {
    /// ahcsim's CSV: one heading, x aft, phase a lead (`omega_rad_s,
    /// heave_amp_m_m, …`, optional surge/sway/yaw columns).
    #[default]
    Native,
    /// WAMIT's motion RAO file `.4` (PER BETA I MOD PHA RE IM), all headings,
    /// nondimensional by `vessel.rao_wamit_ulen_m`.
    Wamit,
    /// A CSV of OrcaFlex's RAO header strings (`heading_deg`, `WP`, `XA`, `XP`
    /// … `RZA`, `RZP`): deg/m, phase lag, x forward, y port.
    Orcaflex,
}

/// Ship dimensions and motion model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// RAO table, relative to the scene file; default: closed form.
    pub rao_file: Option<PathBuf>,
    /// Format of `rao_file`: "native" (one heading), "wamit" (`.4`) or
    /// "orcaflex"; the last two hold several headings and `sea.heading_deg`
    /// picks between them.
    #[serde(default, skip_serializing_if = "RaoFormat::is_native")]
    #[schemars(extend("default" = "native"))]
    pub rao_format: RaoFormat,
    /// WAMIT's length scale ULEN of a "wamit" `rao_file`: its rotations are per
    /// (wave amplitude / ULEN).
    #[serde(default = "default_ulen", skip_serializing_if = "is_default_ulen")]
    #[schemars(extend("default" = 1.0))]
    pub rao_wamit_ulen_m: f64,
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
            rao_format: RaoFormat::Native,
            rao_wamit_ulen_m: default_ulen(),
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

fn default_ulen() -> f64 {
    1.0
}
// Defaults left out of the scene as written (its hash stays that of a scene
// from before these fields).
fn is_default_ulen(x: &f64) -> bool {
    *x == default_ulen()
}

impl RaoFormat {
    fn is_native(&self) -> bool {
        *self == RaoFormat::Native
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AFrame {
    /// Distance O→A along x (Table 1: 35 m).
    pub l_oa_m: f64,
    /// Length A→B (Table 1: 6 m).
    pub l_ab_m: f64,
    /// Angle of AB to the horizon (Table 1: 45°).
    pub alpha_deg: f64,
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

/// The A-frame pivot A and tip B in the ship frame (Eq 3's local vector).
pub fn a_frame_points(a: &AFrame) -> (Vector3<f64>, Vector3<f64>) {
    let alpha = a.alpha_deg.to_radians();
    let pa = Vector3::new(a.l_oa_m, 0.0, 0.0);
    let pb = Vector3::new(
        a.l_oa_m + a.l_ab_m * alpha.cos(),
        0.0,
        a.l_ab_m * alpha.sin(),
    );
    (pa, pb)
}
