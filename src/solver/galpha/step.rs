//! How the solve advances over one step of the world (dt): the whole step,
//! halved where Newton fails or a joint switches within a step long against its
//! axial mode; or, with a tolerance, steps of dt/2^k chosen by a local error
//! estimate (Zienkiewicz & Xie 1991, Earthquake Eng. Struct. Dyn. 20:871:
//! e = (β − 1/6)·h²·(v̇_{n+1} − v̇_n), the position error of the scheme's
//! second-order update against a cubic), as OrcaFlex's variable implicit step
//! and Chrono's adaptive HHT.

use nalgebra::Vector6;

use super::element::State;
use super::scalars::{scalar_dofs, scalar_values};
use super::wheel::SpinDof;
use super::{Breakdown, GenAlphaLine, ang, lin};

/// The state at a step's start, kept while the step may be redone shorter.
#[derive(Debug, Clone)]
pub(super) struct Saved {
    s0: Vec<State>,
    vd0: Vec<Vector6<f64>>,
    a0: Vec<Vector6<f64>>,
    vd_prev: Vec<Vector6<f64>>,
    taut: Vec<bool>,
    dofs: Vec<SpinDof>,
    contact: Vec<Vec<bool>>,
}

/// Halvings of a step whose Newton iterations fail, at most (1/64 of it).
const MAX_HALVINGS: u32 = 6;

impl GenAlphaLine {
    /// Whether the step of length `h` just solved from the start saved at
    /// `depth` is too long for what switched in it: a joint's slack (against
    /// `event_step_s`) or a capsule's touch of the wheel (against the
    /// contact's).
    fn event(&self, h: f64, depth: usize) -> bool {
        self.switched(depth).is_some_and(|need| h > need)
    }

    /// What switched in the step solved from the start saved at `depth`, as
    /// the longest step it allows (s): a joint's slack `event_step_s`, a
    /// capsule's touch of a wheel that wheel's; `None` if nothing switched.
    fn switched(&self, depth: usize) -> Option<f64> {
        let joint = (self.taut != self.saved[depth].taut).then_some(self.event_step_s);
        self.wheels
            .iter()
            .zip(&self.saved[depth].contact)
            .filter(|(w, c)| w.contact != **c)
            .map(|(w, _)| w.event_step_s)
            .chain(joint)
            .reduce(f64::min)
    }

    /// Takes the state from the given bodies at `g0` to `g1` over `h`: one
    /// step, or, where Newton fails (a snap within a long step) or a joint
    /// switches within a step longer than `event_step_s`, two halves with the
    /// given bodies between them on the cubic through their ends' positions and
    /// velocities.
    pub(super) fn span(
        &mut self,
        g0: &[State],
        g1: &[State],
        h: f64,
        depth: u32,
    ) -> Result<(), Breakdown> {
        self.h = h;
        self.save(depth as usize);
        let res = self.solve_step(g1);
        // A joint switching within a step long against its axial mode: the
        // unilateral spring's energy error there grows with (ωh)² and, many
        // switches on, can feed a slack line (at dt 20 ms on 20 m segments).
        let event = self.event(h, depth as usize);
        if depth >= MAX_HALVINGS || (res.is_ok() && !event) {
            return match res {
                Ok(()) => {
                    self.lte_m = self.local_error_m();
                    self.commit();
                    Ok(())
                }
                Err(mut e) => {
                    e.detail += &format!(", with the step halved {MAX_HALVINGS} times");
                    Err(e)
                }
            };
        }
        self.restore(depth as usize);
        self.counts.redone += 1;
        let mid: Vec<State> = g0
            .iter()
            .zip(g1)
            .map(|(a, b)| State {
                x: (a.x + b.x) * 0.5 + (a.v - b.v) * (h / 8.0),
                q: a.q.slerp(&b.q, 0.5),
                v: (b.x - a.x) * (1.5 / h) - (a.v + b.v) * 0.25,
                w: (a.w + b.w) * 0.5,
            })
            .collect();
        self.span(g0, &mid, h / 2.0, depth + 1)?;
        self.span(&mid, g1, h / 2.0, depth + 1)
    }

    /// Keeps the step's start at `depth` (no allocation after the first time).
    pub(super) fn save(&mut self, depth: usize) {
        if self.saved.len() <= depth {
            self.saved.push(Saved {
                s0: self.s0.clone(),
                vd0: self.vd0.clone(),
                a0: self.a0.clone(),
                vd_prev: self.vd_prev.clone(),
                taut: self.taut.clone(),
                dofs: scalar_values(&self.wheels, &self.drum).collect(),
                contact: self.wheels.iter().map(|w| w.contact.clone()).collect(),
            });
            return;
        }
        let k = &mut self.saved[depth];
        k.s0.copy_from_slice(&self.s0);
        k.vd0.copy_from_slice(&self.vd0);
        k.a0.copy_from_slice(&self.a0);
        k.vd_prev.copy_from_slice(&self.vd_prev);
        k.taut.copy_from_slice(&self.taut);
        for (d, v) in k
            .dofs
            .iter_mut()
            .zip(scalar_values(&self.wheels, &self.drum))
        {
            *d = v;
        }
        for (c, w) in k.contact.iter_mut().zip(&self.wheels) {
            c.copy_from_slice(&w.contact);
        }
    }

    /// Puts back the step's start kept at `depth`.
    pub(super) fn restore(&mut self, depth: usize) {
        let k = &self.saved[depth];
        self.s0.copy_from_slice(&k.s0);
        self.vd0.copy_from_slice(&k.vd0);
        self.a0.copy_from_slice(&k.a0);
        self.vd_prev.copy_from_slice(&k.vd_prev);
        self.taut.copy_from_slice(&k.taut);
        for (w, c) in self.wheels.iter_mut().zip(&k.contact) {
            w.contact.copy_from_slice(c);
        }
        for (d, v) in scalar_dofs(&mut self.wheels, &mut self.drum).zip(&k.dofs) {
            *d = *v;
        }
        self.place_drum();
    }

    /// The converged iterate becomes the state at the step's start.
    pub(super) fn commit(&mut self) {
        self.counts.steps += 1;
        self.shortest_s = self.shortest_s.min(self.h);
        self.h_last = self.h;
        let sc = self.scheme;
        for d in self.scalar_dofs() {
            d.commit(&sc);
        }
        for &i in self.free().iter() {
            let a1 =
                Vector6::from_fn(|r, _| sc.pseudo(self.vd1[i][r], self.vd0[i][r], self.a0[i][r]));
            self.a0[i] = a1;
            self.vd_prev[i] = self.vd0[i];
            self.vd0[i] = self.vd1[i];
        }
        self.s0.copy_from_slice(&self.s1);
    }
}

/// Finest step of the controlled solve: dt / 2^MAX_LEVEL.
const MAX_LEVEL: u32 = 10;
/// The step is doubled back only where the estimate for the doubled step
/// (2³ × this one's) stays below this share of the tolerance.
const GROW_SHARE: f64 = 0.5;

/// The top's state at `tau` into a step of length `h` from `top0` to `top1`:
/// the cubic through its ends' positions and velocities, the rotation slerped.
fn top_at(top0: &State, top1: &State, h: f64, tau: f64) -> State {
    let s = tau / h;
    let (s2, s3) = (s * s, s * s * s);
    let x = top0.x * (2.0 * s3 - 3.0 * s2 + 1.0)
        + top0.v * ((s3 - 2.0 * s2 + s) * h)
        + top1.x * (3.0 * s2 - 2.0 * s3)
        + top1.v * ((s3 - s2) * h);
    let v = (top1.x - top0.x) * ((6.0 * s - 6.0 * s2) / h)
        + top0.v * (3.0 * s2 - 4.0 * s + 1.0)
        + top1.v * (3.0 * s2 - 2.0 * s);
    State {
        x,
        q: top0.q.slerp(&top1.q, s),
        v,
        w: top0.w * (1.0 - s) + top1.w * s,
    }
}

/// Newton's tolerance is raised to this fraction of the last step's local error
/// estimate where that is large (a snap, a slack spell): Newton's error then stays
/// a thousandth of the step's own (Hairer & Wanner, Solving ODEs II, IV.8, stop
/// Newton at κ·Tol with κ ~ 10⁻¹–10⁻²; 10⁻¹ here let a slack line's step be
/// taken so loosely that its tangent turned singular, on the MoorDyn
/// cross-check's public case).
const NEWTON_OF_STEP_ERROR: f64 = 1e-3;
/// At most this many times `TOLERANCE` (1e-8 m).
const NEWTON_RAISED_AT_MOST: f64 = 100.0;

impl GenAlphaLine {
    /// The error Newton may leave after iteration `it` of this step (m): its
    /// tolerance, from the third iteration on raised to [`NEWTON_OF_STEP_ERROR`]
    /// of the last step's local error estimate, at most
    /// [`NEWTON_RAISED_AT_MOST`] times (a test's tolerance scales alike). Not
    /// before: the contraction of the first two corrections alone misjudges a
    /// step far from its solution (a kicked line's step stopped there was
    /// 2·10⁻⁷ m from the converged one at a raised 10⁻⁸ m).
    pub(super) fn stop_tolerance(&self, it: usize) -> f64 {
        if it < 2 {
            return self.newton_tol;
        }
        let raise = (NEWTON_OF_STEP_ERROR * self.lte_m / super::TOLERANCE)
            .clamp(1.0, NEWTON_RAISED_AT_MOST);
        self.newton_tol * raise
    }

    /// The local error estimate of the step just solved, over the step's start
    /// (m): (β − 1/6)·h²·|Δv̇| on the centre, plus the rotation's times the
    /// body's anchor lever, the largest over the bodies.
    fn local_error_m(&self) -> f64 {
        let c = (self.scheme.beta - 1.0 / 6.0).abs() * self.h * self.h;
        let wheel = self
            .wheels
            .iter()
            .map(|w| c * (w.dof.vd1 - w.dof.vd0).abs() * w.rim_m())
            .chain(
                self.drum
                    .iter()
                    .map(|d| c * (d.dof.vd1 - d.dof.vd0).abs() * d.rim_m),
            )
            .fold(0.0, f64::max);
        self.free()
            .iter()
            .map(|&i| {
                let d: Vector6<f64> = self.vd1[i] - self.vd0[i];
                c * (lin(&d).norm() + ang(&d).norm() * self.bodies[i].lever_m)
            })
            .fold(wheel, f64::max)
    }

    /// Takes the state from the given bodies at `g0` to `g1` over `dt` in steps of
    /// dt/2^level: a step whose estimate is above `tol_m` (or whose Newton
    /// fails, or where a joint switches within a step long against its axial
    /// mode) is redone at a finer level; the level is coarsened again where the
    /// doubled step's estimate would stay well inside the tolerance. At the
    /// finest level a step is taken whatever its estimate.
    pub(super) fn controlled(
        &mut self,
        g0: &[State],
        g1: &[State],
        dt: f64,
        tol_m: f64,
    ) -> Result<(), Breakdown> {
        let mut b = std::mem::take(&mut self.g_step);
        let res = self.controlled_in(g0, g1, dt, tol_m, &mut b);
        self.g_step = b;
        res
    }

    /// [`Self::controlled`] with `b` the buffer of the given bodies' states at
    /// each step's end.
    fn controlled_in(
        &mut self,
        g0: &[State],
        g1: &[State],
        dt: f64,
        tol_m: f64,
        b: &mut Vec<State>,
    ) -> Result<(), Breakdown> {
        b.clear();
        b.extend_from_slice(g1);
        let grid = 1u64 << MAX_LEVEL;
        // The finest level whose step is short enough for a joint to switch in.
        let level_for = |step: f64| {
            (0..MAX_LEVEL)
                .find(|&l| dt / (1u64 << l) as f64 <= step)
                .unwrap_or(MAX_LEVEL)
        };
        let mut event_level = level_for(self.event_step_s);
        let mut at = 0u64;
        while at < grid {
            let unit = grid >> self.level;
            let end = at + unit;
            for (j, bj) in b.iter_mut().enumerate() {
                *bj = if end == grid {
                    g1[j]
                } else {
                    top_at(&g0[j], &g1[j], dt, end as f64 / grid as f64 * dt)
                };
            }
            // Exact in binary: every step of a level has the same length.
            self.h = dt / (1u64 << self.level) as f64;
            self.save(0);
            let res = self.solve_step(b);
            let need = self.switched(0);
            let switched = need.is_some();
            let event = need.is_some_and(|need| self.h > need);
            if let Some(need) = need {
                event_level = level_for(need);
            }
            let ratio = match res {
                Ok(()) => self.local_error_m() / tol_m,
                Err(_) => f64::INFINITY,
            };
            if (ratio > 1.0 || event) && self.level < MAX_LEVEL {
                self.restore(0);
                self.counts.redone += 1;
                // The error goes as h³: as many levels as that asks, one to
                // three; a switch, straight to a step short enough for it.
                let up = if ratio.is_finite() && ratio > 1.0 {
                    (ratio.log2() / 3.0).ceil().clamp(1.0, 3.0) as u32
                } else {
                    1
                };
                let mut level = self.level + up;
                if event {
                    level = level.max(event_level);
                }
                self.level = level.min(MAX_LEVEL);
                continue;
            }
            if let Err(mut e) = res {
                e.detail += &format!(", with the step at dt/{grid}");
                return Err(e);
            }
            self.over_tolerance += u64::from(ratio > 1.0);
            self.lte_m = ratio * tol_m;
            self.commit();
            at = end;
            // Coarser where the doubled step's estimate stays well inside the
            // tolerance, on the coarser grid, and not past a switch's step
            // while joints are switching.
            let coarser_ok = !(switched && self.level <= event_level);
            if self.level > 0
                && at.is_multiple_of(2 * unit)
                && ratio * 8.0 < GROW_SHARE
                && coarser_ok
            {
                self.level -= 1;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    /// The top between a step's ends is the cubic through their positions and
    /// velocities: a cubic motion is reproduced exactly, position and velocity,
    /// and the ends are the ends.
    #[test]
    fn the_top_between_the_ends_is_their_cubic() {
        let x = |t: f64| Vector3::new(0.3 * t * t * t - t, 2.0 * t * t, 1.0 + 0.5 * t);
        let v = |t: f64| Vector3::new(0.9 * t * t - 1.0, 4.0 * t, 0.5);
        let at = |t: f64| State {
            x: x(t),
            q: UnitQuaternion::identity(),
            v: v(t),
            w: Vector3::zeros(),
        };
        let (t0, h) = (0.7, 0.02);
        let (a, b) = (at(t0), at(t0 + h));
        for tau in [0.0, 0.003, 0.01, 0.0175, h] {
            let s = top_at(&a, &b, h, tau);
            assert!((s.x - x(t0 + tau)).norm() < 1e-12, "x at {tau}");
            assert!((s.v - v(t0 + tau)).norm() < 1e-9, "v at {tau}");
        }
    }

    use crate::env::vessel::ShipMotion;
    use crate::input::{LineSolver, Scene};
    use crate::model::flexible::FlexibleSim;
    use crate::solver::galpha::GenAlphaLine;

    /// The solve of the bundled heaving line's rig, its bodies kicked across
    /// and along (the same in every call).
    fn kicked_line() -> (FlexibleSim, GenAlphaLine) {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut scene =
            Scene::load(&root.join("scenes/bare/line-1000m-heave-direct.toml")).unwrap();
        scene.simulation.line_solver = LineSolver::GeneralizedAlpha;
        let mut sim = FlexibleSim::from_scene(&scene, &ShipMotion::calm()).unwrap();
        let line = GenAlphaLine::new(&sim.rig, sim.rig.galpha);
        for (k, s) in sim.rig.segments.iter().enumerate() {
            let v = 0.05 * (k as f64 * 0.7).sin();
            sim.rig.world.bodies[s.body]
                .set_linvel(rapier3d_f64::math::Vector::new(v, 0.3 * v, -v), true);
        }
        (sim, line)
    }

    /// Where Newton stops, the error the contraction estimate leaves is near
    /// the tolerance: from the same state, steps (dt 20 ms, a kicked line)
    /// stopped at their tolerance (`TOLERANCE`, raised after the kick by the
    /// last step's error estimate, [`GenAlphaLine::stop_tolerance`]) end within
    /// 3 times it of the same steps iterated to 1e-13 (every body's position,
    /// and its rotation as the RMS motion of its mass, `turned_m`), and took
    /// fewer iterations. Measured at `TOLERANCE` (stop 31): at most 2.8e-11 m
    /// over the six steps; the raised tolerances and errors are printed. With rotations taken in radians a
    /// segment's torsion (its spin about its own axis, held by m·r²/2 and the
    /// bushing's torsion) was left 1.1e-9 rad short in one step, where the
    /// kept tangent stopped contracting at 2e-9 rad after the stop: a motion of
    /// the wire's surface of 2e-11 m. Without the last step's slowest
    /// contraction in the estimate, a step stops no earlier than the converged
    /// one's count (the iterations' assertion fails after 3 steps).
    #[test]
    fn newton_stops_within_its_tolerance_of_the_converged_step() {
        for warm in [0usize, 3, 10, 20, 40, 80] {
            let (mut a, mut la) = kicked_line();
            let (mut b, mut lb) = kicked_line();
            for _ in 0..warm {
                la.step_world(&mut a.rig.world, None).unwrap();
                lb.step_world(&mut b.rig.world, None).unwrap();
            }
            lb.newton_tol = 1e-13;
            // The tolerances this step may stop at (raised after the kick from
            // its third iteration on).
            let (first, raised) = (la.stop_tolerance(0), la.stop_tolerance(2));
            let (ia, ib) = (la.counts.newton_iterations, lb.counts.newton_iterations);
            la.step_world(&mut a.rig.world, None).unwrap();
            lb.step_world(&mut b.rig.world, None).unwrap();
            let (na, nb) = (
                la.counts.newton_iterations - ia,
                lb.counts.newton_iterations - ib,
            );
            let tol = if na > 2 { raised } else { first };
            let mut worst: f64 = 0.0;
            for (i, (x, y)) in la.s1.iter().zip(&lb.s1).enumerate() {
                let turn = (x.q * y.q.inverse()).scaled_axis();
                worst = worst.max((x.x - y.x).norm()).max(lb.turned_m(i, &turn));
            }
            eprintln!(
                "after {warm} steps: {na} iterations to {tol:.1e}, {nb} to 1e-13 or as much \
                 raised; positions within {worst:.2e}"
            );
            assert!(
                worst < 3.0 * tol,
                "after {warm} steps: {worst:e} m from the converged step"
            );
            assert!(na <= nb, "after {warm} steps: {na} iterations against {nb}");
        }
    }

    /// A step whose Newton iterations cannot reach their tolerance (here 0) is
    /// reported as stalled, and the solver then names that as the likely
    /// cause; a state that is not a number is not a stall.
    #[test]
    fn a_stalled_newton_is_reported_as_such() {
        use crate::solver::RopeSolver;
        let (mut sim, mut line) = kicked_line();
        line.newton_tol = 0.0;
        let e = line.step(&mut sim.rig, &mut []).unwrap_err();
        assert!(e.contains("Newton did not converge"), "{e}");
        let cause = line.likely_cause().expect("a cause");
        assert!(cause.contains("stopped contracting"), "{cause}");

        let (mut sim, mut line) = kicked_line();
        let body = sim.rig.segments[3].body;
        sim.rig.world.bodies[body]
            .set_linvel(rapier3d_f64::math::Vector::new(f64::NAN, 0.0, 0.0), true);
        let e = line.step(&mut sim.rig, &mut []).unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        assert_eq!(line.likely_cause(), None);
    }
}
