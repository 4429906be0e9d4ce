//! Running a scene: the model it names, stepped by [`run_steps`] with the observers
//! the run asks for.

use std::path::Path;

use super::flexible::FlexibleSim;
use super::rigid::RigidSim;
use super::sim::{Simulation, run_steps};
use crate::env::vessel::ShipMotion;
use crate::error::Error;
use crate::input::{Model, Scene};
use crate::observe::events::EventLog;
use crate::observe::recorder::Recorder;
use crate::observe::{Observer, SeriesObserver, TimeSeries};

/// Runs a validated scene with the model it names, the ship moved by `motion`:
/// its series (streamed to `csv` if given, else kept) and, if the run stopped
/// early, the error that stopped it. With a recorder, its frames and the event
/// log are recorded.
pub fn simulate(
    scene: &Scene,
    motion: &ShipMotion,
    rec: Option<&mut Recorder>,
    csv: Option<&Path>,
) -> (TimeSeries, Option<Error>) {
    let shape = super::lower::run_shape(scene);
    let mut series = TimeSeries::new(&shape.columns);
    let w = scene.analysis_window();
    series.capture_window(w.start_s, w.end_s, super::summary::LIFT_QUANTITIES);
    if let Some(p) = csv
        && let Err(e) = series.stream_to(p)
    {
        return (series, Some(e));
    }
    let mut sim: Box<dyn Simulation + '_> = match scene.model {
        Model::Rigid => Box::new(RigidSim::new(super::lower::rigid(scene), motion)),
        Model::Flexible => {
            match super::lower::flexible(scene).and_then(|s| FlexibleSim::new(s, motion)) {
                Ok(sim) => Box::new(sim),
                Err(e) => return (series, Some(e)),
            }
        }
    };
    let mut log = rec
        .is_some()
        .then(|| EventLog::new(&shape.columns, shape.load_submerged_weight_n))
        .flatten();
    let mut out = SeriesObserver {
        series: &mut series,
        every: shape.output_every,
    };
    let mut observers: Vec<&mut dyn Observer> = vec![&mut out];
    if let Some(r) = rec {
        observers.push(r);
    }
    if let Some(l) = &mut log {
        observers.push(l);
    }
    let err = run_steps(sim.as_mut(), shape.steps, &mut observers);
    (series, err)
}

/// As [`simulate`], without a recorder, the series kept.
pub fn run(scene: &Scene, motion: &ShipMotion) -> (TimeSeries, Option<Error>) {
    simulate(scene, motion, None, None)
}
