//! A local model of the rope on the sheave: a grooved wheel (fixed, or free on a
//! revolute joint with its inertia), and a rope of short capsule segments joined
//! by the Eq 11–12 bushings, laid over the top of the wheel between two ends.
//! With rapier's solve, rope and wheel touch through rapier's contacts with
//! Coulomb friction and the joints are bilateral (per-step slack switching on
//! this stiff short chain blew it up, so a slack local rope can carry
//! compression); the implicit solve computes the contacts itself
//! ([`crate::solver::chain`]) and lets these joints go slack (docs/contact.md).
//!
//! World frame: z up, the wheel's axle along world y through the origin, so the
//! rope runs in the x–z plane and a lateral offset is along y.
//!
//! [`SheaveRope`] is a set of bodies and joints in a world it does not own: the
//! flexible rig ([`crate::rig::Rig`]) hangs its line from end B in the same world.
//! [`IsolatedSheave`](crate::model::IsolatedSheave) is the sheave model alone, in a world of its own.

use rapier3d_f64::prelude::*;

use super::body::axle_speed_rad_s;
use super::bushing::{JointAxial, RopeJoint, joint_axial, joint_solver_tension};
use crate::contact::{
    ContactReport, EscapeState, ImpactLaw, SheaveGeometry, contact_report, escaped,
    groove_coordinates,
};

mod build;
mod path;
mod spec;

pub use path::tangent_angles;
pub use spec::{
    DRUM_FLANGE_HEIGHT_M, DRUM_FLANGE_THICKNESS_M, DrumParts, DrumSpec, End, SheaveRopeSpec,
};

/// The bodies and joints of the local model, in a world owned elsewhere.
#[derive(Debug, Clone)]
pub struct SheaveRope {
    /// Wheel geometry.
    pub geometry: SheaveGeometry,
    /// The wheel body.
    pub wheel: RigidBodyHandle,
    /// The wheel's collider.
    pub wheel_collider: ColliderHandle,
    /// End bodies A and B.
    pub ends: [RigidBodyHandle; 2],
    /// Rope segment bodies from A to B.
    pub segments: Vec<RigidBodyHandle>,
    /// Length of every segment.
    pub segment_length_m: f64,
    /// Joints from A to B (joint 0 joins end A to segment 0).
    pub joints: Vec<RopeJoint>,
    /// Joints at the two tangent points (where the rope meets and leaves the wheel).
    pub tangent_joints: [usize; 2],
    /// Wrap angle of the initial rope path.
    pub initial_wrap_rad: f64,
    /// The wheel's mount (fixed or kinematic).
    pub mount: RigidBodyHandle,
    /// The wheel's revolute joint, if it turns.
    pub wheel_joint: Option<ImpulseJointHandle>,
    /// Rope–wheel friction coefficient.
    pub friction: f64,
    /// Positions of the two ends at t = 0 in the wheel's frame.
    pub ends_local: [Vector; 2],
    /// The drum, when modelled (then `ends[0]` is its body).
    pub drum: Option<DrumParts>,
    /// Whether the implicit solve holds the rope (its joints are force elements).
    pub implicit: bool,
    /// The implicit solve's contact law.
    pub law: ImpactLaw,
    /// The implicit solve's rope contact after the last step: on the wheel, and
    /// on the drum.
    pub solved_reports: [Option<ContactReport>; 2],
    /// Half length of each segment's capsule core.
    pub half_core_m: Vec<f64>,
}

impl SheaveRope {
    /// Clears the forces on the rope's bodies before a step of the direct solve
    /// (which adds its own each step).
    pub fn clear_forces(&self, world: &mut PhysicsWorld) {
        for &h in self.segments.iter().chain(&self.ends) {
            if let Some(b) = world.bodies.get_mut(h) {
                b.reset_forces(false);
            }
        }
    }

    /// Moves a kinematic end (0 = A, 1 = B) to `p` by the end of the next step.
    pub fn set_end_target(&self, world: &mut PhysicsWorld, end: usize, p: Vector) {
        let b = &mut world.bodies[self.ends[end]];
        let rot = *b.rotation();
        b.set_next_kinematic_position(Pose::from_parts(p, rot));
    }

    /// Moves the kinematic mount (and so the wheel's axle) to `pose` by the end of
    /// the next step.
    pub fn set_mount_target(&self, world: &mut PhysicsWorld, pose: Pose) {
        world.bodies[self.mount].set_next_kinematic_position(pose);
    }

    /// Sets the force on a [`End::Force`] end (0 = A, 1 = B) for the next step.
    pub fn set_end_force(&self, world: &mut PhysicsWorld, end: usize, f: Vector) {
        let b = &mut world.bodies[self.ends[end]];
        b.reset_forces(false);
        b.add_force(f, false);
    }

    /// Holds the wheel and the rope on it (a braking motor on the wheel's joint,
    /// friction raised to 5 on the wheel), or frees both again.
    pub fn brake_wheel(&self, world: &mut PhysicsWorld, on: bool) {
        if let Some(h) = self.wheel_joint
            && let Some(j) = world.impulse_joints.get_mut(h, true)
            && let Some(r) = j.data.as_revolute_mut()
        {
            if on {
                r.set_motor_velocity(0.0, 1.0e7);
            } else {
                // Off the motor mask: a motor with a zero factor is a rigid velocity
                // constraint in rapier, which would keep the wheel braked.
                j.data.motor_axes.remove(JointAxesMask::ANG_X);
            }
        }
        if let Some(c) = world.colliders.get_mut(self.wheel_collider) {
            c.set_friction(if on { 5.0 } else { self.friction });
        }
    }

    /// Axial state of joint `j`.
    pub fn axial(&self, world: &PhysicsWorld, j: usize) -> JointAxial {
        joint_axial(world, &self.joints[j])
    }

    /// Tension in joint `j` from the solver's impulse (see [`joint_solver_tension`]).
    pub fn tension_n(&self, world: &PhysicsWorld, j: usize) -> f64 {
        joint_solver_tension(world, &self.joints[j])
    }

    /// Contact of the rope on the wheel over the last step.
    pub fn contact(&self, world: &PhysicsWorld) -> ContactReport {
        if let Some(r) = self.solved_reports[0] {
            return r;
        }
        contact_report(
            world,
            self.wheel_collider,
            world.integration_parameters.dt,
            self.segment_length_m,
        )
    }

    /// Angular speed of the wheel about its axle, relative to its mount (rad/s).
    pub fn wheel_speed_rad_s(&self, world: &PhysicsWorld) -> f64 {
        axle_speed_rad_s(world, self.mount, self.wheel)
    }

    /// The segment farthest out of the groove, if any has left it.
    pub fn escape(&self, world: &PhysicsWorld) -> Option<EscapeState> {
        let pose = *world.bodies[self.wheel].position();
        let mut worst: Option<EscapeState> = None;
        for (k, &b) in self.segments.iter().enumerate() {
            let (lat, rad) = groove_coordinates(&pose, world.bodies[b].translation());
            if escaped(&self.geometry, lat, rad)
                && worst.is_none_or(|w| lat.abs() > w.lateral_m.abs())
            {
                worst = Some(EscapeState {
                    segment: k,
                    lateral_m: lat,
                });
            }
        }
        worst
    }

    /// Largest lateral offset of any rope centre on the wheel (m).
    pub fn max_lateral_on_wheel_m(&self, world: &PhysicsWorld) -> f64 {
        let pose = *world.bodies[self.wheel].position();
        self.segments
            .iter()
            .map(|&b| groove_coordinates(&pose, world.bodies[b].translation()))
            .filter(|&(_, rad)| self.geometry.near_wheel(rad))
            .map(|(lat, _)| lat.abs())
            .fold(0.0, f64::max)
    }
}
