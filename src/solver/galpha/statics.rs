//! The rope's static equilibrium before t = 0, where the rig lays it out by
//! geometry alone (the rope over the sheave: on the groove but not pressed into
//! it, each joint stretched by the same tension, no shear in the joints that
//! carry the tension round the wheel). Left so, the first steps release those
//! forces as a shock: a start-up peak in the tension, a wave down the line and
//! a lateral kick that the statistics would count.
//!
//! The solve is dynamic relaxation with kinetic damping (OrcaFlex's and
//! MoorDyn's way to their initial conditions, and Chrono's `DoStaticRelaxing`):
//! steps of this scheme far longer than the rope's periods, each from rest
//! with the given bodies held at their t = 0 poses, so that each step is, in
//! the limit, a Newton step on the static balance F(x) = 0 (the inertia a
//! regularisation of it). The rounds stop when a step of at least
//! [`SETTLED_STEP_S`] moves no body by more than [`SETTLED_M`]. A drum is
//! held at its angle as a braked wheel's spin is (its unknown out of the
//! solve): its motor's loops have no torque at rest. With the drum the rounds
//! are many (79 on the sea state 3 drum scene): the rope's creep across the
//! sheave's plane to the span's fleet angle is held back by the regularised
//! friction, viscous below its slip speed, so a step moves it in proportion to
//! its length (docs/contact.md, "Start-up shocks"). `AHCSIM_STATICS_TRACE` set
//! prints each round: the step, Newton's iterations, the largest move and the
//! largest force left at rest, and which bodies.

use nalgebra::{Vector3, Vector6};
use rapier3d_f64::prelude::*;

use super::element::State;
use super::scheme::Scheme;
use super::{Breakdown, GenAlphaLine, Part};

/// The relaxation's step (s): long against every period of the rope over the
/// sheave (its 0.1 m joints' axial period is ~0.1 ms), short enough for Newton
/// from rest where a contact engages.
const STEP_S: f64 = 0.05;
/// The longest step (s), to which it doubles after each round that converges:
/// long against the load's heave and the line's pendulum, so that the last
/// rounds are Newton steps on the statics alone.
const LONGEST_S: f64 = 1e4;
/// The scheme's ρ∞ in the relaxation, whatever the scene's: its steps are a
/// regularised Newton on the statics, whose end does not depend on it.
const STATICS_RHO: f64 = 0.8;
/// The most rounds.
const MAX_ROUNDS: usize = 200;
/// The most rounds a step is held after its doubling failed, before it is
/// doubled again.
const MAX_HOLD: usize = 16;
/// The shortest step tried where Newton fails (s).
const SHORTEST_S: f64 = 1e-5;
/// Settled only in a step at least this long (s): long against the load's
/// yaw on the line's torsion (a period of ~130 s on the 1000 m line), the
/// softest of its modes, so that a step halved after failures, which moves
/// nothing for being short, does not pass for settled.
const SETTLED_STEP_S: f64 = 100.0;
/// Settled when no body's centre (or the RMS motion of its mass in a
/// rotation) moves more than this in a round (m).
const SETTLED_M: f64 = 1e-9;

impl GenAlphaLine {
    /// Brings the chain in `world` to its static equilibrium with the given
    /// bodies held where they are, and leaves it there at rest (the world's
    /// bodies moved and their velocities zero).
    pub fn settle_world(&mut self, world: &mut PhysicsWorld) -> Result<(), Breakdown> {
        // The drum held at its angle, as a braked wheel.
        if let Some(d) = &mut self.drum {
            d.held = true;
        }
        self.start(world, None);
        let scheme = std::mem::replace(&mut self.scheme, Scheme::new(STATICS_RHO));
        let trace = std::env::var_os("AHCSIM_STATICS_TRACE").is_some();
        let rest = |s: &State| State {
            v: Vector3::zeros(),
            w: Vector3::zeros(),
            ..*s
        };
        let ends: Vec<State> = self.g_end.iter().map(rest).collect();
        let counts = self.counts;
        let mut h = STEP_S;
        // Rounds to hold h before the next doubling, and that hold after the
        // next failure: each failure doubles it, a doubled step that
        // converges clears it.
        let (mut hold, mut backoff, mut grown) = (0usize, 0usize, false);
        let mut settled = false;
        // The last step's breakdown, when the steps ran short of SHORTEST_S.
        let mut failed: Option<Breakdown> = None;
        for round in 0..MAX_ROUNDS {
            self.at_rest();
            if trace {
                self.trace_rest(round, h);
            }
            let iters = self.counts.newton_iterations;
            self.h = h;
            self.h_last = h;
            self.save(0);
            if let Err(e) = self.solve_step(&ends) {
                self.restore(0);
                if trace {
                    eprintln!(
                        "statics round {round}: h {h:.3e} s failed after {} Newton iterations",
                        self.counts.newton_iterations - iters
                    );
                }
                h *= 0.5;
                backoff = (2 * backoff).clamp(1, MAX_HOLD);
                (hold, grown) = (backoff, false);
                if h < SHORTEST_S {
                    failed = Some(e);
                    break;
                }
                continue;
            }
            let (moved, who) = self
                .free()
                .iter()
                .map(|&i| {
                    let (a, b) = (&self.s0[i], &self.s1[i]);
                    let turn = (b.q * a.q.inverse()).scaled_axis();
                    ((b.x - a.x).norm().max(self.turned_m(i, &turn)), i)
                })
                .fold((0.0, 0), |m, x| if x.0 > m.0 { x } else { m });
            if trace {
                eprintln!(
                    "statics round {round}: h {h:.3e} s, {} Newton iterations, moved {moved:.3e} m (body {who})",
                    self.counts.newton_iterations - iters
                );
            }
            self.commit();
            if grown {
                backoff = 0;
            }
            if hold == 0 {
                h = (2.0 * h).min(LONGEST_S);
                grown = true;
            } else {
                (hold, grown) = (hold - 1, false);
            }
            if moved < SETTLED_M && self.h >= SETTLED_STEP_S {
                settled = true;
                break;
            }
        }
        self.at_rest();
        self.scheme = scheme;
        if let Some(d) = &mut self.drum {
            d.held = false;
        }
        // The contact at t = 0 as the steps report it.
        for w in &mut self.wheels {
            w.finish(&self.s0, &self.g_end[w.mount_slot]);
        }
        // The counts are the dynamics'; the statics are not time steps.
        self.counts = counts;
        self.h_last = 0.0;
        self.started = false;
        self.write_back(world, &self.s0);
        if settled {
            return Ok(());
        }
        Err(match failed {
            Some(mut e) => {
                e.detail += &format!(
                    ", in the statics before t = 0, at every step down to {SHORTEST_S:e} s"
                );
                e
            }
            None => Breakdown::at(
                Part::Line,
                format!(
                    "the statics before t = 0 did not settle in {MAX_ROUNDS} rounds of relaxation"
                ),
            ),
        })
    }

    /// Prints the static residual at rest at the state s0 (the largest force
    /// and body, the merit's root, the scalars' residuals).
    fn trace_rest(&mut self, round: usize, h: f64) {
        self.s1.copy_from_slice(&self.s0);
        for &i in self.free().iter() {
            self.vd1[i] = Vector6::zeros();
        }
        for d in self.scalar_dofs() {
            d.vd1 = 0.0;
            d.v1 = 0.0;
            d.x1 = d.x0;
        }
        self.place_drum();
        self.residual();
        if round == 0 {
            for (k, w) in self.wheels.iter().enumerate() {
                let touching: Vec<usize> = w
                    .candidates
                    .iter()
                    .zip(&w.now)
                    .filter(|(_, t)| **t)
                    .map(|(c, _)| c.0)
                    .collect();
                eprintln!(
                    "statics: {} bodies; wheel {k}: candidates {}..={}, touching {:?}",
                    self.bodies.len(),
                    w.candidates[0].0,
                    w.candidates[w.candidates.len() - 1].0,
                    touching
                );
            }
        }
        let (mut big, mut who, mut bigm) = (0.0, 0, 0.0);
        let mut whom_i = 0;
        for &i in self.free().iter() {
            let f = super::lin(&self.work[i]).norm();
            if f > big {
                (big, who) = (f, i);
            }
            let t = super::ang(&self.work[i]).norm();
            if t > bigm {
                (bigm, whom_i) = (t, i);
            }
        }
        let sum: Vector3<f64> = self.free().iter().map(|&i| super::lin(&self.work[i])).sum();
        eprintln!(
            "statics round {round} at rest (next h {h:.3e}): largest force {big:.3e} N body {who} \
             ({:?}), largest moment {bigm:.3e} N·m body {whom_i}, sum {:?}, merit^0.5 {:.3e}, scalars {:?}",
            super::lin(&self.work[who]).as_slice(),
            sum.as_slice(),
            self.merit().sqrt(),
            self.sres
        );
    }

    /// Every free body and scalar unknown at rest: no velocity, acceleration or
    /// pseudo-acceleration.
    fn at_rest(&mut self) {
        for &i in self.free().iter() {
            self.s0[i].v = Vector3::zeros();
            self.s0[i].w = Vector3::zeros();
            self.vd0[i] = Vector6::zeros();
            self.a0[i] = Vector6::zeros();
            self.vd_prev[i] = Vector6::zeros();
        }
        for d in self.scalar_dofs() {
            d.v0 = 0.0;
            d.vd0 = 0.0;
            d.a0 = 0.0;
            d.vd_prev = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::env::vessel::ShipMotion;
    use crate::input::Scene;
    use crate::model::flexible::FlexibleSim;
    use crate::solver::RopeSolver;
    use crate::solver::galpha::GenAlphaLine;

    /// Statics that cannot be reached (Newton held to a tolerance of 0, so that
    /// no step converges) stop with a diagnostic that says so: where, that it
    /// was the statics before t = 0 and down to what step, and a likely cause
    /// that names the statics, not the dynamics' slack or groove.
    #[test]
    fn statics_that_fail_say_so() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene = Scene::load(&root.join("scenes/contact/ss3-55kN-ahc-contact.toml")).unwrap();
        let scene: &'static Scene = Box::leak(Box::new(scene));
        let motion: &'static ShipMotion = Box::leak(Box::new(ShipMotion::calm()));
        let mut sim = FlexibleSim::from_scene(scene, motion).unwrap();
        let station = sim.contact.as_ref().expect("the contact model");
        let mut line = GenAlphaLine::with_sheave(&sim.rig, &station.rig, sim.rig.galpha);
        line.newton_tol = 0.0;
        let e = line.settle_world(&mut sim.rig.world).unwrap_err();
        let text = e.to_string();
        eprintln!("{text}");
        assert!(e.stalled, "{text}");
        assert!(text.contains("Newton did not converge"), "{text}");
        assert!(text.contains("statics before t = 0"), "{text}");
        let cause = line.likely_cause().expect("a cause");
        assert!(cause.contains("static equilibrium"), "{cause}");
    }
}
