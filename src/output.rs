//! Run outputs: a time series with units, its statistics, and the run folder
//! (CSV, JSON summary, Markdown table), written completely or not at all.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Running min, max, mean and M2 (Welford) of one column.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Running {
    n: f64,
    min: f64,
    max: f64,
    mean: f64,
    m2: f64,
}

impl Running {
    fn new() -> Self {
        Running {
            n: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            mean: 0.0,
            m2: 0.0,
        }
    }

    fn push(&mut self, x: f64) {
        self.n += 1.0;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        let d = x - self.mean;
        self.mean += d / self.n;
        self.m2 += d * (x - self.mean);
    }

    fn stats(&self, unit: &str) -> Stats {
        if self.n == 0.0 {
            return Stats::of(&[], unit);
        }
        Stats {
            unit: unit.into(),
            min: self.min,
            max: self.max,
            mean: self.mean,
            std: (self.m2 / self.n).sqrt(),
        }
    }
}

/// Slack statistics gathered row by row: a sample is slack when any flexible
/// joint is slack (`slack_joints` > 0) or, for the rigid rope, when the tension is
/// negative (the rope would have to push).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlackStats {
    /// Samples seen.
    pub samples: usize,
    /// Slack samples.
    pub slack_samples: usize,
    /// Times the wire went slack.
    pub events: usize,
    /// Highest top tension within 2 s after a slack spell ends (N).
    pub snap_peak_n: f64,
    /// Lowest tension at the load (N).
    pub min_load_tension_n: f64,
    prev_slack: bool,
    snap_until: Option<f64>,
}

impl SlackStats {
    fn push(&mut self, t: f64, top: f64, slack_joints: Option<f64>, load: f64) {
        let slack = slack_joints.map_or(top < 0.0, |n| n > 0.0);
        if self.samples == 0 {
            self.min_load_tension_n = f64::INFINITY;
        }
        self.samples += 1;
        if slack {
            self.slack_samples += 1;
            if !self.prev_slack && self.samples > 1 {
                self.events += 1;
            }
        }
        if self.prev_slack && !slack {
            self.snap_until = Some(t + 2.0);
        }
        if let Some(end) = self.snap_until {
            if t <= end {
                self.snap_peak_n = self.snap_peak_n.max(top);
            } else {
                self.snap_until = None;
            }
        }
        self.min_load_tension_n = self.min_load_tension_n.min(load);
        self.prev_slack = slack;
    }
}

/// Columns of equal length, each with a name and a unit. Statistics are kept as
/// rows arrive; the rows themselves are kept in memory, or streamed to a CSV file
/// (see [`TimeSeries::stream_to`]) so a long run's memory stays flat.
#[derive(Debug)]
pub struct TimeSeries {
    columns: Vec<(String, String)>,
    data: Vec<Vec<f64>>,
    keep: bool,
    rows: usize,
    running: Vec<Running>,
    slack: Option<(usize, usize, Option<usize>, usize, SlackStats)>,
    sink: Option<(PathBuf, std::io::BufWriter<std::fs::File>)>,
    /// Figures the model reports beside the series (events such as a sheave
    /// escape); they go into the summary's metrics.
    pub events: BTreeMap<String, f64>,
}

impl TimeSeries {
    /// An empty series with these (name, unit) columns, kept in memory.
    pub fn new(columns: &[(&str, &str)]) -> Self {
        let pos = |n: &str| columns.iter().position(|(c, _)| *c == n);
        let slack = match (pos("time_s"), pos("rope_tension_n")) {
            (Some(t), Some(top)) => Some((
                t,
                top,
                pos("slack_joints"),
                pos("load_tension_n").unwrap_or(top),
                SlackStats::default(),
            )),
            _ => None,
        };
        TimeSeries {
            columns: columns
                .iter()
                .map(|(n, u)| (n.to_string(), u.to_string()))
                .collect(),
            data: vec![Vec::new(); columns.len()],
            keep: true,
            rows: 0,
            running: vec![Running::new(); columns.len()],
            slack,
            sink: None,
            events: BTreeMap::new(),
        }
    }

    /// An empty series that streams its rows to a CSV file at `path`.
    pub fn streaming(columns: &[(&str, &str)], path: &Path) -> Result<Self> {
        let mut s = TimeSeries::new(columns);
        s.stream_to(path)?;
        Ok(s)
    }

    /// From now on, writes rows to a CSV file at `path` (header first) instead of
    /// keeping them; call before the first row.
    pub fn stream_to(&mut self, path: &Path) -> Result<()> {
        let f = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
        let mut w = std::io::BufWriter::new(f);
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        writeln!(w, "{}", names.join(",")).map_err(|e| Error::io(path, e))?;
        self.sink = Some((path.to_path_buf(), w));
        self.keep = false;
        Ok(())
    }

    /// Flushes a streamed CSV to disk.
    pub fn flush(&mut self) -> Result<()> {
        if let Some((p, w)) = &mut self.sink {
            w.flush()
                .and_then(|_| w.get_ref().sync_all())
                .map_err(|e| Error::io(p, e))?;
        }
        Ok(())
    }

    /// Appends one row (one value per column).
    pub fn push(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.columns.len(), "row width");
        for (r, &x) in self.running.iter_mut().zip(row) {
            r.push(x);
        }
        if let Some((t, top, sj, load, s)) = &mut self.slack {
            s.push(row[*t], row[*top], sj.map(|i| row[i]), row[*load]);
        }
        if self.keep {
            for (c, &x) in self.data.iter_mut().zip(row) {
                c.push(x);
            }
        }
        if let Some((_, w)) = &mut self.sink {
            let mut line = String::with_capacity(16 * row.len());
            for (i, x) in row.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(&format!("{x}"));
            }
            line.push('\n');
            // A write error surfaces at flush().
            let _ = w.write_all(line.as_bytes());
        }
        self.rows += 1;
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// A column by name (None when streamed or unknown).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        if !self.keep {
            return None;
        }
        self.columns
            .iter()
            .position(|(n, _)| n == name)
            .map(|i| &self.data[i][..])
    }

    /// (name, unit) pairs.
    pub fn columns(&self) -> &[(String, String)] {
        &self.columns
    }

    /// The largest time reached (s).
    pub fn time_span(&self) -> f64 {
        self.columns
            .iter()
            .position(|(n, _)| n == "time_s")
            .filter(|&i| self.running[i].n > 0.0)
            .map_or(0.0, |i| self.running[i].max)
    }

    /// CSV text of a series kept in memory; the header names each column with its
    /// unit in the name.
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        s.push_str(&names.join(","));
        s.push('\n');
        for r in 0..self.data.first().map_or(0, Vec::len) {
            for (i, c) in self.data.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                s.push_str(&format!("{}", c[r]));
            }
            s.push('\n');
        }
        s
    }

    /// Statistics of every column but time.
    pub fn stats(&self) -> BTreeMap<String, Stats> {
        self.columns
            .iter()
            .zip(&self.running)
            .filter(|((n, _), _)| n != "time_s")
            .map(|((n, u), r)| (n.clone(), r.stats(u)))
            .collect()
    }

    /// Slack statistics, when the series has a rope tension column.
    pub fn slack(&self) -> Option<&SlackStats> {
        self.slack.as_ref().map(|s| &s.4)
    }
}

/// Min, max, mean and (population) standard deviation of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Unit.
    pub unit: String,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
}

impl Stats {
    /// Statistics of `d` (all zero for an empty slice).
    pub fn of(d: &[f64], unit: &str) -> Self {
        if d.is_empty() {
            return Stats {
                unit: unit.into(),
                min: 0.0,
                max: 0.0,
                mean: 0.0,
                std: 0.0,
            };
        }
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        Stats {
            unit: unit.into(),
            min: d.iter().cloned().fold(f64::INFINITY, f64::min),
            max: d.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            mean,
            std: var.sqrt(),
        }
    }
}

/// The JSON summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// ahcsim version that made the run.
    pub ahcsim_version: String,
    /// Scene name.
    pub scene_name: String,
    /// SHA-256 of the canonical scene (and of any record it reads).
    pub scene_sha256: String,
    /// Sea seed.
    pub seed: u64,
    /// Model.
    pub model: String,
    /// "complete", or "incomplete" when the run stopped early.
    pub status: String,
    /// Why the run stopped early.
    pub error: Option<String>,
    /// Simulated time covered by the outputs.
    pub simulated_s: f64,
    /// Output samples.
    pub samples: usize,
    /// Derived figures (efficiency, slack fraction, …).
    pub metrics: BTreeMap<String, f64>,
    /// Per-quantity statistics.
    pub quantities: BTreeMap<String, Stats>,
}

/// The files a run folder holds: nothing else is ever replaced.
pub const RUN_FILES: &[&str] = &[
    "timeseries.csv",
    "summary.json",
    "summary.md",
    "run.rrd",
    "time_histories.png",
];

/// Whether `dir` may be written as an output folder holding `files`: it does not
/// exist, or it is a folder holding nothing but such files (an earlier output
/// of this program). Refuses, with the reason, a path that is a file, the
/// working folder or one of its parents, a folder that holds anything else, or
/// a path whose last part cannot name a folder (`.`, `..`, empty).
pub fn check_out_dir(dir: &Path, files: &[&str]) -> std::result::Result<(), String> {
    let last = dir.components().next_back();
    if !matches!(last, Some(std::path::Component::Normal(_))) {
        return Err(format!(
            "`{}` does not name a folder of its own; give a new folder's name",
            dir.display()
        ));
    }
    if let Some(name) = dir.file_name()
        && name.len() > 200
    {
        return Err(format!(
            "the folder name is {} bytes long (at most 200)",
            name.len()
        ));
    }
    let text = dir.to_string_lossy();
    if text.contains('\\') {
        return Err(format!(
            "`{text}` holds a backslash: paths here are written with `/`"
        ));
    }
    if text.starts_with('~') {
        return Err(format!(
            "`{text}` starts with `~`, which only a shell expands; write the folder out"
        ));
    }
    let mut up = dir.parent();
    while let Some(a) = up {
        if a.as_os_str().is_empty() {
            break;
        }
        if a.exists() {
            if !a.is_dir() {
                return Err(format!(
                    "`{}` is a file, so no folder can be made under it",
                    a.display()
                ));
            }
            break;
        }
        up = a.parent();
    }
    if let (Ok(cwd), Ok(abs)) = (std::env::current_dir(), std::fs::canonicalize(dir))
        && cwd.starts_with(&abs)
    {
        return Err(format!(
            "`{}` is the working folder or one of its parents; give a new folder's name",
            dir.display()
        ));
    }
    match std::fs::symlink_metadata(dir) {
        Err(_) => Ok(()),
        Ok(m) if !m.is_dir() => Err(format!(
            "`{}` is an existing file, not an output folder; give a folder's name (the file \
             is left as it is)",
            dir.display()
        )),
        Ok(_) => {
            let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let mut foreign = vec![];
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                let known = files.iter().any(|f| {
                    f.strip_prefix("*.")
                        .map_or(*f == name, |ext| name.ends_with(&format!(".{ext}")))
                });
                if !known || !e.file_type().is_ok_and(|t| t.is_file()) {
                    foreign.push(name);
                }
            }
            if foreign.is_empty() {
                Ok(())
            } else {
                foreign.sort();
                Err(format!(
                    "`{}` holds files this program did not write ({}{}); they would be \
                     replaced: give another folder, or move them away",
                    dir.display(),
                    foreign[..foreign.len().min(3)].join(", "),
                    if foreign.len() > 3 { ", …" } else { "" }
                ))
            }
        }
    }
}

/// A run folder written atomically: files go into a hidden sibling folder while
/// the run goes on, and [`RunDir::commit`] renames it onto the real name (replacing
/// an earlier run there, which [`check_out_dir`] allows). Dropped without a commit,
/// it leaves nothing behind, not even the parent folders it made; hidden folders
/// of killed runs are removed when the next run of the same folder starts.
#[derive(Debug)]
pub struct RunDir {
    dir: PathBuf,
    tmp: PathBuf,
    made: Vec<PathBuf>,
    committed: bool,
}

/// Whether the process `pid` is running (Linux `/proc`; elsewhere assumed so).
fn alive(pid: u32) -> bool {
    let proc_root = Path::new("/proc");
    !proc_root.is_dir() || proc_root.join(pid.to_string()).exists()
}

impl RunDir {
    /// Creates the temporary folder for `dir`, after checking that `dir` may be
    /// written ([`check_out_dir`]) and removing what killed runs left.
    pub fn create(dir: &Path) -> Result<RunDir> {
        check_out_dir(dir, RUN_FILES).map_err(Error::Other)?;
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut made = vec![];
        let mut p = parent.as_path();
        while !p.as_os_str().is_empty() && !p.exists() {
            made.push(p.to_path_buf());
            match p.parent() {
                Some(q) => p = q,
                None => break,
            }
        }
        std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
        let base = dir
            .file_name()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "run".into());
        let prefix = format!(".{base}.tmp-");
        if let Ok(entries) = std::fs::read_dir(&parent) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                let pid = name
                    .strip_prefix(&prefix)
                    .map(|r| r.strip_suffix(".old").unwrap_or(r))
                    .and_then(|r| r.parse::<u32>().ok());
                if let Some(pid) = pid
                    && (pid == std::process::id() || !alive(pid))
                {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let tmp = parent.join(format!("{prefix}{}", std::process::id()));
        let created = std::fs::create_dir(&tmp).map_err(|e| Error::io(&tmp, e));
        let run_dir = RunDir {
            dir: dir.to_path_buf(),
            tmp,
            made,
            committed: false,
        };
        created.map(|_| run_dir)
    }

    /// Where a file of the run goes while the run is in progress.
    pub fn path(&self, name: &str) -> PathBuf {
        self.tmp.join(name)
    }

    /// Writes the remaining files and moves the folder into place.
    pub fn commit(mut self, files: &[(&str, String)]) -> Result<()> {
        for (name, contents) in files {
            let p = self.tmp.join(name);
            let mut f = std::fs::File::create(&p).map_err(|e| Error::io(&p, e))?;
            f.write_all(contents.as_bytes())
                .and_then(|_| f.sync_all())
                .map_err(|e| Error::io(&p, e))?;
        }
        let dir = self.dir.clone();
        // Checked again: the folder may have changed while the run went on.
        check_out_dir(&dir, RUN_FILES).map_err(Error::Other)?;
        if dir.exists() {
            let old = self.tmp.with_file_name(format!(
                "{}.old",
                self.tmp.file_name().expect("named").to_string_lossy()
            ));
            std::fs::rename(&dir, &old).map_err(|e| Error::io(&dir, e))?;
            if let Err(e) = std::fs::rename(&self.tmp, &dir) {
                // Put the earlier run back where it was.
                let _ = std::fs::rename(&old, &dir);
                return Err(Error::io(&dir, e));
            }
            std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))?;
        } else {
            std::fs::rename(&self.tmp, &dir).map_err(|e| Error::io(&dir, e))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
            // The parents this run made, innermost first, if still empty.
            for p in &self.made {
                let _ = std::fs::remove_dir(p);
            }
        }
    }
}

/// A range "a to b" with a sign on each end, as the paper's tables print them.
pub fn range_text(s: &Stats, scale: f64, decimals: usize) -> String {
    format!(
        "{:+.*} to {:+.*}",
        decimals,
        s.min * scale,
        decimals,
        s.max * scale
    )
}

/// A Markdown table in the form of the paper's Table 2: displacement, velocity and
/// acceleration ranges of ship (heave at O), hoisting point B and load (about its
/// static position), and the rope tension range.
pub fn table2_markdown(summary: &Summary) -> String {
    let q = &summary.quantities;
    let cell = |name: &str, scale: f64, dec: usize| {
        q.get(name)
            .map_or_else(|| "/".to_string(), |s| range_text(s, scale, dec))
    };
    let mut s = format!(
        "# {} — ranges in the form of Table 2 (Xie et al. 2023)\n\n\
         Model: {}, status: {}, simulated {:.1} s, {} samples, seed {}.\n\n\
         | Object | Displacement (m) | Velocity (m/s) | Acceleration (m/s²) | Tension (kN) |\n\
         |---|---|---|---|---|\n",
        summary.scene_name,
        summary.model,
        summary.status,
        summary.simulated_s,
        summary.samples,
        summary.seed
    );
    for (label, prefix) in [
        ("Ship (heave at O)", "ship_heave"),
        ("Hoisting point B", "b_heave"),
        ("Load", "load"),
    ] {
        let disp = if prefix == "load" {
            "load_displacement_z_m".to_string()
        } else {
            format!("{prefix}_m")
        };
        let (vel, acc) = if prefix == "load" {
            (
                "load_velocity_z".to_string(),
                "load_acceleration_z".to_string(),
            )
        } else {
            (
                format!("{prefix}_velocity"),
                format!("{prefix}_acceleration"),
            )
        };
        s.push_str(&format!(
            "| {label} | {} | {} | {} | / |\n",
            cell(&disp, 1.0, 2),
            cell(&format!("{vel}_m_s"), 1.0, 2),
            cell(&format!("{acc}_m_s2"), 1.0, 1)
        ));
    }
    s.push_str(&format!(
        "| Rope | / | / | / | {} |\n",
        cell("rope_tension_n", 1e-3, 1)
    ));
    if !summary.metrics.is_empty() {
        s.push_str("\n| Metric | Value |\n|---|---|\n");
        for (k, v) in &summary.metrics {
            // No "-0.0000" for a value that rounds to zero.
            let v = if v.abs() < 5e-5 { 0.0 } else { *v };
            s.push_str(&format!("| {k} | {v:.4} |\n"));
        }
    }
    if let Some(e) = &summary.error {
        s.push_str(&format!("\n**Run incomplete:** {e}\n"));
    }
    s
}

/// Writes a table as `dir/<stem>.csv` and as `dir/<stem>.md`: a Markdown table
/// after `preamble` (a title and any text, ending in a blank line).
pub fn write_table(
    dir: &Path,
    stem: &str,
    preamble: &str,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<()> {
    let mut csv = csv::Writer::from_writer(vec![]);
    let mut md = format!(
        "{preamble}| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    csv.write_record(header)
        .map_err(|e| Error::Other(e.to_string()))?;
    for row in rows {
        md.push_str(&format!("| {} |\n", row.join(" | ")));
        csv.write_record(row)
            .map_err(|e| Error::Other(e.to_string()))?;
    }
    let bytes = csv.into_inner().map_err(|e| Error::Other(e.to_string()))?;
    std::fs::write(dir.join(format!("{stem}.csv")), bytes).map_err(|e| Error::io(dir, e))?;
    std::fs::write(dir.join(format!("{stem}.md")), md).map_err(|e| Error::io(dir, e))?;
    Ok(())
}
