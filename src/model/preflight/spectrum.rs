//! The spectrum sea: steepness, frequency band and components.

use crate::input::Scene;

use super::Problems;

/// Limiting steepness of a sea state (DNV-RP-C205 §3.5.5.4): S_p = 2π·Hs/(g·Tp²)
/// at most 1/15 for Tp ≤ 8 s and 1/25 for Tp ≥ 15 s, linear in between.
pub fn limiting_steepness(tp_s: f64) -> f64 {
    let u = ((tp_s - 8.0) / 7.0).clamp(0.0, 1.0);
    1.0 / 15.0 + u * (1.0 / 25.0 - 1.0 / 15.0)
}

pub use crate::env::sea::MIN_COMPONENTS;

/// Smallest share of the spectrum's variance the frequency band must hold.
pub const MIN_BAND_ENERGY: f64 = 0.9;

/// Whether the band [lo, hi] (rad/s) holds less than [`MIN_BAND_ENERGY`] of the
/// spectrum's variance: then whether the low end is the one to move (more of the
/// variance lies below the band than above it; else the high end), and why. `None` when the band holds it.
pub fn band_shortfall(
    spec: &crate::env::sea::Spectrum,
    lo: f64,
    hi: f64,
) -> Option<(bool, String)> {
    let total = spec.moment(0, 1e-3, 50.0, 200_000);
    let band = spec.moment(0, lo, hi, 20_000);
    (total > 0.0 && band < MIN_BAND_ENERGY * total).then(|| {
        (
            spec.moment(0, 1e-3, lo, 20_000) > spec.moment(0, hi, 50.0, 20_000),
            format!(
                "the band {lo}–{hi} rad/s holds {:.0} % of the spectrum's energy (peak at {:.3} \
                 rad/s), so the sea would have Hs = {:.2} m, not {:.2} m; widen the band to hold \
                 at least {:.0} %",
                100.0 * band / total,
                spec.peak_omega(),
                4.0 * band.sqrt(),
                4.0 * total.sqrt(),
                100.0 * MIN_BAND_ENERGY
            ),
        )
    })
}

/// The spectrum: a sea that can exist, a band that holds it, and components
/// that do not repeat within the run.
pub(super) fn spectrum(s: &Scene, p: &mut Problems) {
    let sea = &s.sea;
    let spec = crate::model::lower::spectrum_of(s);
    if let crate::env::sea::Spectrum::Jonswap { hs_m, tp_s, .. } = spec {
        let steep = std::f64::consts::TAU * hs_m / (s.simulation.gravity_m_s2 * tp_s * tp_s);
        let limit = limiting_steepness(tp_s);
        if steep > limit {
            p.push((
                "sea.tp_s".into(),
                format!(
                    "{tp_s} s with Hs = {hs_m} m is a sea steeper than waves can stand: \
                     steepness 2π·Hs/(g·Tp²) = {steep:.3} against DNV-RP-C205's limit {limit:.3} \
                     (1/15 to 1/25); at this Hs Tp is at least {:.2} s",
                    (std::f64::consts::TAU * hs_m / (s.simulation.gravity_m_s2 * limit)).sqrt()
                ),
            ));
        }
    }
    if let Some((below_peak, why)) = band_shortfall(&spec, sea.omega_min_rad_s, sea.omega_max_rad_s)
    {
        p.push((
            if below_peak {
                "sea.omega_min_rad_s"
            } else {
                "sea.omega_max_rad_s"
            }
            .into(),
            why,
        ));
    }
    if sea.components < MIN_COMPONENTS {
        p.push((
            "sea.components".into(),
            format!(
                "{} components do not make an irregular sea (a few regular waves); use at least \
                 {MIN_COMPONENTS}",
                sea.components
            ),
        ));
    }
    if !sea.jitter {
        let d_omega = (sea.omega_max_rad_s - sea.omega_min_rad_s) / sea.components as f64;
        let repeat = std::f64::consts::TAU / d_omega;
        if repeat < s.simulation.duration_s {
            p.push((
                "sea.components".into(),
                format!(
                    "{} components on an even grid (sea.jitter = false) repeat the sea every \
                     {repeat:.0} s, within the {} s run: its statistics would count the same \
                     waves again; use at least {} components or sea.jitter = true",
                    sea.components,
                    s.simulation.duration_s,
                    (s.simulation.duration_s * d_omega * sea.components as f64
                        / std::f64::consts::TAU)
                        .ceil() as usize
                ),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// DNV-RP-C205 §3.5.5.4's limits at and between their ends.
    #[test]
    fn limiting_steepness_follows_dnv() {
        assert!((limiting_steepness(5.0) - 1.0 / 15.0).abs() < 1e-15);
        assert!((limiting_steepness(8.0) - 1.0 / 15.0).abs() < 1e-15);
        assert!((limiting_steepness(15.0) - 1.0 / 25.0).abs() < 1e-15);
        assert!((limiting_steepness(30.0) - 1.0 / 25.0).abs() < 1e-15);
        let mid = limiting_steepness(11.5);
        assert!((mid - 0.5 * (1.0 / 15.0 + 1.0 / 25.0)).abs() < 1e-15);
    }
}
