//! How the rope's bodies are stepped, behind one seam, [`RopeSolver`]:
//! rapier's iterative joints ([`rapier::RapierJoints`]) or the implicit solve of
//! the whole chain ([`implicit::ImplicitLine`], on [`chain::DirectChain`]), or the
//! whole chain's second-order generalized-α solve ([`galpha::GenAlphaLine`]). A
//! new solver is one more implementation; a new term of a solve (a second
//! sheave) goes in `chain/` and `galpha/` (a contact term beside `wheel.rs`, a
//! scalar unknown beside `drum.rs`).

pub mod chain;
pub mod galpha;
pub mod implicit;
pub mod rapier;

use rapier3d_f64::prelude::{PhysicsWorld, RigidBodyHandle};

use crate::contact::ContactReport;
pub use crate::rig::drum::{DrumCommand, DrumHold};
use crate::rig::{Rig, RopeJoint};

/// A solver of the rope's bushings. One step of a run calls
/// [`RopeSolver::before_forces`], applies the external forces, then
/// [`RopeSolver::step`].
pub trait RopeSolver {
    /// The solver as the diagnostics name it.
    fn name(&self) -> &'static str;
    /// The settings to change when this solver fails on `rig`.
    fn remedy(&self, rig: &Rig) -> String;
    /// After [`RopeSolver::step`] or [`RopeSolver::settle`] failed: the likely
    /// cause, where the solver knows one (None: a state it cannot use, the
    /// diagnostics' default).
    fn likely_cause(&self) -> Option<String> {
        None
    }
    /// Whether each step is solved exactly (no iterations that may not converge).
    fn exact(&self) -> bool;
    /// Before a step's forces are applied: what the solver must set up first (the
    /// slack switch of rapier's joints).
    fn before_forces(&mut self, rig: &mut Rig);
    /// Steps `rig`'s world by one dt. `above`: the joints of the rope over the
    /// sheave when they are in this solve, else empty. An error names the body at
    /// which the solve broke down.
    fn step(&mut self, rig: &mut Rig, above: &mut [RopeJoint]) -> Result<(), String>;
    /// Before t = 0: brings the rope the solve holds to its static equilibrium
    /// with the given bodies held, at rest, where the rig lays it out by
    /// geometry (the rope over the sheave); whether it did (a solve that does
    /// not starts from the layout). An error names where it broke down.
    fn settle(&mut self, _rig: &mut Rig) -> Result<bool, String> {
        Ok(false)
    }
    /// Slack joints of the line in the last step.
    fn slack_joints(&self, rig: &Rig) -> usize;
    /// Whether the solve computes the water's forces on the line itself (then
    /// [`Rig::apply_hydro`] is not needed before its step).
    fn owns_hydro(&self) -> bool {
        false
    }
    /// Whether the rope over the sheave, its wheel and drum are in this solve
    /// (else rapier's contacts and motors hold them).
    fn holds_sheave(&self) -> bool {
        false
    }
    /// The winch's command to the drum for the next step, when the solve drives
    /// the drum.
    fn set_drum_command(&mut self, _command: DrumCommand) {}
    /// Before the first step: takes the drum `drum` into the solve (its angle
    /// an unknown, the line's top lowered by its payout); whether it did (else
    /// rapier steps the drum).
    fn hold_drum(&mut self, _world: &mut PhysicsWorld, _drum: &DrumHold) -> bool {
        false
    }
    /// The drum motor's torque over the last step along the axle (N·m), when the
    /// solve drives the drum.
    fn drum_torque_n_m(&self) -> Option<f64> {
        None
    }
    /// The solve's own rope contact on the wheel and on the drum after the last
    /// step, when it computes them.
    fn contact_reports(&self) -> [Option<ContactReport>; 2] {
        [None, None]
    }
    /// Brakes (`on`) or frees the wheel in the solve, when it holds the wheel.
    fn brake_wheel(&mut self, _on: bool) {}
    /// The velocity (m/s, at its origin) and angular velocity (rad/s) that the
    /// kinematic body `body` will have at the end of the next step, when its
    /// driver knows them (the ship's motion for the sheave's mount); a solve
    /// that follows the body uses them in place of the step's mean.
    fn give_velocity(
        &mut self,
        _body: RigidBodyHandle,
        _v: nalgebra::Vector3<f64>,
        _w: nalgebra::Vector3<f64>,
    ) {
    }
    /// Figures of the whole run so far for the summary (the steps a solve that
    /// chooses its own step took).
    fn figures(&self) -> Vec<(&'static str, f64)> {
        vec![]
    }
}
