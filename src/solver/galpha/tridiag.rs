//! A block-tridiagonal system of 6×6 blocks, not necessarily symmetric (a
//! bushing's tangent is not: its axis turns with the upper body only), factored
//! once by block LU (the Thomas algorithm) and solved for many right-hand sides:
//! modified Newton reuses the factors.

use nalgebra::{Matrix2, Matrix6, Vector2, Vector6};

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

/// The most scalar unknowns a border holds: the sheave's spin and the drum's.
pub(crate) const MAX_SCALARS: usize = 2;

/// Scalar unknowns coupled to the blocks (the wheel's spin, the drum's):
/// their columns `cols[j]` (∂ of each block row by unknown j), rows `rows[j]`
/// (its equation's ∂ by each block's unknowns) and the dense `corner`,
/// solved by the Schur complement on the factored blocks A:
/// [[A, C], [Rᵀ, D]]. Fixed-size: the corner beyond the scalars in use is the
/// identity, so nothing is allocated per factorisation or solve.
#[derive(Debug, Clone)]
pub(crate) struct Border {
    pub(crate) cols: Vec<Vec<Vector6<f64>>>,
    pub(crate) rows: Vec<Vec<Vector6<f64>>>,
    pub(crate) corner: Matrix2<f64>,
    /// A⁻¹·C, and the factors of D − Rᵀ·A⁻¹·C.
    z: Vec<Vec<Vector6<f64>>>,
    schur: Option<nalgebra::LU<f64, nalgebra::U2, nalgebra::U2>>,
}

impl Border {
    /// `m` (at most [`MAX_SCALARS`]) scalar unknowns beside `n` blocks.
    pub(crate) fn new(n: usize, m: usize) -> Border {
        assert!(m <= MAX_SCALARS, "{m} scalar unknowns");
        let mut b = Border {
            cols: vec![vec![Vector6::zeros(); n]; m],
            rows: vec![vec![Vector6::zeros(); n]; m],
            corner: Matrix2::zeros(),
            z: vec![vec![Vector6::zeros(); n]; m],
            schur: None,
        };
        b.clear();
        b
    }

    pub(crate) fn clear(&mut self) {
        for c in self.cols.iter_mut().chain(self.rows.iter_mut()) {
            c.fill(Vector6::zeros());
        }
        self.corner = Matrix2::identity();
        for j in 0..self.cols.len() {
            self.corner[(j, j)] = 0.0;
        }
    }

    /// Factors the border on the factored blocks `a`; false if singular.
    pub(crate) fn factor(&mut self, a: &BlockTridiag) -> bool {
        for (z, c) in self.z.iter_mut().zip(&self.cols) {
            z.copy_from_slice(c);
            a.solve(z);
        }
        let mut s = self.corner;
        for (i, r) in self.rows.iter().enumerate() {
            for (j, z) in self.z.iter().enumerate() {
                s[(i, j)] -= r.iter().zip(z).map(|(r, z)| r.dot(z)).sum::<f64>();
            }
        }
        if s.iter().any(|x| !x.is_finite()) {
            return false;
        }
        let lu = s.lu();
        let ok = lu.is_invertible();
        self.schur = Some(lu);
        ok
    }

    /// Solves for the blocks' right-hand side `rhs` and the scalars' `rs`, in
    /// place.
    pub(crate) fn solve(&self, a: &BlockTridiag, rhs: &mut [Vector6<f64>], rs: &mut [f64]) {
        a.solve(rhs);
        let mut b = Vector2::zeros();
        for (i, r) in self.rows.iter().enumerate() {
            b[i] = rs[i] - r.iter().zip(rhs.iter()).map(|(r, y)| r.dot(y)).sum::<f64>();
        }
        let s = self
            .schur
            .as_ref()
            .and_then(|lu| lu.solve(&b))
            .unwrap_or_else(|| Vector2::repeat(f64::NAN));
        for (j, z) in self.z.iter().enumerate() {
            for (x, zk) in rhs.iter_mut().zip(z) {
                *x -= zk * s[j];
            }
        }
        rs.copy_from_slice(&s.as_slice()[..rs.len()]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic stream in [−1, 1).
    fn stream(seed: f64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x = (x * 7919.0 + 0.618_f64).fract();
            x * 2.0 - 1.0
        }
    }

    /// A non-symmetric, diagonally dominant system of `n` blocks.
    fn random(n: usize, rnd: &mut impl FnMut() -> f64) -> BlockTridiag {
        let mut t = BlockTridiag::new(n);
        for k in 0..n {
            t.diag[k] = Matrix6::from_fn(|_, _| rnd()) + Matrix6::identity() * 20.0;
            if k + 1 < n {
                t.upper[k] = Matrix6::from_fn(|_, _| rnd());
                t.lower[k] = Matrix6::from_fn(|_, _| rnd());
            }
        }
        t
    }

    /// The blocks assembled into a dense matrix with `extra` more rows and
    /// columns (zero).
    fn dense(t: &BlockTridiag, extra: usize) -> nalgebra::DMatrix<f64> {
        let n = t.diag.len();
        let mut d = nalgebra::DMatrix::zeros(6 * n + extra, 6 * n + extra);
        for k in 0..n {
            d.view_mut((6 * k, 6 * k), (6, 6)).copy_from(&t.diag[k]);
            if k + 1 < n {
                d.view_mut((6 * k, 6 * k + 6), (6, 6))
                    .copy_from(&t.upper[k]);
                d.view_mut((6 * k + 6, 6 * k), (6, 6))
                    .copy_from(&t.lower[k]);
            }
        }
        d
    }

    fn stacked(b: &[Vector6<f64>], extra: &[f64]) -> nalgebra::DVector<f64> {
        let mut v = nalgebra::DVector::zeros(6 * b.len() + extra.len());
        for (k, bk) in b.iter().enumerate() {
            v.rows_mut(6 * k, 6).copy_from(bk);
        }
        for (i, e) in extra.iter().enumerate() {
            v[6 * b.len() + i] = *e;
        }
        v
    }

    /// Against nalgebra's dense LU on the assembled matrix: a non-symmetric,
    /// diagonally dominant system of 5 blocks, to round-off.
    #[test]
    fn matches_dense_lu() {
        let mut rnd = stream(0.37);
        let n = 5;
        let mut t = random(n, &mut rnd);
        let b: Vec<Vector6<f64>> = (0..n).map(|_| Vector6::from_fn(|_, _| rnd())).collect();
        let want = dense(&t, 0)
            .lu()
            .solve(&stacked(&b, &[]))
            .expect("invertible");
        t.factor_from(0).expect("invertible");
        let mut got = b.clone();
        t.solve(&mut got);
        for (k, g) in got.iter().enumerate() {
            let w = want.rows(6 * k, 6);
            assert!((g - w).norm() < 1e-12 * (1.0 + w.norm()), "block {k}");
        }
    }

    /// The bordered system [[A, C], [Rᵀ, D]] with one and two scalar unknowns
    /// against nalgebra's dense LU on the assembled matrix, to round-off.
    #[test]
    fn border_matches_dense_lu() {
        for ms in 1..=MAX_SCALARS {
            let mut rnd = stream(0.21);
            let n = 4;
            let mut t = random(n, &mut rnd);
            let mut b = Border::new(n, ms);
            for j in 0..ms {
                for k in 0..n {
                    b.cols[j][k] = Vector6::from_fn(|_, _| rnd());
                    b.rows[j][k] = Vector6::from_fn(|_, _| rnd());
                }
            }
            for i in 0..ms {
                for j in 0..ms {
                    b.corner[(i, j)] = if i == j { 15.0 } else { rnd() };
                }
            }
            let mut d = dense(&t, ms);
            for j in 0..ms {
                for k in 0..n {
                    d.view_mut((6 * k, 6 * n + j), (6, 1))
                        .copy_from(&b.cols[j][k]);
                    d.view_mut((6 * n + j, 6 * k), (1, 6))
                        .copy_from(&b.rows[j][k].transpose());
                }
            }
            d.view_mut((6 * n, 6 * n), (ms, ms))
                .copy_from(&b.corner.view((0, 0), (ms, ms)));
            let rhs: Vec<Vector6<f64>> = (0..n).map(|_| Vector6::from_fn(|_, _| rnd())).collect();
            let rs: Vec<f64> = (0..ms).map(|_| rnd()).collect();
            let want = d.lu().solve(&stacked(&rhs, &rs)).expect("invertible");
            t.factor_from(0).expect("invertible");
            assert!(b.factor(&t));
            let (mut got, mut s) = (rhs.clone(), rs.clone());
            b.solve(&t, &mut got, &mut s);
            for (k, g) in got.iter().enumerate() {
                let w = want.rows(6 * k, 6);
                assert!((g - w).norm() < 1e-12 * (1.0 + w.norm()), "{ms}: block {k}");
            }
            for j in 0..ms {
                let w = want[6 * n + j];
                assert!(
                    (s[j] - w).abs() < 1e-12 * (1.0 + w.abs()),
                    "{ms}: scalar {j}"
                );
            }
        }
    }
}
