//! The rope over the sheave alone, in a world of its own: the contact tests'
//! rig.

use rapier3d_f64::prelude::*;

use crate::contact::{ContactReport, EscapeState};
use crate::input::LineSolver;
use crate::rig::GenAlphaSpec;
use crate::rig::sheave::{SheaveRope, SheaveRopeSpec};
use crate::solver::chain::DirectChain;
use crate::solver::galpha::GenAlphaLine;

/// The local model alone, in a world of its own (the contact tests use it).
pub struct IsolatedSheave {
    /// rapier's world, holding only the model.
    pub world: PhysicsWorld,
    /// The model's bodies and joints.
    pub rig: SheaveRope,
    /// The direct solve, when the spec asks for it.
    pub chain: Option<DirectChain>,
    /// The generalized-α solve, when the spec asks for it.
    pub galpha: Option<GenAlphaLine>,
}

/// ρ∞ of the model's generalized-α solve (the scenes' default).
const RHO_INFINITY: f64 = 0.8;

impl IsolatedSheave {
    /// Builds the model of `spec` in a new world.
    pub fn build(spec: &SheaveRopeSpec) -> IsolatedSheave {
        let mut world = SheaveRope::world(spec);
        let rig = SheaveRope::build(&mut world, spec);
        let chain = (spec.solver == LineSolver::Direct).then(|| {
            let mut chain = DirectChain::new(&world, &[], &rig.joints);
            rig.attach_direct(&mut chain);
            chain
        });
        let galpha = (spec.solver == LineSolver::GeneralizedAlpha).then(|| {
            let settings = GenAlphaSpec {
                rho_infinity: RHO_INFINITY,
                step_tolerance_m: None,
            };
            GenAlphaLine::sheave_alone(&world, &rig, settings)
        });
        IsolatedSheave {
            world,
            rig,
            chain,
            galpha,
        }
    }

    /// One step: the direct solve, if used, then rapier. Panics if the direct
    /// solve breaks down.
    pub fn step(&mut self) {
        if self.chain.is_some() || self.galpha.is_some() {
            self.rig.clear_forces(&mut self.world);
        }
        self.step_with_forces();
    }

    /// One step with the forces already set on the bodies (the direct solve's
    /// and the generalized-α solve's take them as they are). Panics if a solve
    /// breaks down.
    pub fn step_with_forces(&mut self) {
        if let Some(g) = &mut self.galpha {
            g.step_world(&mut self.world, None)
                .expect("the generalized-α solve of the sheave model");
            for (jt, &t) in self.rig.joints.iter_mut().zip(g.taut()) {
                jt.taut = t;
            }
            self.rig.solved_reports = [g.sheave_report(), None];
            return;
        }
        if let Some(chain) = &mut self.chain {
            chain
                .apply(&mut self.world, &mut [], &mut self.rig.joints)
                .expect("the direct solve of the sheave model");
            self.rig.solved_reports = chain.contact_reports();
        }
        self.world.step();
    }

    /// The rope's contacts on the wheel that press after the last step of an
    /// implicit solve: rope segment (0 at end A), normal and friction force
    /// (N); `None` with rapier's solve.
    pub fn contact_forces(&self) -> Option<Vec<(usize, f64, f64)>> {
        let seg = |i: usize| {
            self.rig
                .segments
                .iter()
                .position(|&b| self.index_of(b) == Some(i))
        };
        if let Some(g) = &self.galpha {
            return Some(
                g.sheave_forces()
                    .iter()
                    .filter_map(|&(i, n, f)| seg(i).map(|k| (k, n, f)))
                    .collect(),
            );
        }
        let chain = self.chain.as_ref()?;
        Some(
            chain
                .sheave()?
                .forces()
                .filter_map(|(i, n, f)| seg(i).map(|k| (k, n, f)))
                .collect(),
        )
    }

    /// The implicit solve's index of body `b`.
    fn index_of(&self, b: RigidBodyHandle) -> Option<usize> {
        match (&self.galpha, &self.chain) {
            (Some(g), _) => g.index_of(b),
            (None, Some(c)) => c.index_of(b),
            _ => None,
        }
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
