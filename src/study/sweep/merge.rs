//! Merging the results of a sweep's shards.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

use super::resume::{check_fresh_dir, read_results};
use super::tables::write_tables;
use super::{KeepSeries, RunResult, Sweep, series_path, sweep_err};

/// Merges shard folders into `dir`: the results must come from one sweep (same
/// hash), no run twice, every run of the sweep present; an escape study's
/// shards give its tables too.
pub fn merge(sweep: &Sweep, shards: &[PathBuf], dir: &Path) -> Result<Vec<RunResult>> {
    let same = crate::observe::same_path;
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
    for (i, s) in shards.iter().enumerate() {
        if let Some(j) = shards[..i].iter().position(|e| same(e, s)) {
            return Err(sweep_err(
                s,
                "SHARDS",
                format!(
                    "is given twice (shards {} and {}): name each shard's folder once",
                    j + 1,
                    i + 1
                ),
            )
            .into());
        }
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
    // Not onto another sweep's results (a folder of this sweep's is replaced).
    check_fresh_dir(sweep, dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let results: Vec<RunResult> = all.into_values().collect();
    let mut text = String::new();
    for r in &results {
        text.push_str(&serde_json::to_string(r).map_err(|e| Error::Other(e.to_string()))?);
        text.push('\n');
    }
    std::fs::write(dir.join("results.jsonl"), text).map_err(|e| Error::io(dir, e))?;
    copy_series(sweep, shards, dir, &results)?;
    write_tables(sweep, dir, &results)?;
    // The shards of an escape study (`ahcsim escape-study --shard`): its tables
    // too, as one machine's study writes them.
    if shards.iter().any(|s| s.join("escape_study.csv").is_file()) {
        crate::study::escape::study_tables(sweep, dir, &results)?;
    }
    Ok(results)
}

/// With `keep_series`, copies each result's kept series from the shard that ran
/// it into `dir` (the same bytes: a merged folder equals a one-machine sweep's).
fn copy_series(sweep: &Sweep, shards: &[PathBuf], dir: &Path, results: &[RunResult]) -> Result<()> {
    if sweep.spec.keep_series != Some(KeepSeries::Parquet) {
        return Ok(());
    }
    for r in results {
        let to = series_path(dir, r.run);
        let Some(from) = shards
            .iter()
            .map(|s| series_path(s, r.run))
            .find(|p| p.is_file())
        else {
            return Err(sweep_err(
                &sweep.path,
                "keep_series",
                format!(
                    "no shard folder holds run {}'s series ({}), which keep_series asks for",
                    r.run,
                    series_path(Path::new(""), r.run).display()
                ),
            )
            .into());
        };
        let folder = to.parent().expect("in series/");
        std::fs::create_dir_all(folder).map_err(|e| Error::io(folder, e))?;
        std::fs::copy(&from, &to).map_err(|e| Error::io(&to, e))?;
    }
    Ok(())
}
