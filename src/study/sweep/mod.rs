//! Parameter sweeps: a base scene, axes of values for dotted scene fields, and
//! seeds; the cross product runs in parallel (rayon), each result is appended to
//! `results.jsonl` as it finishes (so a killed sweep loses only runs in flight and
//! `--resume` skips what is done), and `summary.csv` / `summary.md` are written at
//! the end, in run order. `--shard K/N` runs every N-th run from the K-th, and
//! [`merge`] combines shard outputs.

mod load;
mod merge;
mod resume;
mod run;
mod tables;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::InputErrors;
use crate::observe::Stats;

pub use merge::merge;
pub use resume::{BATCH_FILES, check_batch_dir, check_fresh_dir, order_results, previous_results};
pub use run::{run, run_one, run_plans};
pub use tables::write_tables;

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Keep each run's time series in the sweep folder as
    /// `series/run-<index>.parquet` (`"parquet"`, the same file a run folder's
    /// `timeseries.parquet` is), so extremes across seeds can be recomputed;
    /// absent: none kept. docs/output-formats.md.
    pub keep_series: Option<KeepSeries>,
}

/// The format a sweep keeps its runs' series in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum KeepSeries {
    /// `series/run-<index>.parquet`.
    Parquet,
}

/// Where a sweep folder keeps run `index`'s series.
pub fn series_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(SERIES_DIR).join(format!("run-{index}.parquet"))
}

/// The sweep folder's subfolder of kept series.
pub const SERIES_DIR: &str = "series";

/// The stopping rule of an escape study: seeds run in batches per condition, and
/// a condition stops once its Wilson 95 % interval is narrower than
/// `interval_width` (or its seeds run out).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Dotted field path in the scene, e.g. `load.mass_kg`.
    pub field: String,
    /// Values (numbers, strings or booleans, as the field takes).
    #[schemars(with = "Vec<serde_json::Value>")]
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
    pub metrics: BTreeMap<String, crate::observe::Metric>,
    /// Statistics per quantity.
    pub quantities: BTreeMap<String, Stats>,
    /// The case in words, for captions (absent in folders from before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<crate::observe::case::Case>,
    /// The run's lift-analysis statistics over its analysis window, as in its
    /// summary.json (docs/statistics.md); absent in results written before them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<serde_json::Value>,
}

fn sweep_err(path: &Path, field: &str, msg: impl Into<String>) -> InputErrors {
    InputErrors::single(path, field, msg)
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
