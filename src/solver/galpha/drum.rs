//! The winch drum in the generalized-α solve, driven by the winch motor's speed
//! loop (with its payout loop and torque limit) and pulled by the rope's first
//! joint. Its angle relative to its mount is a scalar unknown of the scheme (a
//! border row and column of the tangent, as the sheave's spin); the chain's
//! first body follows from it and a given motion, in one of two ways
//! ([`Placement`]).

use nalgebra::{UnitQuaternion, Vector3, Vector6};
use rapier3d_f64::prelude::*;

use super::element::State;
use super::scheme::Scheme;
use super::wheel::SpinDof;
use crate::solver::DrumCommand;

/// How the chain's first body follows the drum's angle.
#[derive(Debug, Clone, Copy)]
pub(super) enum Placement {
    /// It is the drum, with the rope wound on it (`contact.drum`): it turns on
    /// its axle, its centre and its rotation at angle 0 held in the mount's
    /// frame.
    Turning {
        centre_local: Vector3<f64>,
        rot_local: UnitQuaternion<f64>,
    },
    /// It is the rope's drum-side end (`drum.body`: the line's top, or the
    /// contact model's drum-side end): moved from its given motion by the rope
    /// paid out, r·angle (r the term's `rim_m`) along `dir` (unit) in the frame of the given body
    /// `frame` (the sheave's mount; none: world axes). The drum is a rapier body
    /// of its own, `drum`, on an axle along world Y fixed in the world, `rot0`
    /// its rotation at angle 0.
    Hoisting {
        dir: Vector3<f64>,
        frame: Option<usize>,
        drum: RigidBodyHandle,
        rot0: UnitQuaternion<f64>,
    },
}

/// The drum as a scalar unknown of the solve.
#[derive(Debug, Clone)]
pub(super) struct DrumTerm {
    /// The chain's body 0 (the drum, or the line's top).
    pub(super) body: RigidBodyHandle,
    pub(super) placement: Placement,
    /// Its index among the solve's scalar unknowns.
    pub(super) border: usize,
    /// The given body the placement follows (its slot there): the drum's mount,
    /// or the top's own given motion.
    pub(super) mount_slot: usize,
    /// How far body 0's anchor moves per radian (m): a correction's size, and
    /// a hoisting drum's radius.
    pub(super) rim_m: f64,
    /// Polar moment of inertia of drum and drive (kg·m²).
    inertia_kg_m2: f64,
    /// The motor: torque per unit speed error (N·m·s/rad), and its limit (N·m).
    gain_n_m_s: f64,
    max_torque_n_m: f64,
    /// The winch's command for the world step, and the angle it was given at.
    command: DrumCommand,
    commanded_at_rad: f64,
    /// The angle relative to the mount (rad, from its start) and its rates.
    pub(super) dof: SpinDof,
    /// The mount's angular acceleration about the axle over the world step
    /// (rad/s²).
    pub(super) mount_accel: f64,
    /// Held at its angle (the statics before t = 0): its unknown out of the
    /// solve, as a braked wheel's spin (residual zero, corner one).
    pub(super) held: bool,
}

impl DrumTerm {
    /// The drum `body` on a mount at `m` now (the rope wound on it), its
    /// index `border` among the scalar unknowns; `rim_m` its anchor's lever.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn turning(
        body: RigidBodyHandle,
        border: usize,
        mount_slot: usize,
        m: &State,
        drum: &State,
        rim_m: f64,
        motor: [f64; 3],
    ) -> DrumTerm {
        let placement = Placement::Turning {
            centre_local: m.q.inverse() * (drum.x - m.x),
            rot_local: m.q.inverse() * drum.q,
        };
        DrumTerm::new(body, placement, border, mount_slot, rim_m, motor)
    }

    /// `motor`: inertia (kg·m²), speed gain (N·m·s/rad), torque limit (N·m).
    pub(super) fn new(
        body: RigidBodyHandle,
        placement: Placement,
        border: usize,
        mount_slot: usize,
        rim_m: f64,
        [inertia_kg_m2, gain_n_m_s, max_torque_n_m]: [f64; 3],
    ) -> DrumTerm {
        DrumTerm {
            body,
            placement,
            border,
            mount_slot,
            rim_m,
            inertia_kg_m2,
            gain_n_m_s,
            max_torque_n_m,
            command: DrumCommand::default(),
            commanded_at_rad: 0.0,
            dof: SpinDof::default(),
            mount_accel: 0.0,
            held: false,
        }
    }

    /// The axle (world) with the mount at `m`, when the mount turns it (a
    /// hoisting drum's mount is fixed: zero).
    pub(super) fn axle(&self, m: &State) -> Vector3<f64> {
        match self.placement {
            Placement::Turning { rot_local, .. } => m.q * (rot_local * Vector3::y()),
            Placement::Hoisting { .. } => Vector3::zeros(),
        }
    }

    /// A hoisting drum's payout direction (world) and its frame's angular
    /// velocity, the given bodies at `given`.
    fn payout_dir(&self, given: &[State]) -> (Vector3<f64>, Vector3<f64>) {
        match self.placement {
            Placement::Hoisting {
                dir,
                frame: Some(f),
                ..
            } => (given[f].q * dir, given[f].w),
            Placement::Hoisting { dir, .. } => (dir, Vector3::zeros()),
            Placement::Turning { .. } => (Vector3::zeros(), Vector3::zeros()),
        }
    }

    /// Body 0's motion per unit of the angle (the generalized force's
    /// weights), the given bodies at `given`: its rope's moment about the
    /// axle, or its pull along the payout times the radius.
    pub(super) fn lever(&self, given: &[State]) -> Vector6<f64> {
        match self.placement {
            Placement::Turning { .. } => {
                let a = self.axle(&given[self.mount_slot]);
                Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z)
            }
            Placement::Hoisting { .. } => {
                let d = self.payout_dir(given).0 * self.rim_m;
                Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0)
            }
        }
    }

    /// Body 0's state, the given bodies at `given`, at the angle `x` and spin
    /// `v` relative to its mount.
    pub(super) fn state(&self, given: &[State], x: f64, v: f64) -> State {
        let m = &given[self.mount_slot];
        match self.placement {
            Placement::Turning {
                centre_local,
                rot_local,
            } => {
                let c = m.x + m.q * centre_local;
                let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), x);
                State {
                    x: c,
                    q: m.q * rot_local * turn,
                    v: m.v + m.w.cross(&(c - m.x)),
                    w: m.w + self.axle(m) * v,
                }
            }
            Placement::Hoisting { .. } => {
                let (dir, w) = self.payout_dir(given);
                let arm = dir * (self.rim_m * x);
                State {
                    x: m.x + arm,
                    v: m.v + w.cross(&arm) + dir * (self.rim_m * v),
                    ..*m
                }
            }
        }
    }

    /// At angle 0, spinning relative to its mount at `m` as the world has it.
    pub(super) fn start_dof(&self, world: &PhysicsWorld, m: &State) -> SpinDof {
        match self.placement {
            Placement::Turning { .. } => SpinDof::spinning(world, self.body, m, &self.axle(m)),
            Placement::Hoisting { drum, .. } => SpinDof::at(world.bodies[drum].angvel().y),
        }
    }

    /// The winch's command for the next world step (the angle now its
    /// reference).
    pub(super) fn set_command(&mut self, c: DrumCommand) {
        self.command = c;
        self.commanded_at_rad = self.dof.x1;
    }

    /// The speed loop's error at the angle `x` and spin `v` (rad/s): the
    /// command's speed plus the payout loop's correction, which closes on the
    /// angle over the step, less the spin.
    fn error(&self, x: f64, v: f64) -> f64 {
        let turned = x - self.commanded_at_rad;
        let c = &self.command;
        c.speed_rad_s() + c.position_gain * (c.lag_rad() - turned) - v
    }

    /// The motor's torque along the axle at the iterate (N·m): the speed
    /// loop, held at its limit.
    pub(super) fn motor_n_m(&self) -> f64 {
        (self.gain_n_m_s * self.error(self.dof.x1, self.dof.v1))
            .clamp(-self.max_torque_n_m, self.max_torque_n_m)
    }

    /// The spin's residual I·(ṡ + the mount's angular acceleration) − motor −
    /// the rope's torque `rope_n_m` along the axle.
    pub(super) fn residual(&self, rope_n_m: f64) -> f64 {
        if self.held {
            return 0.0;
        }
        self.inertia_kg_m2 * (self.dof.vd1 + self.mount_accel) - self.motor_n_m() - rope_n_m
    }

    /// ∂(residual)/∂ṡ before the rope's share, for ∂v/∂ṡ = `gv` and ∂x/∂ṡ =
    /// `bq`: the inertia, and the motor inside its limit (0 at it).
    pub(super) fn inertia(&self, gv: f64, bq: f64) -> f64 {
        let inside =
            (self.gain_n_m_s * self.error(self.dof.x1, self.dof.v1)).abs() < self.max_torque_n_m;
        let motor = if inside {
            self.gain_n_m_s * (gv + self.command.position_gain * bq)
        } else {
            0.0
        };
        self.inertia_kg_m2 + motor
    }

    /// The inertia alone (kg·m²).
    pub(super) fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// The spin's acceleration at the start from the start's residual `res`
    /// (zero while held).
    pub(super) fn start(&mut self, res: f64) {
        self.dof.start(if self.held {
            0.0
        } else {
            -res / self.inertia_kg_m2
        });
    }

    /// Applies a Newton correction `ds` of ṡ (none while held); returns the
    /// anchor's travel rate |ds|·r (m/s²).
    pub(super) fn correct(&mut self, sc: &Scheme, h: f64, ds: f64) -> f64 {
        if self.held {
            return 0.0;
        }
        self.dof.correct(sc, h, ds);
        ds.abs() * self.rim_m
    }

    /// Gives body 0 its state `s` (`pose`: and its pose; else its velocities
    /// only, before rapier steps a turning drum on its axle), and a hoisting
    /// drum's body its angle and spin.
    pub(super) fn write(&self, world: &mut PhysicsWorld, s: &State, pose: bool) {
        match self.placement {
            Placement::Turning { .. } => s.put(world, self.body, pose),
            Placement::Hoisting { drum, rot0, .. } => {
                if !pose {
                    return;
                }
                s.put(world, self.body, true);
                let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.dof.x1);
                let d = State {
                    x: crate::math::v3(world.bodies[drum].translation()),
                    q: turn * rot0,
                    v: Vector3::zeros(),
                    w: Vector3::y() * self.dof.v1,
                };
                d.put(world, drum, true);
            }
        }
    }

    /// Bodies and joints of the world that are the drum's own, beside the
    /// chain (a hoisting drum and its fixed mount, its axle).
    pub(super) fn own_bodies_joints(&self) -> (usize, usize) {
        match self.placement {
            Placement::Turning { .. } => (0, 0),
            Placement::Hoisting { .. } => (2, 1),
        }
    }
}
