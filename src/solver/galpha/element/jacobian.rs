//! The elements' forces differentiated in closed form: the bushing's
//! [`JointJacobian`] and the segment's water (the Newton tangent's parts).

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::{BushingLaw, Hydro, PairGeometry, State, gauss_drag};
use crate::math::skew;

/// A bushing's forces differentiated at a state of its two bodies: `k[p][q]`
/// by body q's position and rotation (a world rotation vector φ applied as
/// exp(φ)·q), `c[p][q]` by its linear and angular velocity, of the generalized
/// force on body p (p, q: 0 the upper, 1 the lower). 6×6 blocks in the order
/// of [`State`]'s motion (N/m, N/rad, N·s/m, N·m·s/rad …).
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointJacobian {
    pub(crate) k: [[Matrix6<f64>; 2]; 2],
    pub(crate) c: [[Matrix6<f64>; 2]; 2],
}

impl BushingLaw {
    /// The derivatives of [`BushingLaw::forces`] at (`a`, `b`), in closed
    /// form: the axial direction turning with `a`, the relative rotation's log
    /// through the inverse of SO(3)'s left Jacobian, the moment arms moving
    /// with the bodies (every term of the forces' linearisation).
    pub(crate) fn jacobian(&self, a: &State, b: &State, taut: bool) -> JointJacobian {
        let i3 = Matrix3::identity();
        let PairGeometry {
            ra,
            rb,
            n,
            delta,
            p,
            dd,
            k: [kx, ks, kt, kb],
            c: [cx, cs, ct, cb],
        } = self.geometry(a, b, taut);
        let nn = n * n.transpose();
        let split = |along: f64, across: f64| i3 * across + nn * (along - across);
        // ∂(split·u)/∂φ_a through the axis n turning with `a`.
        let turn = |along: f64, across: f64, u: &Vector3<f64>| {
            -((i3 * n.dot(u) + n * u.transpose()) * skew(&n)) * (along - across)
        };
        let (sk, sc, st, sw) = (split(kx, ks), split(cx, cs), split(kt, kb), split(ct, cb));
        let f = -(sk * delta + sc * dd);
        let theta = self.bend(a, b);
        let wr = b.w - a.w;
        let jinv = left_jacobian_inv(&theta);
        let (sra, srb, sp, swa) = (skew(&ra), skew(&rb), skew(&p), skew(&a.w));
        // The force f on b, and the moment t, by each variable.
        let df = [
            [
                sk - sc * swa,
                -(sk * sra + turn(kx, ks, &delta) + turn(cx, cs, &dd)),
            ],
            [-sk + sc * swa, sk * srb + sc * (skew(&b.w) - swa) * srb],
        ];
        let dfv = [[sc, -sc * sp], [-sc, sc * srb]];
        let z = Matrix3::zeros();
        let dt = [
            [
                z,
                st * (skew(&theta) + jinv) - turn(kt, kb, &theta) - turn(ct, cb, &wr),
            ],
            [z, -st * jinv],
        ];
        let dtw = [[z, sw], [z, -sw]];
        // The lever p by each body's position and rotation.
        let dp = [[-i3, z], [i3, -srb]];
        let sf = skew(&f);
        let mut out = JointJacobian {
            k: [[Matrix6::zeros(); 2]; 2],
            c: [[Matrix6::zeros(); 2]; 2],
        };
        for q in 0..2 {
            for v in 0..2 {
                // Forces on b: (f, rb × f + t); on a: (−f, −(p × f + t)).
                let (f_k, t_k, f_c, t_c) = (df[q][v], dt[q][v], dfv[q][v], dtw[q][v]);
                let arm_b = if q == 1 && v == 1 { sf * srb } else { z };
                let put = |m: &mut Matrix6<f64>, lin: Matrix3<f64>, ang: Matrix3<f64>| {
                    m.fixed_view_mut::<3, 3>(0, 3 * v).copy_from(&lin);
                    m.fixed_view_mut::<3, 3>(3, 3 * v).copy_from(&ang);
                };
                put(&mut out.k[1][q], f_k, srb * f_k + t_k + arm_b);
                put(&mut out.k[0][q], -f_k, sf * dp[q][v] - sp * f_k - t_k);
                put(&mut out.c[1][q], f_c, srb * f_c + t_c);
                put(&mut out.c[0][q], -f_c, -sp * f_c - t_c);
            }
        }
        out
    }
}

/// The inverse of SO(3)'s left Jacobian at θ (world axes): log(exp(ψ)·R) ≈
/// log(R) + J⁻¹(log R)·ψ; I − ½[θ]× + (1/φ² − (1 + cos φ)/(2φ·sin φ))·[θ]×²,
/// φ = |θ|, by its series for small angles.
fn left_jacobian_inv(theta: &Vector3<f64>) -> Matrix3<f64> {
    let p2 = theta.norm_squared();
    let s = skew(theta);
    let c = if p2 < 1e-6 {
        1.0 / 12.0 + p2 / 720.0
    } else {
        let p = p2.sqrt();
        1.0 / p2 - (1.0 + p.cos()) / (2.0 * p * p.sin())
    };
    Matrix3::identity() - s * 0.5 + s * s * c
}

impl Hydro {
    /// A rope segment's water force differentiated at `s`, in closed form: by
    /// its rotation (a world rotation vector, as [`JointJacobian`]; the axis
    /// and the Gauss points turning with it) and by its velocity and angular
    /// velocity, as 6×6 blocks (k, c); zero where the water does nothing (a
    /// dry body); None for the load (its tangent is taken by differences).
    pub(crate) fn jacobian(&self, s: &State) -> Option<(Matrix6<f64>, Matrix6<f64>)> {
        let zero = Some((Matrix6::zeros(), Matrix6::zeros()));
        let (water, length_m, gains) = match *self {
            Hydro::None => return zero,
            Hydro::Load { .. } => return None,
            Hydro::Segment {
                water,
                length_m,
                gains,
                ..
            } => (water, length_m, gains),
        };
        if s.x.z > water.surface_z {
            return zero;
        }
        let i3 = Matrix3::identity();
        let axis = s.q * Vector3::y();
        let (kn, kt) = gains;
        // d(|u|·u)/du.
        let quad = |u: &Vector3<f64>| {
            let n = u.norm();
            if n > 0.0 {
                i3 * n + u * u.transpose() / n
            } else {
                Matrix3::zeros()
            }
        };
        let aa = axis * axis.transpose();
        let (mut k, mut c) = (Matrix6::zeros(), Matrix6::zeros());
        for sign in [-1.0, 1.0] {
            let [r, v, vn, vt, f] = gauss_drag(s, &axis, length_m, gains, sign);
            let (dn, dt) = (quad(&vn) * kn, quad(&vt) * kt);
            // f by the point's velocity, through the split along the axis.
            let by_v = -(dn * (i3 - aa) + dt * aa);
            let sr = skew(&r);
            // The rotation turns the axis (da = −[a]φ), the point (dr = −[r]φ)
            // and so the point's velocity (−[ω][r]φ).
            let dvel = -skew(&s.w) * sr;
            let dvt = aa * dvel - (i3 * axis.dot(&v) + axis * v.transpose()) * skew(&axis);
            let by_rot = -(dn * (dvel - dvt) + dt * dvt);
            let by_w = -(by_v * sr);
            let put = |m: &mut Matrix6<f64>, col: usize, df: Matrix3<f64>, extra: Matrix3<f64>| {
                let lin = m.fixed_view::<3, 3>(0, col) + df;
                m.fixed_view_mut::<3, 3>(0, col).copy_from(&lin);
                let ang = m.fixed_view::<3, 3>(3, col) + sr * df + extra;
                m.fixed_view_mut::<3, 3>(3, col).copy_from(&ang);
            };
            put(&mut k, 3, by_rot, skew(&f) * sr);
            put(&mut c, 0, by_v, Matrix3::zeros());
            put(&mut c, 3, by_w, Matrix3::zeros());
        }
        Some((k, c))
    }
}
