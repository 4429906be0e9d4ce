//! What a run hands out, through one interface, [`Observer`]: the time series,
//! the event log and the rerun recorder; and the run folder, the Markdown tables
//! and the plots made from them.

pub mod along_line;
pub mod case;
pub mod events;
pub mod layout;
mod metric;
pub mod parquet;
pub mod plot;
pub mod recorder;
pub mod run_dir;
pub mod series;
pub mod stats;
pub mod tables;

pub use metric::Metric;
pub use run_dir::{RUN_FILES, RunDir, check_out_dir, check_parent_dir, same_path, write_atomic};
pub use series::{SlackStats, Stats, Summary, TimeSeries};
pub use tables::{range_text, summary_markdown, table2_markdown, write_table};

use recorder::Recorder;

/// A simulated time as written out (s): the step loop's `steps · dt` rounded
/// to the nanosecond, so that 70 steps of 5 ms are written 0.35, not the float
/// product 0.35000000000000003. Output only: the dynamics keep the product.
pub fn output_time(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

/// A progress bar of `len` steps drawn with `template` (indicatif's; drawn on
/// a terminal only).
pub(crate) fn progress_bar(len: u64, template: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(indicatif::ProgressStyle::with_template(template).expect("valid template"));
    bar
}

/// Whether time `t` (s) is in the window [`start`, `end`]: times are step
/// counts × dt, so the ends allow for their round-off.
pub(crate) fn in_window(t: f64, (start, end): (f64, f64)) -> bool {
    let eps = 1e-9 * end.abs().max(1.0);
    t >= start - eps && t <= end + eps
}

/// A line for a run's text log.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Simulated time (s).
    pub time_s: f64,
    /// `INFO`, `WARN` or `ERROR`.
    pub level: &'static str,
    /// What happened.
    pub text: String,
}

/// A state that draws itself into a recording.
pub trait Drawable {
    /// Logs the current frame; `row` is the state's output row.
    fn draw(&self, r: &mut Recorder, row: &[f64]);
    /// The line's segments, top first, for along-line results (none for a model
    /// without segments).
    fn segments(&self) -> Vec<along_line::SegmentState> {
        vec![]
    }
}

/// Something that watches a run step by step. The step loop
/// ([`crate::model::sim::run_steps`]) hands every observer the rows it asks for, the run's
/// events, its last row when it stops early, and its figures at the end.
pub trait Observer {
    /// Whether it samples the state after `step` steps.
    fn wants(&self, step: u64) -> bool;
    /// Samples the state after `step` steps: its output row, and the state to
    /// draw. Returns the events it finds in it.
    fn sample(&mut self, step: u64, row: &[f64], state: &dyn Drawable) -> Vec<Event>;
    /// An event of the run.
    fn event(&mut self, _event: &Event) {}
    /// The state a run stopped in early (failed, or stopped by a rule).
    fn last_row(&mut self, _row: &[f64]) {}
    /// The state after the run's last step, `step`, at a normal end (also
    /// handed to [`Observer::sample`] if it wants that step).
    fn finish(&mut self, _step: u64, _row: &[f64]) {}
    /// A figure of the whole run (the first escape's time, …).
    fn figure(&mut self, _name: &str, _value: f64) {}
}

/// Takes a [`TimeSeries`] of every `every`-th step, the last row, and the
/// run's figures; the steps between the rows count in its extremes
/// ([`TimeSeries::between`]).
pub struct SeriesObserver<'a> {
    /// The series written.
    pub series: &'a mut TimeSeries,
    /// Steps between rows.
    pub every: u64,
}

impl Observer for SeriesObserver<'_> {
    fn wants(&self, _step: u64) -> bool {
        true
    }

    fn sample(&mut self, step: u64, row: &[f64], _state: &dyn Drawable) -> Vec<Event> {
        if step % self.every == 0 {
            self.series.push(row);
        } else {
            self.series.between(row);
        }
        vec![]
    }

    fn last_row(&mut self, row: &[f64]) {
        self.series.push(row);
    }

    /// A run whose duration is not a whole number of output intervals ends
    /// between two rows: its end is written as a last row, so the series (and
    /// its time span) reaches the run's end.
    fn finish(&mut self, step: u64, row: &[f64]) {
        if step % self.every != 0 {
            self.series.push(row);
        }
    }

    fn figure(&mut self, name: &str, value: f64) {
        self.series.events.insert(name.into(), value);
    }
}

impl Observer for Recorder {
    fn wants(&self, step: u64) -> bool {
        step % self.every == 0
    }

    fn sample(&mut self, _step: u64, row: &[f64], state: &dyn Drawable) -> Vec<Event> {
        state.draw(self, row);
        vec![]
    }

    fn event(&mut self, e: &Event) {
        self.time(e.time_s);
        Recorder::event(self, e.level, &e.text);
    }
}
