//! One interface for the models, [`Simulation`], and the one step loop that
//! drives any of them and hands their state to the observers.

use crate::error::Error;
use crate::observe::{Drawable, Event, Observer};

/// A dynamic model being stepped: the rigid-rope pendulum or the flexible rig.
pub trait Simulation: Drawable {
    /// Output columns (name, unit).
    fn columns(&self) -> &[(&'static str, &'static str)];
    /// Steps taken.
    fn steps(&self) -> u64;
    /// Simulated time (s).
    fn time(&self) -> f64;
    /// Checks the state reached (before it is output); an error stops the run.
    fn check(&self) -> Result<(), Error> {
        Ok(())
    }
    /// One step.
    fn step(&mut self) -> Result<(), Error>;
    /// The output row now.
    fn row(&self) -> Vec<f64>;
    /// Whether a run that stops early ends its output with the state it stopped
    /// in (the flexible rig's is finite up to the failing step; the pendulum's is
    /// not a number).
    fn row_on_failure(&self) -> bool;
    /// Events of the last step (a sheave escape).
    fn step_events(&self) -> Vec<Event> {
        vec![]
    }
    /// Whether a stopping rule ends the run here (an escape with `on_escape =
    /// "stop"`).
    fn stopped(&self) -> bool {
        false
    }
    /// What the AHC controller is given on the next step (the flexible model;
    /// the rigid model's AHC acts inside its RK4 stages).
    fn ahc_input(&mut self) -> Option<AhcInput> {
        None
    }
    /// Sets the payout (m) and line speed (m/s) of `ahc.mode = "external"` for
    /// the next steps, until set again; false if the run's mode is not that.
    fn set_ahc_command(&mut self, _payout_m: f64, _speed_m_s: f64) -> bool {
        false
    }
    /// Figures of the whole run so far (escape counts, the first escape).
    fn figures(&self) -> Vec<(&'static str, f64)> {
        vec![]
    }
}

/// The AHC controller's inputs for the next step: what `ahc.mode = "ideal"`
/// would pay out is `b_heave_m` at `b_heave_rate_m_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AhcInput {
    /// The end of the next step (s), where the heave is taken, as the rows
    /// write it ([`crate::observe::output_time`]; the heave itself is taken at
    /// the step's unrounded time).
    pub time_s: f64,
    /// B's heave about its rest height there (m).
    pub b_heave_m: f64,
    /// B's heave rate there (m/s).
    pub b_heave_rate_m_s: f64,
    /// The wire's top tension now (N).
    pub tension_n: f64,
}

/// The run's stop where the load's lowest point `lowest_z` (m) is below the
/// seabed at `seabed_z` (m), if the site has one: ahcsim has no seabed contact.
pub(crate) fn seabed_reached(
    time_s: f64,
    lowest_z: f64,
    seabed_z: Option<f64>,
) -> Result<(), Error> {
    match seabed_z {
        Some(floor) if lowest_z < floor => Err(Error::ModelLimit {
            time_s,
            what: format!(
                "the load reached the seabed (its lowest point at z = {lowest_z:.2} m, the \
                 seabed at {floor:.2} m from simulation.water_depth_m), and ahcsim has no \
                 seabed contact"
            ),
            hint: "give the site's true depth, or a shorter rope.length_m or smaller motions so \
                   that the load stays clear of the seabed"
                .into(),
        }),
        _ => Ok(()),
    }
}

/// Runs `sim` to `steps` steps, handing its rows to `observers`. Returns the
/// error that stopped it early, if any (a Ctrl-C is [`Error::Interrupted`]).
pub fn run_steps(
    sim: &mut dyn Simulation,
    steps: u64,
    observers: &mut [&mut dyn Observer],
) -> Option<Error> {
    let end = |sim: &dyn Simulation, observers: &mut [&mut dyn Observer], row: bool| {
        if row {
            let r = sim.row();
            for o in observers.iter_mut() {
                o.last_row(&r);
            }
        }
        for (name, value) in sim.figures() {
            for o in observers.iter_mut() {
                o.figure(name, value);
            }
        }
    };
    let fail = |sim: &dyn Simulation, observers: &mut [&mut dyn Observer], e: Error| {
        end(sim, observers, sim.row_on_failure());
        let ev = Event {
            time_s: crate::observe::output_time(sim.time()),
            level: "ERROR",
            text: e.to_string(),
        };
        for o in observers.iter_mut() {
            o.event(&ev);
        }
        Some(e)
    };
    if let Err(e) = sim.check() {
        return fail(sim, observers, e);
    }
    let mut last = sample(sim, observers);
    while sim.steps() < steps {
        let result = if crate::error::stop_requested() {
            Err(Error::Interrupted { time_s: sim.time() })
        } else {
            sim.step().and_then(|()| sim.check())
        };
        if let Err(e) = result {
            return fail(sim, observers, e);
        }
        for ev in sim.step_events() {
            for o in observers.iter_mut() {
                o.event(&ev);
            }
        }
        if sim.stopped() {
            end(sim, observers, true);
            return None;
        }
        last = sample(sim, observers);
    }
    let r = last.unwrap_or_else(|| sim.row());
    for o in observers.iter_mut() {
        o.finish(sim.steps(), &r);
    }
    end(sim, observers, false);
    None
}

/// Hands the state after this step to the observers that want it (the row is
/// built only then), and their events to all; the row, if it was built.
fn sample(sim: &dyn Simulation, observers: &mut [&mut dyn Observer]) -> Option<Vec<f64>> {
    let step = sim.steps();
    if !observers.iter().any(|o| o.wants(step)) {
        return None;
    }
    let row = sim.row();
    let mut events = vec![];
    for o in observers.iter_mut() {
        if o.wants(step) {
            events.extend(o.sample(step, &row, sim));
        }
    }
    for ev in &events {
        for o in observers.iter_mut() {
            o.event(ev);
        }
    }
    Some(row)
}
