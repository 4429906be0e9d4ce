//! Window statistics against closed forms.

use rand::{Rng, SeedableRng};

use super::*;

/// A narrow-band Gaussian record: 100 sines of equal amplitude at equally
/// spaced frequencies over ±5 % of ω₀ = 2π/8 rad/s, seeded random phases,
/// sampled at 0.1 s over one period of the sum (2π/Δω), so the sample variance
/// is the spectral m₀ exactly. Returns (t, x, m₀, Tz from the spectrum,
/// 2π√(m₀/m₂): Rice's mean up-crossing period).
fn narrow_band(mean: f64, sigma: f64) -> (Vec<f64>, Vec<f64>, f64, f64) {
    let m = 100;
    let w0 = 2.0 * std::f64::consts::PI / 8.0;
    let (lo, hi) = (0.95 * w0, 1.05 * w0);
    let dw = (hi - lo) / m as f64;
    let w: Vec<f64> = (0..m).map(|i| lo + (i as f64 + 0.5) * dw).collect();
    let a = sigma * (2.0 / m as f64).sqrt();
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let phase: Vec<f64> = (0..m)
        .map(|_| rng.random_range(0.0..2.0 * std::f64::consts::PI))
        .collect();
    let period = 2.0 * std::f64::consts::PI / dw;
    let n = (period / 0.1).round() as usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
    let x = t
        .iter()
        .map(|t| {
            mean + w
                .iter()
                .zip(&phase)
                .map(|(w, p)| a * (w * t + p).cos())
                .sum::<f64>()
        })
        .collect();
    let m0 = w.len() as f64 * a * a / 2.0;
    let m2 = w.iter().map(|w| a * a / 2.0 * w * w).sum::<f64>();
    (t, x, m0, 2.0 * std::f64::consts::PI * (m0 / m2).sqrt())
}

/// The test: the Rayleigh MPM over 3 h of a narrow-band Gaussian record
/// (Tz and σ estimated from the record) within 2 % of the closed form
/// mean + σ√(2 ln(D/Tz)) with σ and Tz from the spectrum (the 2 % taken on the
/// excursion above the mean, the stricter reading). Tz from the up-crossings
/// within 3 % of Rice's 2π√(m₀/m₂): about 1000 cycles, and crossings of a
/// narrow band are regular, so the estimate's scatter is well under that. The
/// peaks of a narrow-band process are Rayleigh, a Weibull of shape 2: the
/// moment fit's shape within 0.3 (skewness of ~1000 peaks scatters by ≈ 0.1)
/// and its MPM within 5 % of the closed form.
#[test]
fn rayleigh_mpm_of_narrow_band_record() {
    let (mean, sigma) = (10.0, 2.0);
    let (t, x, m0, tz) = narrow_band(mean, sigma);
    let d = 10_800.0;
    let s = window_stats(&t, &x, "m", d).unwrap();
    assert!(
        (s.std - m0.sqrt()).abs() < 1e-6 * sigma,
        "{} vs {}",
        s.std,
        m0.sqrt()
    );
    let tz_rec = s.tz_s.unwrap();
    assert!((tz_rec / tz - 1.0).abs() < 0.03, "Tz {tz_rec} vs {tz}");
    let closed = sigma * (2.0 * (d / tz).ln()).sqrt();
    let got = s.mpm_rayleigh.mpm.unwrap() - mean;
    assert!((got / closed - 1.0).abs() < 0.02, "{got} vs {closed}");
    let k = s.mpm_weibull_3p.parameters["shape"];
    assert!((k - 2.0).abs() < 0.3, "shape {k}");
    let w = s.mpm_weibull_3p.mpm.unwrap() - mean;
    assert!((w / closed - 1.0).abs() < 0.05, "Weibull {w} vs {closed}");
    // The Gumbel fitted to Rayleigh peaks by ML tends, for many peaks, to the
    // Gumbel nearest the Rayleigh (the ML equations with expectations over
    // the Rayleigh law, integrated here): its MPM within 5 % of that limit's
    // (~1000 peaks), and above the Rayleigh closed form (its exponential tail
    // is heavier: the upper bound docs/statistics.md calls it).
    let limit = gumbel_ml_limit_on_rayleigh(sigma, d / tz);
    let g = s.mpm_gumbel.mpm.unwrap() - mean;
    assert!(
        (g / limit - 1.0).abs() < 0.05,
        "Gumbel {g} vs its limit {limit}"
    );
    assert!(g > closed, "Gumbel {g} not above the Rayleigh {closed}");
    assert_eq!(s.peaks + 1, s.mean_upcrossings);
}

/// The MPM over `n` peaks of the Gumbel that maximum likelihood fits to
/// infinitely many Rayleigh(σ) peaks: β solves β = E[x] − E[x·e^(−x/β)]/E[e^(−x/β)],
/// μ = −β ln E[e^(−x/β)], expectations by the trapezoidal rule over 0–12σ.
fn gumbel_ml_limit_on_rayleigh(sigma: f64, n: f64) -> f64 {
    let e = |g: &dyn Fn(f64) -> f64| {
        let (m, top) = (20_000, 12.0 * sigma);
        let h = top / m as f64;
        (0..=m)
            .map(|i| {
                let x = i as f64 * h;
                let w = if i == 0 || i == m { 0.5 } else { 1.0 };
                w * g(x) * x / (sigma * sigma) * (-x * x / (2.0 * sigma * sigma)).exp()
            })
            .sum::<f64>()
            * h
    };
    let mean = e(&|x| x);
    let f = |b: f64| b - mean + e(&|x| x * (-x / b).exp()) / e(&|x| (-x / b).exp());
    let (mut lo, mut hi) = (1e-3 * sigma, 10.0 * sigma);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let b = 0.5 * (lo + hi);
    -b * e(&|x| (-x / b).exp()).ln() + b * n.ln()
}

/// Percentiles of 0, 1, …, 100 are their own ranks; of two values, linear.
#[test]
fn percentiles_type_7() {
    let v: Vec<f64> = (0..=100).map(f64::from).collect();
    for p in PERCENTILES {
        assert_eq!(percentile(&v, p), p);
    }
    assert_eq!(percentile(&[1.0, 3.0], 25.0), 1.5);
    assert_eq!(percentile(&[4.0], 99.0), 4.0);
}

/// A constant record: its figures are null, each with the reason.
#[test]
fn constant_record_is_undefined_not_a_number() {
    let t: Vec<f64> = (0..50).map(f64::from).collect();
    let s = window_stats(&t, &[2.0; 50], "N", 10_800.0).unwrap();
    assert_eq!((s.std, s.tz_s, s.peaks), (0.0, None, 0));
    for e in [&s.mpm_rayleigh, &s.mpm_gumbel, &s.mpm_weibull_3p] {
        assert!(e.mpm.is_none() && e.undefined.is_some(), "{e:?}");
    }
    assert!(window_stats(&[], &[], "N", 1.0).is_none());
}

/// A record of a few cycles has a Tz, but no MPM: the Rayleigh figure needs
/// as many cycles as the fits (10); a sine over 9 and over 12 periods.
#[test]
fn a_few_cycles_give_no_rayleigh_mpm() {
    for (periods, defined) in [(9.0, false), (12.0, true)] {
        let t: Vec<f64> = (0..(periods * 100.0) as usize + 1)
            .map(|i| i as f64 * 0.1)
            .collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * t / 10.0 - 0.3).sin())
            .collect();
        let s = window_stats(&t, &x, "N", 10_800.0).unwrap();
        assert!(s.tz_s.is_some());
        let r = &s.mpm_rayleigh;
        assert_eq!(r.mpm.is_some(), defined, "{periods} periods: {r:?}");
        if !defined {
            assert!(r.undefined.as_ref().unwrap().contains("cycles"), "{r:?}");
        }
    }
}
