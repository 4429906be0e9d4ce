//! The Newton tangent of the generalized-α solve: each element's forces
//! differentiated at the iterate (the bushings' and the segments' water by
//! their closed-form Jacobians, the rest by forward differences), times
//! ∂x/∂v̇ = β′h² (rotations through dexp) and ∂v/∂v̇ = γ′h; the joints' parts
//! cached, so an active-set change redoes only the joints that changed.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::element::State;
use super::scheme::{dexp, exp_so3};
use super::tridiag::{BlockTridiag, Border};
use super::wheel::WheelTerm;
use super::{FD_STEP, ForcePair, GenAlphaLine, ang};
use crate::math::skew;

/// `s` moved along coordinate `j` of its motion: by `dx` in position (j < 3)
/// or rotation exp(dx·T·e)·q (j ≥ 3, T the rotation update's tangent map), and
/// by `dv` in the matching velocity.
pub(super) fn perturbed(s: &State, j: usize, dx: f64, dv: f64, t: &Matrix3<f64>) -> State {
    let mut p = *s;
    let e = |i: usize| Vector3::from_fn(|r, _| if r == i { 1.0 } else { 0.0 });
    if j < 3 {
        p.x += e(j) * dx;
        p.v += e(j) * dv;
    } else {
        p.q = exp_so3(&(t * e(j - 3) * dx)) * p.q;
        p.w += e(j - 3) * dv;
    }
    p
}

/// The velocity difference of a contact's tangent (m/s, rad/s for the
/// wheel's spin): a thousandth of the friction's transition speed v_s.
const CONTACT_FD_M_S: f64 = 1e-6;

/// Distinct step lengths whose factored tangents are kept.
const KEPT: usize = 3;

/// A factored tangent and what it was built for.
#[derive(Debug, Clone)]
pub(super) struct Factored {
    pub(super) matrix: BlockTridiag,
    /// What each joint added at its last assembly: rows and columns (upper,
    /// upper), (lower, upper), (upper, lower), (lower, lower).
    joint_blocks: Vec<[Matrix6<f64>; 4]>,
    /// The scalar unknowns (the sheave's spin, the drum's) as a border, when
    /// there are any.
    border: Option<Border>,
    /// The active set it was built with, and the rope capsules touching each
    /// wheel then.
    pub(super) taut: Vec<bool>,
    touch: Vec<Vec<bool>>,
    /// Whether it is assembled and factored.
    pub(super) ok: bool,
    /// The step it was built for (s), and the world step it was last used in.
    h: f64,
    used: u64,
}

impl Factored {
    /// Factors the blocks from row `start` on (see
    /// [`BlockTridiag::factor_from`]), and the border. An error is the row of a
    /// singular pivot.
    pub(super) fn factor_from(&mut self, start: usize) -> Result<(), usize> {
        self.matrix.factor_from(start)?;
        if let Some(b) = &mut self.border
            && !b.factor(&self.matrix)
        {
            return Err(usize::MAX);
        }
        Ok(())
    }

    /// Solves for the blocks' right-hand side `rhs` and the scalars' `rs`.
    pub(super) fn solve(&self, rhs: &mut [Vector6<f64>], rs: &mut [f64]) {
        match &self.border {
            Some(b) => b.solve(&self.matrix, rhs, rs),
            None => self.matrix.solve(rhs),
        }
    }
}

impl GenAlphaLine {
    /// Each body's dexp at its rotation increment, into `tmaps`.
    fn refresh_tangent_maps(&mut self) {
        for (t, th) in self.tmaps.iter_mut().zip(&self.theta) {
            *t = dexp(th);
        }
    }

    /// The tangent in use.
    pub(super) fn tan(&mut self) -> &mut Factored {
        &mut self.tangents[self.current]
    }

    /// Uses the tangent kept for step `h`, else the least lately used one
    /// (to be built anew); one not used in this or the last world step is
    /// built anew too (the line has moved on since).
    pub(super) fn select_tangent(&mut self, h: f64) {
        let joints = self.laws.len();
        let n = self.bodies.len();
        let scalars = self.sres.len();
        let clock = self.counts.world_steps + 1;
        let i = match self.tangents.iter().position(|t| t.h == h) {
            Some(i) => {
                if self.tangents[i].used + 1 < clock {
                    self.tangents[i].ok = false;
                }
                i
            }
            None if self.tangents.len() < KEPT => {
                self.tangents.push(Factored {
                    matrix: BlockTridiag::new(n),
                    joint_blocks: vec![[Matrix6::zeros(); 4]; joints],
                    border: (scalars > 0).then(|| Border::new(n, scalars)),
                    taut: vec![true; joints],
                    touch: self.wheels.iter().map(|w| w.now.clone()).collect(),
                    ok: false,
                    h,
                    used: 0,
                });
                self.tangents.len() - 1
            }
            None => {
                let (i, _) = self
                    .tangents
                    .iter()
                    .enumerate()
                    .min_by_key(|(_, t)| t.used)
                    .unwrap();
                self.tangents[i].ok = false;
                self.tangents[i].h = h;
                i
            }
        };
        self.tangents[i].used = clock;
        self.current = i;
    }

    /// The tangent of the residual with respect to v̇_{n+1} at the iterate:
    /// M + ∂(ω × Iω)/∂v̇ − ∂F/∂v̇, with ∂x/∂v̇ = β′h², ∂v/∂v̇ = γ′h
    /// (β′ = β·∂a/∂v̇, γ′ = γ·∂a/∂v̇) and rotations through dexp.
    pub(super) fn assemble(&mut self) {
        self.tan().matrix.clear();
        let n = self.bodies.len();
        self.refresh_tangent_maps();
        for i in 0..n {
            if !self.bodies[i].free {
                self.tan().matrix.diag[i] = Matrix6::identity();
                continue;
            }
            // The residual's iterate is this one: its world inertia.
            let (s, iw) = (self.s1[i], self.iw[i]);
            let mut m = Matrix6::zeros();
            m.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(Matrix3::identity() * self.bodies[i].mass_kg));
            let gyro = skew(&s.w) * iw - skew(&(iw * s.w));
            // The world inertia turning with the body: d(R·I·Rᵀ·u)/dφ =
            // (I·[u]× − [I·u]×) for u = ω̇ and, inside ω × Iω, u = ω.
            let wd = ang(&self.vd1[i]);
            let turn = |u: &Vector3<f64>| iw * skew(u) - skew(&(iw * u));
            let turning = (turn(&wd) + skew(&s.w) * turn(&s.w)) * self.tmaps[i];
            m.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(iw + gyro * self.dv_dvdot() + turning * self.dx_dvdot()));
            if let Some((k, c)) = self.bodies[i].hydro.jacobian(&s) {
                // Weight and the user's force are constant: the water's alone.
                m -= self.by_vdot(&k, &c, &self.tmaps[i]);
            } else {
                let own = |st: &State| (self.own_force(i, st), Vector6::zeros());
                let base = own(&s);
                for j in 0..6 {
                    let (d, _) = self.column(&own, &s, &self.tmaps[i], j, &base, FD_STEP);
                    let mut col = m.column_mut(j);
                    col -= d;
                }
            }
            self.tan().matrix.diag[i] += m;
        }
        for k in 0..n - 1 {
            let b = self.joint_tangent(k);
            self.tan().joint_blocks[k] = b;
            self.add_joint(k, 1.0);
        }
        if let Some(b) = self.tan().border.as_mut() {
            b.clear();
        }
        // Out of `self` while the tangent takes their parts (no copy).
        let wheels = std::mem::take(&mut self.wheels);
        for (k, w) in wheels.iter().enumerate() {
            self.assemble_wheel(k, w);
        }
        self.wheels = wheels;
        self.assemble_drum();
    }

    /// Wheel k's (`w`'s) part: each touching capsule's contact stiffness and
    /// damping on its diagonal block, and the spin's border row, column and
    /// corner. The touches are those of the residual at this iterate.
    fn assemble_wheel(&mut self, k: usize, w: &WheelTerm) {
        let (bq, gv) = (self.dx_dvdot(), self.dv_dvdot());
        let mount = self.g_now[w.mount_slot];
        let spin = w.dof.v1;
        // The friction turns on the scale of v_s: the difference moves the
        // velocity by CONTACT_FD_M_S, the position by as much as goes with it.
        let step = CONTACT_FD_M_S * bq / gv;
        let mut corner = w.inertia();
        self.tan().touch[k].copy_from_slice(&w.now);
        for (&(i, half), &touching) in w.candidates.iter().zip(&w.now) {
            let s = self.s1[i];
            // A given body's row stays the identity.
            if !touching || !self.bodies[i].free {
                continue;
            }
            let f = |st: &State| {
                let (f, t) = w.force(st, half, &mount, spin);
                (f, Vector6::new(t, 0.0, 0.0, 0.0, 0.0, 0.0))
            };
            let base = f(&s);
            let mut block = Matrix6::zeros();
            let mut row = Vector6::zeros();
            for j in 0..6 {
                let (df, dt) = self.column(&f, &s, &self.tmaps[i], j, &base, step);
                block.set_column(j, &-df);
                row[j] = -dt[0];
            }
            self.tan().matrix.diag[i] += block;
            if let (Some(jb), true) = (w.border, w.free) {
                // ∂/∂ṡ through the spin, γ′h per unit ṡ.
                let (fp, tp) = w.force(&s, half, &mount, spin + CONTACT_FD_M_S);
                let b = self.tan().border.as_mut().expect("a border for the wheel");
                b.cols[jb][i] = -(fp - base.0) * (gv / CONTACT_FD_M_S);
                b.rows[jb][i] = row;
                corner -= (tp - base.1[0]) * (gv / CONTACT_FD_M_S);
            }
        }
        if let (Some(jb), Some(b)) = (w.border, self.tan().border.as_mut()) {
            b.corner[(jb, jb)] = corner;
        }
    }

    /// The drum's part: its angle's coupling to the first segment through the
    /// first joint (border row and column), and its corner: inertia, the speed
    /// loop, the joint's stiffness about the axle.
    fn assemble_drum(&mut self) {
        let Some(d) = self.drum.take() else {
            return;
        };
        if d.held {
            // Out of the solve, as a braked wheel: no coupling, corner one.
            self.tan()
                .border
                .as_mut()
                .expect("a border for the drum")
                .corner[(d.border, d.border)] = 1.0;
            self.drum = Some(d);
            return;
        }
        let (bq, gv) = (self.dx_dvdot(), self.dv_dvdot());
        let a6 = d.lever(&self.g_now);
        let (law, taut) = (self.laws[0], self.taut[0]);
        let (s0, s1) = (self.s1[0], self.s1[1]);
        let base = law.forces(&s0, &s1, taut);
        let jb = d.border;
        // Row: the joint's moment on the drum by the first segment's unknowns.
        let mut row = Vector6::zeros();
        if self.bodies[1].free {
            let f = |st: &State| law.forces(&s0, st, taut);
            for j in 0..6 {
                let (da, _) = self.column(&f, &s1, &self.tmaps[1], j, &base, FD_STEP);
                row[j] = -a6.dot(&da);
            }
        }
        // Column and corner: the drum turned by FD_STEP rad and spun by as much
        // as goes with it (γ′h per β′h²), as `column` moves a body.
        let turned = d.state(
            &self.g_now,
            d.dof.x1 + FD_STEP,
            d.dof.v1 + FD_STEP * gv / bq,
        );
        let (fa, fb) = law.forces(&turned, &s1, taut);
        let col = -(fb - base.1) * (bq / FD_STEP);
        let corner = d.inertia(gv, bq) - a6.dot(&(fa - base.0)) * (bq / FD_STEP);
        let free = self.bodies[1].free;
        let b = self.tan().border.as_mut().expect("a border for the drum");
        if free {
            b.cols[jb][1] = col;
            b.rows[jb][1] = row;
        }
        b.corner[(jb, jb)] = corner;
        self.drum = Some(d);
    }

    /// Whether the capsules touching the wheel differ from the tangent's.
    pub(super) fn touching_changed(&mut self) -> bool {
        // The touches of the last residual, at the iterate.
        let t = &self.tangents[self.current];
        self.wheels
            .iter()
            .zip(&t.touch)
            .any(|(w, touch)| w.now != *touch)
    }

    /// ∂v/∂v̇ = γ′h with γ′ = γ·∂a/∂v̇.
    fn dv_dvdot(&self) -> f64 {
        self.scheme.gamma * self.scheme.da() * self.h
    }

    /// ∂x/∂v̇ = β′h² with β′ = β·∂a/∂v̇ (rotations through the tangent map).
    pub(super) fn dx_dvdot(&self) -> f64 {
        let (sc, h) = (self.scheme, self.h);
        sc.beta * sc.da() * h * h
    }

    /// ∂F/∂v̇ of a body's unknowns from a force's derivatives `k` by the body's
    /// position and rotation and `c` by its velocities (6×6, as
    /// the bushing's `JointJacobian`'s): K·diag(I, T)·β′h² + C·γ′h, `t` the
    /// body's tangent map.
    fn by_vdot(&self, k: &Matrix6<f64>, c: &Matrix6<f64>, t: &Matrix3<f64>) -> Matrix6<f64> {
        let mut kt = *k;
        let rot = k.fixed_view::<6, 3>(0, 3) * t;
        kt.fixed_view_mut::<6, 3>(0, 3).copy_from(&rot);
        kt * self.dx_dvdot() + c * self.dv_dvdot()
    }

    /// ∂F/∂v̇ along unknown j of a body at `s` for a force function `f` (its
    /// forces on two bodies), by one forward difference along the direction
    /// the unknown moves the state: ∂x/∂v̇ = β′h² (rotations through the
    /// tangent map `t`) and ∂v/∂v̇ = γ′h together, the position moved by
    /// `step` (m; FD_STEP for the bushings and the water).
    fn column(
        &self,
        f: &dyn Fn(&State) -> ForcePair,
        s: &State,
        t: &Matrix3<f64>,
        j: usize,
        base: &ForcePair,
        step: f64,
    ) -> ForcePair {
        let (bq, gv) = (self.dx_dvdot(), self.dv_dvdot());
        let fp = f(&perturbed(s, j, step, step * gv / bq, t));
        let c = |p: Vector6<f64>, b: Vector6<f64>| (p - b) * (bq / step);
        (c(fp.0, base.0), c(fp.1, base.1))
    }

    /// Joint k's part of the tangent at the iterate (see `joint_blocks`), from
    /// the bushing's closed-form Jacobian: ∂F/∂v̇ = K·diag(I, T)·β′h² + C·γ′h
    /// (T each body's tangent map).
    fn joint_tangent(&self, k: usize) -> [Matrix6<f64>; 4] {
        let j = self.laws[k].jacobian(&self.s1[k], &self.s1[k + 1], self.taut[k]);
        let block = |p: usize, q: usize| -self.by_vdot(&j.k[p][q], &j.c[p][q], &self.tmaps[k + q]);
        let (free_a, free_b) = (self.bodies[k].free, self.bodies[k + 1].free);
        let zero = Matrix6::zeros();
        // Unknowns of the upper body (if free), then of the lower (if free); a
        // given body's row stays the identity.
        [
            if free_a { block(0, 0) } else { zero },
            if free_a && free_b { block(1, 0) } else { zero },
            if free_a && free_b { block(0, 1) } else { zero },
            if free_b { block(1, 1) } else { zero },
        ]
    }

    /// Adds `sign` × joint k's cached blocks to the tangent.
    fn add_joint(&mut self, k: usize, sign: f64) {
        let t = self.tan();
        let b = t.joint_blocks[k];
        t.matrix.diag[k] += b[0] * sign;
        t.matrix.lower[k] += b[1] * sign;
        t.matrix.upper[k] += b[2] * sign;
        t.matrix.diag[k + 1] += b[3] * sign;
    }

    /// After an active-set change: the joints that changed take their tangent
    /// at the iterate, the rest keep theirs, and the factors are redone from the
    /// first row touched. Returns that row.
    pub(super) fn reassemble_changed(&mut self) -> usize {
        self.refresh_tangent_maps();
        let mut start = usize::MAX;
        for k in 0..self.laws.len() {
            if self.taut[k] != self.tangents[self.current].taut[k] {
                self.add_joint(k, -1.0);
                let b = self.joint_tangent(k);
                self.tan().joint_blocks[k] = b;
                self.add_joint(k, 1.0);
                start = start.min(k);
            }
        }
        start
    }
}
