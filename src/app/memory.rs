//! A scene run in memory, writing no file: the series, the summary (the run
//! folder's summary.json) and the events, whole or in chunks of rows. What the
//! Python package (python/) calls.

use crate::env::vessel::ShipMotion;
use crate::error::{Error, Result};
use crate::input::{Scene, scene_hash};
use crate::model::summary::summarize;
use crate::observe::{Drawable, Event, Observer, Summary, TimeSeries};

/// What a run in memory produced.
#[derive(Debug)]
pub struct MemoryRun {
    /// (name, unit) of each column, the order of timeseries.csv.
    pub columns: Vec<(String, String)>,
    /// One vector per column, the rows of timeseries.csv (empty for
    /// [`run_chunked`], which hands them out as they come).
    pub data: Vec<Vec<f64>>,
    /// The summary, as summary.json holds it.
    pub summary: Summary,
    /// The run's events in time order (slack, re-tension, DNV, sheave escapes;
    /// the error that stopped it).
    pub events: Vec<Event>,
    /// The error that stopped the run early (the series is then partial).
    pub failure: Option<Error>,
}

/// Collects the events, and hands the rows out in chunks of `rows` to `sink`
/// (if any), column by column.
struct Collect<'a> {
    every: u64,
    events: Vec<Event>,
    rows: usize,
    chunk: Vec<Vec<f64>>,
    sink: Option<&'a mut dyn FnMut(&[Vec<f64>])>,
}

impl Collect<'_> {
    fn push(&mut self, row: &[f64]) {
        if self.sink.is_none() {
            return;
        }
        if self.chunk.is_empty() {
            self.chunk = vec![Vec::with_capacity(self.rows); row.len()];
        }
        for (c, &x) in self.chunk.iter_mut().zip(row) {
            c.push(x);
        }
        if self.chunk[0].len() >= self.rows {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if let Some(s) = &mut self.sink
            && self.chunk.first().is_some_and(|c| !c.is_empty())
        {
            s(&self.chunk);
            for c in &mut self.chunk {
                c.clear();
            }
        }
    }
}

impl Observer for Collect<'_> {
    fn wants(&self, step: u64) -> bool {
        step % self.every == 0
    }

    fn sample(&mut self, _step: u64, row: &[f64], _state: &dyn Drawable) -> Vec<Event> {
        self.push(row);
        vec![]
    }

    fn event(&mut self, event: &Event) {
        self.events.push(event.clone());
    }

    fn last_row(&mut self, row: &[f64]) {
        self.push(row);
    }

    /// The run's end between two rows, as the series takes it.
    fn finish(&mut self, step: u64, row: &[f64]) {
        if step % self.every != 0 {
            self.push(row);
        }
    }
}

fn run_collect(
    scene: &Scene,
    chunk: Option<(usize, &mut dyn FnMut(&[Vec<f64>]))>,
) -> Result<MemoryRun> {
    let motion = ShipMotion::from_scene(scene)?;
    let hash = scene_hash(scene)?;
    let shape = crate::model::lower::run_shape(scene);
    let mut series = TimeSeries::new(&shape.columns);
    let (rows, sink) = match chunk {
        Some((n, s)) => {
            series.discard_rows();
            (n.max(1), Some(s))
        }
        None => (1, None),
    };
    let mut collect = Collect {
        every: shape.output_every,
        events: vec![],
        rows,
        chunk: vec![],
        sink,
    };
    let (series, failure) = crate::model::run::simulate_observed(
        scene,
        &motion,
        series,
        None,
        crate::model::run::SeriesFiles::default(),
        false,
        &mut [&mut collect],
    );
    collect.flush();
    if let Some(Error::Input(_) | Error::Io { .. }) = &failure {
        return Err(failure.expect("matched"));
    }
    let summary = summarize(scene, &series, &hash, failure.as_ref());
    let columns = series.columns().to_vec();
    let data = match collect.sink {
        Some(_) => vec![],
        None => columns
            .iter()
            .map(|(n, _)| series.column(n).expect("kept").to_vec())
            .collect(),
    };
    Ok(MemoryRun {
        columns,
        data,
        summary,
        events: collect.events,
        failure,
    })
}

/// Runs a validated scene in memory: the rows `ahcsim run` writes to
/// timeseries.csv, its summary.json, the events. Bad input (a record that
/// cannot be read) is an error; a run that stops early returns what it ran
/// with the error in [`MemoryRun::failure`].
pub fn run_in_memory(scene: &Scene) -> Result<MemoryRun> {
    run_collect(scene, None)
}

/// As [`run_in_memory`], the rows handed to `on_chunk` in chunks of
/// `chunk_rows` (the last one shorter), one vector per column, and not kept:
/// memory stays flat over a long run. The chunks joined are
/// [`run_in_memory`]'s `data`.
pub fn run_chunked(
    scene: &Scene,
    chunk_rows: usize,
    on_chunk: &mut dyn FnMut(&[Vec<f64>]),
) -> Result<MemoryRun> {
    run_collect(scene, Some((chunk_rows, on_chunk)))
}
