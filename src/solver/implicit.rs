//! The implicit solve of the line (`simulation.line_solver = "direct"`): the
//! bushings are force elements of one [`DirectChain`], solved before rapier moves
//! the bodies.

use super::RopeSolver;
use super::chain::DirectChain;
use crate::contact::ContactReport;
use crate::rig::{Rig, RopeJoint, SheaveRope};

/// The line (and the rope over the sheave, when it is in the same solve) as one
/// implicitly integrated chain.
#[derive(Debug, Clone)]
pub struct ImplicitLine {
    /// The chain's solve.
    pub chain: DirectChain,
    /// Whether the rope over the sheave is in the chain.
    sheave: bool,
}

impl ImplicitLine {
    /// The solve of `rig`'s line hung below the joints `above` (the rope over the
    /// sheave, if any, top to bottom).
    pub fn new(rig: &Rig, above: &[RopeJoint]) -> ImplicitLine {
        ImplicitLine {
            chain: DirectChain::new(&rig.world, above, &rig.joints),
            sheave: false,
        }
    }

    /// Puts the rope over the sheave's contacts with the wheel and the drum, and
    /// the drum's drive, into the solve (the chain holds that rope).
    pub fn attach_sheave(&mut self, sheave: &SheaveRope) {
        sheave.attach_direct(&mut self.chain);
        self.sheave = true;
    }
}

impl RopeSolver for ImplicitLine {
    fn name(&self) -> &'static str {
        "the implicit line solve (line_solver = \"direct\")"
    }

    fn remedy(&self, _rig: &Rig) -> String {
        "reduce simulation.dt_s; the implicit solve is first order and made for taut lines, \
         so for a line that goes slack and snaps use line_solver = \"rapier\"; check the \
         load, the wire and the segment plan (rope.segments) for values far from a LARS"
            .into()
    }

    fn exact(&self) -> bool {
        true
    }

    /// Nothing: the solve sets its joints' slack flags in its step.
    fn before_forces(&mut self, _rig: &mut Rig) {}

    fn step(&mut self, rig: &mut Rig, above: &mut [RopeJoint]) -> Result<(), String> {
        // Chain body k is the top (0), a body of the rope above, a line segment,
        // or the load.
        let n_above = above.len();
        let segments = rig.segments.len();
        self.chain
            .apply(&mut rig.world, above, &mut rig.joints)
            .map_err(|k| match k.checked_sub(1 + n_above) {
                _ if k == 0 => "top of the line".to_string(),
                None => format!("rope over the sheave, body {k}"),
                Some(s) if s < segments => format!("rope segment {s}"),
                Some(_) => "load".to_string(),
            })?;
        rig.world.step();
        Ok(())
    }

    fn slack_joints(&self, _rig: &Rig) -> usize {
        self.chain.line_slack
    }

    fn holds_sheave(&self) -> bool {
        self.sheave
    }

    fn set_drum_command(&mut self, command: super::DrumCommand) {
        if let Some(d) = self.chain.drive_mut() {
            d.target_rad_s = command.held_rad_s();
        }
    }

    fn drum_torque_n_m(&self) -> Option<f64> {
        self.chain.drive().map(|d| d.torque_n_m)
    }

    fn contact_reports(&self) -> [Option<ContactReport>; 2] {
        self.chain.contact_reports()
    }

    fn brake_wheel(&mut self, on: bool) {
        if let Some(w) = self.chain.sheave_mut() {
            w.brake(on);
        }
    }
}
