//! Most probable maxima (MPM) over a reference duration: from the Rayleigh
//! distribution of a narrow-band Gaussian process, and from Gumbel and
//! 3-parameter Weibull distributions fitted to the peaks (DNV-RP-C205 §3.5,
//! DNV-RP-H103 §3). Each function returns the figure or why it is undefined.

/// Fewest peaks a distribution is fitted to.
pub const MIN_PEAKS: usize = 10;

/// Rayleigh MPM over `duration_s` of a narrow-band Gaussian process with mean
/// `mean`, standard deviation `std` and zero-up-crossing period `tz_s`:
/// mean + σ·√(2 ln N), N = D / Tz the number of cycles in D (DNV-RP-C205 §3.5).
pub fn rayleigh_mpm(mean: f64, std: f64, tz_s: f64, duration_s: f64) -> Result<f64, String> {
    if !(std > 0.0) {
        return Err("the record has no variance".into());
    }
    let n = duration_s / tz_s;
    if !(n > 1.0) {
        return Err(format!(
            "the reference duration {duration_s} s is not longer than Tz = {tz_s:.3} s"
        ));
    }
    Ok(mean + std * (2.0 * n.ln()).sqrt())
}

/// A Gumbel distribution F(x) = exp(−exp(−(x − μ)/β)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gumbel {
    /// Location μ.
    pub location: f64,
    /// Scale β (> 0).
    pub scale: f64,
}

impl Gumbel {
    /// Maximum-likelihood fit to `x` (at least [`MIN_PEAKS`] values, not all
    /// equal): β solves β = x̄ − Σxᵢe^(−xᵢ/β) / Σe^(−xᵢ/β) (Newton from the
    /// moment estimate, the left side minus the right being increasing in β),
    /// then μ = −β ln(Σe^(−xᵢ/β)/n). Asymptotic standard errors (Fisher
    /// information): sd(μ̂) = 1.0529 β/√n, sd(β̂) = 0.7797 β/√n.
    pub fn fit_ml(x: &[f64]) -> Result<Gumbel, String> {
        let (n, mean, std) = moments_check(x)?;
        let x0 = x.iter().cloned().fold(f64::INFINITY, f64::min);
        // Weights shifted by the smallest value so none overflows.
        let wsum = |b: f64| -> (f64, f64, f64) {
            let (mut s, mut sx, mut sxx) = (0.0, 0.0, 0.0);
            for &xi in x {
                let w = (-(xi - x0) / b).exp();
                s += w;
                sx += w * xi;
                sxx += w * xi * xi;
            }
            (s, sx / s, sxx / s - (sx / s).powi(2))
        };
        let mut b = std * 6f64.sqrt() / std::f64::consts::PI;
        for _ in 0..100 {
            let (_, ew, varw) = wsum(b);
            let g = b - mean + ew;
            let step = g / (1.0 + varw / (b * b));
            // Newton, kept positive.
            let next = if b - step > 0.0 { b - step } else { b / 2.0 };
            let done = (next - b).abs() <= 1e-12 * b;
            b = next;
            if done {
                break;
            }
        }
        let (s, _, _) = wsum(b);
        Ok(Gumbel {
            location: x0 - b * (s / n).ln(),
            scale: b,
        })
    }

    /// The mode of the largest of `count` independent values: μ + β ln(count)
    /// (the largest is Gumbel with the same β, its location moved by β ln count).
    pub fn mpm(&self, count: f64) -> f64 {
        self.location + self.scale * count.ln()
    }
}

/// A 3-parameter Weibull distribution F(x) = 1 − exp(−((x − γ)/α)^k), x ≥ γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weibull3 {
    /// Location γ.
    pub location: f64,
    /// Scale α (> 0).
    pub scale: f64,
    /// Shape k (> 0).
    pub shape: f64,
}

/// Shapes the moment fit searches: skewness 6.6 down to −0.87.
const SHAPE_RANGE: (f64, f64) = (0.5, 20.0);

impl Weibull3 {
    /// Method-of-moments fit to `x` (at least [`MIN_PEAKS`] values, not all
    /// equal): the shape k from the sample skewness (the Weibull's skewness
    /// depends on k alone and falls as k grows; bisection over
    /// [`SHAPE_RANGE`]), then α = s / √(Γ(1+2/k) − Γ(1+1/k)²) and
    /// γ = x̄ − α Γ(1+1/k). Population moments (divisor n).
    pub fn fit_moments(x: &[f64]) -> Result<Weibull3, String> {
        let (n, mean, std) = moments_check(x)?;
        let skew = x.iter().map(|v| ((v - mean) / std).powi(3)).sum::<f64>() / n;
        let (mut lo, mut hi) = SHAPE_RANGE;
        if skew > weibull_skewness(lo) || skew < weibull_skewness(hi) {
            return Err(format!(
                "the peaks' skewness {skew:.3} is outside that of a Weibull with shape {lo} to {hi}"
            ));
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if weibull_skewness(mid) > skew {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let k = 0.5 * (lo + hi);
        let (g1, g2) = (gamma(1.0 + 1.0 / k), gamma(1.0 + 2.0 / k));
        let scale = std / (g2 - g1 * g1).sqrt();
        Ok(Weibull3 {
            location: mean - scale * g1,
            scale,
            shape: k,
        })
    }

    /// The value exceeded once in `count` values, 1 − F(x) = 1/count:
    /// γ + α (ln count)^(1/k), the most probable largest of `count` values.
    pub fn mpm(&self, count: f64) -> f64 {
        self.location + self.scale * count.ln().powf(1.0 / self.shape)
    }
}

/// Skewness of a Weibull of shape k.
fn weibull_skewness(k: f64) -> f64 {
    let g = |i: f64| gamma(1.0 + i / k);
    let (g1, g2, g3) = (g(1.0), g(2.0), g(3.0));
    (g3 - 3.0 * g1 * g2 + 2.0 * g1.powi(3)) / (g2 - g1 * g1).powf(1.5)
}

/// Count, mean and (population) standard deviation of `x`, or why no
/// distribution can be fitted to it.
fn moments_check(x: &[f64]) -> Result<(f64, f64, f64), String> {
    if x.len() < MIN_PEAKS {
        return Err(format!(
            "{} peaks; at least {MIN_PEAKS} are needed for a fit",
            x.len()
        ));
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    if !(std > 1e-12 * mean.abs().max(1e-300)) {
        return Err("the peaks are all equal".into());
    }
    Ok((n, mean, std))
}

/// Γ(x) for x > 0 (Lanczos, g = 7, nine terms: relative error below 1e-13
/// over the range used here).
pub fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection.
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Gumbel as GumbelDist, Weibull};

    /// Γ at points with closed forms: Γ(n) = (n−1)!, Γ(1/2) = √π, Γ(3/2) = √π/2.
    #[test]
    fn gamma_closed_forms() {
        let pi = std::f64::consts::PI;
        for (x, g) in [
            (1.0, 1.0),
            (5.0, 24.0),
            (0.5, pi.sqrt()),
            (1.5, pi.sqrt() / 2.0),
        ] {
            assert!((gamma(x) / g - 1.0).abs() < 1e-12, "Γ({x}) = {}", gamma(x));
        }
        // Rayleigh (k = 2) skewness 2√π(π − 3)/(4 − π)^1.5 = 0.631110657818937.
        assert!((weibull_skewness(2.0) - 0.631_110_657_818_937).abs() < 1e-10);
    }

    /// ML fit of 2000 draws from Gumbel(μ = 100, β = 5), seeded: each
    /// parameter within its 99 % confidence interval, ±2.576 × the asymptotic
    /// standard error of the ML estimator (sd(μ̂) = 1.0529 β/√n, sd(β̂) =
    /// 0.7797 β/√n, from the Fisher information of the Gumbel). Also over 40
    /// independent seeds: the mean estimate within the 99 % interval of a mean.
    #[test]
    fn gumbel_fit_within_its_confidence_interval() {
        let (mu, beta, n) = (100.0, 5.0, 2000usize);
        let draw = |seed: u64| -> Vec<f64> {
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
            let d = GumbelDist::new(mu, beta).unwrap();
            (0..n).map(|_| d.sample(&mut rng)).collect()
        };
        let (sd_mu, sd_beta) = (
            1.0529 * beta / (n as f64).sqrt(),
            0.7797 * beta / (n as f64).sqrt(),
        );
        let g = Gumbel::fit_ml(&draw(19)).unwrap();
        assert!((g.location - mu).abs() < 2.576 * sd_mu, "{g:?}");
        assert!((g.scale - beta).abs() < 2.576 * sd_beta, "{g:?}");
        let fits: Vec<Gumbel> = (0..40)
            .map(|s| Gumbel::fit_ml(&draw(1000 + s)).unwrap())
            .collect();
        let m = |f: fn(&Gumbel) -> f64| fits.iter().map(f).sum::<f64>() / 40.0;
        assert!((m(|g| g.location) - mu).abs() < 2.576 * sd_mu / 40f64.sqrt());
        assert!((m(|g| g.scale) - beta).abs() < 2.576 * sd_beta / 40f64.sqrt());
        // The MPM of the largest of N is the Gumbel's own location moved by β ln N.
        assert!((g.mpm(1000.0) - (g.location + g.scale * 1000f64.ln())).abs() < 1e-9);
    }

    /// Moment fit of draws from a 3-parameter Weibull (γ = 50, α = 10, k = 1.8),
    /// seeded: over 40 independent samples of 5000 each, the mean of each
    /// estimate (and of the 1-in-10⁴ value γ + α (ln 10⁴)^(1/k)) lies within
    /// the 99 % confidence interval of a mean, ±2.576 × the spread of the
    /// estimates / √40 (no closed-form standard error for moment estimates
    /// of a Weibull, so the spread is measured), and each single fit's shape
    /// within 15 % of the true one.
    #[test]
    fn weibull_fit_within_its_confidence_interval() {
        let (gamma0, alpha, k) = (50.0, 10.0, 1.8);
        let truth = Weibull3 {
            location: gamma0,
            scale: alpha,
            shape: k,
        };
        let fits: Vec<Weibull3> = (0..40)
            .map(|s| {
                let mut rng = rand::rngs::StdRng::seed_from_u64(500 + s);
                let d = Weibull::new(alpha, k).unwrap();
                let x: Vec<f64> = (0..5000).map(|_| gamma0 + d.sample(&mut rng)).collect();
                Weibull3::fit_moments(&x).unwrap()
            })
            .collect();
        for f in &fits {
            assert!((f.shape / k - 1.0).abs() < 0.15, "{f:?}");
        }
        let check = |name: &str, f: &dyn Fn(&Weibull3) -> f64| {
            let v: Vec<f64> = fits.iter().map(f).collect();
            let m = v.iter().sum::<f64>() / 40.0;
            let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 39.0).sqrt();
            let t = f(&truth);
            assert!(
                (m - t).abs() < 2.576 * s / 40f64.sqrt(),
                "{name}: mean {m}, true {t}, sd {s}"
            );
        };
        check("location", &|w| w.location);
        check("scale", &|w| w.scale);
        check("shape", &|w| w.shape);
        check("1-in-10^4 value", &|w| w.mpm(1e4));
    }

    /// Peaks of a Rayleigh distribution are a Weibull with k = 2: the moment
    /// fit's MPM then equals the Rayleigh formula mean + σ√(2 ln N).
    #[test]
    fn weibull_of_rayleigh_peaks_matches_rayleigh() {
        let w = Weibull3 {
            location: 3.0,
            scale: 2f64.sqrt() * 1.5,
            shape: 2.0,
        };
        let r = rayleigh_mpm(3.0, 1.5, 1.0, 1e4).unwrap();
        assert!((w.mpm(1e4) - r).abs() < 1e-12);
    }

    #[test]
    fn undefined_figures_say_why() {
        assert!(
            rayleigh_mpm(1.0, 0.0, 5.0, 100.0)
                .unwrap_err()
                .contains("variance")
        );
        assert!(rayleigh_mpm(1.0, 1.0, 200.0, 100.0).is_err());
        assert!(Gumbel::fit_ml(&[1.0; 5]).unwrap_err().contains("5 peaks"));
        assert!(
            Weibull3::fit_moments(&[2.0; 20])
                .unwrap_err()
                .contains("equal")
        );
    }
}
