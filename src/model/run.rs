//! Running a scene: the model it names, stepped by [`run_steps`] with the observers
//! the run asks for.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::Arc;

use super::flexible::FlexibleSim;
use super::rigid::RigidSim;
use super::sim::{Simulation, run_steps};
use crate::env::vessel::ShipMotion;
use crate::error::Error;
use crate::input::{Model, Scene};
use crate::observe::along_line::AlongLine;
use crate::observe::events::EventLog;
use crate::observe::recorder::Recorder;
use crate::observe::{Observer, SeriesObserver, TimeSeries};

/// Files a run's series streams into; with none, the series is kept in memory.
#[derive(Debug, Default)]
pub struct SeriesFiles<'a> {
    /// `timeseries.csv`.
    pub csv: Option<&'a Path>,
    /// `timeseries.parquet`, with the file's key-value metadata.
    pub parquet: Option<(&'a Path, Vec<(&'static str, String)>)>,
    /// Along-line results, sampled at their own interval.
    pub along_line: Option<&'a mut AlongLine>,
}

/// Runs a validated scene with the model it names, the ship moved by `motion`:
/// its series (streamed to `files`, else kept) and, if the run stopped
/// early, the error that stopped it. With a recorder, its frames and the event
/// log are recorded. With `progress`, a bar with the simulated time and an ETA
/// goes to stderr while it runs, if stderr is a terminal (else nothing); it
/// changes no output.
pub fn simulate(
    scene: &Scene,
    motion: &ShipMotion,
    rec: Option<&mut Recorder>,
    files: SeriesFiles,
    progress: bool,
) -> (TimeSeries, Option<Error>) {
    let shape = super::lower::run_shape(scene);
    simulate_observed(
        scene,
        motion,
        TimeSeries::new(&shape.columns),
        rec,
        files,
        progress,
        &mut [],
    )
}

/// As [`simulate`], into `series` (made with the run's columns, e.g. told to
/// discard its rows), with `extra` observers after the series. With extra
/// observers, the event log runs as with a recorder (its events go to them).
pub fn simulate_observed(
    scene: &Scene,
    motion: &ShipMotion,
    mut series: TimeSeries,
    rec: Option<&mut Recorder>,
    files: SeriesFiles,
    progress: bool,
    extra: &mut [&mut dyn Observer],
) -> (TimeSeries, Option<Error>) {
    let shape = super::lower::run_shape(scene);
    let w = scene.analysis_window();
    series.capture_window(w.start_s, w.end_s, super::summary::LIFT_QUANTITIES);
    if let Some(p) = files.csv
        && let Err(e) = series.stream_to(p)
    {
        return (series, Some(e));
    }
    if let Some((p, meta)) = &files.parquet
        && let Err(e) = series.stream_parquet_to(p, meta)
    {
        return (series, Some(e));
    }
    let mut sim = match build(scene, Arc::new(motion.clone())) {
        Ok(sim) => sim,
        Err(e) => return (series, Some(e)),
    };
    let mut log = (rec.is_some() || !extra.is_empty())
        .then(|| EventLog::new(&shape.columns, shape.load_submerged_weight_n))
        .flatten();
    let mut out = SeriesObserver {
        series: &mut series,
        every: shape.output_every,
    };
    let mut bar = (progress && std::io::stderr().is_terminal())
        .then(|| Progress::new(shape.steps, shape.output_every, scene.simulation.dt_s));
    let mut observers: Vec<&mut dyn Observer> = vec![&mut out];
    if let Some(b) = &mut bar {
        observers.push(b);
    }
    if let Some(r) = rec {
        observers.push(r);
    }
    if let Some(l) = &mut log {
        observers.push(l);
    }
    if let Some(a) = files.along_line {
        observers.push(a);
    }
    for o in extra.iter_mut() {
        observers.push(&mut **o);
    }
    let err = run_steps(sim.as_mut(), shape.steps, &mut observers);
    if let Some(b) = bar {
        b.bar.finish_and_clear();
    }
    (series, err)
}

/// The simulation of a validated scene with the model it names, at t = 0, the
/// ship moved by `motion` (the simulation holds it).
pub fn build(scene: &Scene, motion: Arc<ShipMotion>) -> Result<Box<dyn Simulation>, Error> {
    Ok(match scene.model {
        Model::Rigid => Box::new(RigidSim::new(super::lower::rigid(scene), motion)),
        Model::Flexible => Box::new(FlexibleSim::new(super::lower::flexible(scene)?, motion)?),
    })
}

/// A progress bar over a run's steps, moved on the output rows (so it asks
/// for no extra row): simulated time, elapsed and ETA.
struct Progress {
    bar: indicatif::ProgressBar,
    every: u64,
    dt_s: f64,
}

impl Progress {
    fn new(steps: u64, every: u64, dt_s: f64) -> Self {
        let bar = crate::observe::progress_bar(
            steps,
            "{bar:30} t = {msg} s, {elapsed} elapsed, ETA {eta}",
        );
        Progress {
            bar,
            every: every.max(1),
            dt_s,
        }
    }
}

impl Observer for Progress {
    fn wants(&self, step: u64) -> bool {
        step % self.every == 0
    }

    fn sample(
        &mut self,
        step: u64,
        _row: &[f64],
        _state: &dyn crate::observe::Drawable,
    ) -> Vec<crate::observe::Event> {
        self.bar.set_position(step);
        let len = self.bar.length().unwrap_or(step);
        self.bar.set_message(format!(
            "{:.1}/{:.1}",
            step as f64 * self.dt_s,
            len as f64 * self.dt_s
        ));
        vec![]
    }
}

/// As [`simulate`], without a recorder, the series kept.
pub fn run(scene: &Scene, motion: &ShipMotion) -> (TimeSeries, Option<Error>) {
    simulate(scene, motion, None, SeriesFiles::default(), false)
}
