//! The rope stepped by its own second-order implicit scheme
//! (`simulation.line_solver = "generalized-alpha"`): generalized-α in its
//! Lie-group form ([`scheme`]) on the bodies of a chain (the rope over the
//! sheave, the line's segments and load), Newton iterations on the full
//! nonlinear residual, the bushings' slack as an active set inside the loop,
//! the water's drag implicit, and the rope's contact with the sheave (Eq 13–15)
//! with the wheel's spin as one more unknown ([`wheel`]). rapier keeps the
//! world: the kinematic bodies' motion (the top, the wheel's mount), the
//! wheel's axle, and the bodies' poses and velocities, which this solve writes
//! back after each step.
//!
//! The tangent is consistent: each element's forces differentiated at the
//! iterate (every geometric-stiffness term, the axis turning with the upper
//! body; the bushings' and the segments' water in closed form, the contacts,
//! the load's water and the drum by differences of their force functions),
//! the world inertia turning with its body, times the tangent map of the
//! rotation update. Modified Newton keeps the factored tangent while the
//! iterations contract fast, across steps, and refreshes it when they do not or
//! when the active set changed. The matrix is block tridiagonal (one 6×6 block
//! row per body) with a border for the wheel's spin, factored in O(N).
//!
//! References: Chung & Hulbert (1993), J. Appl. Mech. 60:371; Arnold & Brüls
//! (2007), Multibody Syst. Dyn. 18:185; Brüls & Cardona (2010), J. Comput.
//! Nonlinear Dyn. 5:031002 (the Lie-group update); Chrono's HHT and OrcaFlex's
//! implicit integrator are of the same family.

use std::sync::Arc;

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};
use rapier3d_f64::prelude::*;

use crate::math::v3;
use element::{Arms, BushingLaw, Hydro, State};
use scheme::{Scheme, exp_so3};
use tangent::Factored;
use tridiag::MAX_SCALARS;

mod attach;
mod build;
mod drum;
mod element;
mod residual;
pub(crate) mod scheme;
mod step;
use step::Saved;
mod scalars;
mod statics;
mod tangent;
mod tridiag;
mod wheel;
mod world;
use drum::DrumTerm;
use wheel::WheelTerm;

/// Newton iterations of a step before it is given up.
const MAX_ITERATIONS: usize = 60;
/// After this many iterations the active set is frozen (a joint hovering at
/// its rest length cannot make the loop cycle).
const FREEZE_ACTIVE_SET: usize = 12;
/// Converged when the error left after the last correction, estimated from
/// the iterations' contraction, is below this for every body (m: translations,
/// and rotations as the RMS motion of the body's mass, `turned_m`).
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
    /// Whether its motion is an unknown (dynamic), else given (kinematic).
    free: bool,
    mass_kg: f64,
    /// Mass times rapier's gravity scale (kg): what gravity pulls.
    weight_kg: f64,
    /// The farthest of its joints' anchors from its centre (m): a rotation
    /// error of θ moves a joint by up to θ times this.
    lever_m: f64,
    /// Inertia about the centre of mass in the body's frame (kg·m²).
    inertia_local: Matrix3<f64>,
    /// Its diagonal, where the rest of it is zero.
    inertia_diag: Option<Vector3<f64>>,
    hydro: Hydro,
}

/// A body whose motion the solve is given (kinematic in rapier): one of the
/// chain's, or one its terms follow (the wheel's mount).
#[derive(Debug, Clone, Copy)]
struct Given {
    handle: RigidBodyHandle,
    /// Its index in the chain, if it is one of the chain's bodies.
    body: Option<usize>,
}

/// A chain of bodies (the rope over the sheave and the line) as one
/// generalized-α system.
pub struct GenAlphaLine {
    scheme: Scheme,
    /// Top to bottom: joint k joins bodies k and k + 1.
    bodies: Vec<Body>,
    /// The bodies given their motion, and their states at the end of the last
    /// world step and at the time of the step being solved.
    given: Vec<Given>,
    g_end: Vec<State>,
    g_now: Vec<State>,
    /// The buffer the next step's given states are written into, and the
    /// controlled step's buffer of their states at each step's end.
    g_next: Vec<State>,
    g_step: Vec<State>,
    /// A given body's velocity and angular velocity at the end of the next
    /// step, when its driver states them (else the step's mean).
    given_velocity: Vec<Option<(Vector3<f64>, Vector3<f64>)>>,
    /// The user forces on each body at the world step's start (N, N·m).
    ext: Vec<Vector6<f64>>,
    /// The rope's contact with the sheave (first) and a drum's barrel, when
    /// the chain runs over them.
    wheels: Vec<WheelTerm>,
    /// The drum, when the chain's first body follows it.
    drum: Option<DrumTerm>,
    /// The line's first joint (those before it: the rope over the sheave).
    line_from: usize,
    /// The given body whose velocity the rig states (the line's top).
    top_given: Option<usize>,
    /// The free bodies' indices.
    free_ids: Arc<[usize]>,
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
    /// Each joint's arms at the iterate, as the active set's update found them.
    arms: Vec<Arms>,
    /// Factored tangents, one per step length lately used (a controlled or
    /// halved step returns to its lengths), and the one in use.
    tangents: Vec<Factored>,
    current: usize,
    work: Vec<Vector6<f64>>,
    /// The last Newton correction, while a line search halves it.
    dir: Vec<Vector6<f64>>,
    /// The step (s).
    h: f64,
    started: bool,
    /// Slack joints of the line in the last step.
    pub line_slack: usize,
    /// The scalar unknowns' residuals (the sheave's spin, the drum's), in
    /// their border order.
    sres: Vec<f64>,
    /// Counts over the run.
    pub counts: Counts,
    /// Newton's tolerance (m: a body's translation, its rotation's RMS motion of its
    /// mass, `turned_m`) in smooth steps: `TOLERANCE` (a test tightens it).
    newton_tol: f64,
    /// The last step's local error estimate (m), which raises that tolerance.
    lte_m: f64,
    /// The slowest contraction of the Newton iterations in the last step that
    /// showed one (the least the next step's estimate assumes).
    rate: f64,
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
    /// Each body's world inertia at the last residual's iterate (kg·m²).
    iw: Vec<Matrix3<f64>>,
    /// Whether the last step that broke down did so with Newton stalled.
    stalled: bool,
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

/// Where in the chain a step of the solve broke down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The body of this chain index.
    Body(usize),
    /// The sheave's or the drum's spin (the scalar unknowns).
    Spins,
    /// The line as a whole.
    Line,
}

/// A step of the solve that broke down: where, and how (the text after the
/// part's name, e.g. " (the Newton tangent is singular)").
#[derive(Debug, Clone, PartialEq)]
pub struct Breakdown {
    /// Where.
    pub part: Part,
    /// How, with the step's halvings.
    pub detail: String,
    /// Newton ran out of iterations without diverging (its corrections stopped
    /// contracting), rather than meeting a state it cannot use.
    pub stalled: bool,
}

impl Breakdown {
    fn at(part: Part, what: impl std::fmt::Display) -> Breakdown {
        Breakdown {
            part,
            detail: format!(" ({what})"),
            stalled: false,
        }
    }
}

impl std::fmt::Display for Breakdown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.part {
            Part::Body(k) => write!(f, "body {k}")?,
            Part::Spins => write!(f, "the sheave's or the drum's spin")?,
            Part::Line => write!(f, "the line")?,
        }
        f.write_str(&self.detail)
    }
}

fn nq(q: rapier3d_f64::math::Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

fn lin(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn ang(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[3], v[4], v[5])
}

impl GenAlphaLine {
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
        let r = r.matrix();
        let Some(d) = self.bodies[i].inertia_diag else {
            return r * self.bodies[i].inertia_local * r.transpose();
        };
        // The same sums in the same order, without the products by the zeros.
        let rd = Matrix3::from_fn(|a, k| r[(a, k)] * d[k]);
        Matrix3::from_fn(|a, b| {
            rd[(a, 0)] * r[(b, 0)] + rd[(a, 1)] * r[(b, 1)] + rd[(a, 2)] * r[(b, 2)]
        })
    }

    /// How far a rotation `dphi` (world, rad) of body i moves its mass, RMS:
    /// √(δφᵀ·I·δφ / m) (m), I at the last residual's iterate. A rope segment's
    /// torsion moves its surface, its bending its ends: each weighed by the
    /// inertia about that axis.
    pub(super) fn turned_m(&self, i: usize, dphi: &Vector3<f64>) -> f64 {
        (dphi.dot(&(self.iw[i] * dphi)) / self.bodies[i].mass_kg).sqrt()
    }

    /// Gravity, the water and the user forces on body i at state s.
    fn own_force(&self, i: usize, s: &State) -> Vector6<f64> {
        let g = self.gravity * self.bodies[i].weight_kg;
        self.bodies[i].hydro.force(s) + Vector6::new(g.x, g.y, g.z, 0.0, 0.0, 0.0) + self.ext[i]
    }

    /// The state of body i from v̇_{n+1}.
    fn advance(&mut self, i: usize) {
        let (sc, h) = (self.scheme, self.h);
        let s0 = &self.s0[i];
        let (vd0, a0, vd1) = (&self.vd0[i], &self.a0[i], &self.vd1[i]);
        let v0 = [s0.v.x, s0.v.y, s0.v.z, s0.w.x, s0.w.y, s0.w.z];
        let (mut v1, mut d) = ([0.0; 6], [0.0; 6]);
        for r in 0..6 {
            let a1 = sc.pseudo(vd1[r], vd0[r], a0[r]);
            v1[r] = sc.velocity(h, v0[r], a0[r], a1);
            d[r] = sc.increment(h, v0[r], a0[r], a1);
        }
        let turn = Vector3::new(d[3], d[4], d[5]);
        self.s1[i] = State {
            x: s0.x + Vector3::new(d[0], d[1], d[2]),
            q: exp_so3(&turn) * s0.q,
            v: Vector3::new(v1[0], v1[1], v1[2]),
            w: Vector3::new(v1[3], v1[4], v1[5]),
        };
        self.theta[i] = turn;
    }

    /// The free bodies' indices.
    fn free(&self) -> Arc<[usize]> {
        self.free_ids.clone()
    }
}

impl GenAlphaLine {
    /// Starts from the world's state: v̇₀ = a₀ = M⁻¹·F at t = 0.
    fn start(&mut self, world: &PhysicsWorld, top_velocity: Option<Vector3<f64>>) {
        let n = self.bodies.len();
        for i in 0..n {
            self.s0[i] = Self::read(world, self.bodies[i].handle);
        }
        for (j, g) in self.given.iter().enumerate() {
            let mut s = Self::read(world, g.handle);
            if let (Some(v), true) = (top_velocity, self.top_given == Some(j)) {
                s.v = v;
            }
            self.g_end[j] = s;
            if let Some(i) = g.body {
                self.s0[i] = s;
            }
        }
        self.g_now.copy_from_slice(&self.g_end);
        for w in &mut self.wheels {
            let m = self.g_end[w.mount_slot];
            w.init_spin(world, &m);
            w.record_contact(&self.s0, &m);
        }
        self.init_drum(world);
        self.s1.copy_from_slice(&self.s0);
        self.vd1.fill(Vector6::zeros());
        self.residual();
        for &i in self.free().iter() {
            let iw = self.inertia(i, &self.s0[i].q);
            let r = -self.work[i];
            let l = lin(&r) / self.bodies[i].mass_kg;
            let a = iw.try_inverse().unwrap_or_else(Matrix3::zeros) * ang(&r);
            self.vd0[i] = Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z);
        }
        self.start_scalars();
        self.a0.copy_from_slice(&self.vd0);
        self.vd_prev.copy_from_slice(&self.vd0);
        self.started = true;
    }

    /// The given bodies at the end of the step being solved: `ends`, in the
    /// order of `given`.
    fn set_given(&mut self, ends: &[State]) {
        for (j, g) in self.given.iter().enumerate() {
            self.g_now[j] = ends[j];
            if let Some(i) = g.body {
                self.s1[i] = ends[j];
            }
        }
        self.place_drum();
    }

    /// One step: Newton on the residual at t_{n+1}, the given bodies at
    /// `ends` then. An error names the body where it broke down and how.
    fn solve_step(&mut self, ends: &[State]) -> Result<(), Breakdown> {
        let (sc, h) = (self.scheme, self.h);
        let bq = self.dx_dvdot();
        self.select_tangent(h);
        self.set_given(ends);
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
            for &i in self.free().iter() {
                let (a, vd, vp) = (self.a0[i], self.vd0[i], self.vd_prev[i]);
                self.a0[i] = Vector6::from_fn(|r, _| sc.shifted(a[r], vd[r], vp[r], h, h_last));
            }
            for d in self.scalar_dofs() {
                d.shift(&sc, h, h_last);
            }
        }
        // Predictor: the acceleration extrapolated linearly from the last two
        // steps (after a step's start, constant).
        for &i in self.free().iter() {
            self.vd1[i] = self.vd0[i] + (self.vd0[i] - self.vd_prev[i]) * ratio;
            self.advance(i);
        }
        for d in self.scalar_dofs() {
            d.predict(&sc, h, ratio);
        }
        self.place_drum();
        self.update_active_set();
        // Whether `arms` holds the joints' arms at the iterate.
        let mut arms_fresh = true;
        let mut last = f64::INFINITY;
        let mut fresh = false;
        // Whether the last two corrections came from the same tangent and
        // active set, so that their ratio is the iterations' contraction.
        let mut same_map = false;
        // The slowest contraction seen in this step.
        let mut slowest: f64 = 0.0;
        // Whether `work` holds the residual at the iterate (a line search
        // leaves it there).
        let mut have_residual = false;
        for it in 0..MAX_ITERATIONS {
            if !have_residual {
                self.residual_from(arms_fresh);
            }
            have_residual = false;
            // The line search's reference (only where it runs).
            let phi = if self.wheels.is_empty() {
                0.0
            } else {
                self.merit()
            };
            let touch = self.touching_changed();
            let t = &self.tangents[self.current];
            if !t.ok || self.taut != t.taut || touch {
                // The contacts' and the drum's parts are not cached: with
                // them, all anew.
                let start = if t.ok && !touch && self.wheels.is_empty() && self.drum.is_none() {
                    self.reassemble_changed()
                } else {
                    self.assemble();
                    0
                };
                let t = &mut self.tangents[self.current];
                t.factor_from(start).map_err(|k| match k {
                    usize::MAX => Breakdown::at(
                        Part::Spins,
                        "the Newton tangent's Schur complement is singular",
                    ),
                    k => Breakdown::at(Part::Body(k), "the Newton tangent is singular"),
                })?;
                t.taut.copy_from_slice(&self.taut);
                t.ok = true;
                fresh = true;
                same_map = false;
                self.counts.factorizations += 1;
            }
            for r in &mut self.work {
                *r = -*r;
            }
            let mut scalars = [0.0; MAX_SCALARS];
            let ds = &mut scalars[..self.sres.len()];
            for (d, r) in ds.iter_mut().zip(&self.sres) {
                *d = -r;
            }
            self.tangents[self.current].solve(&mut self.work, ds);
            let mut size: f64 = 0.0;
            for &i in self.free().iter() {
                let d = self.work[i];
                if d.iter().any(|x| !x.is_finite()) {
                    return Err(Breakdown::at(Part::Body(i), "Newton correction not finite"));
                }
                self.vd1[i] += d;
                size = size
                    .max(lin(&d).norm() * bq)
                    .max(self.turned_m(i, &(ang(&d) * bq)));
                self.advance(i);
            }
            if ds.iter().any(|x| !x.is_finite()) {
                return Err(Breakdown::at(Part::Spins, "Newton correction not finite"));
            }
            size = size.max(self.correct_scalars(ds, 1.0) * bq);
            self.counts.newton_iterations += 1;
            let changed = it < FREEZE_ACTIVE_SET && self.update_active_set();
            arms_fresh = it < FREEZE_ACTIVE_SET;
            // The error left after this correction, from the contraction
            // θ = |Δ_k|/|Δ_{k−1}| the iterations show: θ/(1 − θ)·|Δ_k|
            // (Hairer & Wanner, Solving ODEs II, IV.8), θ no less than the
            // slowest contraction of the last step (one fast correction does
            // not promise the next: a test found a step stopped 3e-9 m short
            // on its own θ); |Δ_k| before a rate is known or where there is
            // none.
            let theta = size / last;
            if same_map {
                slowest = slowest.max(theta);
            }
            let theta = theta.max(self.rate);
            let left = if same_map && theta < 1.0 {
                size * theta / (1.0 - theta)
            } else {
                size
            };
            if left < self.stop_tolerance(it) && !changed {
                if slowest > 0.0 {
                    self.rate = slowest;
                }
                for w in &mut self.wheels {
                    let m = self.g_now[w.mount_slot];
                    w.record_contact(&self.s1, &m);
                }
                return Ok(());
            }
            if !self.wheels.is_empty() && !changed {
                self.line_search(phi, ds);
                have_residual = true;
            }
            if !fresh && size > SLOW_CONTRACTION * last {
                self.tan().ok = false;
            }
            last = size;
            fresh = false;
            same_map = !changed;
        }
        Err(Breakdown {
            stalled: true,
            ..Breakdown::at(
                Part::Line,
                format!(
                    "Newton did not converge in {MAX_ITERATIONS} iterations: last correction \
                     {last:.1e} m"
                ),
            )
        })
    }
}
