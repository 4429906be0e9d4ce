//! A run stepped by its caller (the Python package's `ahcsim.Simulation`): it
//! owns its simulation and the ship motion, and takes the same steps, and gives
//! the same rows, as [`super::run::simulate`].

use std::sync::Arc;

use super::sim::Simulation;
use crate::env::vessel::ShipMotion;
use crate::error::Error;
use crate::input::Scene;

/// A simulation at some step of its run.
pub struct Stepper {
    sim: Box<dyn Simulation>,
    dt_s: f64,
    end_steps: u64,
}

impl Stepper {
    /// The run of a validated scene at t = 0 (its state checked as the run's).
    pub fn new(scene: &Scene) -> Result<Self, Error> {
        let motion = Arc::new(ShipMotion::from_scene(scene)?);
        let sim = super::run::build(scene, motion)?;
        sim.check()?;
        Ok(Stepper {
            sim,
            dt_s: scene.simulation.dt_s,
            end_steps: super::lower::run_shape(scene).steps,
        })
    }

    /// (name, unit) of the row's values: the columns of timeseries.csv.
    pub fn columns(&self) -> &[(&'static str, &'static str)] {
        self.sim.columns()
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// The time step (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The scene's end (s), a whole number of steps.
    pub fn end_s(&self) -> f64 {
        self.end_steps as f64 * self.dt_s
    }

    /// The state now, as a timeseries.csv row.
    pub fn row(&self) -> Vec<f64> {
        self.sim.row()
    }

    /// Steps to the step nearest `t_s` (none if it is not ahead), each checked
    /// as in a run; stops early, with `Ok`, where a stopping rule ends the run
    /// (an escape with `on_escape = "stop"`; see [`Stepper::stopped`]). An error
    /// leaves the state it stopped in.
    pub fn advance_to(&mut self, t_s: f64) -> Result<(), Error> {
        let target = (t_s / self.dt_s).round().max(0.0) as u64;
        while self.sim.steps() < target && !self.sim.stopped() {
            self.sim.step()?;
            self.sim.check()?;
        }
        Ok(())
    }

    /// Whether a stopping rule ended the run.
    pub fn stopped(&self) -> bool {
        self.sim.stopped()
    }
}
