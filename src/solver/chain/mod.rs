//! The line's bushings (Eq 11–12) as force elements solved implicitly and
//! directly (`simulation.line_solver = "direct"`), and the terms beside them
//! ([`Term`]: the sheave, a drum's barrel, the drum's drive).
//!
//! A bushing is what Adams calls it, a force element: f = −K·e − C·ė on the six
//! relative DOFs of two consecutive bodies. With `line_solver = "rapier"` each one
//! is a rapier joint with six force-based motors, solved by PGS; a chain of N
//! joints needs about N iterations to converge. Here the bushings of a chain are
//! linearised about the current state and integrated by backward Euler:
//!
//!   (M + h·JᵀCJ + h²·JᵀKJ)·v′ = M·v + h·F_ext − h·JᵀK·e
//!
//! which is block-tridiagonal (6×6 blocks, one per body) for a chain, so one
//! O(N) block-Thomas solve gives the exact implicit velocities. The bodies take
//! them before rapier steps, and rapier integrates the positions (and solves
//! whatever else touches the bodies) as usual.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use rapier3d_f64::prelude::*;

use crate::contact::ContactReport;
use crate::math::{skew, to_vector, v3};
use crate::rig::{RopeJoint, body_motion};
use blocks::{
    Chol6, add_geometric, anchor_velocity, axial_matrix, bushing_blocks, lever, velocity,
};

mod attach;
mod blocks;
mod drive;
mod wheel;

pub use drive::SpinDrive;
pub use wheel::WheelContact;

/// The chain's joints, top to bottom: those of a rope above (over a sheave),
/// then the line's.
struct Joints<'a> {
    above: &'a mut [RopeJoint],
    line: &'a mut [RopeJoint],
}

impl Joints<'_> {
    fn len(&self) -> usize {
        self.above.len() + self.line.len()
    }
    fn get(&self, k: usize) -> &RopeJoint {
        match k.checked_sub(self.above.len()) {
            Some(i) => &self.line[i],
            None => &self.above[k],
        }
    }
    fn get_mut(&mut self, k: usize) -> &mut RopeJoint {
        match k.checked_sub(self.above.len()) {
            Some(i) => &mut self.line[i],
            None => &mut self.above[k],
        }
    }
}

/// One body of the chain, as the solve sees it.
#[derive(Debug, Clone, Copy)]
struct ChainBody {
    handle: RigidBodyHandle,
    /// Whether the solve finds its velocity (dynamic) or takes it as given.
    free: bool,
}

/// A bushing's state at the start of the step, in world axes.
#[derive(Debug, Clone, Copy)]
struct JointState {
    /// Cross-product matrices of the anchor levers from each body's centre of mass.
    ra: Matrix3<f64>,
    rb: Matrix3<f64>,
    /// The levers themselves.
    ra_v: Vector3<f64>,
    rb_v: Vector3<f64>,
    /// Rope axis (the upper body's, downwards).
    x: Vector3<f64>,
    /// Anchor separation and relative rotation vector (b relative to a).
    delta: Vector3<f64>,
    theta: Vector3<f64>,
}

/// A term of the implicit solve beside the chain's bushings: what else the
/// chain's bodies touch or turn. A new kind of term (a second sheave, with a
/// border row of its own) is one more variant.
#[derive(Debug, Clone)]
pub enum Term {
    /// The rope's contacts with the sheave; its spin, while the wheel turns
    /// freely, is one more unknown (a border row and column: an arrowhead).
    Sheave(WheelContact),
    /// The rope's contacts with a drum's barrel and flanges (frictionless: no
    /// coupling to the drum's spin).
    Barrel(WheelContact),
    /// The drum as the chain's first body, its spin an unknown driven by the
    /// winch motor and coupled to the first segment through the anchor.
    Drive(SpinDrive),
}

/// Most solves per step: a pass re-solves the chain with the axial spring of
/// every slack joint that the last solve left stretched at the end of the step.
const MAX_PASSES: usize = 4;

/// The implicit solve of a chain of bushings.
#[derive(Debug, Clone)]
pub struct DirectChain {
    /// Bodies, top to bottom: joint `k` joins body k and k + 1.
    bodies: Vec<ChainBody>,
    // Per step, sized once.
    mass: Vec<Matrix6<f64>>,
    base: Vec<Vector6<f64>>,
    state: Vec<JointState>,
    // Per pass.
    diag: Vec<Matrix6<f64>>,
    upper: Vec<Matrix6<f64>>,
    rhs: Vec<Vector6<f64>>,
    vel: Vec<Vector6<f64>>,
    gain: Vec<Matrix6<f64>>,
    schur: Vec<Matrix6<f64>>,
    /// The solve's terms beside the bushings, in the order they are gathered.
    terms: Vec<Term>,
    /// Each term's spin (rad/s): solved for a free wheel and a drive, else 0.
    spins: Vec<f64>,
    /// The free wheel's border column (per body), its eliminated copy and A⁻¹
    /// times it.
    border: Vec<Vector6<f64>>,
    col: Vec<Vector6<f64>>,
    z: Vec<Vector6<f64>>,
    /// Velocities at the start of the step.
    v0: Vec<Vector6<f64>>,
    /// Slack joints of the line (below the rope over the sheave) at the start of
    /// the last step ([`crate::solver::RopeSolver::slack_joints`]).
    pub line_slack: usize,
}

impl DirectChain {
    /// The chain of `above` then `joints` (consecutive, top to bottom: each
    /// joint's lower body is the next one's upper body).
    pub fn new(world: &PhysicsWorld, above: &[RopeJoint], joints: &[RopeJoint]) -> DirectChain {
        let body = |h: RigidBodyHandle| ChainBody {
            handle: h,
            free: world.bodies[h].is_dynamic(),
        };
        let first = above.first().unwrap_or(&joints[0]).bushing.upper;
        let bodies: Vec<ChainBody> = std::iter::once(body(first))
            .chain(above.iter().chain(joints).map(|jt| body(jt.bushing.lower)))
            .collect();
        let n = bodies.len();
        let zero_state = JointState {
            ra: Matrix3::zeros(),
            rb: Matrix3::zeros(),
            ra_v: Vector3::zeros(),
            rb_v: Vector3::zeros(),
            x: Vector3::zeros(),
            delta: Vector3::zeros(),
            theta: Vector3::zeros(),
        };
        DirectChain {
            bodies,
            mass: vec![Matrix6::zeros(); n],
            base: vec![Vector6::zeros(); n],
            state: vec![zero_state; n - 1],
            diag: vec![Matrix6::zeros(); n],
            upper: vec![Matrix6::zeros(); n],
            rhs: vec![Vector6::zeros(); n],
            vel: vec![Vector6::zeros(); n],
            gain: vec![Matrix6::zeros(); n],
            schur: vec![Matrix6::zeros(); n],
            terms: vec![],
            spins: vec![],
            border: vec![Vector6::zeros(); n],
            col: vec![Vector6::zeros(); n],
            z: vec![Vector6::zeros(); n],
            v0: vec![Vector6::zeros(); n],
            line_slack: 0,
        }
    }

    /// Adds a term to the solve. A drive must turn the chain's first body (its
    /// spin becomes an unknown eliminated into the next body's row); the solve
    /// takes one sheave (one border row), one barrel and one drive.
    pub fn add(&mut self, term: Term) {
        if let Term::Drive(d) = &term {
            assert_eq!(self.bodies[0].handle, d.body, "the drum is the first body");
            self.bodies[0].free = false;
        }
        assert!(
            !self
                .terms
                .iter()
                .any(|t| std::mem::discriminant(t) == std::mem::discriminant(&term)),
            "one term of each kind: a second sheave needs a border row of its own"
        );
        self.terms.push(term);
        self.spins.push(0.0);
    }

    /// The solve's terms.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// The rope's contact with the sheave, if it is a term.
    pub fn sheave(&self) -> Option<&WheelContact> {
        self.terms.iter().find_map(|t| match t {
            Term::Sheave(w) => Some(w),
            _ => None,
        })
    }

    /// The rope's contact with a drum's barrel, if it is a term.
    pub fn barrel(&self) -> Option<&WheelContact> {
        self.terms.iter().find_map(|t| match t {
            Term::Barrel(w) => Some(w),
            _ => None,
        })
    }

    /// The solve's rope contact after the last step: on the sheave, and on a
    /// drum's barrel.
    pub fn contact_reports(&self) -> [Option<ContactReport>; 2] {
        [
            self.sheave().map(|w| w.report),
            self.barrel().map(|w| w.report),
        ]
    }

    /// The drum's drive, if it is a term.
    pub fn drive(&self) -> Option<&SpinDrive> {
        self.terms.iter().find_map(|t| match t {
            Term::Drive(d) => Some(d),
            _ => None,
        })
    }

    /// The rope's contact with the sheave, to change between steps (its brake).
    pub fn sheave_mut(&mut self) -> Option<&mut WheelContact> {
        self.terms.iter_mut().find_map(|t| match t {
            Term::Sheave(w) => Some(w),
            _ => None,
        })
    }

    /// The drum's drive, to change between steps.
    pub fn drive_mut(&mut self) -> Option<&mut SpinDrive> {
        self.terms.iter_mut().find_map(|t| match t {
            Term::Drive(d) => Some(d),
            _ => None,
        })
    }

    /// The chain index of the body `h`, if it is in the chain.
    pub fn index_of(&self, h: RigidBodyHandle) -> Option<usize> {
        self.bodies.iter().position(|b| b.handle == h)
    }

    /// Solves the chain's implicit step, with gravity and the user forces already
    /// on its dynamic bodies (hydrodynamics), and gives each body its implicit
    /// velocity; rapier then moves them with it (and solves whatever else acts on
    /// them). The wire cannot push: the joints' `taut` flags (set here from the
    /// stretch predicted at the start, as [`crate::solver::rapier::RapierJoints`] does
    /// for rapier's joints) say which axial springs are in the solve, and a slack
    /// joint that ends the step stretched is re-engaged and the chain solved
    /// again (at most `MAX_PASSES` solves).
    /// Only slack → taut, so the passes end: without them a joint that stretches
    /// within a long step snaps back a step late (that ran away at dt 10 ms in
    /// snap loading). Call once per step, after the
    /// other forces are applied and before rapier steps. An error is the index of
    /// the body where the matrix stopped being positive definite.
    pub fn apply(
        &mut self,
        world: &mut PhysicsWorld,
        above: &mut [RopeJoint],
        line: &mut [RopeJoint],
    ) -> Result<(), usize> {
        let mut joints = Joints { above, line };
        let h = world.integration_parameters.dt;
        let g = v3(world.gravity);
        // Mass blocks and momentum plus external impulse.
        for (k, cb) in self.bodies.iter().enumerate() {
            let b = &world.bodies[cb.handle];
            if cb.free {
                let m = b.mass();
                let ii = b.mass_properties().effective_world_inv_inertia;
                let inv = Matrix3::new(
                    ii.m11, ii.m12, ii.m13, ii.m12, ii.m22, ii.m23, ii.m13, ii.m23, ii.m33,
                );
                let inertia = inv.try_inverse().ok_or(k)?;
                let mut mm = Matrix6::zeros();
                mm.fixed_view_mut::<3, 3>(0, 0)
                    .copy_from(&(Matrix3::identity() * m));
                mm.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
                let f = v3(b.user_force()) + g * (m * b.gravity_scale());
                let t = v3(b.user_torque());
                self.mass[k] = mm;
                self.v0[k] = velocity(b);
                self.base[k] = mm * self.v0[k] + Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z) * h;
            } else {
                // A kinematic body's velocity over the step, from its target pose.
                let m = body_motion(world, cb.handle, h);
                self.mass[k] = Matrix6::identity();
                self.base[k] = Vector6::new(m.v.x, m.v.y, m.v.z, m.w.x, m.w.y, m.w.z);
                self.v0[k] = self.base[k];
            }
        }
        for (k, st) in self.state.iter_mut().enumerate() {
            let jt = joints.get(k);
            let ba = &world.bodies[jt.bushing.upper];
            let bb = &world.bodies[jt.bushing.lower];
            let pa = ba.position().transform_point(jt.bushing.anchor_upper);
            let pb = bb.position().transform_point(jt.bushing.anchor_lower);
            // The rotation away from rest, in the upper body's frame:
            // lower = upper · rel · rest.
            let rel = ba.rotation().inverse() * *bb.rotation() * jt.bushing.rest_rotation.inverse();
            // The shorter way round: q and −q are the same rotation.
            let rel = if rel.w < 0.0 { -rel } else { rel };
            let (ra_v, rb_v) = (v3(pa - ba.center_of_mass()), v3(pb - bb.center_of_mass()));
            *st = JointState {
                ra: skew(&ra_v),
                rb: skew(&rb_v),
                ra_v,
                rb_v,
                x: v3(ba.rotation() * jt.bushing.axis_upper),
                delta: v3(pb - pa),
                theta: v3(ba.rotation() * rel.to_scaled_axis()),
            };
        }
        for t in &mut self.terms {
            match t {
                Term::Sheave(w) | Term::Barrel(w) => w.gather(world, h),
                Term::Drive(d) => {
                    d.gather(world, h);
                    self.base[0] = d.known();
                    self.v0[0] = d.known() + d.axis() * d.spin();
                }
            }
        }
        // The wire cannot push: a joint's axial spring is in the solve when its
        // stretch predicted at the end of the step (at the start's velocities) is
        // positive; a joint laid exactly at its rest length counts as taut.
        let mut slack = 0;
        for k in 0..joints.len() {
            let st = &self.state[k];
            let ua = anchor_velocity(&self.v0[k], &st.ra);
            let ub = anchor_velocity(&self.v0[k + 1], &st.rb);
            let taut = (st.delta + (ub - ua) * h).dot(&st.x) > -1e-12;
            joints.get_mut(k).taut = taut;
            if !taut && k >= joints.above.len() {
                slack += 1;
            }
        }
        self.line_slack = slack;
        for _ in 0..MAX_PASSES {
            self.solve(h, &joints)?;
            // Axial stretch at the end of the step, from the solved velocities.
            let mut changed = false;
            for k in 0..joints.len() {
                let jt = joints.get_mut(k);
                let st = &self.state[k];
                let ua = anchor_velocity(&self.vel[k], &st.ra);
                let ub = anchor_velocity(&self.vel[k + 1], &st.rb);
                let stretch = (st.delta + (ub - ua) * h).dot(&st.x);
                // A joint laid exactly at its rest length counts as taut.
                if stretch > -1e-12 && !jt.taut {
                    jt.taut = true;
                    changed = true;
                }
            }
            for (t, &spin) in self.terms.iter_mut().zip(&self.spins) {
                changed |= match t {
                    Term::Sheave(w) => w.update(h, &self.vel, spin),
                    // The barrel turns with the drum's body, not as an unknown.
                    Term::Barrel(w) => w.update(h, &self.vel, 0.0),
                    Term::Drive(d) => d.update(spin),
                };
            }
            if !changed {
                break;
            }
        }
        for (t, &spin) in self.terms.iter_mut().zip(&self.spins) {
            match t {
                Term::Sheave(w) => {
                    w.finish(&self.vel, spin, world);
                    w.set_wheel_velocity(world);
                }
                Term::Barrel(w) => w.finish(&self.vel, 0.0, world),
                Term::Drive(d) => d.finish(spin, world),
            }
        }
        // Each dynamic body takes its implicit velocity now, and rapier's own
        // force increment is cancelled: the solve already holds gravity and the
        // user forces. (Handing the change over as a force instead, through
        // rapier's world inverse inertia, went unstable in bending within 3 s.)
        for (k, cb) in self.bodies.iter().enumerate() {
            if !cb.free {
                continue;
            }
            let b = &mut world.bodies[cb.handle];
            let weight = g * (b.mass() * b.gravity_scale());
            b.reset_forces(false);
            b.add_force(-to_vector(&weight), false);
            let v = &self.vel[k];
            b.set_linvel(Vector::new(v[0], v[1], v[2]), false);
            b.set_angvel(Vector::new(v[3], v[4], v[5]), false);
        }
        Ok(())
    }

    /// One solve with the joints' current `taut` flags: assembles the block
    /// tridiagonal system into `diag`/`upper`/`rhs` and leaves the velocities in
    /// `vel`.
    fn solve(&mut self, h: f64, joints: &Joints) -> Result<(), usize> {
        let n = self.bodies.len();
        self.diag.copy_from_slice(&self.mass);
        self.rhs.copy_from_slice(&self.base);
        self.upper.fill(Matrix6::zeros());
        self.border.fill(Vector6::zeros());
        // The drum's spin equation: coefficient, right-hand side, coupling to
        // the first segment.
        let (mut d_d, mut s_d, mut drum_c) = (0.0, 0.0, Vector6::zeros());
        let kind = |want: fn(&Term) -> bool| self.terms.iter().position(want);
        let drive_at = kind(|t| matches!(t, Term::Drive(_)));
        let sheave_at = kind(|t| matches!(t, Term::Sheave(_)));
        let drive_axis = self.drive().map(SpinDrive::axis);
        for (k, st) in self.state.iter().enumerate() {
            let jt = joints.get(k);
            let [kx, ks, _, kt, kb, _] = jt.bushing.stiffness;
            let [cx, cs, _, ct, cb, _] = jt.bushing.damping;
            let (kx, cx) = if jt.taut {
                (kx, cx)
            } else {
                (0.0, jt.bushing.slack_damping_n_s_m)
            };
            let kl = axial_matrix(&st.x, kx, ks);
            let kr = axial_matrix(&st.x, kt, kb);
            let sl = axial_matrix(&st.x, h * cx + h * h * kx, h * cs + h * h * ks);
            let sr = axial_matrix(&st.x, h * ct + h * h * kt, h * cb + h * h * kb);
            // Spring impulse on b at its anchor, and torque; the opposite on a.
            let f = -(kl * st.delta) * h;
            let t = -(kr * st.theta) * h;
            let (a, b) = (k, k + 1);
            let (free_a, free_b) = (self.bodies[a].free, self.bodies[b].free);
            let [caa, cbb, cab] = bushing_blocks(&sl, &sr, &st.ra, &st.rb);
            let off = -cab;
            // The spring force on b (−f on a), for the geometric stiffness.
            let force = f / h;
            if free_a {
                self.rhs[a] -= lever(&f, &t, &st.ra);
                self.diag[a] += caa;
                add_geometric(&mut self.diag[a], &st.ra_v, &(-force), h);
            }
            if free_b {
                self.rhs[b] += lever(&f, &t, &st.rb);
                self.diag[b] += cbb;
                add_geometric(&mut self.diag[b], &st.rb_v, &force, h);
            }
            match (free_a, free_b) {
                (true, true) => self.upper[a] = off,
                // A known velocity moves to the other body's right-hand side.
                (false, true) => self.rhs[b] -= off.transpose() * self.base[a],
                (true, false) => self.rhs[a] -= off * self.base[b],
                (false, false) => {}
            }
            // The drum's velocity is known but for its spin s along e: u = k + e·s.
            // Its row, projected on e, is the spin's equation; b's row gains
            // (Uᵀ·e)·s.
            if a == 0
                && free_b
                && let Some(e) = drive_axis
            {
                drum_c += off.transpose() * e;
                d_d += e.dot(&(caa * e));
                s_d -= e.dot(&(lever(&f, &t, &st.ra) + caa * self.base[0]));
            }
        }
        // The drum's spin couples only to the first segment: eliminated at once
        // (D₁ −= c·cᵀ/d, r₁ −= c·s/d), it costs nothing more in the sweep.
        if let Some((dd, sd)) = self.drive().map(|d| d.own(h)) {
            d_d += dd;
            s_d += sd;
            if d_d <= 0.0 {
                return Err(0);
            }
            self.diag[1] -= drum_c * drum_c.transpose() / d_d;
            self.rhs[1] -= drum_c * (s_d / d_d);
        }
        // The wheel's spin: a border row and column (an arrowhead matrix).
        let free_wheel = self.sheave().is_some_and(WheelContact::free);
        let (mut d_w, mut s_w) = (0.0, 0.0);
        for t in &self.terms {
            match t {
                Term::Sheave(w) => {
                    (d_w, s_w) = w.assemble(h, &mut self.diag, &mut self.rhs, &mut self.border);
                }
                Term::Barrel(w) => {
                    w.assemble(h, &mut self.diag, &mut self.rhs, &mut self.border);
                }
                Term::Drive(_) => {}
            }
        }
        if free_wheel {
            self.col.copy_from_slice(&self.border);
        }
        // Block Thomas: forward elimination (D′ₖ = Dₖ − Uₖ₋₁ᵀ·D′ₖ₋₁⁻¹·Uₖ₋₁), then
        // back substitution. `gain` holds D′⁻¹·U, and `vel` D′⁻¹ times the
        // eliminated right-hand side until the back pass; `z` the same for the
        // border column.
        // The border column is zero down to the first touching body, and so is
        // its forward elimination.
        let mut border_started = false;
        for k in 0..n {
            if k > 0 {
                let ut = self.upper[k - 1].transpose();
                self.diag[k] -= self.schur[k - 1];
                let r = ut * self.vel[k - 1];
                self.rhs[k] -= r;
                if border_started {
                    let c = ut * self.z[k - 1];
                    self.col[k] -= c;
                }
            }
            let chol = Chol6::new(&self.diag[k]).ok_or(k)?;
            self.vel[k] = chol.solve(&self.rhs[k]);
            (self.gain[k], self.schur[k]) = chol.gain_and_schur(&self.upper[k]);
            if free_wheel {
                border_started |= self.col[k] != Vector6::zeros();
                self.z[k] = if border_started {
                    chol.solve(&self.col[k])
                } else {
                    Vector6::zeros()
                };
            }
        }
        for k in (0..n - 1).rev() {
            let next = self.vel[k + 1];
            self.vel[k] -= self.gain[k] * next;
            if free_wheel {
                let next = self.z[k + 1];
                self.z[k] -= self.gain[k] * next;
            }
        }
        // Schur complement: [[A, c], [cᵀ, d]]·[u; s] = [r; s_w] gives
        // s = (s_w − cᵀ·A⁻¹r) / (d − cᵀ·A⁻¹c), u = A⁻¹r − A⁻¹c·s.
        if free_wheel {
            let (mut num, mut den) = (s_w, d_w);
            for k in 0..n {
                num -= self.border[k].dot(&self.vel[k]);
                den -= self.border[k].dot(&self.z[k]);
            }
            if den <= 0.0 {
                return Err(0);
            }
            let spin = num / den;
            self.spins[sheave_at.expect("a free wheel is the sheave")] = spin;
            for k in 0..n {
                let zk = self.z[k];
                self.vel[k] -= zk * spin;
            }
        }
        // The drum's spin back from the first segment's velocity.
        if let (Some(i), Some(e)) = (drive_at, drive_axis) {
            self.spins[i] = (s_d - drum_c.dot(&self.vel[1])) / d_d;
            self.vel[0] = self.base[0] + e * self.spins[i];
        }
        Ok(())
    }
}
