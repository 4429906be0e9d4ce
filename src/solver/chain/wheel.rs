//! The rope's contact force on a wheel (the sheave, or a drum's barrel and
//! flanges), computed by this program (Eq 13–15) for the implicit solve of the
//! whole rope ([`super::DirectChain`] with `simulation.line_solver = "direct"`
//! and `[contact]`). Each rope capsule is tested at the point of its core nearest
//! the axle (where a chord of the wrap touches) against every edge of the
//! groove's profile ([`crate::contact::GrooveProfile`], the exact narrow phase),
//! so a rope wedged between the groove bottom and a flank gets both contacts.
//!
//! The force on a contact (Eq 13, the Adams IMPACT function) is K_c·x^e plus a
//! STEP-ramped damping, along the surface normal, with regularised Coulomb
//! friction μ·N·v_t / max(|v_t|, v_s) across it. Both are linearised about the
//! start of the step and enter the chain's backward-Euler solve as a
//! spring-damper between the segment and the wheel. The wheel's spin is one
//! more unknown coupled to every touching segment, so the system is the chain's
//! block tridiagonal with a border (an arrowhead), solved by a Schur complement.

use nalgebra::{Matrix3, Vector3, Vector6};
use rapier3d_f64::prelude::*;

use super::blocks::{anchor_velocity, lever, point_block, velocity};
use crate::contact::{
    ContactReport, GrooveProfile, ImpactLaw, WRAP_LEG_OFFSET, arc_span, deflection_wrap,
};
use crate::math::{skew, v3};
use crate::rig::{BodyMotion, body_motion};

/// A contact of the step, linearised at its start.
#[derive(Debug, Clone, Copy)]
struct WheelTouch {
    /// Chain index of the segment, and its body.
    body: usize,
    handle: RigidBodyHandle,
    /// Cross-product matrix of the lever from the segment's centre of mass to the
    /// contact point.
    lever: Matrix3<f64>,
    /// Unit normal out of the wheel (world).
    n: Vector3<f64>,
    /// a × (p − c): the rim velocity at the point per unit wheel spin.
    w: Vector3<f64>,
    /// Velocity of the wheel's material at the point with zero spin relative to
    /// the mount (the mount's motion).
    v_known: Vector3<f64>,
    /// Penetration at the start of the step.
    x0: f64,
    /// Penetration the spring is linearised about (Newton's point).
    x_lin: f64,
    /// Normal force at zero normal velocity and its stiffness × h plus damping.
    f0: f64,
    kc: f64,
    /// Friction damping μ·N / max(|v_t|, v_s).
    cf: f64,
    /// In the solve.
    engaged: bool,
    /// Solved normal force, friction force (on the rope) and slip speed.
    fn_n: f64,
    ft: Vector3<f64>,
}

/// The rope-on-wheel contact of a [`crate::solver::chain::DirectChain`]: its wheel,
/// the chain's bodies that can touch it, and the contacts of the current step.
#[derive(Debug, Clone)]
pub struct WheelContact {
    /// The wheel body (local Y the axle) and its mount.
    pub wheel: RigidBodyHandle,
    mount_body: RigidBodyHandle,
    /// Whether the wheel turns (else it is fixed to the mount), and whether it
    /// does now (not while braked).
    turns: bool,
    free: bool,
    /// Polar moment of inertia about the axle.
    inertia_kg_m2: f64,
    profile: GrooveProfile,
    rope_radius_m: f64,
    /// The contact law.
    pub law: ImpactLaw,
    /// Chain index, body and half core length of each rope capsule.
    candidates: Vec<(usize, RigidBodyHandle, f64)>,
    /// A drum's barrel: the rope wound on it ends there (its wrap is the span
    /// of the wound segments, not a turn between two legs).
    wound: bool,
    contacts: Vec<WheelTouch>,
    /// Wheel spin about the axle (absolute) at the start of the step and solved.
    spin: f64,
    /// Solved spin.
    pub spin_new: f64,
    /// The mount's motion over the step.
    mount: BodyMotion,
    centre: Vector3<f64>,
    axle: Vector3<f64>,
    /// Contact state after the last step.
    pub report: ContactReport,
    segment_length_m: f64,
    /// (angle about the axle, angular length) of each touching segment: the
    /// report's working space, kept between steps.
    angles: Vec<(f64, f64)>,
}

/// Contacts within this much beyond touching are linearised too (they may close
/// within the step).
const REACH_M: f64 = 0.005;

/// A contact's spring is linearised again when the solve's penetration moved
/// from its point by more than this share of x_c max.
const NEWTON_TOLERANCE: f64 = 0.05;

/// The spring's stiffness is at least its tangent at this share of x_c max.
const STIFFNESS_FLOOR: f64 = 0.1;

impl WheelContact {
    /// The contact of the rope capsules `candidates` (chain index, body, half
    /// length of the capsule's core) of radius `rope_radius_m` with the wheel
    /// `wheel` of `profile` (free to turn about its local Y relative to `mount`,
    /// or turning with it or at a speed the solve is given: a frictionless drum
    /// barrel's spin does not enter its normal forces).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        wheel: RigidBodyHandle,
        mount: RigidBodyHandle,
        free: bool,
        inertia_kg_m2: f64,
        profile: GrooveProfile,
        rope_radius_m: f64,
        law: ImpactLaw,
        candidates: Vec<(usize, RigidBodyHandle, f64)>,
        segment_length_m: f64,
    ) -> WheelContact {
        let n = candidates.len();
        WheelContact {
            wound: false,
            wheel,
            mount_body: mount,
            turns: free,
            free,
            inertia_kg_m2,
            profile,
            rope_radius_m,
            law,
            candidates,
            contacts: Vec::with_capacity(3 * n),
            spin: 0.0,
            spin_new: 0.0,
            mount: BodyMotion {
                origin: Vector3::zeros(),
                v: Vector3::zeros(),
                w: Vector3::zeros(),
            },
            centre: Vector3::zeros(),
            axle: Vector3::zeros(),
            report: ContactReport::default(),
            segment_length_m,
            angles: Vec::with_capacity(n),
        }
    }

    /// The same wheel as a drum's barrel, on which the rope ends.
    pub fn wound(mut self) -> WheelContact {
        self.wound = true;
        self
    }

    /// Whether the wheel's spin is an unknown of the solve.
    pub fn free(&self) -> bool {
        self.free
    }

    /// Brakes the wheel to its mount (`on`), or frees it again (if it turns).
    pub fn brake(&mut self, on: bool) {
        self.free = self.turns && !on;
    }

    /// Finds the contacts at the start of a step of length `h` and linearises
    /// them.
    pub fn gather(&mut self, world: &PhysicsWorld, h: f64) {
        let wheel = &world.bodies[self.wheel];
        let pose = *wheel.position();
        self.centre = v3(pose.translation);
        self.axle = v3(pose.rotation * Vector::Y);
        self.mount = body_motion(world, self.mount_body, h);
        self.spin = if self.free {
            v3(wheel.angvel()).dot(&self.axle)
        } else {
            self.mount.w.dot(&self.axle)
        };
        let radius = self.rope_radius_m;
        self.contacts.clear();
        let reach = self.profile.outer_radius_m() + radius + REACH_M;
        for &(k, h_body, half) in &self.candidates {
            let b = &world.bodies[h_body];
            let bp = b.position();
            // A capsule wholly beyond the flange tips touches nothing.
            let c = pose.inverse_transform_point(bp.translation);
            if (c.x * c.x + c.z * c.z).sqrt() - half > reach {
                continue;
            }
            let e0 = pose.inverse_transform_point(bp.transform_point(Vector::new(0.0, half, 0.0)));
            let e1 = pose.inverse_transform_point(bp.transform_point(Vector::new(0.0, -half, 0.0)));
            // The core's point nearest the axle (local y).
            let d = e1 - e0;
            let dd = d.x * d.x + d.z * d.z;
            let t = if dd > 0.0 {
                (-(e0.x * d.x + e0.z * d.z) / dd).clamp(0.0, 1.0)
            } else {
                0.5
            };
            let q = e0 + d * t;
            let rho = (q.x * q.x + q.z * q.z).sqrt();
            if rho < 1e-9 {
                continue;
            }
            let radial = Vector::new(q.x / rho, 0.0, q.z / rho);
            let com = v3(b.center_of_mass());
            let v_body = velocity(b);
            let (law, contacts) = (&self.law, &mut self.contacts);
            let (centre, axle, mount, spin) = (self.centre, self.axle, self.mount, self.spin);
            self.profile
                .touches(q.y, rho, radius, radius + REACH_M, |tc| {
                    let n_local = radial * tc.normal[1] + Vector::Y * tc.normal[0];
                    let n = v3(pose.rotation * n_local).normalize();
                    // The contact point: on the rope's surface, along the normal.
                    let p = v3(pose.transform_point(q)) - n * radius;
                    let w = axle.cross(&(p - centre));
                    let mut c = WheelTouch {
                        body: k,
                        handle: h_body,
                        lever: skew(&(p - com)),
                        n,
                        w,
                        v_known: mount.at(&p) - w * mount.w.dot(&axle),
                        x0: tc.depth_m,
                        x_lin: 0.0,
                        f0: 0.0,
                        kc: 0.0,
                        cf: 0.0,
                        engaged: false,
                        fn_n: 0.0,
                        ft: Vector3::zeros(),
                    };
                    // First guess of the penetration at the end of the step.
                    let v_rel = rel_velocity(&c, &v_body, spin);
                    let vn = v_rel.dot(&n);
                    let x_pred = c.x0 - h * vn;
                    c.x_lin = x_pred.max(0.0);
                    c.engaged = x_pred > 0.0;
                    let vt = v_rel - n * vn;
                    c.linearise(*law, h, vt.norm());
                    contacts.push(c);
                });
        }
    }

    /// Adds the engaged contacts to the chain's system: `diag` and `rhs` per
    /// body, the border column `border` (the wheel spin's coupling), and returns
    /// the wheel's diagonal and right-hand side (none for a fixed wheel).
    pub fn assemble(
        &self,
        h: f64,
        diag: &mut [nalgebra::Matrix6<f64>],
        rhs: &mut [Vector6<f64>],
        border: &mut [Vector6<f64>],
    ) -> (f64, f64) {
        let mut d = self.inertia_kg_m2;
        let mut s = self.inertia_kg_m2 * self.spin;
        let known_spin = if self.free { 0.0 } else { self.spin };
        for c in self.contacts.iter().filter(|c| c.engaged) {
            let nn = c.n * c.n.transpose();
            let sm = nn * c.kc + (Matrix3::identity() - nn) * c.cf;
            let k = c.body;
            diag[k] += point_block(&sm, &c.lever) * h;
            let f = c.n * c.f0 + sm * (c.v_known + c.w * known_spin);
            rhs[k] += lever(&f, &Vector3::zeros(), &c.lever) * h;
            if self.free {
                border[k] -= lever(&(sm * c.w), &Vector3::zeros(), &c.lever) * h;
                d += h * c.w.dot(&(sm * c.w));
                s -= h * c.w.dot(&(c.n * c.f0 + sm * c.v_known));
            }
        }
        (d, s)
    }

    /// After a solve with body velocities `vel` and wheel spin `spin`: a
    /// contact is in the next solve if it ends this one penetrating, and its
    /// spring is linearised again about that penetration (Newton) if it moved.
    /// Returns whether any changed (the chain is then solved again).
    pub fn update(&mut self, h: f64, vel: &[Vector6<f64>], spin: f64) -> bool {
        let spin = if self.free { spin } else { self.spin };
        let law = self.law;
        let mut changed = false;
        for c in &mut self.contacts {
            let v_rel = rel_velocity(c, &vel[c.body], spin);
            let vn = v_rel.dot(&c.n);
            let x1 = c.x0 - h * vn;
            let vt = v_rel - c.n * vn;
            if c.engaged {
                c.fn_n = c.f0 - c.kc * vn;
                c.ft = -(vt * c.cf);
            }
            let engaged = x1 > 0.0;
            let moved = engaged && (x1 - c.x_lin).abs() > NEWTON_TOLERANCE * law.depth_m;
            if engaged != c.engaged || moved {
                c.engaged = engaged;
                c.x_lin = x1.max(0.0);
                c.linearise(law, h, vt.norm());
                changed = true;
            }
        }
        changed
    }

    /// Records the step's contact state (forces on the wheel, wrap, slip) from the
    /// final solve.
    pub fn finish(&mut self, vel: &[Vector6<f64>], spin: f64, world: &PhysicsWorld) {
        let spin = if self.free { spin } else { self.spin };
        self.spin_new = spin;
        let mut rep = ContactReport::default();
        let (e1, e2) = {
            let a = Vector::new(self.axle.x, self.axle.y, self.axle.z);
            let e1 = a.any_orthonormal_vector();
            (v3(e1), v3(a.cross(e1)))
        };
        let mut last = usize::MAX;
        self.angles.clear();
        let mut slip = 0.0;
        for c in &self.contacts {
            if !c.engaged || c.fn_n <= 0.0 {
                continue;
            }
            let v_rel = rel_velocity(c, &vel[c.body], spin);
            let f = c.n * c.fn_n + c.ft;
            rep.force_n -= Vector::new(f.x, f.y, f.z);
            rep.normal_sum_n += c.fn_n;
            if c.body != last {
                last = c.body;
                let p = v3(world.bodies[c.handle].translation()) - self.centre;
                let radial = p - self.axle * p.dot(&self.axle);
                let rho = radial.norm().max(1e-9);
                self.angles.push((
                    radial.dot(&e2).atan2(radial.dot(&e1)),
                    self.segment_length_m / rho,
                ));
                let tangent = self.axle.cross(&(radial / rho));
                slip += (v_rel - c.n * v_rel.dot(&c.n)).dot(&tangent);
                rep.segments_in_contact += 1;
            }
        }
        if !self.angles.is_empty() {
            rep.slip_m_s = slip / self.angles.len() as f64;
            rep.wrap_rad = arc_span(&mut self.angles);
            // The turn between the legs, where free rope runs on either side
            // (as the generalized-α solve's report: src/solver/galpha/wheel.rs).
            let pressed = self.contacts.iter().filter(|c| c.engaged && c.fn_n > 0.0);
            let (lo, hi) = pressed.fold((usize::MAX, 0), |(lo, hi), c| {
                (lo.min(c.body), hi.max(c.body))
            });
            let leg = |k: Option<usize>| {
                let k = k?;
                self.candidates
                    .iter()
                    .find(|c| c.0 == k)
                    .map(|c| v3(*world.bodies[c.1].rotation() * Vector::new(0.0, 1.0, 0.0)))
            };
            if !self.wound
                && let (Some(u), Some(v)) = (
                    leg(lo.checked_sub(WRAP_LEG_OFFSET)),
                    leg(hi.checked_add(WRAP_LEG_OFFSET)),
                )
            {
                rep.wrap_rad = deflection_wrap(u, v, self.axle, rep.wrap_rad);
            }
        }
        self.report = rep;
    }

    /// The contacts of the last step that press: chain index of the segment,
    /// normal force and friction force (N).
    pub fn forces(&self) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        self.contacts
            .iter()
            .filter(|c| c.engaged && c.fn_n > 0.0)
            .map(|c| (c.body, c.fn_n, c.ft.norm()))
    }

    /// Gives the wheel its solved spin (about the axle, with the mount's other
    /// rotation) and the mount's velocity.
    pub fn set_wheel_velocity(&self, world: &mut PhysicsWorld) {
        if !self.free {
            return;
        }
        let m = &self.mount;
        let w = m.w - self.axle * m.w.dot(&self.axle) + self.axle * self.spin_new;
        let v = m.at(&self.centre);
        let b = &mut world.bodies[self.wheel];
        b.set_linvel(Vector::new(v.x, v.y, v.z), false);
        b.set_angvel(Vector::new(w.x, w.y, w.z), false);
    }
}

impl WheelTouch {
    /// Eq 13 linearised about `x_lin`: f = F(x_lin) + k·(x₁ − x_lin) + c·ẋ with
    /// x₁ = x₀ − h·v_n, k the tangent stiffness (floored, since it vanishes at
    /// first touch), c the STEP damping; friction μ·F(x_lin)/max(|v_t|, v_s).
    fn linearise(&mut self, law: ImpactLaw, h: f64, slip: f64) {
        let x = self.x_lin;
        let k_floor = law.exponent * law.stiffness * law.powers(STIFFNESS_FLOOR * law.depth_m).1;
        let (xe, xe1) = law.powers(x);
        let k = (law.exponent * law.stiffness * xe1).max(k_floor);
        let f = law.stiffness * xe;
        self.f0 = f + k * (self.x0 - x);
        self.kc = h * k + law.damping_at(x);
        self.cf = law.friction * f / slip.max(law.transition_speed_m_s);
    }
}

/// Rope velocity relative to the wheel at the contact.
fn rel_velocity(c: &WheelTouch, v: &Vector6<f64>, spin: f64) -> Vector3<f64> {
    anchor_velocity(v, &c.lever) - c.v_known - c.w * spin
}
