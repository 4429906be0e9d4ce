//! The rope–sheave contact force computed by this program (Eq 13–15), for the
//! direct solve of the whole rope ([`crate::bushing::DirectChain`] with
//! `simulation.line_solver = "direct"` and `[contact]`).
//!
//! The narrow phase is exact for this wheel: the groove is a surface of
//! revolution, so the distance from a point to it is the distance, in the
//! meridional plane (lateral y, radius ρ), from (y, ρ) to the groove's profile,
//! the same polyline whose revolution the parry compound of
//! [`SheaveGeometry::shape`] approximates with 96-gons. Each rope capsule is
//! tested at the point of its core nearest the axle (where a chord of the wrap
//! touches), against every edge of the profile, so a rope wedged between the
//! groove bottom and a flank gets both contacts.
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

use crate::bushing::{anchor_velocity, lever, point_block, skew, v3, velocity};
use crate::rig::{BodyMotion, body_motion};
use crate::sheave::{ContactReport, SheaveGeometry, arc_span};

/// Eq 13–15's parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactLaw {
    /// K_c: the force is K_c·x^e (N/m^e).
    pub stiffness: f64,
    /// e, the nonlinear collision index (Table 4: 1.5).
    pub exponent: f64,
    /// x_c max: the penetration at which the damping reaches c_max (Table 4: 0.1 mm).
    pub depth_m: f64,
    /// c_max (N·s/m).
    pub damping_n_s_m: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Slip speed below which friction is viscous (the regularisation, m/s).
    pub transition_speed_m_s: f64,
}

/// Eq 14: the Hertz contact stiffness K_c = 4/3·√R_c·E* of two bodies of radii
/// `r1`, `r2` (infinite for a flat one), Young's moduli `e1`, `e2` and Poisson's
/// ratios `nu1`, `nu2`.
pub fn hertz_stiffness(r1: f64, r2: f64, e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    let rc = 1.0 / (1.0 / r1 + 1.0 / r2);
    let e_star = 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
    4.0 / 3.0 * rc.sqrt() * e_star
}

/// Young's modulus and Poisson's ratio of the sheave's steel.
pub const SHEAVE_STEEL: (f64, f64) = (2.1e11, 0.3);

impl ImpactLaw {
    /// The defaults for a wire of `rope_diameter_m` and Young's modulus
    /// `rope_youngs_pa` (Poisson 0.3) on a steel sheave, and segments of
    /// `segment_mass_kg`:
    /// - K_c by Eq 14, the rope's radius on a flat face (the groove bottom is
    ///   flat across, and its curvature along the wrap is 40 times the rope's).
    ///   For the 32 mm wire this is 1.6·10¹⁰ N/m^1.5, which sinks a 0.1 m
    ///   segment under the wrap's 14 kN (87 kN line) by 0.09 mm: Table 4's
    ///   0.1 mm.
    /// - e = 1.5 and x_c max = 0.1 mm (Table 4).
    /// - c_max: critical damping of one segment on the spring's stiffness at
    ///   x_c max. (The paper's guideline of 0.1–1 % of K_c is in Adams' mm
    ///   units; taken in SI it is 80 times critical.)
    /// - v_s = 1 mm/s, Adams' default friction transition speed.
    pub fn standard(
        rope_diameter_m: f64,
        rope_youngs_pa: f64,
        segment_mass_kg: f64,
        friction: f64,
    ) -> ImpactLaw {
        let (e2, nu2) = SHEAVE_STEEL;
        let stiffness = hertz_stiffness(
            rope_diameter_m / 2.0,
            f64::INFINITY,
            rope_youngs_pa,
            0.3,
            e2,
            nu2,
        );
        let (exponent, depth_m) = (1.5, 1e-4);
        let k_lin = exponent * stiffness * depth_m.powf(exponent - 1.0);
        ImpactLaw {
            stiffness,
            exponent,
            depth_m,
            damping_n_s_m: 2.0 * (k_lin * segment_mass_kg).sqrt(),
            friction,
            transition_speed_m_s: 1e-3,
        }
    }

    /// (x^e, x^(e−1)), with a square root for Table 4's e = 1.5.
    pub fn powers(&self, x: f64) -> (f64, f64) {
        if self.exponent == 1.5 {
            let r = x.sqrt();
            (x * r, r)
        } else {
            (x.powf(self.exponent), x.powf(self.exponent - 1.0))
        }
    }

    /// STEP(x, 0, 0, x_max, c_max): Adams' cubic ramp of the damping.
    pub fn damping_at(&self, x: f64) -> f64 {
        let s = (x / self.depth_m).clamp(0.0, 1.0);
        self.damping_n_s_m * s * s * (3.0 - 2.0 * s)
    }

    /// Penetration under the normal force `f` (the inverse of the spring part).
    pub fn depth_for(&self, f: f64) -> f64 {
        (f.max(0.0) / self.stiffness).powf(1.0 / self.exponent)
    }
}

/// The groove's profile in the meridional plane: points (y, ρ), the solid below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveProfile {
    pts: [[f64; 2]; 8],
}

/// A sphere touching the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Penetration (negative: a gap).
    pub depth_m: f64,
    /// Unit normal out of the wheel, (y, ρ).
    pub normal: [f64; 2],
}

impl GrooveProfile {
    /// The profile of `g`: outer flange face, flange top, flank, groove bottom,
    /// and the same mirrored.
    pub fn new(g: &SheaveGeometry) -> Self {
        Self::with(
            g.bottom_half_width_m,
            g.root_radius_m,
            g.lip_offset_m(),
            g.flange_radius_m(),
            g.flange_thickness_m,
        )
    }

    /// A drum: barrel of radius `barrel_m` between flanges `half_width_m` from
    /// the mid-plane, of radius `flange_m` and thickness `thickness_m`.
    pub fn drum(barrel_m: f64, half_width_m: f64, flange_m: f64, thickness_m: f64) -> Self {
        Self::with(half_width_m, barrel_m, half_width_m, flange_m, thickness_m)
    }

    /// Bottom of half width `b` at radius `r0`, straight sides out to the lips at
    /// `lip` and radius `rf`, flange tops `t` wide.
    fn with(b: f64, r0: f64, lip: f64, rf: f64, t: f64) -> Self {
        let o = lip + t;
        GrooveProfile {
            pts: [
                [-o, 0.0],
                [-o, rf],
                [-lip, rf],
                [-b, r0],
                [b, r0],
                [lip, rf],
                [o, rf],
                [o, 0.0],
            ],
        }
    }

    /// The largest radius of the profile (the flange tips).
    pub fn outer_radius_m(&self) -> f64 {
        self.pts.iter().map(|p| p[1]).fold(0.0, f64::max)
    }

    /// Every edge within `reach` of the point (y, ρ) (a sphere of that radius
    /// centred there), calling `f` with each. A corner shared by two edges counts
    /// once.
    pub fn touches(&self, y: f64, rho: f64, radius: f64, reach: f64, mut f: impl FnMut(Touch)) {
        let last = self.pts.len() - 2;
        for (i, w) in self.pts.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let e = [b[0] - a[0], b[1] - a[1]];
            let len2 = e[0] * e[0] + e[1] * e[1];
            let t = (((y - a[0]) * e[0] + (rho - a[1]) * e[1]) / len2).clamp(0.0, 1.0);
            // The end corner belongs to the next edge.
            if t >= 1.0 && i < last {
                continue;
            }
            let c = [a[0] + t * e[0], a[1] + t * e[1]];
            let d = [y - c[0], rho - c[1]];
            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if dist >= reach || dist < 1e-12 {
                continue;
            }
            f(Touch {
                depth_m: radius - dist,
                normal: [d[0] / dist, d[1] / dist],
            });
        }
    }
}

/// A contact of the step, linearised at its start.
#[derive(Debug, Clone, Copy)]
struct Contact {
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

/// The rope-on-wheel contact of a [`crate::bushing::DirectChain`]: its wheel,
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
    contacts: Vec<Contact>,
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
                    let mut c = Contact {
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

impl Contact {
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
fn rel_velocity(c: &Contact, v: &Vector6<f64>, spin: f64) -> Vector3<f64> {
    anchor_velocity(v, &c.lever) - c.v_known - c.w * spin
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The narrow phase against hand geometry: a rope sphere sitting on the groove
    /// bottom touches it along +ρ with depth r − (ρ − r0); one against a flank
    /// touches along the flank's normal; one far from the wheel touches nothing.
    #[test]
    fn groove_narrow_phase_by_hand() {
        // Flat bottom 60 mm wide at r0 = 0.5 m (wider than the rope, so a rope on
        // it touches only it), flanks out to lips at ±50 mm and ρ = 0.55 m,
        // flanges 20 mm thick.
        let g = GrooveProfile::with(0.03, 0.5, 0.05, 0.55, 0.02);
        assert_eq!(g.outer_radius_m(), 0.55);
        let r = 0.016;
        let mut hits = vec![];
        g.touches(0.0, 0.5 + r - 1e-4, r, r, |t| hits.push(t));
        assert_eq!(hits.len(), 1, "{hits:?}");
        assert!((hits[0].depth_m - 1e-4).abs() < 1e-12);
        assert!((hits[0].normal[0]).abs() < 1e-12 && (hits[0].normal[1] - 1.0).abs() < 1e-12);

        // On the right flank, from (b, r0) to (lip, rf): its normal is
        // the edge's left normal (−Δρ, Δy)/|…|, out of the solid into the groove.
        let (ax, ay, bx, by) = (0.03, 0.5, 0.05, 0.55);
        let (ex, ey) = (bx - ax, by - ay);
        let len = (ex * ex + ey * ey).sqrt();
        let n = [-ey / len, ex / len];
        let mid = [0.5 * (ax + bx), 0.5 * (ay + by)];
        let gap = 0.005;
        let centre = [mid[0] + n[0] * (r + gap), mid[1] + n[1] * (r + gap)];
        let mut hits = vec![];
        g.touches(centre[0], centre[1], r, 2.0 * r, |t| hits.push(t));
        let flank = hits
            .iter()
            .find(|t| (t.normal[0] - n[0]).abs() < 1e-9 && (t.normal[1] - n[1]).abs() < 1e-9)
            .expect("the flank is touched along its normal");
        assert!((flank.depth_m + gap).abs() < 1e-12, "{flank:?}");

        let mut hits = vec![];
        g.touches(0.0, 0.7, r, r, |t| hits.push(t));
        assert!(hits.is_empty());
    }

    /// Eq 14 for two equal steel spheres of radius R against the closed form
    /// K = (4/3)·E*·√(R*), E* = E/(2(1 − ν²)), R* = R/2.
    #[test]
    fn hertz_stiffness_closed_form() {
        let (e, nu, r) = (2.1e11, 0.3, 0.016);
        let k = hertz_stiffness(r, r, e, nu, e, nu);
        let want = 4.0 / 3.0 * (e / (2.0 * (1.0 - nu * nu))) * (r / 2.0).sqrt();
        assert!((k / want - 1.0).abs() < 1e-12, "{k} vs {want}");
    }
}
