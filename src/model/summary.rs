//! The summary of a run: static tensions and the metrics of its series.

use std::collections::BTreeMap;

use crate::error::Error;
use crate::input::{Model, Scene};
use crate::observe::{Summary, TimeSeries};

/// Static tension at the load and at the top of the wire (with its submerged
/// weight for the flexible rope).
pub fn static_tensions(scene: &Scene) -> (f64, f64) {
    let load = scene.load_submerged_weight_n();
    let top = match scene.model {
        Model::Rigid => load,
        Model::Flexible => scene.static_top_tension_n(),
    };
    (load, top)
}

/// The summary of a run's series.
pub fn summarize(
    scene: &Scene,
    series: &TimeSeries,
    hash: &str,
    failure: Option<&Error>,
) -> Summary {
    let quantities = series.stats();
    let mut metrics = BTreeMap::new();
    let (load_static, top_static) = static_tensions(scene);
    metrics.insert("static_load_tension_n".into(), load_static);
    metrics.insert("static_top_tension_n".into(), top_static);
    if let Some(s) = series.slack() {
        metrics.insert(
            "slack_fraction".into(),
            s.slack_samples as f64 / s.samples.max(1) as f64,
        );
        metrics.insert("slack_events".into(), s.events as f64);
        metrics.insert("snap_peak_n".into(), s.snap_peak_n);
        if let Some(t) = quantities.get("rope_tension_n") {
            metrics.insert("dynamic_amplification_factor".into(), t.max / top_static);
        }
        // DNV-RP-H103 §4.7.2: slack when the hydrodynamic force exceeds 0.9 × the
        // static submerged weight, i.e. the load tension falls below 0.1 × static.
        metrics.insert(
            "dnv_slack_criterion_breached".into(),
            if s.min_load_tension_n < 0.1 * load_static {
                1.0
            } else {
                0.0
            },
        );
    }
    if let (Some(b), Some(l)) = (
        quantities.get("b_heave_m"),
        quantities.get("load_displacement_z_m"),
    ) && b.std > 0.0
    {
        metrics.insert("compensation_efficiency_std".into(), 1.0 - l.std / b.std);
        metrics.insert(
            "compensation_efficiency_range".into(),
            1.0 - (l.max - l.min) / (b.max - b.min),
        );
    }
    for (k, v) in &series.events {
        metrics.insert(k.clone(), *v);
    }
    let stopped_by_escape = series.events.get("stopped_by_escape") == Some(&1.0);
    Summary {
        ahcsim_version: env!("CARGO_PKG_VERSION").into(),
        scene_name: scene.name.clone(),
        scene_sha256: hash.into(),
        seed: scene.sea.seed,
        model: format!("{:?}", scene.model).to_lowercase(),
        status: if failure.is_some() {
            "incomplete".into()
        } else if stopped_by_escape {
            "stopped: sheave escape".into()
        } else {
            "complete".into()
        },
        error: failure.map(|e| e.to_string()),
        simulated_s: series.time_span(),
        samples: series.len(),
        case: super::case::describe(scene),
        metrics,
        quantities,
    }
}
