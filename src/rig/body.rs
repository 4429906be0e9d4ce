//! Body kinematics in rapier's world: the rest rotation of every rope body, how a
//! body moves over a step, and the angle and speed of a body on an axle.

use rapier3d_f64::prelude::*;

/// Rotation mapping local +Y to world +Z.
pub fn q0() -> Rotation {
    Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)
}

/// Length of one rapier substep (a motor's impulse is per substep).
#[inline]
pub fn substep_s(world: &PhysicsWorld) -> f64 {
    let ip = &world.integration_parameters;
    ip.dt / ip.num_solver_iterations.max(1) as f64
}

/// How a body moves over the next step: its origin now, that point's velocity,
/// and the angular velocity.
#[derive(Debug, Clone, Copy)]
pub struct BodyMotion {
    /// The body's origin at the start of the step.
    pub origin: nalgebra::Vector3<f64>,
    /// Velocity of the origin.
    pub v: nalgebra::Vector3<f64>,
    /// Angular velocity.
    pub w: nalgebra::Vector3<f64>,
}

impl BodyMotion {
    /// Velocity of the body's point `p` (world).
    pub fn at(&self, p: &nalgebra::Vector3<f64>) -> nalgebra::Vector3<f64> {
        self.v + self.w.cross(&(p - self.origin))
    }
}

/// The motion of `body` over the next step of length `h`: a kinematic body's
/// from its target pose (as rapier will move it), another's its velocity now.
#[inline]
pub fn body_motion(world: &PhysicsWorld, body: RigidBodyHandle, h: f64) -> BodyMotion {
    let v3 = crate::math::v3;
    let b = &world.bodies[body];
    let (p0, p1) = (b.position(), b.next_position());
    let (v, w) = if b.is_kinematic() {
        (
            v3(p1.translation - p0.translation) / h,
            v3((p1.rotation * p0.rotation.inverse()).to_scaled_axis()) / h,
        )
    } else {
        (v3(b.linvel()), v3(b.angvel()))
    };
    BodyMotion {
        origin: v3(p0.translation),
        v,
        w,
    }
}

/// Angle of `body` about its local Y axis (an axle) relative to `mount`, in
/// (−2π, 2π] (the half-angle of the relative quaternion, doubled).
#[inline]
pub fn axle_angle_rad(world: &PhysicsWorld, mount: RigidBodyHandle, body: RigidBodyHandle) -> f64 {
    let q = world.bodies[mount].rotation().inverse() * *world.bodies[body].rotation();
    2.0 * q.y.atan2(q.w)
}

/// Angular speed of `body` about its local Y axis relative to `mount` (rad/s).
#[inline]
pub fn axle_speed_rad_s(
    world: &PhysicsWorld,
    mount: RigidBodyHandle,
    body: RigidBodyHandle,
) -> f64 {
    let b = &world.bodies[body];
    (b.angvel() - world.bodies[mount].angvel()).dot(b.rotation() * Vector::Y)
}
