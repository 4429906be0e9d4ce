//! The rope stepped by its own second-order implicit scheme
//! (`simulation.line_solver = "generalized-alpha"`): generalized-α in its
//! Lie-group form ([`scheme`]) on the bodies of the line (segments and load),
//! Newton iterations on the full nonlinear residual, the bushings' slack as an
//! active set inside the loop, and the water's drag implicit. rapier keeps the
//! world: the top's kinematic motion, and the bodies' poses and velocities,
//! which this solve writes back after each step.
//!
//! The tangent is consistent: each element's forces differentiated at the
//! iterate (every geometric-stiffness term, the axis turning with the upper
//! body) by forward differences of its force function, times the tangent map of
//! the rotation update. Modified Newton keeps the factored tangent while the
//! iterations contract fast, across steps, and refreshes it when they do not or
//! when the active set changed. The matrix is block tridiagonal (one 6×6 block
//! row per body), factored in O(N).
//!
//! References: Chung & Hulbert (1993), J. Appl. Mech. 60:371; Arnold & Brüls
//! (2007), Multibody Syst. Dyn. 18:185; Brüls & Cardona (2010), J. Comput.
//! Nonlinear Dyn. 5:031002 (the Lie-group update); Chrono's HHT and OrcaFlex's
//! implicit integrator are of the same family.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};
use rapier3d_f64::prelude::*;

use super::RopeSolver;
use crate::math::{to_vector, v3};
use crate::rig::{GenAlphaSpec, Rig, RopeJoint};
use element::{BushingLaw, Hydro, State};
use scheme::{Scheme, exp_so3};
use tangent::Factored;

mod element;
pub(crate) mod scheme;
mod step;
use step::Saved;
mod tangent;
mod tridiag;

/// Newton iterations of a step before it is given up.
const MAX_ITERATIONS: usize = 60;
/// After this many iterations the active set is frozen (a joint hovering at
/// its rest length cannot make the loop cycle).
const FREEZE_ACTIVE_SET: usize = 12;
/// Converged when the last correction moved every body by less than this (m,
/// and rad for rotations).
const TOLERANCE: f64 = 1e-10;
/// The tangent is refreshed when a correction shrinks by less than this factor.
const SLOW_CONTRACTION: f64 = 0.25;
/// Forward-difference steps (m, rad, m/s, rad/s).
const FD_STEP: f64 = 1e-7;

/// The generalized forces of an element on its two bodies.
type ForcePair = (Vector6<f64>, Vector6<f64>);

/// One body of the solve.
#[derive(Debug, Clone, Copy)]
struct Body {
    handle: RigidBodyHandle,
    /// Whether its motion is an unknown (dynamic), else given (the kinematic top).
    free: bool,
    mass_kg: f64,
    /// The farthest of its joints' anchors from its centre (m): a rotation
    /// error of θ moves a joint by up to θ times this.
    lever_m: f64,
    /// Inertia about the centre of mass in the body's frame (kg·m²).
    inertia_local: Matrix3<f64>,
    hydro: Hydro,
}

/// The line as one generalized-α system.
pub struct GenAlphaLine {
    scheme: Scheme,
    /// Top to bottom: the top, the segments, the load; joint k joins bodies k
    /// and k + 1.
    bodies: Vec<Body>,
    laws: Vec<BushingLaw>,
    gravity: Vector3<f64>,
    /// The state at t_n, its true acceleration v̇_n and pseudo-acceleration a_n.
    s0: Vec<State>,
    vd0: Vec<Vector6<f64>>,
    /// v̇_{n−1}, for the predictor.
    vd_prev: Vec<Vector6<f64>>,
    a0: Vec<Vector6<f64>>,
    /// The iterate: v̇_{n+1}, the state it gives, each body's rotation increment.
    vd1: Vec<Vector6<f64>>,
    s1: Vec<State>,
    theta: Vec<Vector3<f64>>,
    taut: Vec<bool>,
    /// Factored tangents, one per step length lately used (a controlled or
    /// halved step returns to its lengths), and the one in use.
    tangents: Vec<Factored>,
    current: usize,
    work: Vec<Vector6<f64>>,
    /// The step (s).
    h: f64,
    started: bool,
    /// Slack joints of the line in the last step.
    pub line_slack: usize,
    /// Counts over the run.
    pub counts: Counts,
    /// A step longer than this (s) in which a joint turns slack or taut is
    /// redone as halves: 2/ω of the line's stiffest axial mode, 2·√(k/m).
    event_step_s: f64,
    /// One saved start per depth of halving, allocated once.
    saved: Vec<Saved>,
    /// The local position error allowed per step (m), when the solve chooses
    /// its step; then the step is dt/2^`level`.
    tolerance_m: Option<f64>,
    level: u32,
    /// The shortest step taken (s), and the steps taken at the finest level
    /// with their estimate above the tolerance.
    shortest_s: f64,
    over_tolerance: u64,
    /// The length of the last step taken (s; 0 before the first).
    h_last: f64,
    /// Each body's rotation-update tangent map at the iterate (the assembly's
    /// working space).
    tmaps: Vec<Matrix3<f64>>,
}

/// What the solve did over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Steps of the world (dt).
    pub world_steps: u64,
    /// Steps of the line taken (dt or shorter).
    pub steps: u64,
    /// Steps solved and redone shorter.
    pub redone: u64,
    /// Newton iterations over those steps.
    pub newton_iterations: u64,
    /// Tangent factorisations, whole or from the first row an active-set
    /// change touched.
    pub factorizations: u64,
}

fn nq(q: rapier3d_f64::math::Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

fn rq(q: &UnitQuaternion<f64>) -> rapier3d_f64::math::Rotation {
    rapier3d_f64::math::Rotation::from_xyzw(q.i, q.j, q.k, q.w)
}

fn lin(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn ang(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[3], v[4], v[5])
}

impl GenAlphaLine {
    /// The solve of `rig`'s line (a kinematic top, the segments, the load) with
    /// the settings `spec`.
    pub fn new(rig: &Rig, spec: GenAlphaSpec) -> GenAlphaLine {
        let world = &rig.world;
        let handles: Vec<RigidBodyHandle> = std::iter::once(rig.top)
            .chain(rig.segments.iter().map(|s| s.body))
            .chain([rig.load])
            .collect();
        assert_eq!(
            handles.len(),
            rig.joints.len() + 1,
            "one joint between bodies"
        );
        let bodies: Vec<Body> = handles
            .iter()
            .enumerate()
            .map(|(k, &h)| {
                let b = &world.bodies[h];
                let mp = &b.mass_properties().local_mprops;
                let free = b.is_dynamic();
                if free {
                    assert!(
                        mp.local_com.length() < 1e-12,
                        "centre of mass at the origin"
                    );
                }
                let p = mp.principal_inertia();
                let f = Matrix3::from(nq(mp.principal_inertia_local_frame).to_rotation_matrix());
                let hydro = if k == handles.len() - 1 {
                    Hydro::Load {
                        water: rig.water,
                        hydro: rig.load_hydro,
                    }
                } else if k > 0 {
                    Hydro::Segment {
                        water: rig.water,
                        drag: rig.rope_drag,
                        length_m: rig.segments[k - 1].length_m,
                    }
                } else {
                    Hydro::None
                };
                // The joint above hangs from its lower anchor, the one below from
                // its upper.
                let lever_m = [
                    k.checked_sub(1).map(|j| rig.joints[j].bushing.anchor_lower),
                    rig.joints.get(k).map(|j| j.bushing.anchor_upper),
                ]
                .into_iter()
                .flatten()
                .map(|a| a.length())
                .fold(0.0, f64::max);
                Body {
                    handle: h,
                    free,
                    mass_kg: b.mass(),
                    lever_m,
                    inertia_local: f
                        * Matrix3::from_diagonal(&Vector3::new(p.x, p.y, p.z))
                        * f.transpose(),
                    hydro,
                }
            })
            .collect();
        assert!(
            !bodies[0].free && bodies[1..].iter().all(|b| b.free),
            "a given top, free bodies below"
        );
        let n = bodies.len();
        let omega_max = rig
            .joints
            .iter()
            .enumerate()
            .map(|(k, j)| {
                let m = if k == 0 {
                    bodies[1].mass_kg
                } else {
                    bodies[k].mass_kg.min(bodies[k + 1].mass_kg)
                };
                2.0 * (j.bushing.stiffness[0] / m).sqrt()
            })
            .fold(0.0, f64::max);
        let zero = State {
            x: Vector3::zeros(),
            q: UnitQuaternion::identity(),
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        };
        GenAlphaLine {
            scheme: Scheme::new(spec.rho_infinity),
            laws: rig
                .joints
                .iter()
                .map(|j| BushingLaw::new(&j.bushing))
                .collect(),
            gravity: v3(world.gravity),
            s0: vec![zero; n],
            vd0: vec![Vector6::zeros(); n],
            vd_prev: vec![Vector6::zeros(); n],
            a0: vec![Vector6::zeros(); n],
            vd1: vec![Vector6::zeros(); n],
            s1: vec![zero; n],
            theta: vec![Vector3::zeros(); n],
            taut: vec![true; n - 1],
            tangents: Vec::new(),
            current: 0,
            work: vec![Vector6::zeros(); n - 1],
            h: 0.0,
            started: false,
            line_slack: 0,
            counts: Counts::default(),
            tmaps: vec![Matrix3::identity(); n],
            event_step_s: 2.0 / omega_max,
            saved: Vec::new(),
            tolerance_m: spec.step_tolerance_m,
            level: 0,
            shortest_s: f64::INFINITY,
            over_tolerance: 0,
            h_last: 0.0,
            bodies,
        }
    }

    fn read(world: &PhysicsWorld, h: RigidBodyHandle) -> State {
        let b = &world.bodies[h];
        State {
            x: v3(b.translation()),
            q: nq(*b.rotation()),
            v: v3(b.linvel()),
            w: v3(b.angvel()),
        }
    }

    /// The inertia in world axes at rotation q.
    fn inertia(&self, i: usize, q: &UnitQuaternion<f64>) -> Matrix3<f64> {
        let r = q.to_rotation_matrix();
        r.matrix() * self.bodies[i].inertia_local * r.matrix().transpose()
    }

    /// Gravity and the water on body i at state s.
    fn own_force(&self, i: usize, s: &State) -> Vector6<f64> {
        let g = self.gravity * self.bodies[i].mass_kg;
        self.bodies[i].hydro.force(s) + Vector6::new(g.x, g.y, g.z, 0.0, 0.0, 0.0)
    }

    /// The residual M·v̇ + ω × Iω − F of every free body at the iterate, into
    /// `work` (unknown i − 1 for body i).
    fn residual(&mut self) {
        let n = self.bodies.len();
        for i in 1..n {
            let s = self.s1[i];
            let iw = self.inertia(i, &s.q);
            let vd = self.vd1[i];
            let m = self.bodies[i].mass_kg;
            let l = lin(&vd) * m;
            let a = iw * ang(&vd) + s.w.cross(&(iw * s.w));
            self.work[i - 1] = Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z) - self.own_force(i, &s);
        }
        for k in 0..n - 1 {
            let (fa, fb) = self.laws[k].forces(&self.s1[k], &self.s1[k + 1], self.taut[k]);
            if k > 0 {
                self.work[k - 1] -= fa;
            }
            self.work[k] -= fb;
        }
    }

    /// The state of body i from v̇_{n+1}.
    fn advance(&mut self, i: usize) {
        let (sc, h) = (self.scheme, self.h);
        let (s0, vd0, a0, vd1) = (self.s0[i], self.vd0[i], self.a0[i], self.vd1[i]);
        let a1 = Vector6::from_fn(|r, _| sc.pseudo(vd1[r], vd0[r], a0[r]));
        let v0 = Vector6::new(s0.v.x, s0.v.y, s0.v.z, s0.w.x, s0.w.y, s0.w.z);
        let v1 = Vector6::from_fn(|r, _| sc.velocity(h, v0[r], a0[r], a1[r]));
        let d = Vector6::from_fn(|r, _| sc.increment(h, v0[r], a0[r], a1[r]));
        self.theta[i] = ang(&d);
        self.s1[i] = State {
            x: s0.x + lin(&d),
            q: exp_so3(&ang(&d)) * s0.q,
            v: lin(&v1),
            w: ang(&v1),
        };
    }
}

impl GenAlphaLine {
    /// Starts from the world's state: v̇₀ = a₀ = M⁻¹·F at t = 0.
    fn start(&mut self, rig: &Rig) {
        let n = self.bodies.len();
        for i in 0..n {
            self.s0[i] = Self::read(&rig.world, self.bodies[i].handle);
        }
        if let Some(v) = rig.top_velocity {
            self.s0[0].v = v3(v);
        }
        self.s1.copy_from_slice(&self.s0);
        self.vd1.fill(Vector6::zeros());
        self.residual();
        for i in 1..n {
            let iw = self.inertia(i, &self.s0[i].q);
            let r = -self.work[i - 1];
            let l = lin(&r) / self.bodies[i].mass_kg;
            let a = iw.try_inverse().unwrap_or_else(Matrix3::zeros) * ang(&r);
            self.vd0[i] = Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z);
        }
        self.a0.copy_from_slice(&self.vd0);
        self.vd_prev.copy_from_slice(&self.vd0);
        self.started = true;
    }

    /// Sets the active set from the iterate; whether it changed.
    fn update_active_set(&mut self) -> bool {
        let mut changed = false;
        for k in 0..self.laws.len() {
            // A joint laid exactly at its rest length counts as taut.
            let taut = self.laws[k].stretch(&self.s1[k], &self.s1[k + 1]) > -1e-12;
            changed |= taut != self.taut[k];
            self.taut[k] = taut;
        }
        changed
    }

    /// One step of the line: Newton on the residual at t_{n+1}. An error names
    /// the body where it broke down and how.
    fn solve_step(&mut self, top1: State) -> Result<(), String> {
        let n = self.bodies.len();
        let (sc, h) = (self.scheme, self.h);
        let bq = sc.beta * sc.da() * h * h;
        self.select_tangent(h);
        self.s1[0] = top1;
        // The pseudo-acceleration a_n stands for v̇ at t_n + (α_m − α_f)·h
        // (Arnold & Brüls 2007): a step of another length than the last shifts
        // that time, so a_n is moved along v̇'s rate by as much. Without it each
        // change of the step costs a first-order error (scheme.rs's test).
        let ratio = if self.h_last > 0.0 {
            h / self.h_last
        } else {
            1.0
        };
        if ratio != 1.0 {
            let h_last = self.h_last;
            for i in 1..n {
                let (a, vd, vp) = (self.a0[i], self.vd0[i], self.vd_prev[i]);
                self.a0[i] = Vector6::from_fn(|r, _| sc.shifted(a[r], vd[r], vp[r], h, h_last));
            }
        }
        // Predictor: the acceleration extrapolated linearly from the last two
        // steps (after a step's start, constant).
        for i in 1..n {
            self.vd1[i] = self.vd0[i] + (self.vd0[i] - self.vd_prev[i]) * ratio;
            self.advance(i);
        }
        self.update_active_set();
        let mut last = f64::INFINITY;
        let mut fresh = false;
        for it in 0..MAX_ITERATIONS {
            self.residual();
            let t = &self.tangents[self.current];
            if !t.ok || self.taut != t.taut {
                let start = if t.ok {
                    self.reassemble_changed()
                } else {
                    self.assemble();
                    0
                };
                let t = &mut self.tangents[self.current];
                t.matrix
                    .factor_from(start)
                    .map_err(|k| format!("body {} (the Newton tangent is singular)", k + 1))?;
                t.taut.copy_from_slice(&self.taut);
                t.ok = true;
                fresh = true;
                self.counts.factorizations += 1;
            }
            for r in &mut self.work {
                *r = -*r;
            }
            self.tangents[self.current].matrix.solve(&mut self.work);
            let mut size: f64 = 0.0;
            for i in 1..n {
                let d = self.work[i - 1];
                if d.iter().any(|x| !x.is_finite()) {
                    return Err(format!("body {i} (Newton correction not finite)"));
                }
                self.vd1[i] += d;
                size = size.max(lin(&d).norm() * bq).max(ang(&d).norm() * bq);
                self.advance(i);
            }
            self.counts.newton_iterations += 1;
            let changed = it < FREEZE_ACTIVE_SET && self.update_active_set();
            if size < TOLERANCE && !changed {
                return Ok(());
            }
            if !fresh && size > SLOW_CONTRACTION * last {
                self.tan().ok = false;
            }
            last = size;
            fresh = false;
        }
        Err(format!(
            "the line (Newton did not converge in {MAX_ITERATIONS} iterations: last correction \
             {last:.1e} m)"
        ))
    }
}

impl RopeSolver for GenAlphaLine {
    fn name(&self) -> &'static str {
        "the generalized-α line solve (line_solver = \"generalized-alpha\")"
    }

    fn remedy(&self, _rig: &Rig) -> String {
        "reduce simulation.dt_s; check the load, the wire and the segment plan \
         (rope.segments) for values far from a LARS"
            .into()
    }

    fn exact(&self) -> bool {
        true
    }

    fn before_forces(&mut self, _rig: &mut Rig) {}

    fn owns_hydro(&self) -> bool {
        true
    }

    fn step(&mut self, rig: &mut Rig, above: &mut [RopeJoint]) -> Result<(), String> {
        assert!(
            above.is_empty(),
            "the generalized-α solve holds a line below a given top"
        );
        self.h = rig.world.integration_parameters.dt;
        if !self.started {
            self.start(rig);
        } else {
            // The world's state, which is this solve's own unless something
            // set it between steps (a test's kick).
            for i in 1..self.bodies.len() {
                self.s0[i] = Self::read(&rig.world, self.bodies[i].handle);
            }
        }
        // The top at t_{n+1}: its target pose and velocity.
        let h = self.h;
        let top = &rig.world.bodies[rig.top];
        let (p0, p1) = (top.position(), top.next_position());
        let top1 = State {
            x: v3(p1.translation),
            q: nq(p1.rotation),
            v: rig
                .top_velocity
                .map_or(v3(p1.translation - p0.translation) / h, v3),
            w: v3((p1.rotation * p0.rotation.inverse()).to_scaled_axis()) / h,
        };
        let top0 = self.s0[0];
        match self.tolerance_m {
            None => self.span(top0, top1, h, 0)?,
            Some(tol) => self.controlled(top0, top1, h, tol)?,
        }
        self.h = h;
        self.counts.world_steps += 1;
        let mut slack = 0;
        for (jt, &t) in rig.joints.iter_mut().zip(&self.taut) {
            jt.taut = t;
            slack += usize::from(!t);
        }
        self.line_slack = slack;
        // rapier moves the top and anything else in its world; the line's
        // bodies then take this solve's state. A world of the line alone (no
        // other body, joint or collider) has nothing for rapier's pipeline to
        // do: the top is moved to its target here (a fifth of the step's cost).
        let w = &mut rig.world;
        let alone = w.bodies.len() == self.bodies.len()
            && w.colliders.is_empty()
            && w.impulse_joints.is_empty();
        if alone {
            let top = &mut w.bodies[rig.top];
            let next = *top.next_position();
            top.set_position(next, false);
        } else {
            for b in &self.bodies[1..] {
                w.bodies[b.handle].reset_forces(false);
            }
            w.step();
        }
        for (b, s) in self.bodies.iter().zip(&self.s1).skip(1) {
            let body = &mut rig.world.bodies[b.handle];
            body.set_position(Pose::from_parts(to_vector(&s.x), rq(&s.q)), false);
            body.set_linvel(to_vector(&s.v), false);
            body.set_angvel(to_vector(&s.w), false);
        }
        Ok(())
    }

    fn slack_joints(&self, _rig: &Rig) -> usize {
        self.line_slack
    }

    fn figures(&self) -> Vec<(&'static str, f64)> {
        let mut f = vec![
            ("line_solver_steps", self.counts.steps as f64),
            (
                "line_solver_newton_iterations",
                self.counts.newton_iterations as f64,
            ),
            (
                "line_solver_factorizations",
                self.counts.factorizations as f64,
            ),
            ("line_solver_steps_redone", self.counts.redone as f64),
        ];
        if self.shortest_s.is_finite() {
            f.push(("line_solver_shortest_step_s", self.shortest_s));
        }
        if self.tolerance_m.is_some() {
            f.push((
                "line_solver_steps_over_tolerance",
                self.over_tolerance as f64,
            ));
        }
        f
    }
}
