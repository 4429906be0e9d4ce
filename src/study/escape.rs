//! Monte-Carlo sheave-escape studies: a sweep whose runs use the contact model,
//! grouped by condition (the axes' values) over wave seeds. Each condition
//! reports its escape probability with a Wilson 95 % interval, the time to first
//! escape, slack statistics and the state before each first escape. With a
//! [`StopRule`](crate::study::sweep::StopRule), seeds run in batches and a condition
//! stops once its interval is narrow enough.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::error::Result;
use crate::observe::Metric;
use crate::study::sweep::{
    RunPlan, RunResult, Shard, Sweep, previous_results, run_plans, wilson_interval, write_tables,
};

/// The normal quantile of a two-sided 95 % interval.
const Z95: f64 = 1.959963984540054;

/// The result of one condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionStats {
    /// Axis values of the condition, as text.
    pub params: BTreeMap<String, String>,
    /// Runs done.
    pub runs: usize,
    /// Runs that ended incomplete (numerical trouble): not counted as trials.
    pub failed: usize,
    /// Runs with at least one escape.
    pub escaped: usize,
    /// Of those, runs whose escapes all came with the line slack (within 2 s):
    /// not to be trusted yet (docs/contact.md).
    pub escaped_only_near_slack: usize,
    /// Escape probability (escaped / trials).
    pub probability: f64,
    /// Wilson 95 % interval.
    pub interval: (f64, f64),
    /// Mean and earliest time to the first escape over the runs that escaped.
    pub first_escape_mean_s: Option<f64>,
    /// Earliest first escape.
    pub first_escape_min_s: Option<f64>,
    /// Mean line tension on the step before the first escape.
    pub tension_before_mean_n: Option<f64>,
    /// Mean |roll| at the first escape.
    pub roll_at_escape_mean_rad: Option<f64>,
    /// Mean slack time fraction.
    pub slack_fraction_mean: f64,
    /// Mean number of slack events per run.
    pub slack_events_mean: f64,
    /// Why the condition stopped: "interval" (narrow enough) or "seeds".
    pub stopped_by: String,
}

/// The conditions of a sweep in run order, each with its plans in seed order.
fn conditions(sweep: &Sweep) -> Vec<Vec<&RunPlan>> {
    let mut out: Vec<Vec<&RunPlan>> = vec![];
    for r in &sweep.runs {
        match out.iter_mut().find(|c| c[0].params == r.params) {
            Some(c) => c.push(r),
            None => out.push(vec![r]),
        }
    }
    out
}

fn stats(results: &[&RunResult], width: Option<f64>) -> ConditionStats {
    let ok: Vec<&&RunResult> = results
        .iter()
        .filter(|r| r.status != "incomplete")
        .collect();
    let escaped: Vec<&&&RunResult> = ok
        .iter()
        .filter(|r| {
            r.metrics
                .get("escape_events")
                .and_then(Metric::number)
                .unwrap_or(0.0)
                > 0.0
        })
        .collect();
    let (k, n) = (escaped.len() as u64, ok.len() as u64);
    let interval = wilson_interval(k, n, Z95);
    let mean = |key: &str, f: fn(f64) -> f64| -> Option<f64> {
        let v: Vec<f64> = escaped
            .iter()
            .filter_map(|r| r.metrics.get(key).and_then(Metric::number).map(f))
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let all_mean = |key: &str| -> f64 {
        let v: Vec<f64> = ok
            .iter()
            .filter_map(|r| r.metrics.get(key).and_then(Metric::number))
            .collect();
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let narrow = width.is_some_and(|w| interval.1 - interval.0 < w);
    ConditionStats {
        params: results
            .first()
            .map(|r| r.params.clone())
            .unwrap_or_default(),
        runs: results.len(),
        failed: results.len() - ok.len(),
        escaped: escaped.len(),
        escaped_only_near_slack: escaped
            .iter()
            .filter(|r| r.metrics.get("escape_events_near_slack") == r.metrics.get("escape_events"))
            .count(),
        probability: if n > 0 { k as f64 / n as f64 } else { 0.0 },
        interval,
        first_escape_mean_s: mean("first_escape_time_s", |x| x),
        first_escape_min_s: escaped
            .iter()
            .filter_map(|r| {
                r.metrics
                    .get("first_escape_time_s")
                    .and_then(Metric::number)
            })
            .reduce(f64::min),
        tension_before_mean_n: mean("first_escape_tension_before_n", |x| x),
        roll_at_escape_mean_rad: mean("first_escape_ship_roll_rad", f64::abs),
        slack_fraction_mean: all_mean("slack_fraction"),
        slack_events_mean: all_mean("slack_events"),
        stopped_by: if narrow { "interval" } else { "seeds" }.into(),
    }
}

/// Runs an escape study into `dir` and writes `escape_study.csv` and
/// `escape_study.md` beside the sweep's own outputs. A stopping rule cannot be
/// combined with shards (which runs stop depends on the others).
pub fn run(
    sweep: &Sweep,
    dir: &Path,
    shard: Option<Shard>,
    resume: bool,
    progress: bool,
) -> Result<Vec<ConditionStats>> {
    let conds = conditions(sweep);
    let results = match &sweep.spec.stop {
        None => crate::study::sweep::run(sweep, dir, shard, resume, progress)?,
        Some(_) if shard.is_some() => {
            return Err(crate::error::InputErrors::single(
                &sweep.path,
                "stop",
                "an escape study with a stopping rule cannot be sharded (--shard): which seeds \
                 run depends on the results so far",
            )
            .into());
        }
        Some(rule) => {
            let results_path = dir.join("results.jsonl");
            let mut done = previous_results(sweep, dir, resume)?;
            let mut active: Vec<bool> = vec![true; conds.len()];
            loop {
                // Next batch of each active condition: its first `batch` plans not
                // yet run, after dropping the conditions that are settled.
                let mut todo: Vec<&RunPlan> = vec![];
                for (c, plans) in conds.iter().enumerate() {
                    if !active[c] {
                        continue;
                    }
                    let have: Vec<&RunResult> =
                        plans.iter().filter_map(|p| done.get(&p.index)).collect();
                    let st = stats(&have, Some(rule.interval_width));
                    let left: Vec<&RunPlan> = plans
                        .iter()
                        .filter(|p| !done.contains_key(&p.index))
                        .copied()
                        .collect();
                    if (!have.is_empty() && st.stopped_by == "interval") || left.is_empty() {
                        active[c] = false;
                        continue;
                    }
                    todo.extend(left.into_iter().take(rule.batch));
                }
                if todo.is_empty() {
                    break;
                }
                for r in run_plans(sweep, &results_path, &todo, progress)? {
                    done.insert(r.run, r);
                }
            }
            crate::study::sweep::order_results(&results_path)?;
            let out: Vec<RunResult> = sweep
                .runs
                .iter()
                .filter_map(|p| done.get(&p.index).cloned())
                .collect();
            write_tables(sweep, dir, &out)?;
            out
        }
    };
    study_tables(sweep, dir, &results)
}

/// Writes `escape_study.csv` and `.md` into `dir` from a study's `results`
/// (those of its shards merged, or of its own run), and gives their rows.
pub fn study_tables(
    sweep: &Sweep,
    dir: &Path,
    results: &[RunResult],
) -> Result<Vec<ConditionStats>> {
    let by_index: BTreeMap<usize, &RunResult> = results.iter().map(|r| (r.run, r)).collect();
    let width = sweep.spec.stop.as_ref().map(|s| s.interval_width);
    let table: Vec<ConditionStats> = conditions(sweep)
        .iter()
        .map(|plans| {
            let rs: Vec<&RunResult> = plans
                .iter()
                .filter_map(|p| by_index.get(&p.index).copied())
                .collect();
            stats(&rs, width)
        })
        .filter(|s| s.runs > 0)
        .collect();
    write_study(sweep, dir, &table)?;
    Ok(table)
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or(String::new(), |v| format!("{v:.digits$}"))
}

fn write_study(sweep: &Sweep, dir: &Path, table: &[ConditionStats]) -> Result<()> {
    let fields: Vec<&str> = sweep.spec.axes.iter().map(|a| a.field.as_str()).collect();
    let mut header: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    header.extend(
        [
            "runs",
            "failed",
            "escaped",
            "escaped_only_near_slack",
            "probability",
            "wilson95_low",
            "wilson95_high",
            "first_escape_mean_s",
            "first_escape_min_s",
            "tension_before_mean_kN",
            "roll_at_escape_mean_deg",
            "slack_fraction_mean",
            "slack_events_mean",
            "stopped_by",
        ]
        .map(String::from),
    );
    let mut rows = Vec::with_capacity(table.len());
    for c in table {
        let mut row: Vec<String> = fields
            .iter()
            .map(|f| c.params.get(*f).cloned().unwrap_or_default())
            .collect();
        row.extend([
            c.runs.to_string(),
            c.failed.to_string(),
            c.escaped.to_string(),
            c.escaped_only_near_slack.to_string(),
            format!("{:.4}", c.probability),
            format!("{:.4}", c.interval.0),
            format!("{:.4}", c.interval.1),
            opt(c.first_escape_mean_s, 3),
            opt(c.first_escape_min_s, 3),
            opt(c.tension_before_mean_n.map(|t| t / 1e3), 2),
            opt(c.roll_at_escape_mean_rad.map(f64::to_degrees), 2),
            format!("{:.4}", c.slack_fraction_mean),
            format!("{:.2}", c.slack_events_mean),
            c.stopped_by.clone(),
        ]);
        rows.push(row);
    }
    crate::observe::write_table(
        dir,
        "escape_study",
        &format!(
            "# Escape study {}\n\nEscape probability per condition with its Wilson 95 % interval.\n\n",
            sweep.spec.name
        ),
        &header,
        &rows,
    )
}
