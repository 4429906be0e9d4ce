//! The bushing element (Eq 11–12) between two consecutive rope bodies: a rapier
//! joint with six force-based motors, or the same spring-damper as a force
//! element of the implicit solve ([`crate::solver::chain`]). Its axial state and
//! the wire's slack switch.

use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

use super::body::substep_s;

/// How the bushings of the line (the rope below the sheave) are solved.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum LineSolver {
    /// Each bushing is a rapier joint with six force-based motors, solved by
    /// rapier's PGS with the other constraints (the tests' reference path).
    Rapier,
    /// The bushings are force elements, linearised and integrated by backward
    /// Euler in one block-tridiagonal solve per step (exact and O(N);
    /// `crate::solver::implicit`); rapier integrates the bodies.
    Direct,
    /// The line, and with `[contact]` the rope over the sheave, its contact
    /// with the wheel and the drum, integrated by its own second-order
    /// generalized-α scheme with Newton iterations (`crate::solver::galpha`);
    /// the bushings are force elements and rapier keeps the world. The default.
    #[default]
    GeneralizedAlpha,
}

/// The settings of the generalized-α solve ([`LineSolver::GeneralizedAlpha`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenAlphaSpec {
    /// Spectral radius at infinite frequency ρ∞, in [0, 1].
    pub rho_infinity: f64,
    /// The local error allowed per step on any body's position (m), when the
    /// solve chooses its own step (dt/2^k, at most dt); `None`: the step is dt.
    pub step_tolerance_m: Option<f64>,
}

const AXES: [JointAxis; 6] = [
    JointAxis::LinX,
    JointAxis::LinY,
    JointAxis::LinZ,
    JointAxis::AngX,
    JointAxis::AngY,
    JointAxis::AngZ,
];

/// A bushing's parameters (Eq 11–12): the two bodies it joins, where, and its
/// stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bushing {
    /// Upper body.
    pub upper: RigidBodyHandle,
    /// Lower body.
    pub lower: RigidBodyHandle,
    /// Anchor on the upper body (local, m).
    pub anchor_upper: Vector,
    /// Anchor on the lower body (local, m).
    pub anchor_lower: Vector,
    /// The rope's direction at rest in the upper body's frame (local −Y, except
    /// where the rope leaves a drum).
    pub axis_upper: Vector,
    /// The lower body's rotation in the upper body's frame at rest (identity,
    /// except where the rope leaves a drum).
    pub rest_rotation: Rotation,
    /// Rope length whose elasticity this joint carries (m).
    pub elastic_length_m: f64,
    /// Eq 12 stiffness, rapier axis order (N/m, N·m/rad).
    pub stiffness: [f64; 6],
    /// Damping, rapier axis order (N·s/m, N·m·s/rad).
    pub damping: [f64; 6],
    /// Axial damping while slack (N·s/m): 0 (a slack wire carries no force), or
    /// the axial damping to keep MoorDyn's convention.
    pub slack_damping_n_s_m: f64,
}

/// One bushing joint between two consecutive bodies of the chain: its
/// parameters, the rapier joint that holds it (if any), and its slack state.
#[derive(Debug, Clone, Copy)]
pub struct RopeJoint {
    /// The bushing's parameters.
    pub bushing: Bushing,
    /// rapier joint (none when the bushing is a force element of the implicit
    /// solve, [`crate::solver::chain::DirectChain`]).
    pub handle: Option<ImpulseJointHandle>,
    /// Whether the axial spring is engaged (false while slack): the state.
    pub taut: bool,
}

/// Axial state of a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointAxial {
    /// Stretch along the rope (m); negative is compression.
    pub stretch_m: f64,
    /// Its rate (m/s).
    pub rate_m_s: f64,
    /// Tension: K·s + C·ṡ when stretched, never negative (N).
    pub tension_n: f64,
}

/// The axial force a bushing transmits at `stretch` (m) and `rate` (m/s),
/// positive in tension and 0 where it would push: spring and dashpot while
/// stretched, the slack dashpot (if kept, `rope.damping.in_slack`) while not.
pub(crate) fn axial_force(b: &Bushing, stretch: f64, rate: f64) -> f64 {
    let f = if stretch > 0.0 {
        b.stiffness[0] * stretch + b.damping[0] * rate
    } else {
        b.slack_damping_n_s_m * rate
    };
    f.max(0.0)
}

/// A rope joint's two anchors (world) and its axis, the upper body's.
fn anchors(world: &PhysicsWorld, jt: &RopeJoint) -> (Vector, Vector, Vector) {
    let b1 = &world.bodies[jt.bushing.upper];
    let b2 = &world.bodies[jt.bushing.lower];
    let p1 = b1.position().transform_point(jt.bushing.anchor_upper);
    let p2 = b2.position().transform_point(jt.bushing.anchor_lower);
    (p1, p2, b1.rotation() * jt.bushing.axis_upper)
}

/// Axial stretch of a rope joint (m): [`joint_axial`]'s, without the rate.
pub fn joint_stretch(world: &PhysicsWorld, jt: &RopeJoint) -> f64 {
    let (p1, p2, axis) = anchors(world, jt);
    (p2 - p1).dot(axis)
}

/// Axial stretch, its rate and the tension of a rope joint.
pub fn joint_axial(world: &PhysicsWorld, jt: &RopeJoint) -> JointAxial {
    let (b1, b2) = (
        &world.bodies[jt.bushing.upper],
        &world.bodies[jt.bushing.lower],
    );
    let (p1, p2, axis) = anchors(world, jt);
    let v1 = b1.velocity_at_point(p1);
    let v2 = b2.velocity_at_point(p2);
    let stretch = (p2 - p1).dot(axis);
    let rate = (v2 - v1).dot(axis);
    let tension = axial_force(&jt.bushing, stretch, rate);
    JointAxial {
        stretch_m: stretch,
        rate_m_s: rate,
        tension_n: tension,
    }
}

/// Axial force the solver applied in a joint's spring-damper over the last substep
/// (its motor impulse ÷ the substep length; positive in tension). On short stiff
/// joints this is the reliable tension: their stretch is below the solver's
/// convergence error, so K·stretch is not.
/// A force element of a [`DirectChain`](crate::solver::chain::DirectChain) (no rapier joint) gives K·s + C·ṡ: the
/// direct solve is exact, so its stretch is.
pub fn joint_solver_tension(world: &PhysicsWorld, jt: &RopeJoint) -> f64 {
    match jt.handle.and_then(|h| world.impulse_joints.get(h)) {
        Some(j) if jt.taut => j.data.motors[0].impulse / substep_s(world),
        Some(_) => 0.0,
        None => joint_axial(world, jt).tension_n,
    }
}

/// The wire cannot push: disengages the axial spring of every joint in compression
/// and re-engages it when stretched again.
pub(crate) fn update_slack(world: &mut PhysicsWorld, joints: &mut [RopeJoint]) {
    let dt = world.integration_parameters.dt;
    for jt in joints.iter_mut() {
        // Engage on the stretch predicted at the end of the step: a joint that
        // re-tensions within the step must not overshoot unrestrained until the
        // next one (that instability appeared in snap loading at dt = 5 ms).
        let a = joint_axial(world, jt);
        // A joint laid exactly at its rest length counts as taut (not slack).
        let taut = a.stretch_m + a.rate_m_s * dt > -1e-12;
        if taut != jt.taut {
            jt.taut = taut;
            if let Some(joint) = jt
                .handle
                .and_then(|h| world.impulse_joints.get_mut(h, false))
            {
                if taut {
                    joint.data.set_motor_position(
                        JointAxis::LinX,
                        0.0,
                        jt.bushing.stiffness[0],
                        jt.bushing.damping[0],
                    );
                } else if jt.bushing.slack_damping_n_s_m > 0.0 {
                    // The dashpot alone: a velocity motor towards zero stretch rate.
                    joint.data.set_motor_position(
                        JointAxis::LinX,
                        0.0,
                        0.0,
                        jt.bushing.slack_damping_n_s_m,
                    );
                } else {
                    // Take the axis off the motor mask: a motor with zero stiffness
                    // and damping is a rigid velocity constraint in rapier (its
                    // coefficients become 0), which would freeze the joint and let
                    // it push.
                    joint.data.motor_axes.remove(JointAxesMask::LIN_X);
                }
            }
        }
    }
}

/// A 6-DOF bushing (Eq 11) between two bodies, inserted in `world` as a rapier
/// joint if given (else a force element for [`DirectChain`](crate::solver::chain::DirectChain)); the joint's x
/// axis is local −Y of both, so its axial coordinate is the stretch.
#[allow(clippy::too_many_arguments)]
pub fn make_joint(
    world: Option<&mut PhysicsWorld>,
    upper: RigidBodyHandle,
    lower: RigidBodyHandle,
    anchor_upper: Vector,
    anchor_lower: Vector,
    elastic_length_m: f64,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> RopeJoint {
    let ends = (upper, lower, anchor_upper, anchor_lower);
    bushing(world, ends, None, elastic_length_m, stiffness, damping)
}

/// As [`make_joint`], for an upper body whose local −Y is not along the rope (a
/// drum): `lower_in_upper` is the lower body's rotation in the upper body's frame
/// at rest. The two joint frames coincide at rest, so nothing is preloaded.
#[allow(clippy::too_many_arguments)]
pub fn make_joint_from(
    world: Option<&mut PhysicsWorld>,
    upper: RigidBodyHandle,
    lower: RigidBodyHandle,
    anchor_upper: Vector,
    anchor_lower: Vector,
    lower_in_upper: Rotation,
    elastic_length_m: f64,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> RopeJoint {
    let ends = (upper, lower, anchor_upper, anchor_lower);
    let turn = Some(lower_in_upper);
    bushing(world, ends, turn, elastic_length_m, stiffness, damping)
}

/// The two above: `ends` are the bodies and their anchors; `lower_in_upper`, if
/// any, the lower body's rotation in the upper's frame at rest.
fn bushing(
    world: Option<&mut PhysicsWorld>,
    (upper, lower, anchor_upper, anchor_lower): (RigidBodyHandle, RigidBodyHandle, Vector, Vector),
    lower_in_upper: Option<Rotation>,
    elastic_length_m: f64,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> RopeJoint {
    let down = Vector::new(0.0, -1.0, 0.0);
    let rest_rotation = lower_in_upper.unwrap_or(Rotation::IDENTITY);
    let (b, axis_upper) = match lower_in_upper {
        None => (
            GenericJointBuilder::new(JointAxesMask::empty())
                .local_anchor1(anchor_upper)
                .local_anchor2(anchor_lower)
                .local_axis1(down)
                .local_axis2(down),
            down,
        ),
        Some(turn) => {
            // Joint x along the lower body's −Y.
            let frame = Rotation::from_rotation_arc(Vector::X, down);
            (
                GenericJointBuilder::new(JointAxesMask::empty())
                    .local_frame1(Pose::from_parts(anchor_upper, turn * frame))
                    .local_frame2(Pose::from_parts(anchor_lower, frame)),
                turn * down,
            )
        }
    };
    RopeJoint {
        handle: insert_bushing(world, upper, lower, b, stiffness, damping),
        bushing: Bushing {
            upper,
            lower,
            anchor_upper,
            anchor_lower,
            axis_upper,
            rest_rotation,
            elastic_length_m,
            stiffness,
            damping,
            slack_damping_n_s_m: 0.0,
        },
        taut: true,
    }
}

fn insert_bushing(
    world: Option<&mut PhysicsWorld>,
    upper: RigidBodyHandle,
    lower: RigidBodyHandle,
    mut b: GenericJointBuilder,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> Option<ImpulseJointHandle> {
    b = b.contacts_enabled(false);
    // Eq 11: a force-based (physical N/m, N·s/m) spring-damper on each DOF.
    for (i, axis) in AXES.iter().enumerate() {
        b = b.motor_model(*axis, MotorModel::ForceBased).motor_position(
            *axis,
            0.0,
            stiffness[i],
            damping[i],
        );
    }
    world.map(|w| w.impulse_joints.insert(upper, lower, b.build(), true))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reported tension is the force the joint transmits, clipped where it
    /// would push: spring and dashpot while stretched; while slack, the slack
    /// dashpot's pull when the joint opens (MoorDyn's segment force), else 0.
    #[test]
    fn axial_force_includes_the_slack_dashpot_pull() {
        let mut b = Bushing {
            upper: RigidBodyHandle::invalid(),
            lower: RigidBodyHandle::invalid(),
            anchor_upper: Vector::ZERO,
            anchor_lower: Vector::ZERO,
            axis_upper: -Vector::Y,
            rest_rotation: Rotation::IDENTITY,
            elastic_length_m: 20.0,
            stiffness: [5.6e6, 0.0, 0.0, 0.0, 0.0, 0.0],
            damping: [1.0e3, 0.0, 0.0, 0.0, 0.0, 0.0],
            slack_damping_n_s_m: 0.0,
        };
        assert_eq!(axial_force(&b, 0.01, -2.0), 5.6e4 - 2.0e3);
        assert_eq!(axial_force(&b, 0.001, -10.0), 0.0);
        assert_eq!(axial_force(&b, -0.1, 3.0), 0.0);
        b.slack_damping_n_s_m = 1.0e3;
        assert_eq!(axial_force(&b, -0.1, 3.0), 3.0e3);
        assert_eq!(axial_force(&b, -0.1, -3.0), 0.0);
    }
}
