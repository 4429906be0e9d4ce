//! A run's time series with units, its running statistics, and the summary
//! written beside it.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::observe::Metric;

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

    /// A value between the samples: it counts in the extremes only.
    fn extend(&mut self, x: f64) {
        self.min = self.min.min(x);
        self.max = self.max.max(x);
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
/// negative (the rope would have to push). The slack fraction is over the
/// samples; the events, the snap peak and the lowest load tension over every
/// step (the steps between the samples too).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlackStats {
    /// Samples seen.
    pub samples: usize,
    /// Steps seen (samples and the steps between them).
    steps: usize,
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
    /// The state at one step; `sampled`: a sample of the series.
    fn push(&mut self, t: f64, top: f64, slack_joints: Option<f64>, load: f64, sampled: bool) {
        let slack = slack_joints.map_or(top < 0.0, |n| n > 0.0);
        if self.steps == 0 {
            self.min_load_tension_n = f64::INFINITY;
        }
        self.steps += 1;
        if sampled {
            self.samples += 1;
            self.slack_samples += usize::from(slack);
        }
        if slack && !self.prev_slack && self.steps > 1 {
            self.events += 1;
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
    /// The time column's index.
    time: Option<usize>,
    slack: Option<(usize, usize, Option<usize>, usize, SlackStats)>,
    sink: Option<(PathBuf, std::io::BufWriter<std::fs::File>)>,
    parquet: Option<super::parquet::ParquetSink>,
    window: Option<Capture>,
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
            time: pos("time_s"),
            slack,
            sink: None,
            parquet: None,
            window: None,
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

    /// The series' columns as Parquet float64 columns with their units.
    fn parquet_columns(&self) -> Vec<super::parquet::Column> {
        self.columns
            .iter()
            .map(|(n, u)| super::parquet::Column::float(n, u))
            .collect()
    }

    /// From now on, also writes rows to a Parquet file at `path` (float64 columns,
    /// each with its unit as field metadata; `meta` in the file's key-value
    /// metadata) and no longer keeps them; call before the first row.
    pub fn stream_parquet_to(&mut self, path: &Path, meta: &[(&str, String)]) -> Result<()> {
        self.parquet = Some(super::parquet::ParquetSink::create(
            path,
            &self.parquet_columns(),
            meta,
        )?);
        self.keep = false;
        Ok(())
    }

    /// Closes a streamed Parquet file, with `meta` (the run's status) added to
    /// its key-value metadata; nothing without one.
    pub fn finish_parquet(&mut self, meta: &[(&str, String)]) -> Result<()> {
        match self.parquet.take() {
            Some(p) => p.finish(meta),
            None => Ok(()),
        }
    }

    /// Writes a series kept in memory to a Parquet file at `path`, as
    /// [`TimeSeries::stream_parquet_to`] would have (`meta` in its key-value
    /// metadata); an error for a streamed series, which keeps no rows.
    pub fn write_parquet(&self, path: &Path, meta: &[(&str, String)]) -> Result<()> {
        if !self.keep {
            return Err(Error::Other(format!(
                "{}: the series was streamed, not kept",
                path.display()
            )));
        }
        let mut p = super::parquet::ParquetSink::create(path, &self.parquet_columns(), &[])?;
        let mut row = vec![0.0; self.columns.len()];
        for r in 0..self.data.first().map_or(0, Vec::len) {
            for (x, c) in row.iter_mut().zip(&self.data) {
                *x = c[r];
            }
            p.push(&row);
        }
        p.finish(meta)
    }

    /// From now on, keeps no rows (only the statistics, the window and the
    /// slack figures); for a caller that takes the rows as they come. Call
    /// before the first row.
    pub fn discard_rows(&mut self) {
        self.keep = false;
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
            s.push(row[*t], row[*top], sj.map(|i| row[i]), row[*load], true);
        }
        if let Some(w) = &mut self.window {
            w.push(row);
        }
        if self.keep {
            for (c, &x) in self.data.iter_mut().zip(row) {
                c.push(x);
            }
        }
        if let Some((_, w)) = &mut self.sink {
            // Each value formatted straight into the writer's buffer (no string
            // per value); a write error surfaces at flush().
            for (i, x) in row.iter().enumerate() {
                let _ = if i > 0 {
                    write!(w, ",{x}")
                } else {
                    write!(w, "{x}")
                };
            }
            let _ = w.write_all(b"\n");
        }
        if let Some(p) = &mut self.parquet {
            p.push(row);
        }
        self.rows += 1;
    }

    /// The state at a step between two rows: it counts in the extremes (each
    /// column's min and max, the window's, the snap peak and the lowest load
    /// tension) and the slack events, not in the rows, their means and spreads
    /// or the slack fraction. A peak between the samples is then not lost: a
    /// snap at the top of a slack line lasts about 30 ms (docs/statistics.md).
    pub fn between(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.columns.len(), "row width");
        for (i, (r, &x)) in self.running.iter_mut().zip(row).enumerate() {
            if Some(i) != self.time {
                r.extend(x);
            }
        }
        if let Some((t, top, sj, load, s)) = &mut self.slack {
            s.push(row[*t], row[*top], sj.map(|i| row[i]), row[*load], false);
        }
        if let Some(w) = &mut self.window {
            w.between(row);
        }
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

    /// The largest time of the rows (s): the run's end, which a run ending
    /// between two rows writes as its last ([`crate::observe::Observer::finish`]).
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

    /// From now on, keeps the rows with time in [`start_s`, `end_s`] of those of
    /// the columns `names` the series has (others are skipped), for statistics
    /// over that window; memory: 8 bytes per kept value. Call before the first row.
    pub fn capture_window(&mut self, start_s: f64, end_s: f64, names: &[&str]) {
        let pos = |n: &str| self.columns.iter().position(|(c, _)| c == n);
        let Some(time) = pos("time_s") else {
            return;
        };
        let cols: Vec<usize> = names.iter().filter_map(|n| pos(n)).collect();
        self.window = Some(Capture {
            start_s,
            end_s,
            time,
            data: vec![Vec::new(); cols.len() + 1],
            low: vec![f64::INFINITY; cols.len()],
            high: vec![f64::NEG_INFINITY; cols.len()],
            cols,
        });
    }

    /// The lowest and highest values of column `name` in the window over every
    /// step, the steps between the rows too (None when no window is kept for
    /// that column or no step fell in it).
    pub fn window_extremes(&self, name: &str) -> Option<(f64, f64)> {
        let w = self.window.as_ref()?;
        let i = w.cols.iter().position(|&c| self.columns[c].0 == name)?;
        (w.low[i] <= w.high[i]).then_some((w.low[i], w.high[i]))
    }

    /// The window's times and the values of column `name` in it (None when no
    /// window is kept for that column).
    pub fn window(&self, name: &str) -> Option<(&[f64], &[f64])> {
        let w = self.window.as_ref()?;
        let i = w.cols.iter().position(|&c| self.columns[c].0 == name)?;
        Some((&w.data[0], &w.data[i + 1]))
    }

    /// The window's (start, end) (s), when one is kept.
    pub fn window_span(&self) -> Option<(f64, f64)> {
        self.window.as_ref().map(|w| (w.start_s, w.end_s))
    }

    /// Slack statistics, when the series has a rope tension column.
    pub fn slack(&self) -> Option<&SlackStats> {
        self.slack.as_ref().map(|s| &s.4)
    }
}

/// Rows of some columns inside a time window: `data[0]` the times, then one
/// vector per column of `cols`.
#[derive(Debug)]
struct Capture {
    start_s: f64,
    end_s: f64,
    time: usize,
    cols: Vec<usize>,
    data: Vec<Vec<f64>>,
    /// Each column's extremes in the window over every step.
    low: Vec<f64>,
    high: Vec<f64>,
}

impl Capture {
    fn holds(&self, t: f64) -> bool {
        super::in_window(t, (self.start_s, self.end_s))
    }

    fn push(&mut self, row: &[f64]) {
        let t = row[self.time];
        // A last row may repeat the time of the row before it: keep one.
        if !self.holds(t) || self.data[0].last() == Some(&t) {
            return;
        }
        self.data[0].push(t);
        for (d, &c) in self.data[1..].iter_mut().zip(&self.cols) {
            d.push(row[c]);
        }
        self.between(row);
    }

    /// A step between the rows: its values count in the extremes only.
    fn between(&mut self, row: &[f64]) {
        if !self.holds(row[self.time]) {
            return;
        }
        for ((lo, hi), &c) in self.low.iter_mut().zip(&mut self.high).zip(&self.cols) {
            *lo = lo.min(row[c]);
            *hi = hi.max(row[c]);
        }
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
    /// Scene description.
    pub scene_description: String,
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
    /// The case in words (sea, AHC mode, requested length), for captions.
    pub case: super::case::Case,
    /// Lift-analysis statistics over the analysis window (None when the run
    /// ended before the window began).
    pub analysis: Option<crate::observe::stats::LiftAnalysis>,
    /// What `metrics` and `quantities` are taken over: the whole run.
    pub metrics_span: String,
    /// Where the statistics come from, in words: the minima and maxima (and
    /// the figures made of them) from every step, the rest from the rows.
    pub statistics_from: String,
    /// Derived figures over the whole run (efficiency, slack fraction, …).
    pub metrics: BTreeMap<String, Metric>,
    /// Why each null metric is null.
    pub metrics_undefined: BTreeMap<String, String>,
    /// Per-quantity statistics over the whole run.
    pub quantities: BTreeMap<String, Stats>,
    /// The tension envelope along the line over the analysis window, with
    /// `output.along_line_interval_s` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub along_line: Option<super::along_line::Envelope>,
    /// What the figures above may not resolve, in words (absent when nothing).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}
