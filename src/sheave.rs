//! The hoisting sheave: grooved-wheel geometry built from parry shapes, the
//! contact readout (normal force, wrap angle, slip) and the sheave-escape
//! criterion.
//!
//! Frame: the sheave body's local Y is its axle; the groove's mid-plane is local
//! y = 0. Radii are measured from the axle.

use rapier3d_f64::prelude::*;

use crate::scene::Sheave as SheaveScene;

/// Points per circle in the polyhedral flanks (chord sag 0.05 % of the radius).
const CIRCLE_POINTS: usize = 96;

/// `user_data` of a rope segment's collider, so contact pairs can tell the rope.
pub const ROPE_COLLIDER: u128 = 1;

/// Groove and flange dimensions of a sheave, derived from the scene and rope.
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
    /// From the scene's sheave and the rope diameter.
    pub fn new(s: &SheaveScene, rope_diameter_m: f64) -> Self {
        let r = rope_diameter_m / 2.0;
        let rg = s.groove_radius_ratio * rope_diameter_m;
        let h = (s.throat_angle_deg / 2.0).to_radians();
        SheaveGeometry {
            pitch_radius_m: s.diameter_m / 2.0,
            rope_radius_m: r,
            root_radius_m: s.diameter_m / 2.0 - r,
            // Flanks tangent to the groove circle of radius rg that holds the rope.
            bottom_half_width_m: rg * (1.0 - h.sin()) / h.cos(),
            depth_m: s.groove_depth_ratio * rope_diameter_m,
            flank_half_angle_rad: h,
            flange_thickness_m: 1.5 * rope_diameter_m,
            mass_kg: s.mass_kg,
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

/// Contact state of the rope on a sheave (or drum) after a step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactReport {
    /// Vector sum of the contact forces on the wheel (world frame, N).
    pub force_n: Vector,
    /// Sum of the normal force magnitudes (N).
    pub normal_sum_n: f64,
    /// Angle between the first and last rope segment in contact, plus one
    /// segment's angular length (rad); 0 when nothing touches.
    pub wrap_rad: f64,
    /// Rope segments touching.
    pub segments_in_contact: usize,
    /// Mean tangential speed of the touching rope relative to the wheel's rim (m/s).
    pub slip_m_s: f64,
}

/// Reads the contacts between `wheel` (a collider) and the rope's colliders
/// (tagged [`ROPE_COLLIDER`], segments `segment_length_m` long) after a step of
/// length `dt`.
pub fn contact_report(
    world: &PhysicsWorld,
    wheel: ColliderHandle,
    dt: f64,
    segment_length_m: f64,
) -> ContactReport {
    let mut rep = ContactReport::default();
    let wheel_body = match world.colliders[wheel].parent() {
        Some(b) => &world.bodies[b],
        None => return rep,
    };
    let centre = wheel_body.translation();
    let axle = wheel_body.rotation() * Vector::Y;
    // Angles about the axle from an arbitrary reference.
    let e1 = axle.any_orthonormal_vector();
    let e2 = axle.cross(e1);
    let mut angles: Vec<(f64, f64)> = Vec::new();
    let mut slip = 0.0;
    for pair in world.narrow_phase.contact_pairs_with(wheel) {
        let PairContacts::Rigid(rc) = &pair.contacts else {
            continue;
        };
        let other = if pair.collider1 == wheel {
            pair.collider2
        } else {
            pair.collider1
        };
        if world.colliders[other].user_data != ROPE_COLLIDER {
            continue;
        }
        // The manifold normal points from collider1 to collider2; the force on the
        // wheel points away from the rope.
        let sign = if pair.collider1 == wheel { -1.0 } else { 1.0 };
        let mut touched = false;
        for m in rc.solver_manifolds() {
            let mut imp = 0.0;
            for p in &m.points {
                imp += p.data.impulse;
            }
            if imp > 0.0 {
                touched = true;
                let f = imp / dt;
                rep.normal_sum_n += f;
                rep.force_n += m.data.normal * (sign * f);
            }
        }
        if touched {
            let Some(parent) = world.colliders[other].parent() else {
                continue;
            };
            let b = &world.bodies[parent];
            let rel = b.translation() - centre;
            let radial = rel - axle * rel.dot(axle);
            let rho = radial.length().max(1e-9);
            let ang = radial.dot(e2).atan2(radial.dot(e1));
            angles.push((ang, segment_length_m / rho));
            // Rim velocity at the rope's position versus the rope's velocity, along
            // the circumferential direction.
            let tangent = axle.cross(radial / rho);
            let v_rope = b.linvel().dot(tangent);
            let v_rim = wheel_body.velocity_at_point(b.translation()).dot(tangent);
            slip += v_rope - v_rim;
            rep.segments_in_contact += 1;
        }
    }
    if !angles.is_empty() {
        rep.slip_m_s = slip / angles.len() as f64;
        rep.wrap_rad = arc_span(&mut angles);
    }
    rep
}

/// Angular span of a set of (angle, angular length) contacts on a circle: the
/// complement of the largest gap between sorted contact angles, plus the mean
/// angular length of one contact. Sorts `angles` in place.
pub fn arc_span(angles: &mut [(f64, f64)]) -> f64 {
    let tau = std::f64::consts::TAU;
    for a in angles.iter_mut() {
        a.0 = a.0.rem_euclid(tau);
    }
    angles.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (first, last) = (angles[0].0, angles[angles.len() - 1].0);
    let mut gap = tau - (last - first);
    for w in angles.windows(2) {
        gap = gap.max(w[1].0 - w[0].0);
    }
    let seg = angles.iter().map(|x| x.1).sum::<f64>() / angles.len() as f64;
    (tau - gap + seg).min(tau)
}

/// Position of a rope point relative to a sheave: lateral offset from the groove
/// mid-plane (along the axle, m) and radial distance from the axle (m).
pub fn groove_coordinates(sheave_pose: &Pose, p: Vector) -> (f64, f64) {
    let local = sheave_pose.inverse_transform_point(p);
    let radial = (local.x * local.x + local.z * local.z).sqrt();
    (local.y, radial)
}

/// The sheave-escape criterion: a rope centre within the flange radius plus one
/// rope diameter of the axle (on the wheel, or just off it) lies farther from the
/// groove mid-plane than the flange lip.
pub fn escaped(g: &SheaveGeometry, lateral_m: f64, radial_m: f64) -> bool {
    g.near_wheel(radial_m) && lateral_m.abs() > g.lip_offset_m()
}
