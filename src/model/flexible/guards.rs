//! The run's guards: the diagnostics that stop an unstable run and name the
//! solver in use and what to change.

use super::FlexibleSim;
use crate::error::Error;
use crate::rig::bushing::joint_stretch;

/// A speed no part of the rig reaches unless the integration is unstable.
const MAX_SPEED_M_S: f64 = 100.0;

/// Steps over which the top tension must stay near its static value when the rope
/// starts in static equilibrium (50 ms at dt = 2 ms): a solver that cannot hold
/// the chain shows it there, long before the strain limit.
const CONVERGENCE_STEPS: u64 = 25;

/// Allowed departure of the top tension from static over those steps, on top of
/// the physical change a moving start causes: the line's impedance √(EA·m)
/// (2.1·10⁴ N·s/m for the paper's wire) times the top's speed, counted twice.
const CONVERGENCE_TOLERANCE: f64 = 0.05;

/// The line's implicit solve `solver` broke down at `body`
/// ([`RopeSolver::step`](crate::solver::RopeSolver::step)) in `rig`.
pub(super) fn solve_failed(
    time_s: f64,
    body: String,
    solver: &dyn crate::solver::RopeSolver,
    rig: &crate::rig::Rig,
) -> Error {
    let why = solver.likely_cause().unwrap_or_else(|| {
        "a state is not a number or a segment turned through more than the step can follow".into()
    });
    Error::Numerical {
        time_s,
        body,
        quantity: format!("{} broke down", solver.name()),
        hint: format!("{why}: {}", solver.remedy(rig)),
    }
}

impl FlexibleSim {
    /// The solver that moves the rope in this run, as the diagnostics name it.
    pub(super) fn solver_name(&self) -> &'static str {
        self.solver.name()
    }

    /// The settings to change for the solver in use.
    pub(super) fn remedy(&self) -> String {
        self.solver.remedy(&self.rig)
    }

    /// The load box's lowest corner now (m).
    fn load_lowest_z(&self) -> f64 {
        use rapier3d_f64::math::Vector as V3;
        let body = &self.rig.world.bodies[self.rig.load];
        let q = body.rotation();
        // The box's local axes are the world's x, z, y at rest (local Y up).
        let [hx, hy, hz] = self.p.load_half_m;
        let reach = (q * V3::X).z.abs() * hx + (q * V3::Y).z.abs() * hz + (q * V3::Z).z.abs() * hy;
        body.translation().z - reach
    }

    /// Stops on NaN, on a speed no part of a LARS reaches (energy growth: 100 m/s),
    /// on a stretch no steel wire survives (2 % strain), or on the load
    /// reaching the seabed.
    pub(crate) fn check(&self) -> Result<(), Error> {
        let t = self.time();
        if let Some(t0) = self.p.static_check_n
            && self.steps <= CONVERGENCE_STEPS
            && (self.top_tension - t0).abs()
                > CONVERGENCE_TOLERANCE * t0 + 2.0 * self.p.impedance * self.top_speed
        {
            return Err(Error::Numerical {
                time_s: t,
                body: "rope joint 0".into(),
                quantity: format!(
                    "top tension {:.1} kN against {:.1} kN static after {} steps from equilibrium",
                    self.top_tension / 1e3,
                    t0 / 1e3,
                    self.steps
                ),
                hint: format!(
                    "{} is not converging on this chain of {} segments started in static \
                     equilibrium: {}",
                    self.solver_name(),
                    self.rig.segments.len(),
                    self.remedy()
                ),
            });
        }
        let bodies = &self.rig.world.bodies;
        for (i, s) in self.rig.segments.iter().enumerate() {
            let p = bodies[s.body].translation();
            let v = bodies[s.body].linvel();
            if !p.is_finite() || !v.is_finite() {
                return Err(Error::Numerical {
                    time_s: t,
                    body: format!("rope segment {i}"),
                    quantity: "position or velocity is not a number".into(),
                    hint: format!("{} diverged: {}", self.solver_name(), self.remedy()),
                });
            }
            if v.length() > MAX_SPEED_M_S {
                return Err(Error::Numerical {
                    time_s: t,
                    body: format!("rope segment {i}"),
                    quantity: format!("speed {:.1} m/s (energy growth)", v.length()),
                    hint: format!(
                        "{} is unstable (energy grows): {}",
                        self.solver_name(),
                        self.remedy()
                    ),
                });
            }
        }
        if !bodies[self.rig.load].translation().is_finite() {
            return Err(Error::Numerical {
                time_s: t,
                body: "load".into(),
                quantity: "position is not a number".into(),
                hint: format!("{} diverged: {}", self.solver_name(), self.remedy()),
            });
        }
        if self.p.seabed_z.is_some() {
            crate::model::sim::seabed_reached(t, self.load_lowest_z(), self.p.seabed_z)?;
        }
        for (j, jt) in self.rig.joints.iter().enumerate() {
            let strain = joint_stretch(&self.rig.world, jt) / jt.bushing.elastic_length_m;
            if strain > 0.02 {
                return Err(Error::Numerical {
                    time_s: t,
                    body: format!("rope joint {j}"),
                    quantity: format!(
                        "axial strain {:.2} % (steel wire fails near 1 %)",
                        strain * 100.0
                    ),
                    hint: format!(
                        "the wire is stretched past breaking: a snap load after slack, or {} \
                         failing: {}",
                        self.solver_name(),
                        self.remedy()
                    ),
                });
            }
        }
        Ok(())
    }
}
