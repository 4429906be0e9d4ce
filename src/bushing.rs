//! The line's bushings (Eq 11–12) as force elements solved implicitly and
//! directly: `simulation.line_solver = "direct"`.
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

use crate::rig::RopeJoint;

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
    /// Rope axis (the upper body's, downwards).
    x: Vector3<f64>,
    /// Anchor separation and relative rotation vector (b relative to a).
    delta: Vector3<f64>,
    theta: Vector3<f64>,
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
}

fn v3(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn to_vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Cross-product matrix: [r]×·w = r × w.
fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// K·I + (k_axis − K)·x·xᵀ: a diagonal bushing matrix in world axes.
fn axial_matrix(x: &Vector3<f64>, k_axis: f64, k_other: f64) -> Matrix3<f64> {
    Matrix3::identity() * k_other + x * x.transpose() * (k_axis - k_other)
}

/// Pᵀ·S·Q for P = [[I, −[p]×], [0, I]] (the map from a body's velocity to its
/// anchor's), Q likewise with q, and S = diag(Sl, Sr).
fn coupled(
    sl: &Matrix3<f64>,
    sr: &Matrix3<f64>,
    p: &Matrix3<f64>,
    q: &Matrix3<f64>,
) -> Matrix6<f64> {
    // P = [[I, X], [0, I]] with X = −[p]×, so Pᵀ = [[I, 0], [Xᵀ, I]].
    let xp = -p;
    let xq = -q;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(sl);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(sl * xq));
    m.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(xp.transpose() * sl));
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(xp.transpose() * sl * xq + sr));
    m
}

/// Pᵀ·(f, t) for P as in [`coupled`]: the generalized force of a force f at the
/// anchor and a torque t on a body whose anchor lever is p: (f, p × f + t).
fn lever(f: &Vector3<f64>, t: &Vector3<f64>, p: &Matrix3<f64>) -> Vector6<f64> {
    let ang = p * f + t;
    Vector6::new(f.x, f.y, f.z, ang.x, ang.y, ang.z)
}

/// Velocity of the anchor with lever cross-matrix `r` of a body moving with `v`
/// (linear, angular).
fn anchor_velocity(v: &Vector6<f64>, r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2]) - r * Vector3::new(v[3], v[4], v[5])
}

fn velocity(b: &RigidBody) -> Vector6<f64> {
    let (v, w) = (b.linvel(), b.angvel());
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

impl DirectChain {
    /// The chain of `joints` (consecutive, top to bottom: each joint's lower body
    /// is the next one's upper body).
    pub fn new(world: &PhysicsWorld, joints: &[RopeJoint]) -> DirectChain {
        let body = |h: RigidBodyHandle| ChainBody {
            handle: h,
            free: world.bodies[h].is_dynamic(),
        };
        let bodies: Vec<ChainBody> = std::iter::once(body(joints[0].upper))
            .chain(joints.iter().map(|jt| body(jt.lower)))
            .collect();
        let n = bodies.len();
        let zero_state = JointState {
            ra: Matrix3::zeros(),
            rb: Matrix3::zeros(),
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
        }
    }

    /// Solves the chain's implicit step, with gravity and the user forces already
    /// on its dynamic bodies (hydrodynamics), and gives each body its implicit
    /// velocity; rapier then moves them with it (and solves whatever else acts on
    /// them). The wire cannot push: the joints' `taut` flags (set from the
    /// predicted stretch, [`crate::rig::Rig::update_slack`]) say which axial
    /// springs are in the solve, and a slack joint that ends the step stretched
    /// is re-engaged and the chain solved again (at most [`MAX_PASSES`] solves).
    /// Only slack → taut, so the passes end: without them a joint that stretches
    /// within a long step snaps back a step late (that ran away at dt 10 ms in
    /// snap loading). Call once per step, after the
    /// other forces are applied and before rapier steps. An error is the index of
    /// the body where the matrix stopped being positive definite.
    pub fn apply(
        &mut self,
        world: &mut PhysicsWorld,
        joints: &mut [RopeJoint],
    ) -> Result<(), usize> {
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
                self.base[k] = mm * velocity(b) + Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z) * h;
            } else {
                // A kinematic body's velocity over the step, from its target pose
                // (a position-based kinematic top keeps its rotation).
                let v = (b.next_position().translation - b.position().translation) / h;
                self.mass[k] = Matrix6::identity();
                self.base[k] = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
            }
        }
        for (k, st) in self.state.iter_mut().enumerate() {
            let jt = &joints[k];
            let ba = &world.bodies[jt.upper];
            let bb = &world.bodies[jt.lower];
            let pa = ba.position().transform_point(jt.anchor_upper);
            let pb = bb.position().transform_point(jt.anchor_lower);
            let rel = ba.rotation().inverse() * *bb.rotation();
            *st = JointState {
                ra: skew(&v3(pa - ba.center_of_mass())),
                rb: skew(&v3(pb - bb.center_of_mass())),
                x: v3(ba.rotation() * jt.axis_upper),
                delta: v3(pb - pa),
                theta: v3(ba.rotation() * rel.to_scaled_axis()),
            };
        }
        for _ in 0..MAX_PASSES {
            self.solve(h, joints)?;
            // Axial stretch at the end of the step, from the solved velocities.
            let mut changed = false;
            for (k, jt) in joints.iter_mut().enumerate() {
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
            if !changed {
                break;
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
    fn solve(&mut self, h: f64, joints: &[RopeJoint]) -> Result<(), usize> {
        let n = self.bodies.len();
        self.diag.copy_from_slice(&self.mass);
        self.rhs.copy_from_slice(&self.base);
        self.upper.fill(Matrix6::zeros());
        for (k, (jt, st)) in joints.iter().zip(&self.state).enumerate() {
            let [kx, ks, _, kt, kb, _] = jt.stiffness;
            let [cx, cs, _, ct, cb, _] = jt.damping;
            let (kx, cx) = if jt.taut { (kx, cx) } else { (0.0, 0.0) };
            let kl = axial_matrix(&st.x, kx, ks);
            let kr = axial_matrix(&st.x, kt, kb);
            let sl = axial_matrix(&st.x, h * cx + h * h * kx, h * cs + h * h * ks);
            let sr = axial_matrix(&st.x, h * ct + h * h * kt, h * cb + h * h * kb);
            // Spring impulse on b at its anchor, and torque; the opposite on a.
            let f = -(kl * st.delta) * h;
            let t = -(kr * st.theta) * h;
            let (a, b) = (k, k + 1);
            let (free_a, free_b) = (self.bodies[a].free, self.bodies[b].free);
            let off = -coupled(&sl, &sr, &st.ra, &st.rb);
            if free_a {
                self.rhs[a] -= lever(&f, &t, &st.ra);
                self.diag[a] += coupled(&sl, &sr, &st.ra, &st.ra);
            }
            if free_b {
                self.rhs[b] += lever(&f, &t, &st.rb);
                self.diag[b] += coupled(&sl, &sr, &st.rb, &st.rb);
            }
            match (free_a, free_b) {
                (true, true) => self.upper[a] = off,
                // A known velocity moves to the other body's right-hand side.
                (false, true) => self.rhs[b] -= off.transpose() * self.base[a],
                (true, false) => self.rhs[a] -= off * self.base[b],
                (false, false) => {}
            }
        }
        // Block Thomas: forward elimination (D′ₖ = Dₖ − Uₖ₋₁ᵀ·D′ₖ₋₁⁻¹·Uₖ₋₁), then
        // back substitution. `gain` holds D′⁻¹·U, and `vel` D′⁻¹ times the
        // eliminated right-hand side until the back pass.
        for k in 0..n {
            if k > 0 {
                let ut = self.upper[k - 1].transpose();
                self.diag[k] -= ut * self.gain[k - 1];
                let r = ut * self.vel[k - 1];
                self.rhs[k] -= r;
            }
            let chol = self.diag[k].cholesky().ok_or(k)?;
            self.vel[k] = chol.solve(&self.rhs[k]);
            self.gain[k] = chol.solve(&self.upper[k]);
        }
        for k in (0..n - 1).rev() {
            let next = self.vel[k + 1];
            self.vel[k] -= self.gain[k] * next;
        }
        Ok(())
    }
}
