//! The hoisting sheave's groove and flanges, from the sheave's and the rope's
//! dimensions: the
//! dimensions both contact paths read, and the parry shape of rapier's.
//!
//! Frame: the sheave body's local Y is its axle; the groove's mid-plane is local
//! y = 0. Radii are measured from the axle.

use rapier3d_f64::prelude::*;

/// Points per circle in the polyhedral flanks (chord sag 0.05 % of the radius).
const CIRCLE_POINTS: usize = 96;

/// Groove and flange dimensions of a sheave, derived from its and the rope's
/// dimensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheaveGeometry {
    /// Rope-centre (pitch) radius with the rope on the groove bottom.
    pub pitch_radius_m: f64,
    /// Rope radius.
    pub rope_radius_m: f64,
    /// Radius of the groove bottom (tread).
    pub root_radius_m: f64,
    /// Half width of the flat groove bottom.
    pub bottom_half_width_m: f64,
    /// Groove depth, bottom to flange tip.
    pub depth_m: f64,
    /// Half of the throat angle (flank lean from the radial direction).
    pub flank_half_angle_rad: f64,
    /// Thickness of each flange beyond the flank.
    pub flange_thickness_m: f64,
    /// Mass of the wheel.
    pub mass_kg: f64,
}

impl SheaveGeometry {
    /// A sheave of pitch diameter `diameter_m` and mass `mass_kg` for a rope of
    /// `rope_diameter_m`: groove radius and depth as ratios of the rope diameter,
    /// and the throat (the angle between the flanks, degrees).
    pub fn new(
        diameter_m: f64,
        groove_radius_ratio: f64,
        groove_depth_ratio: f64,
        throat_angle_deg: f64,
        mass_kg: f64,
        rope_diameter_m: f64,
    ) -> Self {
        let r = rope_diameter_m / 2.0;
        let rg = groove_radius_ratio * rope_diameter_m;
        let h = (throat_angle_deg / 2.0).to_radians();
        SheaveGeometry {
            pitch_radius_m: diameter_m / 2.0,
            rope_radius_m: r,
            root_radius_m: diameter_m / 2.0 - r,
            // Flanks tangent to the groove circle of radius rg that holds the rope.
            bottom_half_width_m: rg * (1.0 - h.sin()) / h.cos(),
            depth_m: groove_depth_ratio * rope_diameter_m,
            flank_half_angle_rad: h,
            flange_thickness_m: 1.5 * rope_diameter_m,
            mass_kg,
        }
    }

    /// Radius of the flange tips.
    pub fn flange_radius_m(&self) -> f64 {
        self.root_radius_m + self.depth_m
    }

    /// Lateral (axial) distance from the groove mid-plane to the flange lip: a rope
    /// centre farther out than this has left the groove.
    pub fn lip_offset_m(&self) -> f64 {
        self.bottom_half_width_m + self.depth_m * self.flank_half_angle_rad.tan()
    }

    /// Whether a rope centre at `radial_m` from the axle is on the wheel or just off
    /// it (within one rope diameter of the flange tips).
    pub fn near_wheel(&self, radial_m: f64) -> bool {
        radial_m < self.flange_radius_m() + 2.0 * self.rope_radius_m
    }

    /// Half the overall width of the wheel.
    pub fn half_width_m(&self) -> f64 {
        self.lip_offset_m() + self.flange_thickness_m
    }

    /// Polar moment of inertia about the axle: a rim-heavy wheel, ½·m·(R_f² + R_hub²)
    /// with the hub at half the root radius.
    pub fn inertia_kg_m2(&self) -> f64 {
        let hub = 0.5 * self.root_radius_m;
        0.5 * self.mass_kg * (self.flange_radius_m().powi(2) + hub * hub)
    }

    /// The wheel as a compound of convex pieces: a cylinder for the groove bottom and,
    /// each side, the convex hull of the flank frustum and the flange.
    pub fn shape(&self) -> SharedShape {
        let b = self.bottom_half_width_m;
        let lip = self.lip_offset_m();
        let rf = self.flange_radius_m();
        let mut parts = vec![(Pose::IDENTITY, SharedShape::cylinder(b, self.root_radius_m))];
        for side in [-1.0, 1.0] {
            let mut pts = Vec::with_capacity(3 * CIRCLE_POINTS);
            for (y, rho) in [
                (b, self.root_radius_m),
                (lip, rf),
                (lip + self.flange_thickness_m, rf),
            ] {
                for k in 0..CIRCLE_POINTS {
                    let a = std::f64::consts::TAU * k as f64 / CIRCLE_POINTS as f64;
                    pts.push(Vector::new(rho * a.cos(), side * y, rho * a.sin()));
                }
            }
            let hull = SharedShape::convex_hull(&pts).expect("a frustum hull is never degenerate");
            parts.push((Pose::IDENTITY, hull));
        }
        SharedShape::compound(parts)
    }
}
