//! The generalized-α scheme (Chung & Hulbert 1993) in the Lie-group form of
//! Arnold & Brüls (2007) and Brüls & Cardona (2010): the equations of motion
//! hold at t_{n+1}, a pseudo-acceleration `a` carries the α-weighting, and
//! rotations are updated on SO(3) by the exponential map.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::math::skew;

/// The scheme's coefficients for a spectral radius at infinite frequency ρ∞.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scheme {
    /// α_m, α_f, γ, β of Chung & Hulbert (1993), Eq 25 and 17–18.
    pub(crate) alpha_m: f64,
    pub(crate) alpha_f: f64,
    pub(crate) gamma: f64,
    pub(crate) beta: f64,
}

impl Scheme {
    /// Second order and unconditionally stable for ρ∞ ∈ [0, 1]; ρ∞ = 1 is the
    /// trapezoidal rule (no dissipation), ρ∞ = 0 annihilates the highest
    /// frequencies in one step.
    pub(crate) fn new(rho_inf: f64) -> Scheme {
        let r = rho_inf;
        let alpha_m = (2.0 * r - 1.0) / (r + 1.0);
        let alpha_f = r / (r + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        Scheme {
            alpha_m,
            alpha_f,
            gamma,
            beta,
        }
    }

    /// ∂a_{n+1}/∂v̇_{n+1}.
    pub(crate) fn da(&self) -> f64 {
        (1.0 - self.alpha_f) / (1.0 - self.alpha_m)
    }

    /// The pseudo-acceleration at n+1 from the true one at n+1 and the step's
    /// start: (1 − α_m)·a_{n+1} + α_m·a_n = (1 − α_f)·v̇_{n+1} + α_f·v̇_n.
    pub(crate) fn pseudo(&self, vdot1: f64, vdot0: f64, a0: f64) -> f64 {
        ((1.0 - self.alpha_f) * vdot1 + self.alpha_f * vdot0 - self.alpha_m * a0)
            / (1.0 - self.alpha_m)
    }

    /// Velocity at n+1: v_n + h·((1 − γ)·a_n + γ·a_{n+1}).
    pub(crate) fn velocity(&self, h: f64, v0: f64, a0: f64, a1: f64) -> f64 {
        v0 + h * ((1.0 - self.gamma) * a0 + self.gamma * a1)
    }

    /// The pseudo-acceleration a_n for a step of length `h` after one of
    /// `h_last`: a_n stands for v̇ at t_n + (α_m − α_f)·h (Arnold & Brüls
    /// 2007), so a change of the step moves it along v̇'s rate, taken from the
    /// true accelerations of the last two steps' ends.
    pub(crate) fn shifted(&self, a0: f64, vdot0: f64, vdot_prev: f64, h: f64, h_last: f64) -> f64 {
        a0 + (vdot0 - vdot_prev) * ((self.alpha_m - self.alpha_f) * (h - h_last) / h_last)
    }

    /// Increment over the step: h·v_n + h²·((½ − β)·a_n + β·a_{n+1}).
    pub(crate) fn increment(&self, h: f64, v0: f64, a0: f64, a1: f64) -> f64 {
        h * v0 + h * h * ((0.5 - self.beta) * a0 + self.beta * a1)
    }
}

/// Below this angle (rad) exp and log on SO(3) take their Taylor series to the
/// 8th order: the first term left out is below 1e-19 relative, under round-off.
const SERIES_RAD: f64 = 0.03;

/// exp([θ]×) as a unit quaternion: (cos ½φ, sin(½φ)/φ·θ), φ = |θ|. A step's
/// rotation increments and the tangent's differences are small angles, which
/// take the series (no sin or cos).
#[inline]
pub(crate) fn exp_so3(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    let p2 = theta.norm_squared();
    if p2 < SERIES_RAD * SERIES_RAD {
        let c = 1.0 - p2 / 8.0 * (1.0 - p2 / 48.0 * (1.0 - p2 / 120.0));
        let s = 0.5 * (1.0 - p2 / 24.0 * (1.0 - p2 / 80.0 * (1.0 - p2 / 168.0)));
        let v = theta * s;
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, v.x, v.y, v.z))
    } else {
        UnitQuaternion::from_scaled_axis(*theta)
    }
}

/// log of a unit quaternion with w ≥ 0 (the shorter way round) as a rotation
/// vector: 2·atan(|v|/w)·v/|v|, by its series for small angles.
#[inline]
pub(crate) fn log_so3(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = (q.w, q.imag());
    let s2 = v.norm_squared();
    if s2 < (0.5 * SERIES_RAD) * (0.5 * SERIES_RAD) && w > 0.0 {
        // 2·atan(t)/t·v/w with t = |v|/w.
        let t2 = s2 / (w * w);
        let f = 1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 / 9.0)));
        v * (2.0 * f / w)
    } else {
        q.scaled_axis()
    }
}

/// The tangent map of the exponential in the spatial (world) trivialisation:
/// d/dε exp(θ + ε·δ)·exp(θ)⁻¹ = [dexp(θ)·δ]×, with
/// dexp(θ) = I + (1 − cos φ)/φ²·[θ]× + (φ − sin φ)/φ³·[θ]×², φ = |θ|.
pub(crate) fn dexp(theta: &Vector3<f64>) -> Matrix3<f64> {
    let phi2 = theta.norm_squared();
    let s = skew(theta);
    let (a, b) = if phi2 < 1e-8 {
        // Series: 1/2 − φ²/24, 1/6 − φ²/120.
        (0.5 - phi2 / 24.0, 1.0 / 6.0 - phi2 / 120.0)
    } else {
        let phi = phi2.sqrt();
        ((1.0 - phi.cos()) / phi2, (phi - phi.sin()) / (phi2 * phi))
    };
    Matrix3::identity() + s * a + s * s * b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ρ∞ = 1 gives the trapezoidal rule (α_m = α_f = γ = ½, β = ¼); ρ∞ = 0
    /// gives Chung & Hulbert's α_m = −1, α_f = 0, γ = 3/2, β = 1.
    #[test]
    fn coefficients_are_chung_hulberts() {
        let s = Scheme::new(1.0);
        assert_eq!(
            (s.alpha_m, s.alpha_f, s.gamma, s.beta),
            (0.5, 0.5, 0.5, 0.25)
        );
        let s = Scheme::new(0.0);
        assert_eq!(
            (s.alpha_m, s.alpha_f, s.gamma, s.beta),
            (-1.0, 0.0, 1.5, 1.0)
        );
    }

    /// One step of a linear oscillator ẍ = −ω²x, the algorithmic amplification
    /// matrix's spectral radius: 1 at ρ∞ = 1 for every ωh, and ρ∞ in the limit
    /// ωh → ∞ (Chung & Hulbert's design); the period error at ωh = 0.1 is the
    /// second-order (ωh)²/12-like value, below 0.1 %.
    #[test]
    fn oscillator_spectral_radius_and_period() {
        let step = |s: &Scheme, wh: f64, st: [f64; 3]| -> [f64; 3] {
            // st = (x, v, a) with h = 1, ω = wh; solve the linear step for v̇₁.
            let (h, w2) = (1.0, wh * wh);
            let [x0, v0, a0] = st;
            let vd0 = -w2 * x0;
            // x₁ = x0 + h v0 + h²((½−β)a0 + β a1), a1 = pseudo(vd1): linear in vd1.
            let a1 = |vd1: f64| s.pseudo(vd1, vd0, a0);
            let x1 = |vd1: f64| x0 + s.increment(h, v0, a0, a1(vd1));
            // vd1 + w2·x1(vd1) = 0, linear: vd1 = −w2·x1(0) / (1 + w2·β·da·h²).
            let vd1 = -w2 * x1(0.0) / (1.0 + w2 * s.beta * s.da() * h * h);
            let a = a1(vd1);
            [x1(vd1), s.velocity(h, v0, a0, a), a]
        };
        for (rho, wh, want) in [
            (1.0, 0.5, 1.0),
            (1.0, 50.0, 1.0),
            (0.5, 1e6, 0.5),
            (0.0, 1e6, 0.0),
        ] {
            let s = Scheme::new(rho);
            // The amplification matrix, column by column, and its spectral radius.
            let mut amp = nalgebra::Matrix3::zeros();
            for j in 0..3 {
                let mut e = [0.0; 3];
                e[j] = 1.0;
                let out = step(&s, wh, e);
                for i in 0..3 {
                    amp[(i, j)] = out[i];
                }
            }
            let r = amp
                .complex_eigenvalues()
                .iter()
                .map(|l| l.norm())
                .fold(0.0, f64::max);
            assert!(
                (r - want).abs() < 1e-3,
                "ρ∞ {rho} ωh {wh}: spectral radius {r}"
            );
        }
        // Period at ωh = 0.1: zero crossings over many cycles.
        let s = Scheme::new(0.8);
        let wh = 0.1;
        let mut st = [1.0, 0.0, -wh * wh];
        let (mut last, mut crossings, mut first, mut t_last) = (1.0, 0, 0.0, 0.0);
        for k in 1..20_000 {
            st = step(&s, wh, st);
            if st[0] * last < 0.0 {
                let t = k as f64 - st[0] / (st[0] - last);
                if crossings == 0 {
                    first = t;
                }
                t_last = t;
                crossings += 1;
            }
            last = st[0];
        }
        let period = 2.0 * (t_last - first) / (crossings - 1) as f64;
        let exact = 2.0 * std::f64::consts::PI / wh;
        assert!(
            (period / exact - 1.0).abs() < 1e-3,
            "period {period} vs {exact}"
        );
    }

    /// exp and log against nalgebra's (sin, cos, atan2) from 1e-12 rad to
    /// near π, either side of the series' threshold: within 4e-16 relative.
    #[test]
    fn exp_and_log_match_the_closed_forms() {
        let axis = Vector3::new(0.3, -0.8, 0.5).normalize();
        for phi in [1e-12, 1e-7, 1e-4, 0.0149, 0.0151, 0.0299, 0.0301, 0.5, 3.1] {
            let theta = axis * phi;
            let (q, r) = (exp_so3(&theta), UnitQuaternion::from_scaled_axis(theta));
            let dq = (q.into_inner() - r.into_inner()).norm();
            assert!(dq < 4e-16, "exp at {phi}: {dq:e}");
            let back = log_so3(&r);
            let rel = (back - theta).norm() / phi;
            assert!(rel < 4e-15, "log at {phi}: {rel:e}");
            let rel = (log_so3(&r) - r.scaled_axis()).norm() / phi;
            assert!(rel < 4e-15, "log against nalgebra's at {phi}: {rel:e}");
        }
    }

    /// dexp against the derivative of the exponential by central differences.
    #[test]
    fn dexp_is_the_exponentials_tangent() {
        let theta = Vector3::new(0.3, -0.7, 0.2);
        let d = dexp(&theta);
        let eps = 1e-6;
        for i in 0..3 {
            let mut e = Vector3::zeros();
            e[i] = eps;
            let rp = exp_so3(&(theta + e)) * exp_so3(&theta).inverse();
            let rm = exp_so3(&(theta - e)) * exp_so3(&theta).inverse();
            let col = (rp.scaled_axis() - rm.scaled_axis()) / (2.0 * eps);
            assert!(
                (col - d.column(i)).norm() < 1e-8,
                "column {i}: {col} vs {}",
                d.column(i)
            );
        }
    }

    /// An oscillator ẍ = −x stepped with lengths alternating H and H/4 (a
    /// controlled step's changes), against cos t at t = 10: the error falls as
    /// H² with the pseudo-acceleration shifted at each change, and does not
    /// without (Arnold & Brüls's time offset (α_m − α_f)·h left stale).
    #[test]
    fn alternating_steps_stay_second_order_with_the_shift() {
        let s = Scheme::new(0.8);
        let error = |big: f64, shift: bool| {
            let (mut x, mut v) = (1.0, 0.0);
            let (mut vd, mut a, mut vd_prev, mut h_last) = (-1.0, -1.0, -1.0, 0.0_f64);
            let pairs = (10.0 / (1.25 * big)).round() as usize;
            for k in 0..2 * pairs {
                let h = if k % 2 == 0 { big } else { big / 4.0 };
                if shift && h_last > 0.0 {
                    a = s.shifted(a, vd, vd_prev, h, h_last);
                }
                // v̇₁ = −x₁ with x₁ linear in v̇₁.
                let x_of = |vd1: f64| x + s.increment(h, v, a, s.pseudo(vd1, vd, a));
                let vd1 = -x_of(0.0) / (1.0 + s.beta * s.da() * h * h);
                let a1 = s.pseudo(vd1, vd, a);
                (x, v) = (x_of(vd1), s.velocity(h, v, a, a1));
                (vd_prev, vd, a, h_last) = (vd, vd1, a1, h);
            }
            (x - 10.0_f64.cos()).abs()
        };
        let order = |shift: bool| (error(0.05, shift) / error(0.025, shift)).log2();
        let (with, without) = (order(true), order(false));
        eprintln!(
            "alternating steps: error at H 0.05 / 0.025 with the shift {:.2e} / {:.2e} (order \
             {with:.2}), without {:.2e} / {:.2e} (order {without:.2})",
            error(0.05, true),
            error(0.025, true),
            error(0.05, false),
            error(0.025, false)
        );
        assert!(with > 1.8, "order with the shift {with:.2}");
        // Measured: 2.00 with it; without, the error stalls near 6e-4 (0.3).
        assert!(without < 1.5, "order without it {without:.2}");
    }
}
