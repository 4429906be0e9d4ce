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
        let ddelta = (b.v + b.w.cross(&rb)) - (a.v + a.w.cross(&ra));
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
        let theta = a.q * rel.scaled_axis();
        let t = -(split(&theta, kt, kb) + split(&(b.w - a.w), ct, cb));
        let mb = rb.cross(&f) + t;
        let ma = -(ra.cross(&f) + t);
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
