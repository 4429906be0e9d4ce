//! A run stepped by its caller (the Python package's `ahcsim.Simulation`): it
//! owns its simulation and the ship motion, and takes the same steps, and gives
//! the same rows, as [`super::run::simulate`].

use std::sync::Arc;

use super::sim::{AhcInput, Simulation};
use crate::control::AhcMode;
use crate::env::vessel::ShipMotion;
use crate::error::Error;
use crate::input::{Model, Scene};

/// A simulation at some step of its run.
pub struct Stepper {
    sim: Box<dyn Simulation>,
    /// The scene and its ship motion, to build the run again under an
    /// external AHC command set before the first step.
    scene: Scene,
    motion: Arc<ShipMotion>,
    dt_s: f64,
    end_steps: u64,
}

impl Stepper {
    /// The run of a validated scene at t = 0 (its state checked as the run's).
    pub fn new(scene: &Scene) -> Result<Self, Error> {
        let motion = Arc::new(ShipMotion::from_scene(scene)?);
        let sim = super::run::build(scene, motion.clone())?;
        sim.check()?;
        Ok(Stepper {
            sim,
            scene: scene.clone(),
            motion,
            dt_s: scene.simulation.dt_s,
            end_steps: super::lower::run_shape(scene).steps,
        })
    }

    /// (name, unit) of the row's values: the columns of timeseries.csv.
    pub fn columns(&self) -> &[(&'static str, &'static str)] {
        self.sim.columns()
    }

    /// Simulated time (s), as the rows write it ([`crate::observe::output_time`]).
    pub fn time(&self) -> f64 {
        crate::observe::output_time(self.sim.time())
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// The time step (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The scene's end (s), a whole number of steps, as [`Self::time`] gives
    /// it there (`while time < end_s` stops at the end).
    pub fn end_s(&self) -> f64 {
        crate::observe::output_time(self.end_steps as f64 * self.dt_s)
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

    /// One step, checked as in a run (none once a stopping rule ended it).
    pub fn step(&mut self) -> Result<(), Error> {
        if !self.sim.stopped() {
            self.sim.step()?;
            self.sim.check()?;
        }
        Ok(())
    }

    /// What the AHC controller is given on the next step ([`AhcInput`]): with
    /// `ahc.mode = "ideal"` it pays out `b_heave_m` at `b_heave_rate_m_s`. None
    /// for the rigid model (its AHC acts inside the RK4 stages).
    pub fn ahc_input(&mut self) -> Option<AhcInput> {
        self.sim.ahc_input()
    }

    /// Sets the payout (m) and line speed (m/s, positive paying out) of
    /// `ahc.mode = "external"` for the next steps, held until set again; the
    /// acceleration is the speed's change over each step, as ideal AHC's.
    /// [`Error::Other`] if the run's mode is another or a value is not finite.
    pub fn set_ahc_command(&mut self, payout_m: f64, speed_m_s: f64) -> Result<(), Error> {
        self.external(payout_m, speed_m_s)?;
        let set = self.sim.set_ahc_command(payout_m, speed_m_s);
        debug_assert!(set, "an external-mode flexible run");
        Ok(())
    }

    /// As [`Stepper::set_ahc_command`], and the payout and speed at t = 0 as
    /// well: the run is built again with the rope in equilibrium under that
    /// payout (ideal AHC's starts under B's heave at t = 0). Only before the
    /// first step ([`Error::Other`] after).
    pub fn set_ahc_start(&mut self, payout_m: f64, speed_m_s: f64) -> Result<(), Error> {
        self.external(payout_m, speed_m_s)?;
        if self.sim.steps() > 0 {
            return Err(Error::Other(
                "set_ahc_start is the state at t = 0: only before the first step".into(),
            ));
        }
        let mut spec = super::lower::flexible(&self.scene)?;
        spec.ahc.start_command = (payout_m, speed_m_s);
        let sim = super::flexible::FlexibleSim::new(spec, self.motion.clone())?;
        sim.check()?;
        self.sim = Box::new(sim);
        Ok(())
    }

    /// Whether the run takes an external command, and it is finite.
    fn external(&self, payout_m: f64, speed_m_s: f64) -> Result<(), Error> {
        if !payout_m.is_finite() || !speed_m_s.is_finite() {
            return Err(Error::Other(format!(
                "the AHC command must be finite (got payout {payout_m} m, speed {speed_m_s} m/s)"
            )));
        }
        if self.scene.ahc.mode != AhcMode::External || self.scene.model != Model::Flexible {
            return Err(Error::Other(
                "an AHC command needs ahc.mode = \"external\" (and model = \"flexible\")".into(),
            ));
        }
        Ok(())
    }

    /// Whether a stopping rule ended the run.
    pub fn stopped(&self) -> bool {
        self.sim.stopped()
    }
}
