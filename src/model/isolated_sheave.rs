//! The rope over the sheave alone, in a world of its own: the contact tests'
//! rig.

use rapier3d_f64::prelude::*;

use crate::contact::{ContactReport, EscapeState};
use crate::rig::sheave::{SheaveRope, SheaveRopeSpec};
use crate::solver::chain::DirectChain;

/// The local model alone, in a world of its own (the contact tests use it).
pub struct IsolatedSheave {
    /// rapier's world, holding only the model.
    pub world: PhysicsWorld,
    /// The model's bodies and joints.
    pub rig: SheaveRope,
    /// The direct solve, when the spec asks for it.
    pub chain: Option<DirectChain>,
}

impl IsolatedSheave {
    /// Builds the model of `spec` in a new world.
    pub fn build(spec: &SheaveRopeSpec) -> IsolatedSheave {
        let mut world = SheaveRope::world(spec);
        let rig = SheaveRope::build(&mut world, spec);
        let chain = rig.implicit.then(|| {
            let mut chain = DirectChain::new(&world, &[], &rig.joints);
            rig.attach_direct(&mut chain);
            chain
        });
        IsolatedSheave { world, rig, chain }
    }

    /// One step: the direct solve, if used, then rapier. Panics if the direct
    /// solve breaks down.
    pub fn step(&mut self) {
        if let Some(chain) = &mut self.chain {
            self.rig.clear_forces(&mut self.world);
            chain
                .apply(&mut self.world, &mut [], &mut self.rig.joints)
                .expect("the direct solve of the sheave model");
            self.rig.solved_reports = chain.contact_reports();
        }
        self.world.step();
    }

    /// Moves a kinematic end to `p` by the end of the next step.
    pub fn set_end_target(&mut self, end: usize, p: Vector) {
        self.rig.set_end_target(&mut self.world, end, p);
    }

    /// World position of end `end`.
    pub fn end_position(&self, end: usize) -> Vector {
        self.world.bodies[self.rig.ends[end]].translation()
    }

    /// Tension in joint `j` from the solver's impulse.
    pub fn tension_n(&self, j: usize) -> f64 {
        self.rig.tension_n(&self.world, j)
    }

    /// Contact of the rope on the wheel over the last step.
    pub fn contact(&self) -> ContactReport {
        self.rig.contact(&self.world)
    }

    /// Angular speed of the wheel about its axle (rad/s).
    pub fn wheel_speed_rad_s(&self) -> f64 {
        self.rig.wheel_speed_rad_s(&self.world)
    }

    /// The segment farthest out of the groove, if any has left it.
    pub fn escape(&self) -> Option<EscapeState> {
        self.rig.escape(&self.world)
    }

    /// Largest lateral offset of any rope centre on the wheel (m).
    pub fn max_lateral_on_wheel_m(&self) -> f64 {
        self.rig.max_lateral_on_wheel_m(&self.world)
    }
}
