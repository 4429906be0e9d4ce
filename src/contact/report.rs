//! What rapier's contacts say of the rope on a wheel after a step: normal force,
//! wrap angle, slip.

use rapier3d_f64::prelude::*;

/// `user_data` of a rope segment's collider, so contact pairs can tell the rope.
pub const ROPE_COLLIDER: u128 = 1;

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

/// How many segments beyond the last pressing ones the legs' directions are
/// read for [`deflection_wrap`]: past the bend's transition (√(EI/T) ≈ 0.09 m,
/// under one 0.1 m segment, at the baseline's tension and bending).
pub const WRAP_LEG_OFFSET: usize = 4;

/// The wrap from the rope's directions `into` and `out_of` the contact (the
/// segments either side of it) about the axle `axle`: the angle the rope turns
/// through, which on a wheel is the arc it lies on (exact for straight legs,
/// where the span of touching segments is within a segment or two). The turn
/// is within [0, π]; `span`, the coarse [`arc_span`], picks the branch beyond π.
pub fn deflection_wrap(
    into: nalgebra::Vector3<f64>,
    out_of: nalgebra::Vector3<f64>,
    axle: nalgebra::Vector3<f64>,
    span: f64,
) -> f64 {
    let plane = |u: nalgebra::Vector3<f64>| u - axle * u.dot(&axle);
    let (u, v) = (plane(into), plane(out_of));
    let turn = u.cross(&v).norm().atan2(u.dot(&v));
    if span > std::f64::consts::PI {
        std::f64::consts::TAU - turn
    } else {
        turn
    }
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
