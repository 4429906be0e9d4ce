//! Hydrodynamic forces in still water: buoyancy, Morison drag on rope segments,
//! and the load's drag (Eq 10) and added mass.

use rapier3d_f64::math::Vector;
use serde::{Deserialize, Serialize};

/// Water properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Water {
    /// Density.
    pub rho: f64,
    /// Gravity.
    pub g: f64,
    /// Height of the still-water surface.
    pub surface_z: f64,
}

/// The rope's diameter and Morison coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RopeDrag {
    /// Diameter d.
    pub diameter_m: f64,
    /// Normal drag coefficient C_n (Eq 8).
    pub cn: f64,
    /// Tangential drag coefficient C_t (on the surface πd).
    pub ct: f64,
}

/// Buoyancy plus Morison drag on a rope segment of length `l` with unit axis
/// `axis`, moving at `v` through still water. Drag: normal ½ρC_n·d·l·|v_n|v_n
/// (Eq 8's C_n), tangential ½ρC_t·πd·l·|v_t|v_t. Buoyancy ρg·πd²/4·l when the
/// segment's centre is below the surface.
pub fn segment_force(
    w: &Water,
    rope: &RopeDrag,
    centre_z: f64,
    axis: Vector,
    v: Vector,
    l: f64,
) -> Vector {
    let (d, cn, ct) = (rope.diameter_m, rope.cn, rope.ct);
    if centre_z > w.surface_z {
        return Vector::ZERO;
    }
    let vt = axis * v.dot(axis);
    let vn = v - vt;
    let buoy = Vector::new(
        0.0,
        0.0,
        w.rho * w.g * std::f64::consts::PI * d * d / 4.0 * l,
    );
    let fn_ = -0.5 * w.rho * cn * d * l * vn.length() * vn;
    let ft = -0.5 * w.rho * ct * std::f64::consts::PI * d * l * vt.length() * vt;
    buoy + fn_ + ft
}

/// How the load's quadratic drag combines its axes (`load.drag_law`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum DragLaw {
    /// −½ρ·C_i·S_i·|v_i|·v_i on each axis alone: the paper's Eq 8 and 10, the
    /// component form of OrcaFlex's buoys.
    #[default]
    PerAxis,
    /// −½ρ·C_i·S_i·|v|·v_i: Morison's drag on the velocity vector (MoorDyn's Point
    /// and Body, DNV-RP-H103), so a heaving load's drag damps its sway as well.
    Vector,
}

impl DragLaw {
    /// The speed that multiplies each component of velocity `v` (m/s).
    pub fn speeds<const N: usize>(self, v: [f64; N]) -> [f64; N] {
        match self {
            DragLaw::PerAxis => v.map(f64::abs),
            DragLaw::Vector => [v.iter().map(|x| x * x).sum::<f64>().sqrt(); N],
        }
    }
}

/// The load's coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadHydro {
    /// Displaced volume.
    pub volume_m3: f64,
    /// ½ρ C_x S_x (applied on x and y).
    pub drag_x: f64,
    /// ½ρ C_z S_z.
    pub drag_z: f64,
    /// Added mass A = C_A·ρ·V.
    pub added_mass_kg: f64,
    /// How the drag's axes combine.
    pub drag_law: DragLaw,
}

/// Buoyancy and drag on the load (Eq 10's ρgV and −½ρC S|v|v by `drag_law`, the
/// x coefficients also on y), plus the upward force A·g that cancels the gravity
/// rapier applies to the added mass it carries as extra inertia.
pub fn load_force(w: &Water, h: &LoadHydro, v: Vector) -> Vector {
    let [sx, sy, sz] = h.drag_law.speeds([v.x, v.y, v.z]);
    Vector::new(
        -h.drag_x * sx * v.x,
        -h.drag_x * sy * v.y,
        w.rho * w.g * h.volume_m3 + h.added_mass_kg * w.g - h.drag_z * sz * v.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A load heaving at 2 m/s and swaying at 0.1 m/s: per axis, the sway's drag
    /// is ½ρC S·0.1²; on the velocity vector, ½ρC S·|v|·0.1, 20 times that; the
    /// heave's drag is the same to 0.13 %.
    #[test]
    fn the_vector_law_damps_sway_with_the_heave_speed() {
        let w = Water {
            rho: 1025.0,
            g: 9.81,
            surface_z: 0.0,
        };
        let law = |drag_law| LoadHydro {
            volume_m3: 0.0,
            drag_x: 100.0,
            drag_z: 50.0,
            added_mass_kg: 0.0,
            drag_law,
        };
        let v = Vector::new(0.1, 0.0, 2.0);
        let speed = (0.1f64 * 0.1 + 4.0).sqrt();
        let a = load_force(&w, &law(DragLaw::PerAxis), v);
        let b = load_force(&w, &law(DragLaw::Vector), v);
        assert!((a.x + 100.0 * 0.1 * 0.1).abs() < 1e-12, "{a:?}");
        assert!((b.x + 100.0 * speed * 0.1).abs() < 1e-12, "{b:?}");
        assert!((a.z + 50.0 * 4.0).abs() < 1e-12 && (b.z + 50.0 * speed * 2.0).abs() < 1e-12);
        assert!(b.x / a.x > 19.9 && (b.z / a.z - 1.0).abs() < 1.3e-3);
    }
}
