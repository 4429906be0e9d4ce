//! rapier's iterative solver: each bushing a joint with six force-based motors,
//! solved by PGS with the rest of the world.

use super::RopeSolver;
use crate::rig::{Rig, RopeJoint, bushing};

/// The line's bushings as rapier joints (`simulation.line_solver = "rapier"`).
#[derive(Debug, Clone, Copy, Default)]
pub struct RapierJoints {
    /// Whether the world holds the sheave contact model (rapier's contacts and
    /// the rope over the sheave), whose settings then matter most.
    pub sheave: bool,
}

impl RopeSolver for RapierJoints {
    fn name(&self) -> &'static str {
        if self.sheave {
            "rapier's iterative solver of the contact model"
        } else {
            "rapier's iterative joint solver (line_solver = \"rapier\")"
        }
    }

    fn remedy(&self, rig: &Rig) -> String {
        if self.sheave {
            "increase contact.substeps or contact.pgs_iterations, or reduce simulation.dt_s".into()
        } else {
            format!(
                "increase simulation.substeps (about in proportion to the {} segments) or \
                 reduce simulation.dt_s, or use fewer, longer segments (rope.segments)",
                rig.segments.len()
            )
        }
    }

    fn exact(&self) -> bool {
        false
    }

    /// The wire cannot push: the axial spring of every joint in compression is
    /// disengaged, and re-engaged when stretched again.
    fn before_forces(&mut self, rig: &mut Rig) {
        bushing::update_slack(&mut rig.world, &mut rig.joints);
    }

    fn step(&mut self, rig: &mut Rig, _above: &mut [RopeJoint]) -> Result<(), String> {
        rig.world.step();
        Ok(())
    }

    fn slack_joints(&self, rig: &Rig) -> usize {
        rig.joints.iter().filter(|j| !j.taut).count()
    }
}
