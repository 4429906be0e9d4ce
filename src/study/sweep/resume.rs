//! A sweep folder: its earlier results (for `--resume`) and what it may hold.

use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::Path;

use crate::error::{Error, Result};

use super::{RunResult, Sweep, sweep_err};

pub(super) fn read_results(path: &Path) -> Result<Vec<RunResult>> {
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
                sweep.out_field(dir),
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
            sweep.out_field(dir),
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
    "series/*.parquet",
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
        .map_err(|m| sweep_err(&sweep.path, sweep.out_field(dir), m).into())
}

/// Puts `results.jsonl`'s lines in run order once every run is in (they are
/// appended as runs finish, in an order the threads decide), so the same
/// sweep gives the same bytes. Every line is kept; one that names no run (cut
/// short by a kill) goes last. Written whole or not at all.
pub fn order_results(path: &Path) -> Result<()> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io(path, e)),
    };
    let mut lines: Vec<(u64, &str)> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let run = serde_json::from_str::<serde_json::Value>(l)
                .ok()
                .and_then(|v| v.get("run").and_then(serde_json::Value::as_u64));
            (run.unwrap_or(u64::MAX), l)
        })
        .collect();
    lines.sort_by_key(|l| l.0);
    let ordered: String = lines.iter().map(|l| format!("{}\n", l.1)).collect();
    if ordered == text {
        return Ok(());
    }
    crate::observe::write_atomic(path, ordered.as_bytes())
}
