//! A block-tridiagonal system of 6×6 blocks, not necessarily symmetric (a
//! bushing's tangent is not: its axis turns with the upper body only), factored
//! once by block LU (the Thomas algorithm) and solved for many right-hand sides:
//! modified Newton reuses the factors.

use nalgebra::{Matrix6, Vector6};

/// The blocks: `diag[k]`, `upper[k]` (row k, column k + 1) and `lower[k]`
/// (row k + 1, column k).
#[derive(Debug, Clone)]
pub(crate) struct BlockTridiag {
    pub(crate) diag: Vec<Matrix6<f64>>,
    pub(crate) upper: Vec<Matrix6<f64>>,
    pub(crate) lower: Vec<Matrix6<f64>>,
    /// Factors: the inverse of each eliminated pivot block (by LU with partial
    /// pivoting; a solve is then one product) and D′⁻¹·U.
    pivots: Vec<Matrix6<f64>>,
    gain: Vec<Matrix6<f64>>,
}

impl BlockTridiag {
    pub(crate) fn new(n: usize) -> BlockTridiag {
        BlockTridiag {
            diag: vec![Matrix6::zeros(); n],
            upper: vec![Matrix6::zeros(); n.saturating_sub(1)],
            lower: vec![Matrix6::zeros(); n.saturating_sub(1)],
            pivots: vec![Matrix6::zeros(); n],
            gain: vec![Matrix6::zeros(); n.saturating_sub(1)],
        }
    }

    /// Zeroes the blocks.
    pub(crate) fn clear(&mut self) {
        self.diag.fill(Matrix6::zeros());
        self.upper.fill(Matrix6::zeros());
        self.lower.fill(Matrix6::zeros());
    }

    /// Factors the blocks (D′ₖ = Dₖ − Lₖ₋₁·D′ₖ₋₁⁻¹·Uₖ₋₁) from block row
    /// `start` on, the rows above it (blocks and factors) unchanged since the
    /// last factorisation (0: all). An error is the index of a singular pivot.
    pub(crate) fn factor_from(&mut self, start: usize) -> Result<(), usize> {
        let n = self.diag.len();
        for k in start..n {
            let mut d = self.diag[k];
            if k > 0 {
                d -= self.lower[k - 1] * self.gain[k - 1];
            }
            if d.iter().any(|x| !x.is_finite()) {
                return Err(k);
            }
            let inv = d.lu().try_inverse().ok_or(k)?;
            if k + 1 < n {
                self.gain[k] = inv * self.upper[k];
            }
            self.pivots[k] = inv;
        }
        Ok(())
    }

    /// Solves the factored system for `rhs`, in place.
    pub(crate) fn solve(&self, rhs: &mut [Vector6<f64>]) {
        let n = rhs.len();
        for k in 0..n {
            if k > 0 {
                let prev = rhs[k - 1];
                rhs[k] -= self.lower[k - 1] * prev;
            }
            rhs[k] = self.pivots[k] * rhs[k];
        }
        for k in (0..n.saturating_sub(1)).rev() {
            let next = rhs[k + 1];
            rhs[k] -= self.gain[k] * next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against nalgebra's dense LU on the assembled matrix: a non-symmetric,
    /// diagonally dominant system of 5 blocks, to round-off.
    #[test]
    fn matches_dense_lu() {
        let n = 5;
        let mut x = 0.37;
        let mut rnd = || {
            x = (x * 7919.0 + 0.618_f64).fract();
            x * 2.0 - 1.0
        };
        let mut t = BlockTridiag::new(n);
        for k in 0..n {
            t.diag[k] = Matrix6::from_fn(|_, _| rnd()) + Matrix6::identity() * 20.0;
            if k + 1 < n {
                t.upper[k] = Matrix6::from_fn(|_, _| rnd());
                t.lower[k] = Matrix6::from_fn(|_, _| rnd());
            }
        }
        let mut dense = nalgebra::DMatrix::zeros(6 * n, 6 * n);
        for k in 0..n {
            dense.view_mut((6 * k, 6 * k), (6, 6)).copy_from(&t.diag[k]);
            if k + 1 < n {
                dense
                    .view_mut((6 * k, 6 * k + 6), (6, 6))
                    .copy_from(&t.upper[k]);
                dense
                    .view_mut((6 * k + 6, 6 * k), (6, 6))
                    .copy_from(&t.lower[k]);
            }
        }
        let b: Vec<Vector6<f64>> = (0..n).map(|_| Vector6::from_fn(|_, _| rnd())).collect();
        let mut db = nalgebra::DVector::zeros(6 * n);
        for k in 0..n {
            db.rows_mut(6 * k, 6).copy_from(&b[k]);
        }
        let want = dense.lu().solve(&db).expect("invertible");
        t.factor_from(0).expect("invertible");
        let mut got = b.clone();
        t.solve(&mut got);
        for k in 0..n {
            let w = want.rows(6 * k, 6);
            assert!((got[k] - w).norm() < 1e-12 * (1.0 + w.norm()), "block {k}");
        }
    }
}
