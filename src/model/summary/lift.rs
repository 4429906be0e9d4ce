//! The lift-analysis section: statistics over the analysis window of the
//! quantities a lift analysis reads, the DAF on the most probable maximum, the
//! slack margins and the wire's utilisation (docs/statistics.md).

use std::collections::BTreeMap;

use super::static_tensions;
use crate::input::Scene;
use crate::observe::stats::{LiftAnalysis, window_stats};
use crate::observe::{Metric, TimeSeries};

/// The quantities with window statistics, those of the run's columns present.
pub const LIFT_QUANTITIES: &[&str] = &[
    "rope_tension_n",
    "load_tension_n",
    "load_displacement_z_m",
    "load_velocity_z_m_s",
    "payout_m",
    "sheave_contact_force_n",
];

/// The MPM estimates, by the suffix their figures take.
const METHODS: [&str; 3] = ["rayleigh", "gumbel", "weibull_3p"];

/// The lift-analysis section of a run whose series kept its analysis window
/// (see [`TimeSeries::capture_window`]); None when it kept none or the run
/// ended before the window began.
pub fn lift_analysis(scene: &Scene, series: &TimeSeries) -> Option<LiftAnalysis> {
    let w = scene.analysis_window();
    let mut quantities = BTreeMap::new();
    let mut samples = 0;
    for name in LIFT_QUANTITIES {
        let Some((t, x)) = series.window(name) else {
            continue;
        };
        let unit = series
            .columns()
            .iter()
            .find(|(n, _)| n == name)
            .map_or("", |(_, u)| u.as_str());
        if let Some(mut s) = window_stats(t, x, unit, w.reference_duration_s) {
            // The extremes over every step in the window, between the rows too.
            if let Some((lo, hi)) = series.window_extremes(name) {
                s.min = s.min.min(lo);
                s.max = s.max.max(hi);
            }
            samples = s.samples;
            quantities.insert(name.to_string(), s);
        }
    }
    if quantities.is_empty() {
        return None;
    }
    let (load_static, top_static) = static_tensions(scene);
    let mut figures = BTreeMap::new();
    let mut undefined = BTreeMap::new();
    let mut put = |k: String, v: Result<f64, String>| match v {
        Ok(x) => {
            figures.insert(k, Metric::Value(x));
        }
        Err(e) => {
            figures.insert(k.clone(), Metric::Undefined);
            undefined.insert(k, e);
        }
    };
    let mbl = scene.rope.minimum_breaking_load_n;
    let factor = scene.analysis.design_factor;
    if let Some(top) = quantities.get("rope_tension_n") {
        let mpms = [&top.mpm_rayleigh, &top.mpm_gumbel, &top.mpm_weibull_3p];
        put("daf_sample_max".into(), Ok(top.max / top_static));
        for (m, e) in METHODS.iter().zip(mpms) {
            let mpm = e.mpm.ok_or_else(|| {
                format!(
                    "no {m} MPM: {}",
                    e.undefined.as_deref().unwrap_or("undefined")
                )
            });
            put(format!("daf_mpm_{m}"), mpm.clone().map(|x| x / top_static));
            if let (Some(mbl), Some(f)) = (mbl, factor) {
                put(format!("utilisation_mpm_{m}"), mpm.map(|x| x * f / mbl));
            }
        }
        if let (Some(mbl), Some(f)) = (mbl, factor) {
            put("utilisation_sample_max".into(), Ok(top.max * f / mbl));
        }
        put("slack_margin_top".into(), Ok(top.min / top_static));
    }
    // The rigid rope has one tension: the load's is the top's.
    let load = quantities
        .get("load_tension_n")
        .or(quantities.get("rope_tension_n"));
    if let Some(l) = load {
        let margin = l.min / load_static;
        put("slack_margin_load".into(), Ok(margin));
        // DNV-RP-H103 §4.7.2: slack when the load tension falls below 0.1 × static.
        figures.insert(
            "dnv_slack_criterion_breached".into(),
            Metric::Flag(margin < 0.1),
        );
    }
    // A run stopped before the window's end has its statistics over what it
    // ran, and says so.
    let last = series.time_span();
    let (end_s, end_from) = if last < w.end_s - 1e-9 * w.end_s.max(1.0) {
        (
            last,
            format!(
                "the run stopped at {last} s, before the window's end {} s",
                w.end_s
            ),
        )
    } else if scene.analysis.end_s.is_some() {
        (w.end_s, "analysis.end_s".to_string())
    } else {
        (w.end_s, "default: the run's end".to_string())
    };
    Some(LiftAnalysis {
        start_s: w.start_s,
        end_s,
        start_from: w.start_from,
        end_from,
        samples,
        reference_duration_s: w.reference_duration_s,
        minimum_breaking_load_n: mbl,
        design_factor: factor,
        quantities,
        figures,
        undefined,
    })
}
