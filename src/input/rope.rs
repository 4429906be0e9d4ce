//! The `[rope]` and `[load]` sections.

use serde::{Deserialize, Serialize};

pub use crate::rope::plan::SegmentPlan;

use super::ship::default_true;

/// The wire rope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Minimum breaking load of the wire, MBL (N); optional. With it the summary
    /// gives the utilisation MPM × `analysis.design_factor` / MBL.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minimum_breaking_load_n: Option<f64>,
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

/// Bushing damping per Table 3, interpreted as physical (force-based) values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BushingDamping {
    /// C11 (Table 3: 1 N·s/mm), the same on every joint whatever its length.
    /// Give this or `axial_n_s`.
    #[serde(default)]
    pub axial_n_s_m: Option<f64>,
    /// The axial dashpot as a property of the wire, MoorDyn's BA (N·s: force per
    /// unit strain rate): each joint gets BA ÷ its elastic length, as its
    /// stiffness is EA ÷ that length, so a half-length end joint damps its own
    /// mode as the others do. Give this or `axial_n_s_m`.
    #[serde(default)]
    pub axial_n_s: Option<f64>,
    /// C22 = C33 (Table 3: 1 N·s/mm).
    pub shear_n_s_m: f64,
    /// C44–C66 (Table 3: "10", unit garbled; read as N·m·s/rad).
    pub rotational_n_m_s_rad: f64,
    /// Keep the axial dashpot of a slack joint of the line (MoorDyn's convention:
    /// its segment damping acts in compression too). Default false: a slack wire
    /// carries no axial force, spring or dashpot.
    #[serde(default)]
    pub in_slack: bool,
}

impl Default for BushingDamping {
    fn default() -> Self {
        BushingDamping {
            axial_n_s_m: Some(1000.0),
            axial_n_s: None,
            shear_n_s_m: 1000.0,
            rotational_n_m_s_rad: 10.0,
            in_slack: false,
        }
    }
}

/// The underwater load (a box).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Height of the line's attachment above the box's centre (m); absent: half
    /// of `size_m[2]`, the top face. A top-hung box is a pendulum about that
    /// point, its swing coupled to the line's lateral motion; 0 hangs it by its
    /// centre, where its rotation leaves its translation alone (a point load, as
    /// MoorDyn's Point or OrcaFlex's 3D buoy). Above the top face it is a taut
    /// sling set held rigid (OrcaFlex's 6D buoy connection), at most twice the
    /// box's largest side above it; longer slings belong in `rope.length_m`.
    #[serde(default)]
    pub attachment_height_m: Option<f64>,
    /// How the drag's axes combine: "per_axis" (default; the paper's Eq 8 and 10)
    /// or "vector" (Morison on the velocity vector, MoorDyn's convention).
    #[serde(default)]
    pub drag_law: crate::env::hydro::DragLaw,
}

impl Load {
    /// The attachment's height above the centre (m), the default resolved.
    pub fn attachment_height(&self) -> f64 {
        self.attachment_height_m.unwrap_or(self.size_m[2] / 2.0)
    }
}

fn default_box() -> [f64; 3] {
    [1.5, 1.5, 1.5]
}
