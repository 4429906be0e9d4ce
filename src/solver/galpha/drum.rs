//! The winch drum in the generalized-α solve: the chain's first body, turning
//! on its axle relative to its mount (the ship), driven by the winch motor's
//! speed loop with its torque limit and pulled by the rope's first joint. Its
//! angle relative to the mount is a scalar unknown of the scheme (a border row
//! and column of the tangent, as the sheave's spin); the body's pose and
//! velocity follow from it and the mount's motion.

use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

use super::element::State;
use super::wheel::SpinDof;

/// The drum as a scalar unknown of the solve.
#[derive(Debug, Clone)]
pub(super) struct DrumTerm {
    /// The drum body (the chain's body 0).
    pub(super) body: RigidBodyHandle,
    /// Its index among the solve's scalar unknowns.
    pub(super) border: usize,
    /// The mount, as a given body of the solve (its slot there).
    pub(super) mount_slot: usize,
    /// The drum's centre, and its rotation at angle 0, in the mount's frame.
    centre_local: Vector3<f64>,
    rot_local: UnitQuaternion<f64>,
    /// Polar moment of inertia of drum and drive (kg·m²).
    inertia_kg_m2: f64,
    /// The motor: torque per unit speed error (N·m·s/rad), and its limit (N·m).
    gain_n_m_s: f64,
    max_torque_n_m: f64,
    /// Commanded speed relative to the mount (rad/s), set before each step.
    pub(super) target_rad_s: f64,
    /// The angle relative to the mount (rad, from its start) and its rates.
    pub(super) dof: SpinDof,
    /// The mount's angular acceleration about the axle over the world step
    /// (rad/s²).
    pub(super) mount_accel: f64,
}

impl DrumTerm {
    /// The drum `body` on a mount at `m` now, its index `border` among the
    /// scalar unknowns.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        body: RigidBodyHandle,
        border: usize,
        mount_slot: usize,
        m: &State,
        drum: &State,
        inertia_kg_m2: f64,
        gain_n_m_s: f64,
        max_torque_n_m: f64,
    ) -> DrumTerm {
        DrumTerm {
            body,
            border,
            mount_slot,
            centre_local: m.q.inverse() * (drum.x - m.x),
            rot_local: m.q.inverse() * drum.q,
            inertia_kg_m2,
            gain_n_m_s,
            max_torque_n_m,
            target_rad_s: 0.0,
            dof: SpinDof::default(),
            mount_accel: 0.0,
        }
    }

    /// The axle (world) with the mount at `m`.
    pub(super) fn axle(&self, m: &State) -> Vector3<f64> {
        m.q * (self.rot_local * Vector3::y())
    }

    /// The drum body's state with the mount at `m`, at the angle `x` and
    /// spin `v` relative to it.
    pub(super) fn state(&self, m: &State, x: f64, v: f64) -> State {
        let c = m.x + m.q * self.centre_local;
        let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), x);
        State {
            x: c,
            q: m.q * self.rot_local * turn,
            v: m.v + m.w.cross(&(c - m.x)),
            w: m.w + self.axle(m) * v,
        }
    }

    /// The motor's torque along the axle at the spin `v` relative to the
    /// mount (N·m): the speed loop, held at its limit.
    pub(super) fn motor_n_m(&self, v: f64) -> f64 {
        (self.gain_n_m_s * (self.target_rad_s - v)).clamp(-self.max_torque_n_m, self.max_torque_n_m)
    }

    /// ∂(motor torque)/∂v: −gain inside the limit, 0 at it.
    pub(super) fn motor_slope(&self, v: f64) -> f64 {
        if (self.gain_n_m_s * (self.target_rad_s - v)).abs() < self.max_torque_n_m {
            -self.gain_n_m_s
        } else {
            0.0
        }
    }

    /// The spin's residual I·(ṡ + the mount's angular acceleration) − motor −
    /// the rope's torque `rope_n_m` along the axle.
    pub(super) fn residual(&self, rope_n_m: f64) -> f64 {
        self.inertia_kg_m2 * (self.dof.vd1 + self.mount_accel)
            - self.motor_n_m(self.dof.v1)
            - rope_n_m
    }

    /// ∂(residual)/∂ṡ before the rope's share, for ∂v/∂ṡ = `gv`.
    pub(super) fn inertia(&self, gv: f64) -> f64 {
        self.inertia_kg_m2 - self.motor_slope(self.dof.v1) * gv
    }

    /// The inertia alone (kg·m²).
    pub(super) fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// Gives the drum body its state `s` (before rapier steps it on its axle,
    /// and after, in place of rapier's).
    pub(super) fn write(&self, world: &mut PhysicsWorld, s: &State, pose: bool) {
        let b = &mut world.bodies[self.body];
        b.set_linvel(crate::math::to_vector(&s.v), false);
        b.set_angvel(crate::math::to_vector(&s.w), false);
        if pose {
            b.set_position(
                Pose::from_parts(crate::math::to_vector(&s.x), super::rq(&s.q)),
                false,
            );
        }
    }
}
