//! The 6×6 block algebra of a bushing or a contact between bodies: lever maps,
//! the blocks a spring-damper adds to the chain's matrix, its geometric
//! stiffness, and the LDLᵀ factorisation of one block.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use rapier3d_f64::prelude::*;

/// K·I + (k_axis − K)·x·xᵀ: a diagonal bushing matrix in world axes.
#[inline]
pub(super) fn axial_matrix(x: &Vector3<f64>, k_axis: f64, k_other: f64) -> Matrix3<f64> {
    Matrix3::identity() * k_other + x * x.transpose() * (k_axis - k_other)
}

/// The three blocks of a bushing S = diag(Sl, Sr) between anchors with lever
/// cross-matrices `ra`, `rb`: Pₐᵀ·S·Pₐ, P_bᵀ·S·P_b and Pₐᵀ·S·P_b, with
/// P = [[I, X], [0, I]], X = −[r]× (the map from a body's velocity to its
/// anchor's). They share the products Sl·Xₐ and Sl·X_b (Sl is symmetric, so
/// Xᵀ·Sl = (Sl·X)ᵀ).
#[inline]
pub(super) fn bushing_blocks(
    sl: &Matrix3<f64>,
    sr: &Matrix3<f64>,
    ra: &Matrix3<f64>,
    rb: &Matrix3<f64>,
) -> [Matrix6<f64>; 3] {
    let (xa, xb) = (-ra, -rb);
    let (a, b) = (sl * xa, sl * xb);
    let mut blocks = [
        block(sl, &a, &a, &xa),
        block(sl, &b, &b, &xb),
        block(sl, &b, &a, &xa),
    ];
    for m in &mut blocks {
        let mut rr = m.fixed_view_mut::<3, 3>(3, 3);
        rr += sr;
    }
    blocks
}

/// [[Sl, R], [Lᵀ, Xᵀ·R]]: Pₐᵀ·diag(Sl, 0)·P_b with R = Sl·X_b, L = Sl·Xₐ, X = Xₐ.
#[inline]
fn block(
    sl: &Matrix3<f64>,
    right: &Matrix3<f64>,
    left: &Matrix3<f64>,
    x: &Matrix3<f64>,
) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(sl);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(right);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&left.transpose());
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(x.transpose() * right));
    m
}

/// Pᵀ·S·P for a point spring-damper S (3×3, symmetric) at the lever with
/// cross-matrix `r`: a contact's block on its body.
#[inline]
pub(crate) fn point_block(s: &Matrix3<f64>, r: &Matrix3<f64>) -> Matrix6<f64> {
    let x = -r;
    let a = s * x;
    block(s, &a, &a, &x)
}

/// Pᵀ·(f, t) for P as in [`bushing_blocks`]: the generalized force of a force f at the
/// anchor and a torque t on a body whose anchor lever is p: (f, p × f + t).
#[inline]
pub(crate) fn lever(f: &Vector3<f64>, t: &Vector3<f64>, p: &Matrix3<f64>) -> Vector6<f64> {
    let ang = p * f + t;
    Vector6::new(f.x, f.y, f.z, ang.x, ang.y, ang.z)
}

/// A symmetric positive definite 6×6 block factored as L·D·Lᵀ (L unit lower
/// triangular), in fixed arrays: no square roots on the pivots' dependency
/// chain (nalgebra's generic Cholesky took a third of the contact model's step).
pub(super) struct Chol6 {
    /// L, row-major, below the diagonal.
    l: [[f64; 6]; 6],
    /// 1 / Dᵢᵢ.
    inv: [f64; 6],
}

// Index loops read as the triangular formulas they are.
#[allow(clippy::needless_range_loop)]
impl Chol6 {
    #[inline]
    pub(super) fn new(m: &Matrix6<f64>) -> Option<Chol6> {
        let a = m.as_slice(); // column-major; symmetric, so also row-major
        let mut l = [[0.0; 6]; 6];
        // w[i][k] = L[i][k]·D[k]
        let mut w = [[0.0; 6]; 6];
        let mut inv = [0.0; 6];
        for j in 0..6 {
            let mut d = a[j * 6 + j];
            for k in 0..j {
                d -= l[j][k] * w[j][k];
            }
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            inv[j] = 1.0 / d;
            for i in j + 1..6 {
                let mut s = a[j * 6 + i];
                for k in 0..j {
                    s -= l[i][k] * w[j][k];
                }
                w[i][j] = s;
                l[i][j] = s * inv[j];
            }
        }
        Some(Chol6 { l, inv })
    }

    #[inline]
    fn solve_in_place(&self, x: &mut [f64]) {
        for i in 1..6 {
            let mut s = x[i];
            for k in 0..i {
                s -= self.l[i][k] * x[k];
            }
            x[i] = s;
        }
        for i in 0..6 {
            x[i] *= self.inv[i];
        }
        for i in (0..5).rev() {
            let mut s = x[i];
            for k in i + 1..6 {
                s -= self.l[k][i] * x[k];
            }
            x[i] = s;
        }
    }

    #[inline]
    pub(super) fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut x = *b;
        self.solve_in_place(x.as_mut_slice());
        x
    }

    /// For the block U below this one: D′⁻¹·U (the sweep's gain) and Uᵀ·D′⁻¹·U
    /// (what the next block loses), the latter as Wᵀ·D⁻¹·W with W = L⁻¹·U, which
    /// is symmetric and so costs half a product.
    #[inline]
    pub(super) fn gain_and_schur(&self, u: &Matrix6<f64>) -> (Matrix6<f64>, Matrix6<f64>) {
        let mut w = *u;
        for col in w.as_mut_slice().chunks_exact_mut(6) {
            for i in 1..6 {
                let mut s = col[i];
                for k in 0..i {
                    s -= self.l[i][k] * col[k];
                }
                col[i] = s;
            }
        }
        // V = D⁻¹·W, then S = Wᵀ·V and the gain L⁻ᵀ·V.
        let mut v = w;
        for col in v.as_mut_slice().chunks_exact_mut(6) {
            for i in 0..6 {
                col[i] *= self.inv[i];
            }
        }
        let mut schur = Matrix6::zeros();
        for a in 0..6 {
            for b in a..6 {
                let x = w.column(a).dot(&v.column(b));
                schur[(a, b)] = x;
                schur[(b, a)] = x;
            }
        }
        let mut gain = v;
        for col in gain.as_mut_slice().chunks_exact_mut(6) {
            for i in (0..5).rev() {
                let mut s = col[i];
                for k in i + 1..6 {
                    s -= self.l[k][i] * col[k];
                }
                col[i] = s;
            }
        }
        (gain, schur)
    }
}

/// The geometric stiffness of a force `f` pulling on a body at lever `r`:
/// turning the body by δθ turns the lever, and the moment r × f changes by
/// (r·fᵀ − (r·f)·I)·δθ. Its part along the lever, (r·f)·(I − r̂r̂ᵀ), restores
/// when the force pulls outwards (tension); added as h²·that to the body's
/// rotational block, it makes the tension's restoring moment implicit. Without
/// it a short, light segment's rotation under the line's tension is integrated
/// explicitly (ω·h about 1 for the 0.1 m rope over the sheave) and runs away.
/// A pushing lever (r·f < 0) adds nothing.
#[inline]
pub(super) fn add_geometric(diag: &mut Matrix6<f64>, r: &Vector3<f64>, f: &Vector3<f64>, h: f64) {
    let rf = r.dot(f);
    let r2 = r.norm_squared();
    if rf <= 0.0 || r2 == 0.0 {
        return;
    }
    let g = (Matrix3::identity() - r * r.transpose() / r2) * (rf * h * h);
    let mut block = diag.fixed_view_mut::<3, 3>(3, 3);
    block += g;
}

/// Velocity of the anchor with lever cross-matrix `r` of a body moving with `v`
/// (linear, angular).
#[inline]
pub(crate) fn anchor_velocity(v: &Vector6<f64>, r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2]) - r * Vector3::new(v[3], v[4], v[5])
}

#[inline]
pub(crate) fn velocity(b: &RigidBody) -> Vector6<f64> {
    let (v, w) = (b.linvel(), b.angvel());
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    /// A symmetric positive definite 6×6 from a seeded product AᵀA + I.
    fn spd(seed: u64) -> Matrix6<f64> {
        let mut x = seed as f64 + 0.5;
        let a = Matrix6::from_fn(|_, _| {
            // A small linear congruential sequence on [−1, 1): no dependence.
            x = (x * 7919.0 + 0.618).fract() * 2.0 - 1.0;
            x
        });
        a.transpose() * a + Matrix6::identity() * 0.1
    }

    /// The fixed-array LDLᵀ against nalgebra's Cholesky: the same solution of a
    /// 6×6 system and the same Schur complement UᵀM⁻¹U and gain M⁻¹U, to
    /// round-off (1e-10 relative on matrices of condition up to ~1e3).
    #[test]
    fn chol6_matches_nalgebra() {
        for seed in 0..20 {
            let m = spd(seed);
            let u = spd(seed + 100) - Matrix6::identity();
            let b = Vector6::from_fn(|i, _| (i as f64 - 2.5) * (seed as f64 + 1.0));
            let ours = Chol6::new(&m).expect("positive definite");
            let reference = m.cholesky().expect("positive definite");
            let x = ours.solve(&b);
            let xr = reference.solve(&b);
            assert!((x - xr).norm() <= 1e-10 * xr.norm(), "seed {seed}: solve");
            let (gain, schur) = ours.gain_and_schur(&u);
            let gr = reference.solve(&u);
            let sr = u.transpose() * gr;
            assert!((gain - gr).norm() <= 1e-10 * gr.norm(), "seed {seed}: gain");
            assert!(
                (schur - sr).norm() <= 1e-10 * sr.norm(),
                "seed {seed}: Schur"
            );
        }
        // Not positive definite: refused, as nalgebra refuses it.
        let mut m = spd(3);
        m[(4, 4)] = -1.0;
        assert!(Chol6::new(&m).is_none());
        assert!(m.cholesky().is_none());
    }
}
