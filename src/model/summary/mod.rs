//! The summary of a run: static tensions, the metrics of its series over the
//! whole run, and the lift-analysis statistics over its analysis window.

mod lift;

use std::collections::BTreeMap;

use crate::error::Error;
use crate::input::{AhcMode, Model, Scene};
use crate::observe::{Metric, Summary, TimeSeries};

pub use lift::{LIFT_QUANTITIES, lift_analysis};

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

/// Figures the models report that are counts, and that are flags.
const COUNT_FIGURES: &[&str] = &[
    "escape_events",
    "escape_events_near_slack",
    "first_escape_segment",
    "line_solver_steps",
    "line_solver_newton_iterations",
    "line_solver_factorizations",
    "line_solver_steps_redone",
    "line_solver_steps_over_tolerance",
];
const FLAG_FIGURES: &[&str] = &["stopped_by_escape"];

/// The longest fixed step (s) at which a slack line's snaps and tension dips
/// are resolved (the MoorDyn cross-check's slack cases pass at 2 ms).
const SLACK_RESOLVED_DT_S: f64 = 0.0025;

/// A drum torque at least this share of `ahc.max_torque_n_m` is at the limit.
const TORQUE_AT_LIMIT: f64 = 0.999;

/// A model's figure with its type.
fn figure(name: &str, v: f64) -> Metric {
    if FLAG_FIGURES.contains(&name) {
        Metric::Flag(v != 0.0)
    } else if COUNT_FIGURES.contains(&name) && v >= 0.0 && v.fract() == 0.0 {
        Metric::Count(v as u64)
    } else {
        Metric::Value(v)
    }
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
    let mut undefined = BTreeMap::new();
    let (load_static, top_static) = static_tensions(scene);
    metrics.insert("static_load_tension_n".into(), Metric::Value(load_static));
    metrics.insert("static_top_tension_n".into(), Metric::Value(top_static));
    if let Some(s) = series.slack() {
        metrics.insert(
            "slack_fraction".into(),
            Metric::Value(s.slack_samples as f64 / s.samples.max(1) as f64),
        );
        metrics.insert("slack_events".into(), Metric::Count(s.events as u64));
        metrics.insert("snap_peak_n".into(), Metric::Value(s.snap_peak_n));
        if let Some(t) = quantities.get("rope_tension_n") {
            metrics.insert(
                "dynamic_amplification_factor".into(),
                Metric::Value(t.max / top_static),
            );
        }
        // DNV-RP-H103 §4.7.2: slack when the hydrodynamic force exceeds 0.9 × the
        // static submerged weight, i.e. the load tension falls below 0.1 × static.
        metrics.insert(
            "dnv_slack_criterion_breached".into(),
            Metric::Flag(s.min_load_tension_n < 0.1 * load_static),
        );
    }
    if let (Some(b), Some(l)) = (
        quantities.get("b_heave_m"),
        quantities.get("load_displacement_z_m"),
    ) {
        for (k, v) in [
            ("compensation_efficiency_std", 1.0 - l.std / b.std),
            (
                "compensation_efficiency_range",
                1.0 - (l.max - l.min) / (b.max - b.min),
            ),
        ] {
            let why = if scene.ahc.mode == AhcMode::Off {
                Some("AHC is off: there is no compensation to rate")
            } else if !(b.std > 0.0) {
                Some("the hoisting point B does not move")
            } else {
                None
            };
            metrics.insert(
                k.into(),
                why.map_or(Metric::Value(v), |_| Metric::Undefined),
            );
            if let Some(w) = why {
                undefined.insert(k.into(), w.into());
            }
        }
    }
    // The realistic winch's drum at its torque limit: there the winch renders
    // (the load runs off the command), which the compensation figures show
    // without saying why.
    if scene.ahc.mode == AhcMode::Realistic
        && let Some(t) = quantities.get("drum_torque_n_m")
    {
        let peak = t.max.abs().max(t.min.abs());
        metrics.insert(
            "drum_torque_limit_reached".into(),
            Metric::Flag(peak >= TORQUE_AT_LIMIT * scene.ahc.max_torque_n_m),
        );
    }
    for (k, v) in &series.events {
        metrics.insert(k.clone(), figure(k, *v));
    }
    let mut notes = vec![];
    // The wire at or past its breaking load: it would have parted there, and
    // what follows is not a physical result (the run goes on to show how far).
    if let Some(mbl) = scene.rope.minimum_breaking_load_n {
        let peak = ["rope_tension_n", "load_tension_n"]
            .iter()
            .filter_map(|k| quantities.get(*k).map(|q| (*k, q.max)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, peak)) = peak {
            metrics.insert("mbl_exceeded".into(), Metric::Flag(peak >= mbl));
            if peak >= mbl {
                notes.push(format!(
                    "{k} reached {:.1} kN, at or above the wire's minimum breaking load \
                     (rope.minimum_breaking_load_n = {:.1} kN, {:.2} of it): the wire would \
                     have parted; the figures after that are not a physical result",
                    peak / 1e3,
                    mbl / 1e3,
                    peak / mbl
                ));
            }
        }
    }
    // A slack line's snaps and tension dips are waves a few tens of ms wide:
    // at a fixed step much above 2 ms they are not resolved (the MoorDyn
    // cross-check's slack cases at 20 ms: minimum top tension off by up to
    // 10 kN where 2 ms agrees; docs/moordyn-crosscheck.md).
    let galpha = scene.simulation.line_solver == crate::input::LineSolver::GeneralizedAlpha;
    if let Some(s) = series.slack()
        && scene.model == Model::Flexible
        && s.events > 0
        && !(galpha && scene.simulation.step_tolerance_m.is_some())
        && scene.simulation.dt_s > SLACK_RESOLVED_DT_S
    {
        let or_tolerance = if galpha {
            " or with simulation.step_tolerance_m (the step chosen to an error)"
        } else {
            ""
        };
        notes.push(format!(
            "the line went slack ({} spells) at a fixed step of {} s: snap loads and the \
             tension's dips are waves tens of ms wide in the flexible rope, resolved at dt_s ≤ \
             {SLACK_RESOLVED_DT_S} s{or_tolerance}; the extremes here may be off by several per \
             cent",
            s.events, scene.simulation.dt_s
        ));
    }
    let analysis = lift_analysis(scene, series);
    // A window the file sets is refused that short; the default one is noted.
    if let Some(a) = &analysis
        && scene.analysis.start_s.is_none()
        && scene.analysis.end_s.is_none()
        && a.samples < crate::input::MIN_WINDOW_SAMPLES
    {
        notes.push(format!(
            "the default analysis window ({} to {} s) holds {} output samples, fewer than the \
             {} an analysis window needs: its means, spreads, percentiles and MPMs say little; \
             run longer or write rows more often (simulation.output_interval_s)",
            a.start_s,
            a.end_s,
            a.samples,
            crate::input::MIN_WINDOW_SAMPLES
        ));
    }
    let stopped_by_escape = series.events.get("stopped_by_escape") == Some(&1.0);
    Summary {
        ahcsim_version: env!("CARGO_PKG_VERSION").into(),
        scene_name: scene.name.clone(),
        scene_description: scene.description.clone(),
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
        case: crate::model::case::describe(scene),
        analysis,
        metrics_span: format!("whole run, 0 to {} s", series.time_span()),
        statistics_from: format!(
            "min, max, slack events and snap peak over every step (dt {} s); means, spreads, \
             percentiles, peaks, MPM fits and slack fraction over the rows (every {} s)",
            scene.simulation.dt_s, scene.simulation.output_interval_s
        ),
        metrics,
        metrics_undefined: undefined,
        quantities,
        along_line: None,
        notes,
    }
}
