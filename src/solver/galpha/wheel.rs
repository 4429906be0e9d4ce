//! The rope's contact with the sheave in the generalized-α solve: the force of
//! Eq 13 (the Adams IMPACT function, K_c·x^e plus a STEP-ramped damping, with
//! Coulomb friction regularised below v_s) on each rope segment, evaluated at
//! the iterate from the segment's state, the wheel's mount and its spin, and the
//! wheel's spin relative to its mount as one more unknown of the scheme (a
//! border row and column of the tangent). The narrow phase is the direct
//! solve's: the point of each capsule's core nearest the axle against every edge
//! of the groove's profile ([`crate::contact::GrooveProfile`]).
//!
//! Unlike the direct solve's contact ([`crate::solver::chain::WheelContact`]),
//! nothing is linearised about the step's start: the force is a function of the
//! state at t_{n+1}, so Newton converges on the contact as on the bushings.

use nalgebra::{Vector3, Vector6};
use rapier3d_f64::prelude::*;

use super::element::State;
use super::scheme::Scheme;
use crate::contact::{
    ContactReport, GrooveProfile, ImpactLaw, WRAP_LEG_OFFSET, arc_span, deflection_wrap,
};

/// A scalar degree of freedom of the scheme (an angle): its position,
/// velocity, true and pseudo acceleration at the step's start, the last
/// step's acceleration, and the iterate's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct SpinDof {
    pub(super) x0: f64,
    pub(super) x1: f64,
    pub(super) v0: f64,
    pub(super) vd0: f64,
    pub(super) a0: f64,
    pub(super) vd_prev: f64,
    pub(super) vd1: f64,
    pub(super) v1: f64,
}

impl SpinDof {
    /// At rest at angle 0 but for the spin of `body` about `axle` relative to
    /// the mount at `m`, read from the world.
    pub(super) fn spinning(
        world: &PhysicsWorld,
        body: RigidBodyHandle,
        m: &State,
        axle: &Vector3<f64>,
    ) -> SpinDof {
        SpinDof::at((crate::math::v3(world.bodies[body].angvel()) - m.w).dot(axle))
    }

    /// At rest at angle 0 but for the spin `v`.
    pub(super) fn at(v: f64) -> SpinDof {
        SpinDof {
            v0: v,
            v1: v,
            ..SpinDof::default()
        }
    }

    /// The start's acceleration `vd` (the pseudo-acceleration and the last
    /// step's with it).
    pub(super) fn start(&mut self, vd: f64) {
        self.vd0 = vd;
        self.a0 = vd;
        self.vd_prev = vd;
    }

    /// Applies a Newton correction `d` of the acceleration.
    pub(super) fn correct(&mut self, sc: &Scheme, h: f64, d: f64) {
        self.vd1 += d;
        self.advance(sc, h);
    }

    /// a_n moved for a step of `h` after one of `h_last` (as the bodies').
    pub(super) fn shift(&mut self, sc: &Scheme, h: f64, h_last: f64) {
        self.a0 = sc.shifted(self.a0, self.vd0, self.vd_prev, h, h_last);
    }

    /// The predictor (as the bodies').
    pub(super) fn predict(&mut self, sc: &Scheme, h: f64, ratio: f64) {
        self.vd1 = self.vd0 + (self.vd0 - self.vd_prev) * ratio;
        self.advance(sc, h);
    }

    pub(super) fn advance(&mut self, sc: &Scheme, h: f64) {
        let a1 = sc.pseudo(self.vd1, self.vd0, self.a0);
        self.v1 = sc.velocity(h, self.v0, self.a0, a1);
        self.x1 = self.x0 + sc.increment(h, self.v0, self.a0, a1);
    }

    /// The converged iterate becomes the step's start.
    pub(super) fn commit(&mut self, sc: &Scheme) {
        self.a0 = sc.pseudo(self.vd1, self.vd0, self.a0);
        self.vd_prev = self.vd0;
        self.vd0 = self.vd1;
        self.v0 = self.v1;
        self.x0 = self.x1;
    }
}

/// The rope's contact with one wheel, and the wheel's spin.
#[derive(Debug, Clone)]
pub(super) struct WheelTerm {
    /// The wheel body (its local Y the axle).
    wheel: RigidBodyHandle,
    /// The wheel's spin's index among the solve's scalar unknowns, when it
    /// turns (a drum's barrel turns with the drum and has none).
    pub(super) border: Option<usize>,
    /// The wheel's mount, as a given body of the solve (its slot there).
    pub(super) mount_slot: usize,
    /// The wheel's centre and axle in the mount's frame.
    centre_local: Vector3<f64>,
    axle_local: Vector3<f64>,
    /// Whether the wheel turns (a revolute joint), and whether it does now (not
    /// while braked).
    turns: bool,
    pub(super) free: bool,
    /// Polar moment of inertia about the axle (kg·m²).
    inertia_kg_m2: f64,
    profile: GrooveProfile,
    rope_radius_m: f64,
    law: ImpactLaw,
    /// Chain index of each rope capsule and half the length of its core (m).
    pub(super) candidates: Vec<(usize, f64)>,
    /// The spin relative to the mount (rad/s).
    pub(super) dof: SpinDof,
    /// Whether each candidate touched at the end of the last step solved, and
    /// at the iterate of the last residual.
    pub(super) contact: Vec<bool>,
    pub(super) now: Vec<bool>,
    /// The profile's largest radius (m).
    outer_m: f64,
    /// A step longer than this (s) in which a capsule touches or leaves the
    /// wheel is redone as halves: 2/ω of a segment on the contact's tangent
    /// stiffness at x_c max (an impact's energy error grows with (ωh)², and
    /// generalized-α's pseudo-acceleration carries it past the release).
    pub(super) event_step_s: f64,
    /// The mount's angular acceleration about the axle over the world step
    /// (rad/s²): the wheel's inertia resists it.
    pub(super) mount_accel: f64,
    segment_length_m: f64,
    /// Contact state after the last world step.
    pub(super) report: ContactReport,
    /// The contacts that pressed at the last world step's end: chain index,
    /// normal and friction force (N).
    pub(super) pressing: Vec<(usize, f64, f64)>,
    /// (angle about the axle, angular length) of each pressing segment: the
    /// report's working space.
    angles: Vec<(f64, f64)>,
    /// A drum's barrel: the rope wound on it ends there (its wrap is the span
    /// of the wound segments, not a turn between two legs).
    wound: bool,
}

/// The rope's velocity relative to the wheel's rim at `p`: the segment at `s`
/// against the wheel of centre `c` and axle `a` on the mount at `m`, spinning
/// at `spin` relative to it.
fn slip_velocity(
    s: &State,
    m: &State,
    c: &Vector3<f64>,
    a: &Vector3<f64>,
    spin: f64,
    p: &Vector3<f64>,
) -> Vector3<f64> {
    let rope = s.v + s.w.cross(&(p - s.x));
    let rim = m.v + m.w.cross(&(p - m.x)) + a.cross(&(p - c)) * spin;
    rope - rim
}

/// One touch of a capsule on a profile edge.
struct Touch {
    /// The contact point on the rope's surface, the normal out of the wheel.
    p: Vector3<f64>,
    n: Vector3<f64>,
    depth_m: f64,
}

impl WheelTerm {
    /// The contact of the capsules `candidates` (chain index, half core length)
    /// of radius `rope_radius_m` with a wheel of `profile` whose centre and axle
    /// in its mount's frame are `centre_local`, `axle_local`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        wheel: RigidBodyHandle,
        border: Option<usize>,
        mount_slot: usize,
        centre_local: Vector3<f64>,
        axle_local: Vector3<f64>,
        turns: bool,
        inertia_kg_m2: f64,
        profile: GrooveProfile,
        rope_radius_m: f64,
        law: ImpactLaw,
        candidates: Vec<(usize, f64)>,
        segment_length_m: f64,
        segment_mass_kg: f64,
    ) -> WheelTerm {
        let n = candidates.len();
        let k = law.exponent * law.stiffness * law.powers(law.depth_m).1;
        WheelTerm {
            wheel,
            border: border.filter(|_| turns),
            mount_slot,
            centre_local,
            axle_local,
            turns,
            free: turns,
            inertia_kg_m2,
            profile,
            rope_radius_m,
            law,
            candidates,
            dof: SpinDof::default(),
            contact: vec![false; n],
            now: vec![false; n],
            outer_m: profile.outer_radius_m(),
            event_step_s: 2.0 / (k / segment_mass_kg).sqrt(),
            mount_accel: 0.0,
            segment_length_m,
            report: ContactReport::default(),
            pressing: Vec::with_capacity(n),
            angles: Vec::with_capacity(n),
            wound: false,
        }
    }

    /// The same wheel as a drum's barrel, on which the rope ends.
    pub(super) fn wound(mut self) -> WheelTerm {
        self.wound = true;
        self
    }

    /// The spin relative to the mount `m` now, from the world.
    pub(super) fn init_spin(&mut self, world: &PhysicsWorld, m: &State) {
        self.dof = if self.free {
            SpinDof::spinning(world, self.wheel, m, &self.frame(m).1)
        } else {
            SpinDof::default()
        };
    }

    /// Gives the wheel its solved spin (with the mount's motion at `m`), before
    /// rapier moves it on its axle.
    pub(super) fn set_wheel_velocity(&self, world: &mut PhysicsWorld, m: &State) {
        if !self.turns {
            return;
        }
        let (c, a) = self.frame(m);
        let w = m.w + a * self.dof.v1;
        let v = m.v + m.w.cross(&(c - m.x));
        let b = &mut world.bodies[self.wheel];
        b.set_linvel(crate::math::to_vector(&v), false);
        b.set_angvel(crate::math::to_vector(&w), false);
    }

    /// The largest radius of the wheel (m): a spin error times it is the rim's.
    pub(super) fn rim_m(&self) -> f64 {
        self.outer_m
    }

    /// Brakes the wheel to its mount (`on`), or frees it again (if it turns).
    pub(super) fn brake(&mut self, on: bool) {
        self.free = self.turns && !on;
        if !self.free {
            self.dof = SpinDof::default();
        }
    }

    /// The wheel's centre and axle (world) with the mount at `m`.
    pub(super) fn frame(&self, m: &State) -> (Vector3<f64>, Vector3<f64>) {
        (m.x + m.q * self.centre_local, m.q * self.axle_local)
    }

    /// The touches of the capsule at `s` (half core `half`) with the wheel of
    /// centre `c` and axle `a`, each given to `f`.
    fn touches(
        &self,
        s: &State,
        half: f64,
        c: &Vector3<f64>,
        a: &Vector3<f64>,
        mut f: impl FnMut(Touch),
    ) {
        let radial = |u: Vector3<f64>| u - a * u.dot(a);
        // A capsule wholly beyond the flange tips touches nothing.
        let r = self.rope_radius_m;
        if radial(s.x - c).norm() - half > self.outer_m + r {
            return;
        }
        let axis = s.q * Vector3::y();
        let e0 = s.x + axis * half;
        let d = axis * (-2.0 * half);
        // The core's point nearest the axle.
        let (r0, rd) = (radial(e0 - c), radial(d));
        let dd = rd.norm_squared();
        let t = if dd > 0.0 {
            (-r0.dot(&rd) / dd).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let q = e0 + d * t;
        let rq = radial(q - c);
        let rho = rq.norm();
        if rho < 1e-9 {
            return;
        }
        let (y, out) = ((q - c).dot(a), rq / rho);
        self.profile.touches(y, rho, r, r, |tc| {
            let n = (out * tc.normal[1] + a * tc.normal[0]).normalize();
            f(Touch {
                p: q - n * r,
                n,
                depth_m: tc.depth_m,
            });
        });
    }

    /// The contact force on the segment at `s` (force, moment about its centre)
    /// and its torque on the wheel about the axle (N·m), with the mount at `m`
    /// and the wheel's spin `spin` relative to it (rad/s).
    pub(super) fn force(&self, s: &State, half: f64, m: &State, spin: f64) -> (Vector6<f64>, f64) {
        let (c, a) = self.frame(m);
        let (f, t, _) = self.force_in(s, half, m, &c, &a, spin);
        (f, t)
    }

    /// [`Self::force`] with the wheel's centre `c` and axle `a` given, and
    /// whether the capsule touches.
    pub(super) fn force_in(
        &self,
        s: &State,
        half: f64,
        m: &State,
        c: &Vector3<f64>,
        a: &Vector3<f64>,
        spin: f64,
    ) -> (Vector6<f64>, f64, bool) {
        let law = self.law;
        let (mut out, mut torque, mut any) = (Vector6::zeros(), 0.0, false);
        self.touches(s, half, c, a, |t| {
            any = true;
            let f = self.pressure(s, m, c, a, spin, &t, law);
            let mo = (t.p - s.x).cross(&f);
            out += Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z);
            torque -= a.dot(&(t.p - c).cross(&f));
        });
        (out, torque, any)
    }

    /// Eq 13 at one touch: the normal force K_c·x^e − STEP(x)·c_max·ẋ (never
    /// pulling) and regularised Coulomb friction μ·N·v_t / √(|v_t|² + v_s²),
    /// on the rope.
    #[allow(clippy::too_many_arguments)]
    fn pressure(
        &self,
        s: &State,
        m: &State,
        c: &Vector3<f64>,
        a: &Vector3<f64>,
        spin: f64,
        t: &Touch,
        law: ImpactLaw,
    ) -> Vector3<f64> {
        let v = slip_velocity(s, m, c, a, spin, &t.p);
        let vn = v.dot(&t.n);
        let normal =
            smooth_max0(law.stiffness * law.powers(t.depth_m).0 - law.damping_at(t.depth_m) * vn);
        let vt = v - t.n * vn;
        // Smooth for Newton: viscous below v_s, Coulomb above (within
        // ½·(v_s/|v_t|)² of μN; 2·10⁻⁴ at 50 mm/s of sliding).
        let slip = (vt.norm_squared() + law.transition_speed_m_s.powi(2)).sqrt();
        t.n * normal - vt * (law.friction * normal / slip)
    }

    /// Records which capsules touch at the states `s` (the chain's).
    pub(super) fn record_contact(&mut self, s: &[State], m: &State) {
        let (c, a) = self.frame(m);
        for k in 0..self.candidates.len() {
            let (i, half) = self.candidates[k];
            let mut any = false;
            self.touches(&s[i], half, &c, &a, |_| any = true);
            self.contact[k] = any;
        }
    }

    /// The spin's residual I·(ṡ + mount's angular acceleration) − torque; zero
    /// while braked (the spin is then held at the mount's).
    pub(super) fn residual(&self, torque: f64) -> f64 {
        if self.free {
            self.inertia_kg_m2 * (self.dof.vd1 + self.mount_accel) - torque
        } else {
            0.0
        }
    }

    /// ∂(residual)/∂ṡ before the contacts' share.
    pub(super) fn inertia(&self) -> f64 {
        if self.free { self.inertia_kg_m2 } else { 1.0 }
    }

    /// Applies a Newton correction `ds` of ṡ; returns |ds| (rad/s²).
    pub(super) fn correct(&mut self, sc: &Scheme, h: f64, ds: f64) -> f64 {
        if !self.free {
            return 0.0;
        }
        self.dof.correct(sc, h, ds);
        ds.abs() * self.outer_m
    }

    /// The contact state at the states `s` (the chain's) with the mount at `m`:
    /// forces on the wheel, wrap, slip, and the pressing contacts.
    pub(super) fn finish(&mut self, s: &[State], m: &State) {
        let (c, a) = self.frame(m);
        let (e1, e2) = {
            let e1 = a
                .cross(&Vector3::x())
                .try_normalize(1e-9)
                .unwrap_or_else(|| a.cross(&Vector3::z()).normalize());
            (e1, a.cross(&e1))
        };
        let mut rep = ContactReport::default();
        // The report's working space, kept between steps.
        let (mut angles, mut pressing) = (
            std::mem::take(&mut self.angles),
            std::mem::take(&mut self.pressing),
        );
        angles.clear();
        pressing.clear();
        let mut slip = 0.0;
        let (law, spin) = (self.law, self.dof.v1);
        for &(i, half) in &self.candidates {
            let st = &s[i];
            // The slip at the segment's first pressing touch, along the rim.
            let mut pressed: Option<f64> = None;
            self.touches(st, half, &c, &a, |t| {
                let f = self.pressure(st, m, &c, &a, spin, &t, law);
                let normal = f.dot(&t.n);
                // Pressing: beyond the clamp's smoothing (a capsule leaving
                // fast keeps a fraction of a newton).
                if normal <= CLAMP_N {
                    return;
                }
                if pressed.is_none() {
                    let r = t.p - c;
                    let tangent = a.cross(&(r - a * r.dot(&a))).normalize();
                    pressed = Some(slip_velocity(st, m, &c, &a, spin, &t.p).dot(&tangent));
                }
                rep.force_n -= rapier3d_f64::math::Vector::new(f.x, f.y, f.z);
                rep.normal_sum_n += normal;
                pressing.push((i, normal, (f - t.n * normal).norm()));
            });
            if let Some(v) = pressed {
                let p = st.x - c;
                let radial = p - a * p.dot(&a);
                let rho = radial.norm().max(1e-9);
                angles.push((
                    radial.dot(&e2).atan2(radial.dot(&e1)),
                    self.segment_length_m / rho,
                ));
                slip += v;
                rep.segments_in_contact += 1;
            }
        }
        if !angles.is_empty() {
            rep.slip_m_s = slip / angles.len() as f64;
            rep.wrap_rad = arc_span(&mut angles);
            // Where free rope runs on either side (not on a drum's barrel), the
            // turn between the legs: rope segments WRAP_LEG_OFFSET beyond the
            // last pressing ones, past the bend's transition.
            let (lo, hi) = pressing
                .iter()
                .fold((usize::MAX, 0), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
            let first_rope = self.candidates[0].0;
            if !self.wound
                && lo >= first_rope + WRAP_LEG_OFFSET
                && hi + WRAP_LEG_OFFSET + 1 < s.len()
            {
                let axis = |st: &State| st.q * Vector3::y();
                rep.wrap_rad = deflection_wrap(
                    axis(&s[lo - WRAP_LEG_OFFSET]),
                    axis(&s[hi + WRAP_LEG_OFFSET]),
                    a,
                    rep.wrap_rad,
                );
            }
        }
        self.report = rep;
        (self.angles, self.pressing) = (angles, pressing);
    }
}

/// The width of the contact's smoothed clamp (N): about 10⁻⁴ of a 0.1 m
/// segment's share of the wrap force at the baseline's tension.
const CLAMP_N: f64 = 1.0;

/// max(f, 0) smoothed over [`CLAMP_N`]: (f + √(f² + CLAMP_N²))/2, so that the
/// residual is differentiable where a contact's damping outweighs its spring.
fn smooth_max0(f: f64) -> f64 {
    0.5 * (f + (f * f + CLAMP_N * CLAMP_N).sqrt())
}
