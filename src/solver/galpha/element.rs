//! The forces of the rope's elements at a state of the step, each from its
//! bodies' states alone: the bushing (Eq 11–12) between two bodies, and the
//! water's buoyancy and drag (Eq 8, Morison) on one. The integrator takes their
//! tangents by differentiating these functions.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::env::hydro::{LoadHydro, RopeDrag, Water};
use crate::rig::bushing::Bushing;

/// A body's state: centre of mass and rotation, linear and angular velocity
/// (world axes; m, m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct State {
    pub(crate) x: Vector3<f64>,
    pub(crate) q: UnitQuaternion<f64>,
    pub(crate) v: Vector3<f64>,
    pub(crate) w: Vector3<f64>,
}

/// A bushing's parameters in nalgebra's types.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BushingLaw {
    anchor_a: Vector3<f64>,
    anchor_b: Vector3<f64>,
    axis_a: Vector3<f64>,
    rest_inv: UnitQuaternion<f64>,
    /// Stiffness and damping, axial, shear, torsion, bending.
    k: [f64; 4],
    c: [f64; 4],
    slack_c: f64,
}

fn nq(q: rapier3d_f64::math::Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

impl BushingLaw {
    pub(crate) fn new(b: &Bushing) -> BushingLaw {
        let v = crate::math::v3;
        let [kx, ks, _, kt, kb, _] = b.stiffness;
        let [cx, cs, _, ct, cb, _] = b.damping;
        BushingLaw {
            anchor_a: v(b.anchor_upper),
            anchor_b: v(b.anchor_lower),
            axis_a: v(b.axis_upper),
            rest_inv: nq(b.rest_rotation).inverse(),
            k: [kx, ks, kt, kb],
            c: [cx, cs, ct, cb],
            slack_c: b.slack_damping_n_s_m,
        }
    }

    /// The stretch along the rope (m) of bodies `a` (upper) and `b`.
    pub(crate) fn stretch(&self, a: &State, b: &State) -> f64 {
        let pa = a.x + a.q * self.anchor_a;
        let pb = b.x + b.q * self.anchor_b;
        (pb - pa).dot(&(a.q * self.axis_a))
    }

    /// The generalized forces (force, moment about the centre of mass) on `a`
    /// and on `b`. `taut`: the axial spring is engaged (else only the slack
    /// dashpot acts along the rope).
    pub(crate) fn forces(&self, a: &State, b: &State, taut: bool) -> (Vector6<f64>, Vector6<f64>) {
        let (ra, rb) = (a.q * self.anchor_a, b.q * self.anchor_b);
        let x = a.q * self.axis_a;
        let delta = (b.x + rb) - (a.x + ra);
        // The velocity of b's anchor relative to the point of `a` there: what
        // the dashpot resists (zero in a rigid motion of the pair, and its force's
        // power never positive).
        let ddelta = (b.v + b.w.cross(&rb)) - (a.v + a.w.cross(&(ra + delta)));
        let [kx, ks, kt, kb] = self.k;
        let [cx, cs, ct, cb] = self.c;
        let (kx, cx) = if taut { (kx, cx) } else { (0.0, self.slack_c) };
        // K·I + (k_axis − K)·x·xᵀ applied to u.
        let split = |u: &Vector3<f64>, along: f64, across: f64| {
            let ux = x * x.dot(u);
            ux * along + (u - ux) * across
        };
        let f = -(split(&delta, kx, ks) + split(&ddelta, cx, cs));
        // Relative rotation away from rest, as a world rotation vector (the
        // shorter way round).
        let rel = a.q.inverse() * b.q * self.rest_inv;
        let rel = if rel.w < 0.0 {
            UnitQuaternion::new_unchecked(-rel.into_inner())
        } else {
            rel
        };
        let theta = a.q * super::scheme::log_so3(&rel);
        let t = -(split(&theta, kt, kb) + split(&(b.w - a.w), ct, cb));
        // The force acts on `a` where it acts on `b` (at b's anchor): with the
        // axial/shear split turning with `a`, that is the gradient of the
        // potential ½·δᵀ·K(x)·δ and keeps the pair's moment balanced.
        let mb = rb.cross(&f) + t;
        let ma = -((ra + delta).cross(&f) + t);
        (
            Vector6::new(-f.x, -f.y, -f.z, ma.x, ma.y, ma.z),
            Vector6::new(f.x, f.y, f.z, mb.x, mb.y, mb.z),
        )
    }
}

/// What the water does to a body.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Hydro {
    /// Nothing (a body above the water is a segment with its centre dry).
    None,
    /// A rope segment of `length_m` along its local Y: buoyancy at its centre,
    /// Morison drag at the two Gauss points of its length.
    Segment {
        water: Water,
        drag: RopeDrag,
        length_m: f64,
    },
    /// The load: buoyancy, its added mass's weight given back, and drag per
    /// world axis on its velocity ([`crate::env::hydro::load_force`]).
    Load { water: Water, hydro: LoadHydro },
}

/// Gauss–Legendre points of two-point quadrature on [−½, ½].
const GAUSS: f64 = 0.288_675_134_594_812_9; // 1 / (2√3)

impl Hydro {
    /// The generalized force on a body at `s`.
    pub(crate) fn force(&self, s: &State) -> Vector6<f64> {
        match *self {
            Hydro::None => Vector6::zeros(),
            Hydro::Segment {
                water,
                drag,
                length_m,
            } => {
                if s.x.z > water.surface_z {
                    return Vector6::zeros();
                }
                let axis = s.q * Vector3::y();
                let (d, pi) = (drag.diameter_m, std::f64::consts::PI);
                let buoy = water.rho * water.g * pi * d * d / 4.0 * length_m;
                let mut out = Vector6::new(0.0, 0.0, buoy, 0.0, 0.0, 0.0);
                let half = length_m / 2.0;
                for sign in [-1.0, 1.0] {
                    let r = axis * (sign * GAUSS * length_m);
                    let v = s.v + s.w.cross(&r);
                    let vt = axis * v.dot(&axis);
                    let vn = v - vt;
                    let f = -vn * (0.5 * water.rho * drag.cn * d * half * vn.norm())
                        - vt * (0.5 * water.rho * drag.ct * pi * d * half * vt.norm());
                    let m = r.cross(&f);
                    out += Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
                }
                out
            }
            Hydro::Load { water, hydro } => {
                let v = crate::math::to_vector(&s.v);
                let f = crate::math::v3(crate::env::hydro::load_force(&water, &hydro, v));
                Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> BushingLaw {
        BushingLaw {
            anchor_a: Vector3::new(0.0, -10.0, 0.0),
            anchor_b: Vector3::new(0.0, 10.0, 0.0),
            axis_a: -Vector3::y(),
            rest_inv: UnitQuaternion::identity(),
            k: [5.6e6, 1.6e6, 0.0, 0.0],
            c: [1.0e3, 1.0e3, 0.0, 0.0],
            slack_c: 1.0e3,
        }
    }

    /// Two segments bent, twisted and pulled apart (or pushed together: `gap`
    /// along the upper axis, m), moving.
    fn pair(gap: f64) -> (State, State) {
        let qa = UnitQuaternion::from_scaled_axis(Vector3::new(0.05, -0.02, 0.1));
        let qb = UnitQuaternion::from_scaled_axis(Vector3::new(-0.08, 0.03, 0.2));
        let a = State {
            x: Vector3::new(1.0, 2.0, -3.0),
            q: qa,
            v: Vector3::new(0.3, -0.1, 0.2),
            w: Vector3::new(0.01, 0.02, -0.03),
        };
        let pa = a.x + qa * Vector3::new(0.0, -10.0, 0.0);
        let pb = pa + qa * Vector3::new(0.004, -gap, -0.003);
        let b = State {
            x: pb - qb * Vector3::new(0.0, 10.0, 0.0),
            q: qb,
            v: Vector3::new(-0.2, 0.4, 0.1),
            w: Vector3::new(-0.02, 0.01, 0.04),
        };
        (a, b)
    }

    /// The pair's forces have no net moment (about any point): the bushing is
    /// internal to the rope. Applying the force on the upper body at its own
    /// anchor, 0.2–0.5 m from the lower's, left a couple of gap × force.
    #[test]
    fn bushing_forces_balance_moments() {
        for (gap, taut) in [(0.02, true), (-0.5, false), (-0.2, true)] {
            let (a, b) = pair(gap);
            let (fa, fb) = law().forces(&a, &b, taut);
            let f = |g: &Vector6<f64>| Vector3::new(g[0], g[1], g[2]);
            let m = |g: &Vector6<f64>| Vector3::new(g[3], g[4], g[5]);
            let net_force = f(&fa) + f(&fb);
            let net_moment = a.x.cross(&f(&fa)) + m(&fa) + b.x.cross(&f(&fb)) + m(&fb);
            let scale = f(&fb).norm() * 20.0;
            assert!(net_force.norm() < 1e-9 * scale, "{net_force}");
            assert!(
                net_moment.norm() < 1e-9 * scale,
                "gap {gap}: {net_moment} of {scale}"
            );
        }
    }

    /// With no damping the spring's moment on the upper body is minus the
    /// derivative of its energy ½·δᵀ·K(x)·δ under a rotation of that body (the
    /// axial direction turning with it), by central differences; 1e-6 relative.
    #[test]
    fn bushing_spring_is_the_gradient_of_its_energy() {
        let mut l = law();
        l.c = [0.0; 4];
        l.slack_c = 0.0;
        for (gap, taut) in [(0.02, true), (-0.5, false)] {
            let (a, b) = pair(gap);
            let energy = |qa: UnitQuaternion<f64>| {
                let d = (b.x + b.q * l.anchor_b) - (a.x + qa * l.anchor_a);
                let x = qa * l.axis_a;
                let (kx, ks) = (if taut { l.k[0] } else { 0.0 }, l.k[1]);
                let dx = x.dot(&d);
                0.5 * (ks * (d.norm_squared() - dx * dx) + kx * dx * dx)
            };
            let (fa, _) = l.forces(&a, &b, taut);
            let h = 1e-6;
            for axis in 0..3 {
                let mut e = Vector3::zeros();
                e[axis] = h;
                let up = energy(UnitQuaternion::from_scaled_axis(e) * a.q);
                let down = energy(UnitQuaternion::from_scaled_axis(-e) * a.q);
                let dv = -(up - down) / (2.0 * h);
                let moment = fa[3 + axis];
                let scale = fa.fixed_rows::<3>(3).norm().max(1.0);
                assert!(
                    (moment - dv).abs() < 1e-6 * scale,
                    "gap {gap}, axis {axis}: {moment} vs {dv}"
                );
            }
        }
    }

    /// The dashpots never give the pair power (Σ F·v + M·ω ≤ 0) and resist no
    /// rigid motion of it (zero power, zero force).
    #[test]
    fn bushing_dashpots_dissipate() {
        let mut l = law();
        l.k = [0.0; 4];
        l.c = [1.0e3, 1.0e3, 50.0, 20.0];
        let power = |a: &State, b: &State, taut: bool| {
            let (fa, fb) = l.forces(a, b, taut);
            let p = |g: &Vector6<f64>, s: &State| {
                Vector3::new(g[0], g[1], g[2]).dot(&s.v) + Vector3::new(g[3], g[4], g[5]).dot(&s.w)
            };
            (p(&fa, a) + p(&fb, b), fb.norm())
        };
        for (gap, taut) in [(0.02, true), (-0.5, false), (-0.2, true)] {
            let (a, b) = pair(gap);
            let (p, _) = power(&a, &b, taut);
            assert!(p <= 0.0, "gap {gap}: power {p} W");
            // The pair turning and moving as one rigid body.
            let (w, v0) = (Vector3::new(0.2, -0.1, 0.3), Vector3::new(1.0, 0.5, -0.2));
            let rigid = |s: State| State {
                v: v0 + w.cross(&s.x),
                w,
                ..s
            };
            let (p, f) = power(&rigid(a), &rigid(b), taut);
            assert!(
                p.abs() < 1e-9 && f < 1e-9,
                "gap {gap}: rigid motion, power {p} W, force {f}"
            );
        }
    }
}
