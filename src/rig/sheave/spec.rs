//! What the rope over the sheave is built from: its ends, the drum at one of
//! them, and the whole model's parameters.

use rapier3d_f64::prelude::*;

use crate::contact::{GrooveProfile, ImpactLaw, SheaveGeometry};
use crate::rig::bushing::LineSolver;
use crate::rope::RopeProps;

/// How one end of the rope is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// Attached to a kinematic point that the caller moves.
    Kinematic,
    /// A hanging point mass.
    Mass {
        /// Mass of the end body.
        mass_kg: f64,
    },
    /// A weightless body of this mass that the caller pulls with a force
    /// ([`SheaveRope::set_end_force`](super::SheaveRope::set_end_force)): the line's tension below the model.
    Force {
        /// Mass of the end body.
        mass_kg: f64,
    },
}

/// The winch drum at the drum-side end: a barrel with flanges on a revolute
/// joint to the sheave's mount (both are fixed to the ship), turned by a motor,
/// with rope wound on it. Paying out turns it so that its top moves towards the
/// sheave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrumSpec {
    /// Axle position in the wheel's x–z plane (wheel centre at the origin).
    pub centre: [f64; 2],
    /// Barrel radius (the rope's centre runs one rope radius outside it).
    pub barrel_radius_m: f64,
    /// Width between flanges.
    pub width_m: f64,
    /// Rotational inertia of drum and drive about the axle.
    pub inertia_kg_m2: f64,
    /// Rope wound on the barrel at t = 0 (m); the anchor is at its end.
    pub wound_m: f64,
    /// Longest segment of the free span between drum and sheave: the span is
    /// graded from the fine segment length at both ends up to this.
    pub span_segment_m: f64,
    /// The motor's torque limit (N·m).
    pub max_torque_n_m: f64,
    /// Speed-loop gain of the motor: torque per unit speed error (N·m·s/rad).
    pub speed_gain_n_m_s: f64,
}

/// What to build.
#[derive(Debug, Clone, Copy)]
pub struct SheaveRopeSpec {
    /// Wheel geometry.
    pub geometry: SheaveGeometry,
    /// Rope properties.
    pub rope: RopeProps,
    /// Multiplier on the Eq 12 bending stiffness (1 = solid section, as the paper).
    pub bending_scale: f64,
    /// Multiplier on the Eq 12 axial (and shear) stiffness (see docs/contact.md).
    pub axial_scale: f64,
    /// Multiplier on the segments' inertia (not their weight); see docs/contact.md.
    pub mass_scale: f64,
    /// Segment length.
    pub segment_length_m: f64,
    /// Rope end A (x–z plane, x < 0 side) and how it is held.
    pub end_a: ([f64; 2], End),
    /// Rope end B (x > 0 side) and how it is held.
    pub end_b: ([f64; 2], End),
    /// Whether the wheel turns (revolute joint) or is fixed.
    pub free_wheel: bool,
    /// Coulomb friction coefficient rope–wheel.
    pub friction: f64,
    /// Time step.
    pub dt_s: f64,
    /// rapier substeps.
    pub substeps: usize,
    /// PGS iterations per substep.
    pub pgs_iterations: usize,
    /// Gravity.
    pub gravity_m_s2: f64,
    /// Tension the rope is laid with (each joint pre-stretched by T/K), so a run
    /// starts near equilibrium instead of with a shock that buckles the rope.
    pub initial_tension_n: f64,
    /// World pose of the wheel centre at t = 0 (its local y is the axle).
    pub origin: Pose,
    /// Whether the wheel's mount is kinematic (moved with the ship by
    /// [`SheaveRope::set_mount_target`](super::SheaveRope::set_mount_target)) or fixed.
    pub mount_kinematic: bool,
    /// A winch drum in place of end A (whose point is then ignored), if any.
    pub drum: Option<DrumSpec>,
    /// Who solves the rope: rapier's joints and contacts, or the implicit solve
    /// (`Direct`: the joints are force elements of a
    /// [`crate::solver::chain::DirectChain`] and the rope–wheel force is `law`'s).
    pub solver: LineSolver,
    /// The implicit solve's contact law (Eq 13–15); rapier's contacts use
    /// `friction`.
    pub law: ImpactLaw,
}

/// The modelled drum's parts.
#[derive(Debug, Clone, Copy)]
pub struct DrumParts {
    /// The drum body.
    pub body: RigidBodyHandle,
    /// Its collider (barrel and flanges).
    pub collider: ColliderHandle,
    /// The revolute joint (with the motor) to the mount.
    pub joint: ImpulseJointHandle,
    /// Radius of the rope's centre on the barrel.
    pub pitch_radius_m: f64,
    /// Rope wrap on the barrel at t = 0 (rad).
    pub initial_wrap_rad: f64,
    /// Index of the first joint of the free span (where the rope leaves the barrel).
    pub span_start_joint: usize,
    /// What it was built from.
    pub spec: DrumSpec,
}

/// How far the drum's flanges stand above the barrel.
pub const DRUM_FLANGE_HEIGHT_M: f64 = 0.3;

/// How thick the drum's flanges are.
pub const DRUM_FLANGE_THICKNESS_M: f64 = 0.03;

impl DrumParts {
    /// The barrel and its flanges as a contact profile (the implicit solves'
    /// narrow phase).
    pub fn barrel_profile(&self) -> GrooveProfile {
        let rb = self.spec.barrel_radius_m;
        GrooveProfile::drum(
            rb,
            self.spec.width_m / 2.0,
            rb + DRUM_FLANGE_HEIGHT_M,
            DRUM_FLANGE_THICKNESS_M,
        )
    }
}
