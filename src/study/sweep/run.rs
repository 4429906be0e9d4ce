//! Running a sweep's runs in parallel, each result appended as it finishes.

use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

use rayon::prelude::*;

use crate::env::vessel::ShipMotion;
use crate::error::{Error, Result};

use super::resume::{order_results, previous_results};
use super::tables::write_tables;
use super::{KeepSeries, RunPlan, RunResult, Shard, Sweep, series_path};

/// Runs a sweep (or one shard of it) into `dir`. With `resume`, runs already in
/// `dir/results.jsonl` are skipped. Returns the results in run order.
pub fn run(
    sweep: &Sweep,
    dir: &Path,
    shard: Option<Shard>,
    resume: bool,
    progress: bool,
) -> Result<Vec<RunResult>> {
    let results_path = dir.join("results.jsonl");
    let mut done = previous_results(sweep, dir, resume)?;
    let mine: Vec<&RunPlan> = sweep
        .runs
        .iter()
        .filter(|r| shard.is_none_or(|s| r.index % s.n == s.k - 1))
        .collect();
    let todo: Vec<&RunPlan> = mine
        .iter()
        .filter(|r| !done.contains_key(&r.index))
        .copied()
        .collect();
    for r in run_plans(sweep, &results_path, &todo, progress)? {
        done.insert(r.run, r);
    }
    order_results(&results_path)?;
    let results: Vec<RunResult> = mine
        .iter()
        .filter_map(|p| done.get(&p.index).cloned())
        .collect();
    write_tables(sweep, dir, &results)?;
    Ok(results)
}

/// Runs `todo` in parallel, appending each result to `results_path` (flushed and
/// synced) as it finishes.
pub fn run_plans(
    sweep: &Sweep,
    results_path: &Path,
    todo: &[&RunPlan],
    progress: bool,
) -> Result<Vec<RunResult>> {
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(results_path)
        .map_err(|e| Error::io(results_path, e))?;
    let sink = Mutex::new(file);
    let bar = if progress {
        crate::observe::progress_bar(
            todo.len() as u64,
            "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta} {msg}",
        )
    } else {
        indicatif::ProgressBar::hidden()
    };
    let fresh: Vec<Result<RunResult>> = todo
        .par_iter()
        .map(|plan| {
            if crate::error::stop_requested() {
                return Err(Error::Interrupted { time_s: 0.0 });
            }
            let r = run_kept(sweep, plan, results_path.parent())?;
            let line = serde_json::to_string(&r).map_err(|e| Error::Other(e.to_string()))? + "\n";
            let mut f = sink.lock().expect("results file lock");
            f.write_all(line.as_bytes())
                .and_then(|_| f.flush())
                .and_then(|_| f.sync_data())
                .map_err(|e| Error::io(results_path, e))?;
            bar.inc(1);
            Ok(r)
        })
        .collect();
    bar.finish_and_clear();
    let fresh: Vec<RunResult> = match fresh.into_iter().collect() {
        Ok(v) => v,
        Err(Error::Interrupted { .. }) => {
            return Err(Error::BatchInterrupted {
                results: results_path.to_path_buf(),
            });
        }
        Err(e) => return Err(e),
    };
    Ok(fresh)
}

/// Runs one plan and returns its result line.
pub fn run_one(sweep: &Sweep, plan: &RunPlan) -> Result<RunResult> {
    run_kept(sweep, plan, None)
}

/// As [`run_one`]; with the sweep folder `dir` and `keep_series` set, the run's
/// series goes to [`series_path`] first (written under a hidden name and renamed,
/// so a kill leaves no half file under the real name; `--resume` writes it again).
fn run_kept(sweep: &Sweep, plan: &RunPlan, dir: Option<&Path>) -> Result<RunResult> {
    let scene = sweep.scene(plan)?;
    let motion = ShipMotion::from_scene(&scene)?;
    let (series, failure) = crate::model::run::run(&scene, &motion);
    // An interrupted run is no result: it is not written, and `--resume` runs it.
    if let Some(e @ Error::Interrupted { .. }) = failure {
        return Err(e);
    }
    let summary = crate::model::summary::summarize(&scene, &series, "", failure.as_ref());
    if let (Some(dir), Some(KeepSeries::Parquet)) = (dir, sweep.spec.keep_series) {
        let path = series_path(dir, plan.index);
        let folder = path.parent().expect("in series/");
        std::fs::create_dir_all(folder).map_err(|e| Error::io(folder, e))?;
        let tmp = folder.join(format!(".run-{}.parquet", plan.index));
        let mut meta = vec![
            ("ahcsim_version", summary.ahcsim_version.clone()),
            ("scene_name", scene.name.clone()),
            ("sweep_sha256", sweep.sha256.clone()),
            ("run", plan.index.to_string()),
            ("seed", scene.sea.seed.to_string()),
            ("dt_s", format!("{}", scene.simulation.dt_s)),
            (
                "output_interval_s",
                format!("{}", scene.simulation.output_interval_s),
            ),
            ("status", summary.status.clone()),
        ];
        meta.extend(summary.error.clone().map(|e| ("error", e)));
        series.write_parquet(&tmp, &meta)?;
        std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
    }
    Ok(RunResult {
        run: plan.index,
        sweep_sha256: sweep.sha256.clone(),
        params: plan
            .params
            .iter()
            .map(|(f, v)| (f.clone(), value_text(v)))
            .collect(),
        seed: scene.sea.seed,
        status: summary.status,
        error: summary.error,
        metrics: summary.metrics,
        quantities: summary.quantities,
        case: Some(summary.case),
        analysis: summary
            .analysis
            .as_ref()
            .map(|a| serde_json::to_value(a).map_err(|e| Error::Other(e.to_string())))
            .transpose()?,
    })
}

/// A parameter value as a table cell: strings without their TOML quotes.
fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
