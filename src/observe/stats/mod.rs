//! Lift-analysis statistics of a record over an analysis window: mean, std,
//! percentiles, Tz, peaks and the most probable maximum over a reference
//! duration by three methods (see docs/statistics.md).

pub mod extremes;
pub mod lift;
pub mod peaks;

pub use lift::LiftAnalysis;

use std::collections::BTreeMap;

use serde::Serialize;

use extremes::{Gumbel, MIN_PEAKS, Weibull3, rayleigh_mpm};

/// The percentiles given per quantity (%).
pub const PERCENTILES: [f64; 5] = [1.0, 5.0, 50.0, 95.0, 99.0];

/// One distribution's estimate of the most probable maximum: the method, its
/// fitted parameters, and the MPM, or null and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MpmEstimate {
    /// Distribution and fitting method.
    pub method: &'static str,
    /// Fitted parameters (in the quantity's unit, shapes dimensionless).
    pub parameters: BTreeMap<&'static str, f64>,
    /// Most probable maximum over the reference duration, in the quantity's unit.
    pub mpm: Option<f64>,
    /// Why `mpm` is null.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub undefined: Option<String>,
}

impl MpmEstimate {
    fn new(
        method: &'static str,
        r: Result<(Vec<(&'static str, f64)>, f64), String>,
    ) -> MpmEstimate {
        match r {
            Ok((p, mpm)) => MpmEstimate {
                method,
                parameters: p.into_iter().collect(),
                mpm: Some(mpm),
                undefined: None,
            },
            Err(e) => MpmEstimate {
                method,
                parameters: BTreeMap::new(),
                mpm: None,
                undefined: Some(e),
            },
        }
    }
}

/// Statistics of one quantity over the analysis window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowStats {
    /// Unit.
    pub unit: String,
    /// Samples in the window.
    pub samples: usize,
    /// Minimum: of the samples, or over every step where the series kept
    /// the steps between them ([`crate::observe::TimeSeries::window_extremes`]).
    pub min: f64,
    /// Maximum, as the minimum.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (population, divisor n).
    pub std: f64,
    /// Percentiles "p1" … "p99" (linear between order statistics, numpy's default).
    pub percentiles: BTreeMap<String, f64>,
    /// Up-crossings of the mean.
    pub mean_upcrossings: usize,
    /// Mean zero-up-crossing period about the mean (s); null with fewer than two
    /// up-crossings.
    pub tz_s: Option<f64>,
    /// Peaks: maxima between successive up-crossings of the mean.
    pub peaks: usize,
    /// Cycles expected in the reference duration, D / Tz; null without Tz.
    pub cycles_in_reference: Option<f64>,
    /// MPM over the reference duration from the Rayleigh distribution.
    pub mpm_rayleigh: MpmEstimate,
    /// MPM from a Gumbel distribution fitted to the peaks.
    pub mpm_gumbel: MpmEstimate,
    /// MPM from a 3-parameter Weibull distribution fitted to the peaks.
    pub mpm_weibull_3p: MpmEstimate,
}

/// Statistics of the record (`t`, `x`) in `unit` (the window's samples only)
/// with the MPM over `reference_s`. None for an empty record.
pub fn window_stats(t: &[f64], x: &[f64], unit: &str, reference_s: f64) -> Option<WindowStats> {
    if x.is_empty() {
        return None;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    let magnitude = sorted[0].abs().max(sorted[sorted.len() - 1].abs());
    let floor = round_off(unit, magnitude);
    // Crossings of round-off are no cycles: no Tz, no peaks, no MPM.
    let c = if std > floor {
        peaks::upcrossing_peaks(t, x, mean)
    } else {
        peaks::Crossings {
            upcrossings: 0,
            tz_s: None,
            peaks: vec![],
        }
    };
    let no_tz = || {
        if std <= floor {
            format!(
                "no variance beyond round-off (std {std:.3e} {unit}, not above {floor:.1e} {unit})"
            )
        } else {
            "fewer than two up-crossings of the mean: no Tz".to_string()
        }
    };
    let cycles = c.tz_s.map(|tz| reference_s / tz);
    let rayleigh = c
        .tz_s
        .ok_or_else(no_tz)
        .and_then(|tz| {
            // As many cycles as the fits need: a Tz and σ of a cycle or two are
            // no basis for the reference duration's extreme.
            if c.peaks.len() < MIN_PEAKS {
                return Err(format!(
                    "{} cycles in the window; at least {MIN_PEAKS} are needed for Tz and σ",
                    c.peaks.len()
                ));
            }
            rayleigh_mpm(mean, std, tz, reference_s)
        })
        .map(|m| (vec![("mean", mean), ("std", std)], m));
    let count = || -> Result<f64, String> {
        match cycles {
            Some(n) if n > 1.0 => Ok(n),
            Some(n) => Err(format!(
                "{n:.3} cycles in the reference duration; more than one needed"
            )),
            None => Err(no_tz()),
        }
    };
    let gumbel = Gumbel::fit_ml(&c.peaks).and_then(|g| {
        count().map(|n| (vec![("location", g.location), ("scale", g.scale)], g.mpm(n)))
    });
    let weibull = Weibull3::fit_moments(&c.peaks).and_then(|w| {
        count().map(|n| {
            (
                vec![
                    ("location", w.location),
                    ("scale", w.scale),
                    ("shape", w.shape),
                ],
                w.mpm(n),
            )
        })
    });
    Some(WindowStats {
        unit: unit.into(),
        samples: x.len(),
        min: sorted[0],
        max: sorted[sorted.len() - 1],
        mean,
        std,
        percentiles: PERCENTILES
            .iter()
            .map(|p| (format!("p{p}"), percentile(&sorted, *p)))
            .collect(),
        mean_upcrossings: c.upcrossings,
        tz_s: c.tz_s,
        peaks: c.peaks.len(),
        cycles_in_reference: cycles,
        mpm_rayleigh: MpmEstimate::new(
            "Rayleigh: mean + std·√(2 ln(D/Tz)) (narrow-band Gaussian)",
            rayleigh,
        ),
        mpm_gumbel: MpmEstimate::new(
            "Gumbel fitted to the peaks by maximum likelihood; location + scale·ln(D/Tz) \
             (an exponential tail: above the Rayleigh for a Gaussian response, an upper bound)",
            gumbel,
        ),
        mpm_weibull_3p: MpmEstimate::new(
            "3-parameter Weibull fitted to the peaks by the method of moments; \
             location + scale·(ln(D/Tz))^(1/shape)",
            weibull,
        ),
    })
}

/// The largest standard deviation that is round-off, not motion: 1e-9 of the
/// record's magnitude, and at least a nanometre (per second, per second²) or
/// a micronewton, so that a motion cancelled to round-off (ideal AHC) gets no
/// Tz, peaks or MPM.
fn round_off(unit: &str, magnitude: f64) -> f64 {
    let least = match unit {
        "N" | "N·m" => 1e-6,
        u if u.starts_with('m') || u.starts_with("rad") => 1e-9,
        _ => 0.0,
    };
    (1e-9 * magnitude).max(least)
}

/// The `p`-th percentile of sorted values, linear between order statistics
/// (position (n − 1)·p/100; Hyndman and Fan type 7).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p / 100.0;
    let (lo, f) = (h.floor() as usize, h - h.floor());
    match sorted.get(lo + 1) {
        Some(hi) => sorted[lo] + f * (hi - sorted[lo]),
        None => sorted[lo],
    }
}

#[cfg(test)]
mod tests;
