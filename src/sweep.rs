//! Parameter sweeps: a base scene, axes of values for dotted scene fields, and
//! seeds; the cross product runs in parallel (rayon), each result is appended to
//! `results.jsonl` as it finishes (so a killed sweep loses only runs in flight and
//! `--resume` skips what is done), and `summary.csv` / `summary.md` are written at
//! the end, in run order. `--shard K/N` runs every N-th run from the K-th, and
//! [`merge`] combines shard outputs.

use std::collections::{BTreeMap, BTreeSet};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::{Error, InputErrors, Result};
use crate::observe::Stats;
use crate::input::{Model, Scene};
use crate::source::SourceMap;
use crate::env::vessel::ShipMotion;

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Sweep name (names the default output folder).
    pub name: String,
    /// Base scene, relative to the sweep file.
    pub base: PathBuf,
    /// Output folder; default `runs/sweeps/<name>`.
    pub out: Option<PathBuf>,
    /// Sea seeds; each run of the cross product is repeated for every seed.
    #[serde(default)]
    pub seeds: Vec<u64>,
    /// Override of the base scene's duration for every run.
    pub duration_s: Option<f64>,
    /// Axes to vary.
    #[serde(default, rename = "axis")]
    pub axes: Vec<Axis>,
    /// Escape studies only: stop a condition once its escape probability is known
    /// well enough.
    pub stop: Option<StopRule>,
}

/// The stopping rule of an escape study: seeds run in batches per condition, and
/// a condition stops once its Wilson 95 % interval is narrower than
/// `interval_width` (or its seeds run out).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopRule {
    /// Width of the 95 % interval at which a condition stops (0–1).
    pub interval_width: f64,
    /// Seeds per batch.
    #[serde(default = "default_batch")]
    pub batch: usize,
}

fn default_batch() -> usize {
    4
}

/// One axis: a dotted scene field and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Dotted field path in the scene, e.g. `load.mass_kg`.
    pub field: String,
    /// Values (numbers, strings or booleans, as the field takes).
    pub values: Vec<toml::Value>,
}

/// One run of a sweep: its index, its parameter values and its seed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPlan {
    /// Position in the cross product (the order of results).
    pub index: usize,
    /// (field, value) per axis.
    pub params: Vec<(String, toml::Value)>,
    /// Sea seed, if the sweep sets seeds.
    pub seed: Option<u64>,
}

/// A loaded, checked sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The spec.
    pub spec: SweepSpec,
    /// The sweep file.
    pub path: PathBuf,
    /// The base scene's text.
    pub base_text: String,
    /// The base scene's path.
    pub base_path: PathBuf,
    /// SHA-256 of the sweep file and the base scene: shards of one sweep share it.
    pub sha256: String,
    /// Every run, in order.
    pub runs: Vec<RunPlan>,
}

/// One line of `results.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Run index.
    pub run: usize,
    /// Sweep hash.
    pub sweep_sha256: String,
    /// Parameter values, as text.
    pub params: BTreeMap<String, String>,
    /// Sea seed.
    pub seed: u64,
    /// "complete" or "incomplete".
    pub status: String,
    /// Why not complete.
    pub error: Option<String>,
    /// Metrics of the run summary.
    pub metrics: BTreeMap<String, f64>,
    /// Statistics per quantity.
    pub quantities: BTreeMap<String, Stats>,
}

fn sweep_err(path: &Path, field: &str, msg: impl Into<String>) -> InputErrors {
    InputErrors::single(path, field, msg)
}

impl Sweep {
    /// Reads and checks a sweep file: every run's scene is built and validated now,
    /// so a bad value stops the sweep before anything runs.
    pub fn load(path: &Path) -> Result<Sweep> {
        let bytes = std::fs::read(path)
            .map_err(|e| sweep_err(path, "(file)", format!("cannot read the sweep file: {e}")))?;
        let text = crate::input::utf8_text(bytes, path, "a sweep file is TOML text")?;
        if crate::app::file_kind(&text) == crate::app::FileKind::Scene {
            return Err(sweep_err(
                path,
                "(file)",
                "is a scene file, not a sweep or study file: run it with `ahcsim run`",
            )
            .into());
        }
        let map = SourceMap::new(&text);
        let spec: SweepSpec = toml::from_str(&text).map_err(|e| map.input_error(&e, path))?;
        if let Some(st) = &spec.stop {
            if !(st.interval_width > 0.0 && st.interval_width <= 1.0) {
                return Err(sweep_err(
                    path,
                    "stop.interval_width",
                    format!("{} is outside the allowed range 0 to 1", st.interval_width),
                )
                .into());
            }
            if st.batch == 0 {
                return Err(sweep_err(path, "stop.batch", "must be at least 1").into());
            }
        }
        let name_ok = !spec.name.is_empty()
            && spec.name.len() <= 100
            && !matches!(spec.name.as_str(), "." | "..")
            && spec
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if !name_ok {
            return Err(sweep_err(
                path,
                "name",
                format!(
                    "`{}` cannot name the sweep's folder: use 1–100 letters, digits, '-', '_' or \
                     '.' (not `.` or `..`)",
                    spec.name
                ),
            )
            .into());
        }
        if let Some(&s) = spec.seeds.iter().find(|&&s| s > i64::MAX as u64) {
            return Err(sweep_err(
                path,
                "seeds",
                format!("{s} is above 2^63 − 1, the largest seed a scene file can hold"),
            )
            .into());
        }
        for (i, s) in spec.seeds.iter().enumerate() {
            if spec.seeds[..i].contains(s) {
                return Err(sweep_err(
                    path,
                    "seeds",
                    format!("seed {s} is listed twice: the same run would count as two"),
                )
                .into());
            }
        }
        if let Some(st) = &spec.stop
            && st.batch >= spec.seeds.len()
            && spec.seeds.len() >= 2
        {
            return Err(sweep_err(
                path,
                "stop.batch",
                format!(
                    "{} seeds a batch runs all {} seeds at once, so the stopping rule never acts; \
                     use a smaller batch",
                    st.batch,
                    spec.seeds.len()
                ),
            )
            .into());
        }
        for (i, a) in spec.axes.iter().enumerate() {
            if a.field == "name" || a.field.starts_with("output") {
                return Err(sweep_err(
                    path,
                    "axis.field",
                    format!(
                        "`{}` is not used by a sweep's runs (they write only results.jsonl and \
                         the tables); sweep a physical field",
                        a.field
                    ),
                )
                .into());
            }
            for (k, v) in a.values.iter().enumerate() {
                if a.values[..k].contains(v) {
                    return Err(sweep_err(
                        path,
                        "axis.values",
                        format!(
                            "`{}` takes {v} twice: the same run would count as two",
                            a.field
                        ),
                    )
                    .into());
                }
            }
            if spec.axes[..i].iter().any(|b| b.field == a.field) {
                return Err(sweep_err(
                    path,
                    "axis.field",
                    format!(
                        "`{}` is swept by two axes; give each field one axis",
                        a.field
                    ),
                )
                .into());
            }
            let clash = match a.field.as_str() {
                "sea.seed" if !spec.seeds.is_empty() => Some("seeds"),
                "simulation.duration_s" if spec.duration_s.is_some() => Some("duration_s"),
                _ => None,
            };
            if let Some(key) = clash {
                return Err(sweep_err(
                    path,
                    "axis.field",
                    format!(
                        "`{}` is swept by an axis and set for every run by `{key}`; keep one",
                        a.field
                    ),
                )
                .into());
            }
        }
        if spec.stop.is_some() && spec.seeds.len() < 2 {
            return Err(sweep_err(
                path,
                "seeds",
                "a stopping rule ([stop]) runs seeds in batches until the interval is narrow: \
                 give at least two seeds",
            )
            .into());
        }
        if spec.axes.iter().any(|a| a.values.is_empty()) {
            return Err(
                sweep_err(path, "axis.values", "every axis needs at least one value").into(),
            );
        }
        let base_path = path.parent().unwrap_or(Path::new(".")).join(&spec.base);
        let base_text = std::fs::read_to_string(&base_path).map_err(|e| {
            sweep_err(
                path,
                "base",
                format!("cannot read {}: {e}", base_path.display()),
            )
        })?;
        if crate::app::file_kind(&base_text) == crate::app::FileKind::Sweep {
            return Err(sweep_err(
                path,
                "base",
                format!(
                    "{} is a sweep file; the base of a sweep is a scene",
                    base_path.display()
                ),
            )
            .into());
        }
        // Seeds draw a spectrum's phases: any other sea is the same for every seed,
        // and its runs would count as independent trials.
        let source = toml::from_str::<toml::Table>(&base_text)
            .ok()
            .and_then(|t| t.get("sea")?.get("source")?.as_str().map(str::to_string));
        if !spec.seeds.is_empty()
            && !spec.axes.iter().any(|a| a.field == "sea.source")
            && source.as_deref() != Some("spectrum")
        {
            return Err(sweep_err(
                path,
                "seeds",
                format!(
                    "vary a spectrum sea's phases, but the base's sea is {}: every seed would \
                     give the same run",
                    source.map_or("a bare line's or calm".to_string(), |s| format!("\"{s}\""))
                ),
            )
            .into());
        }
        let mut runs = vec![];
        let seeds: Vec<Option<u64>> = if spec.seeds.is_empty() {
            vec![None]
        } else {
            spec.seeds.iter().map(|&s| Some(s)).collect()
        };
        let mut combos: Vec<Vec<(String, toml::Value)>> = vec![vec![]];
        for a in &spec.axes {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    a.values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((a.field.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        for params in combos {
            for &seed in &seeds {
                runs.push(RunPlan {
                    index: runs.len(),
                    params: params.clone(),
                    seed,
                });
            }
        }
        let mut sweep = Sweep {
            spec,
            path: path.to_path_buf(),
            base_text,
            base_path,
            sha256: String::new(),
            runs,
        };
        // The hash covers the sweep file, the base scene and every file a run
        // reads (records, RAO tables), so shards and resumed runs of a changed
        // input never mix.
        let mut h = Sha256::new();
        h.update(text.as_bytes());
        h.update(sweep.base_text.as_bytes());
        let mut files = std::collections::BTreeSet::new();
        for r in &sweep.runs {
            let scene = sweep.scene(r)?;
            files.extend(crate::app::files_read(&scene));
        }
        for f in &files {
            h.update(f.to_string_lossy().as_bytes());
            h.update(std::fs::read(f).map_err(|e| Error::io(f, e))?);
        }
        sweep.sha256 = format!("{:x}", h.finalize());
        Ok(sweep)
    }

    /// The validated scene of one run.
    pub fn scene(&self, run: &RunPlan) -> Result<Scene> {
        let mut doc: toml::Table = toml::from_str(&self.base_text)
            .map_err(|e| sweep_err(&self.base_path, "(document)", e.message().to_string()))?;
        let mut set = |field: &str, value: toml::Value| -> std::result::Result<(), InputErrors> {
            let parts: Vec<&str> = field.split('.').collect();
            let mut t = &mut doc;
            for p in &parts[..parts.len() - 1] {
                t = t
                    .entry(p.to_string())
                    .or_insert_with(|| toml::Value::Table(Default::default()))
                    .as_table_mut()
                    .ok_or_else(|| {
                        sweep_err(
                            &self.path,
                            field,
                            format!("`{p}` is not a table in the base scene"),
                        )
                    })?;
            }
            t.insert(parts[parts.len() - 1].to_string(), value);
            Ok(())
        };
        for (f, v) in &run.params {
            set(f, v.clone())?;
        }
        if let Some(seed) = run.seed {
            set("sea.seed", toml::Value::Integer(seed as i64))?;
        }
        if let Some(d) = self.spec.duration_s {
            set("simulation.duration_s", toml::Value::Float(d))?;
        }
        let text = toml::to_string(&doc).map_err(|e| Error::Other(e.to_string()))?;
        // Errors in the scene name the sweep file and the run, with the scene's
        // field; errors in a record or table the scene reads name that file.
        let relabel = |e: InputErrors| -> Error {
            let label = run_label(run);
            InputErrors(
                e.0.into_iter()
                    .map(|mut x| {
                        if x.file == self.base_path {
                            x.file = self.path.clone();
                            x.line = None;
                            x.column = None;
                        }
                        x.message = format!("{} (run {}: {label})", x.message, run.index);
                        x
                    })
                    .collect(),
            )
            .into()
        };
        let scene = Scene::from_toml_str(&text, &self.base_path).map_err(relabel)?;
        let varied: Vec<&str> = self.spec.axes.iter().map(|a| a.field.as_str()).collect();
        match crate::model::preflight::check_varied(&scene, &self.base_path, &text, &varied) {
            Ok(_) => Ok(scene),
            Err(Error::Input(e)) => Err(relabel(e)),
            Err(e) => Err(e),
        }
    }

    /// The output folder.
    pub fn out_dir(&self, out: Option<&Path>) -> PathBuf {
        out.map(|p| p.components().collect())
            .or_else(|| self.spec.out.clone())
            .unwrap_or_else(|| PathBuf::from("runs/sweeps").join(&self.spec.name))
    }
}

/// A parameter value as a table cell: strings without their TOML quotes.
fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn run_label(run: &RunPlan) -> String {
    let mut parts: Vec<String> = run
        .params
        .iter()
        .map(|(f, v)| format!("{f} = {v}"))
        .collect();
    if let Some(s) = run.seed {
        parts.push(format!("seed = {s}"));
    }
    parts.join(", ")
}

/// Wilson score interval for a binomial proportion: `successes` out of `n` at the
/// normal quantile `z` (1.96 for 95 %). Returns (low, high); (0, 1) for n = 0.
pub fn wilson_interval(successes: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// A shard "K/N": 1 ≤ K ≤ N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K.
    pub k: usize,
    /// N.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (k, n) = s.split_once('/').ok_or("a shard is K/N, e.g. 2/8")?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| "K is not a whole number")?,
            n.trim().parse().map_err(|_| "N is not a whole number")?,
        );
        if n == 0 || k == 0 || k > n {
            return Err(format!("shard {k}/{n}: need 1 ≤ K ≤ N"));
        }
        Ok(Shard { k, n })
    }
}

/// Runs one plan and returns its result line.
pub fn run_one(sweep: &Sweep, plan: &RunPlan) -> Result<RunResult> {
    let scene = sweep.scene(plan)?;
    let motion = ShipMotion::from_scene(&scene)?;
    let (series, failure) = match scene.model {
        Model::Rigid => crate::model::rigid::run(&scene, &motion),
        Model::Flexible => crate::model::flexible::run(&scene, &motion),
    };
    // An interrupted run is no result: it is not written, and `--resume` runs it.
    if let Some(e @ Error::Interrupted { .. }) = failure {
        return Err(e);
    }
    let summary = crate::app::summarize(&scene, &series, "", failure.as_ref());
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
    })
}

fn read_results(path: &Path) -> Result<Vec<RunResult>> {
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(Error::io(path, e)),
    };
    let mut out = vec![];
    for (i, line) in std::io::BufReader::new(f).lines().enumerate() {
        let line = line.map_err(|e| Error::io(path, e))?;
        if line.trim().is_empty() {
            continue;
        }
        // A line cut short by a kill is dropped (and re-run on resume), and so is
        // a run an earlier version wrote after an interrupt.
        match serde_json::from_str::<RunResult>(&line) {
            Ok(r)
                if r.error
                    .as_deref()
                    .is_some_and(|e| e.starts_with("interrupted")) =>
            {
                eprintln!(
                    "{}:{}: run {} was interrupted; it runs again",
                    path.display(),
                    i + 1,
                    r.run
                )
            }
            Ok(r) => out.push(r),
            Err(_) => eprintln!(
                "{}:{}: ignoring an incomplete result line",
                path.display(),
                i + 1
            ),
        }
    }
    Ok(out)
}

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
    let results: Vec<RunResult> = mine
        .iter()
        .filter_map(|p| done.get(&p.index).cloned())
        .collect();
    write_tables(sweep, dir, &results)?;
    Ok(results)
}

/// The results already in `dir/results.jsonl` with `resume` (checked to be this
/// sweep's), else none (and the file is removed).
pub fn previous_results(
    sweep: &Sweep,
    dir: &Path,
    resume: bool,
) -> Result<BTreeMap<usize, RunResult>> {
    // Every check first: a refused sweep touches nothing in the folder.
    check_batch_dir(sweep, dir)?;
    let results_path = dir.join("results.jsonl");
    let old = read_results(&results_path)?;
    if let Some(r) = old.iter().find(|r| r.sweep_sha256 != sweep.sha256) {
        let (field, what) = if resume {
            (
                "--resume",
                "resume in that sweep's folder or start afresh without --resume",
            )
        } else {
            (
                "--out",
                "they would be lost: give another --out, or remove the file",
            )
        };
        return Err(sweep_err(
            &sweep.path,
            field,
            format!(
                "{} holds results of another sweep (hash {}), or of this file or the files it \
                 reads before they changed; {what}",
                results_path.display(),
                r.sweep_sha256
            ),
        )
        .into());
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    // The tables are written again at the end; until then none may stand beside
    // results they do not summarise.
    for f in TABLE_FILES {
        let p = dir.join(f);
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
    }
    let mut done = BTreeMap::new();
    if resume {
        for r in old {
            done.insert(r.run, r);
        }
    } else if results_path.exists() {
        // Starting afresh replaces this sweep's earlier results.
        std::fs::remove_file(&results_path).map_err(|e| Error::io(&results_path, e))?;
    }
    Ok(done)
}

/// Whether `dir` could take this sweep's outputs afresh: a folder of its own
/// files whose results, if any, are this sweep's (what `sweep` checks first).
pub fn check_fresh_dir(sweep: &Sweep, dir: &Path) -> Result<()> {
    check_batch_dir(sweep, dir)?;
    let results_path = dir.join("results.jsonl");
    if let Some(r) = read_results(&results_path)?
        .iter()
        .find(|r| r.sweep_sha256 != sweep.sha256)
    {
        return Err(sweep_err(
            &sweep.path,
            "out",
            format!(
                "{} holds results of another sweep (hash {}); they would be lost",
                results_path.display(),
                r.sweep_sha256
            ),
        )
        .into());
    }
    Ok(())
}

/// The files a sweep or study folder holds; nothing else there is replaced.
pub const BATCH_FILES: &[&str] = &[
    "results.jsonl",
    "summary.csv",
    "summary.md",
    "escape_study.csv",
    "escape_study.md",
    "*.png",
];

/// The tables written from `results.jsonl` at the end of a sweep or study.
const TABLE_FILES: &[&str] = &[
    "summary.csv",
    "summary.md",
    "escape_study.csv",
    "escape_study.md",
];

/// Whether `dir` may take a sweep's outputs ([`crate::observe::check_out_dir`]):
/// an input error on the sweep file if not.
pub fn check_batch_dir(sweep: &Sweep, dir: &Path) -> Result<()> {
    crate::observe::check_out_dir(dir, BATCH_FILES)
        .map_err(|m| sweep_err(&sweep.path, "--out", m).into())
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
        let b = indicatif::ProgressBar::new(todo.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta} {msg}",
            )
            .expect("valid template"),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let fresh: Vec<Result<RunResult>> = todo
        .par_iter()
        .map(|plan| {
            if crate::error::stop_requested() {
                return Err(Error::Interrupted { time_s: 0.0 });
            }
            let r = run_one(sweep, plan)?;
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

/// Merges shard folders into `dir`: the results must come from one sweep (same
/// hash), no run twice; with `complete`, every run of the sweep must be present.
pub fn merge(sweep: &Sweep, shards: &[PathBuf], dir: &Path) -> Result<Vec<RunResult>> {
    let same = |a: &Path, b: &Path| match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    if let Some(s) = shards.iter().find(|s| same(s, dir)) {
        return Err(sweep_err(
            &sweep.path,
            "--out",
            format!(
                "{} is one of the shards; merge into a new folder so the shard's results stay",
                s.display()
            ),
        )
        .into());
    }
    let mut all: BTreeMap<usize, RunResult> = BTreeMap::new();
    for s in shards {
        let p = s.join("results.jsonl");
        if !p.is_file() {
            return Err(sweep_err(&p, "(file)", "no results.jsonl in this shard folder").into());
        }
        for r in read_results(&p)? {
            if r.sweep_sha256 != sweep.sha256 {
                return Err(sweep_err(
                    &p,
                    "sweep_sha256",
                    format!("run {} comes from another sweep", r.run),
                )
                .into());
            }
            if all.insert(r.run, r.clone()).is_some() {
                return Err(sweep_err(
                    &p,
                    "run",
                    format!("run {} appears in more than one shard", r.run),
                )
                .into());
            }
        }
    }
    let missing: BTreeSet<usize> = sweep
        .runs
        .iter()
        .map(|r| r.index)
        .filter(|i| !all.contains_key(i))
        .collect();
    if !missing.is_empty() {
        return Err(sweep_err(
            &sweep.path,
            "shards",
            format!(
                "the shards lack {} of {} runs (first missing: {}); merge every shard's folder",
                missing.len(),
                sweep.runs.len(),
                missing.iter().next().expect("non-empty")
            ),
        )
        .into());
    }
    check_batch_dir(sweep, dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let results: Vec<RunResult> = all.into_values().collect();
    let mut text = String::new();
    for r in &results {
        text.push_str(&serde_json::to_string(r).map_err(|e| Error::Other(e.to_string()))?);
        text.push('\n');
    }
    std::fs::write(dir.join("results.jsonl"), text).map_err(|e| Error::io(dir, e))?;
    write_tables(sweep, dir, &results)?;
    Ok(results)
}

/// The quantities tabulated per run: (column, quantity, statistic, scale).
const TABLE: &[(&str, &str, &str, f64)] = &[
    ("load_disp_min_m", "load_displacement_z_m", "min", 1.0),
    ("load_disp_max_m", "load_displacement_z_m", "max", 1.0),
    ("load_vel_max_m_s", "load_velocity_z_m_s", "max", 1.0),
    ("tension_min_kN", "rope_tension_n", "min", 1e-3),
    ("tension_max_kN", "rope_tension_n", "max", 1e-3),
];

/// Writes `summary.csv` and `summary.md` for `results`.
pub fn write_tables(sweep: &Sweep, dir: &Path, results: &[RunResult]) -> Result<()> {
    let fields: Vec<&str> = sweep.spec.axes.iter().map(|a| a.field.as_str()).collect();
    let mut header: Vec<String> = vec!["run".into()];
    header.extend(fields.iter().map(|f| f.to_string()));
    header.extend(["seed".into(), "status".into()]);
    header.extend(TABLE.iter().map(|t| t.0.to_string()));
    header.extend([
        "compensation_efficiency_std".into(),
        "slack_fraction".into(),
    ]);
    let mut rows = Vec::with_capacity(results.len());
    for r in results {
        let mut row: Vec<String> = vec![r.run.to_string()];
        row.extend(
            fields
                .iter()
                .map(|f| r.params.get(*f).cloned().unwrap_or_default()),
        );
        row.extend([r.seed.to_string(), r.status.clone()]);
        for (_, q, stat, scale) in TABLE {
            row.push(r.quantities.get(*q).map_or(String::new(), |s| {
                let v = match *stat {
                    "min" => s.min,
                    _ => s.max,
                };
                format!("{:.4}", v * scale)
            }));
        }
        for m in ["compensation_efficiency_std", "slack_fraction"] {
            row.push(
                r.metrics
                    .get(m)
                    .map_or(String::new(), |v| format!("{v:.4}")),
            );
        }
        rows.push(row);
    }
    crate::observe::write_table(
        dir,
        "summary",
        &format!("# Sweep {}\n\n", sweep.spec.name),
        &header,
        &rows,
    )
}
