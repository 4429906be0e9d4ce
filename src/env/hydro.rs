//! Hydrodynamic forces in still water: buoyancy, Morison drag on rope segments,
//! and the load's drag (Eq 10) and added mass.

use rapier3d_f64::math::Vector;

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
}

/// Buoyancy and drag on the load (Eq 10's ρgV and −½ρC S|v|v per axis, the x
/// coefficients also on y), plus the upward force A·g that cancels the gravity
/// rapier applies to the added mass it carries as extra inertia.
pub fn load_force(w: &Water, h: &LoadHydro, v: Vector) -> Vector {
    Vector::new(
        -h.drag_x * v.x.abs() * v.x,
        -h.drag_x * v.y.abs() * v.y,
        w.rho * w.g * h.volume_m3 + h.added_mass_kg * w.g - h.drag_z * v.z.abs() * v.z,
    )
}
