//! The flexible-rope simulation: each step runs sea → ship → controller →
//! hydrodynamic forces → the rope solver and rapier's step; the step loop
//! ([`crate::model::sim::run_steps`]) samples it.
//!
//! The rope hangs from the hoisting point B (or a bare line's top). AHC payout is
//! applied by lowering the rope's attachment below B by the payout, which equals
//! paying wire out over the sheave for the vertical water column.

use rapier3d_f64::math::Vector as V3;

use crate::control::Controller;
use crate::env::vessel::MotionStepper;
use std::sync::Arc;

use crate::env::vessel::ShipMotion;
use crate::error::Error;
use crate::rig::LineSolver;
use crate::rig::{Rig, WinchDrum};
use crate::solver::RopeSolver;
use crate::solver::galpha::GenAlphaLine;
use crate::solver::implicit::ImplicitLine;
use crate::solver::rapier::RapierJoints;
use guards::solve_failed;
use sheave::SheaveStation;
use spec::{FlexibleSpec, TopSpec};
use top::{TopDrive, TopState};

mod guards;
pub mod sheave;
mod sim;
pub mod spec;
mod top;

/// Column names and units of the flexible model's time series.
pub const COLUMNS: &[(&str, &str)] = &[
    ("time_s", "s"),
    ("wave_elevation_m", "m"),
    ("ship_heave_m", "m"),
    ("ship_pitch_rad", "rad"),
    ("ship_roll_rad", "rad"),
    ("b_heave_m", "m"),
    ("b_heave_velocity_m_s", "m/s"),
    ("payout_m", "m"),
    ("payout_speed_m_s", "m/s"),
    ("payout_acceleration_m_s2", "m/s^2"),
    ("drum_torque_n_m", "N*m"),
    ("rope_tension_n", "N"),
    ("load_tension_n", "N"),
    ("load_x_m", "m"),
    ("load_y_m", "m"),
    ("load_displacement_z_m", "m"),
    ("load_velocity_z_m_s", "m/s"),
    ("load_acceleration_z_m_s2", "m/s^2"),
    ("slack_joints", "1"),
];

/// A flexible-rope run in progress.
pub struct FlexibleSim {
    /// What does not change over the run.
    p: RunParams,
    /// The rapier rig.
    pub rig: Rig,
    /// What steps the rope's bodies.
    solver: Box<dyn RopeSolver>,
    top: TopDrive,
    /// The AHC controller.
    pub controller: Controller,
    /// The rope–sheave contact model, when the scene has `[contact]`.
    pub contact: Option<SheaveStation>,
    /// The winch drum as a rapier body, when the scene has `drum.body`.
    pub drum: Option<WinchDrum>,
    /// Whether the solver drives that drum (its angle an unknown of the line's
    /// solve, the top lowered by its payout) rather than rapier.
    drum_held: bool,
    /// Steps taken.
    pub steps: u64,
    /// The load's vertical speed on the last step (m/s) and its change rate
    /// (m/s²).
    last_load_vz: f64,
    load_az: f64,
    /// Top tension on the last step (N).
    top_tension: f64,
    /// Slack joints of the line on the last step.
    slack: usize,
    /// The top's speed on the last step (m/s).
    top_speed: f64,
    /// An escape that began on the last step.
    pub new_escape: Option<sheave::EscapeEvent>,
    /// Last time a joint of the line was slack (s).
    last_slack_s: f64,
    /// The driven point now.
    now: TopState,
    /// The driven point at the next step's end, once [`FlexibleSim::ahc_input`]
    /// computed it (the next step takes it).
    next: Option<TopState>,
}

/// A flexible run's parameters, fixed when it is built.
struct RunParams {
    /// Rest position of the driven point (m): B with the ship at rest, or a bare
    /// line's top.
    rest: [f64; 3],
    /// A bare line's top height at rest (m).
    top_z: f64,
    /// Time step (s).
    dt: f64,
    /// Static top tension to hold over the first steps (None: the rope does not
    /// start in equilibrium, or the implicit solve moves it).
    static_check_n: Option<f64>,
    /// √(EA·m) of the rope (N·s/m).
    impedance: f64,
    /// The seabed's height (m), if the site has one.
    seabed_z: Option<f64>,
    /// The load box's half extents, x, y, z in the world at rest (m).
    load_half_m: [f64; 3],
    /// Output columns.
    columns: Vec<(&'static str, &'static str)>,
}

/// Steps the rig with `solver`: its set-up, the water's forces unless the
/// solver computes them itself, the step; when the solver holds the rope over
/// the sheave, the contact model's couplings go in and come out around it.
fn step_rig(
    rig: &mut Rig,
    solver: &mut dyn RopeSolver,
    contact: Option<&mut SheaveStation>,
) -> Result<(), String> {
    solver.before_forces(rig);
    if !solver.owns_hydro() {
        rig.apply_hydro();
    }
    match contact {
        Some(c) if solver.holds_sheave() => c.step_in(rig, solver),
        _ => solver.step(rig, &mut []),
    }
}

/// Dynamic relaxation of the contact model with the drum before t = 0 (s). A
/// solve that is exact at each step takes it in steps of at most
/// [`RELAX_STEP_S`] whatever the scene's dt: the start is then the same at
/// every dt up to it, and a longer dt does not meet the cold layout's first
/// shock in one step (at dt 10 ms Newton failed there). rapier's iterative
/// joints take the scene's dt: what they hold still depends on it (relaxed at
/// 2 ms, the line top lost 12 % in the first 5 ms step).
const RELAX_S: f64 = 0.2;
/// The longest step of that relaxation (s): the bundled scenes' dt.
const RELAX_STEP_S: f64 = 0.002;

impl FlexibleSim {
    /// Builds the run of `spec`. `motion` drives the ship (ignored for a bare
    /// line).
    pub fn new(spec: FlexibleSpec, motion: Arc<ShipMotion>) -> Result<Self, Error> {
        let FlexibleSpec {
            dt_s,
            top,
            ahc,
            seed,
            static_top_n: static_top,
            line,
            sheave,
            drum_body,
            impedance_n_s_m,
            columns,
            seabed_z_m,
            ..
        } = spec;
        let (mut top, top_z) = match top {
            TopSpec::Sinusoid {
                amplitude_m,
                lateral_amplitude_m,
                omega_rad_s,
                ramp_s,
                top_z_m,
            } => (
                TopDrive::Sinusoid {
                    amplitude: amplitude_m,
                    lateral: lateral_amplitude_m,
                    omega: omega_rad_s,
                    ramp: ramp_s,
                },
                top_z_m,
            ),
            TopSpec::Record { record, top_z_m } => (TopDrive::Record(record), top_z_m),
            TopSpec::Still { top_z_m } => (TopDrive::Still, top_z_m),
            TopSpec::Ship { b_local } => (
                TopDrive::Ship {
                    motion,
                    b_local,
                    stepper: MotionStepper::new(dt_s),
                },
                0.0,
            ),
        };
        // Rest position of the driven point: ship at rest / top at rest.
        let rest = match &top {
            TopDrive::Ship { b_local, .. } => [b_local.x, b_local.y, b_local.z],
            _ => [0.0, 0.0, top_z],
        };
        let mut controller = Controller::new(
            &ahc.settings,
            dt_s,
            ahc.drum_radius_m,
            ahc.drum_inertia_kg_m2,
            seed,
        );
        controller.set_command(ahc.start_command.0, ahc.start_command.1);
        // The rope starts in static equilibrium below where the top is at t = 0, so
        // a run starts without a transient; the load's static height is referred to
        // the rest position.
        let d0 = top.at(0.0, top_z);
        let ws = controller.start(dt_s, d0.p[2] - rest[2], d0.v[2], static_top);
        let (mut rig, mut solver, contact) = match (&sheave, &top) {
            // One world: the rope over the sheave, and the line hanging from it.
            (Some(station), TopDrive::Ship { .. }) => {
                let (contact, world) =
                    SheaveStation::new(station, &d0.ship, ws.payout_m, static_top);
                let (junction, p) = contact.junction(&world);
                let leg = contact.leg_below_b_m(&world);
                let implicit = contact.rig.implicit;
                let mut rig =
                    Rig::build_hanging(&line, world, junction, p, line.length_m - leg, implicit);
                rig.load_static_z -= p.z - (rest[2] - leg);
                // The direct solve spans the rope over the sheave and the line, and
                // computes their contacts with the wheel and the drum.
                let mut solver: Box<dyn RopeSolver> = match rig.solver {
                    LineSolver::Direct => {
                        let mut s = ImplicitLine::new(&rig, &contact.rig.joints);
                        s.attach_sheave(&contact.rig);
                        Box::new(s)
                    }
                    LineSolver::GeneralizedAlpha => {
                        Box::new(GenAlphaLine::with_sheave(&rig, &contact.rig, rig.galpha))
                    }
                    LineSolver::Rapier => Box::new(RapierJoints { sheave: true }),
                };
                // The rope over the sheave from its statics: the rig lays it
                // out by geometry, and its first steps would release that.
                let mut contact = contact;
                let settled = solver
                    .settle(&mut rig)
                    .map_err(|body| solve_failed(0.0, body, solver.as_ref(), &rig))?;
                contact.from_statics = settled;
                if settled {
                    // The t = 0 sample's contact: the statics'.
                    contact.rig.solved_reports = solver.contact_reports();
                }
                // With the drum, where the solve did not settle the rope (the
                // direct and rapier solves; the generalized-α solve's statics
                // where they fail): dynamic relaxation before t = 0 (as line
                // codes do for their initial conditions). The solver starts cold, and on the long drum-side
                // chain its first steps would run rope over the free wheel. Wheel
                // braked, drum held, ship at its t = 0 state.
                if station.rig.drum.is_some() && !settled {
                    contact.brake_wheel(&mut rig.world, solver.as_mut(), true);
                    let h = if solver.exact() {
                        dt_s.min(RELAX_STEP_S)
                    } else {
                        dt_s
                    };
                    rig.world.integration_parameters.dt = h;
                    for _ in 0..(RELAX_S / h).round() as usize {
                        contact
                            .prepare(&mut rig.world, &d0.ship, ws.payout_m, 0.0)
                            .expect("no payout while relaxing");
                        step_rig(&mut rig, solver.as_mut(), Some(&mut contact)).map_err(
                            |body| {
                                let body = format!(
                                    "{body}, in the relaxation before t = 0 (wheel braked, drum \
                                     held, steps of {h} s)"
                                );
                                solve_failed(0.0, body, solver.as_ref(), &rig)
                            },
                        )?;
                        contact.after_step(&rig.world, 0.0, &d0.ship, static_top, false);
                    }
                    rig.world.integration_parameters.dt = dt_s;
                    contact.brake_wheel(&mut rig.world, solver.as_mut(), false);
                }
                (rig, solver, Some(contact))
            }
            _ => {
                let top0 = V3::new(d0.p[0], d0.p[1], d0.p[2] - ws.payout_m);
                let mut rig = Rig::build(&line, top0);
                rig.load_static_z -= top0.z - rest[2];
                let solver: Box<dyn RopeSolver> = match rig.solver {
                    LineSolver::Direct => Box::new(ImplicitLine::new(&rig, &[])),
                    LineSolver::GeneralizedAlpha => Box::new(GenAlphaLine::new(&rig, rig.galpha)),
                    LineSolver::Rapier => Box::new(RapierJoints { sheave: false }),
                };
                (rig, solver, None)
            }
        };
        let top_tension = rig.static_tension_n[0];
        // The drum body: the line's solve takes it in where it can (its angle
        // an unknown with the line's), else rapier steps it.
        let mut contact = contact;
        let (drum, drum_held) = match (&top, drum_body) {
            (TopDrive::Ship { .. }, Some(d)) => {
                let dr = WinchDrum::build(&mut rig.world, &d, ws.payout_m, ws.speed_m_s);
                let held = match &mut contact {
                    Some(c) => c.hold_end(&mut rig.world, solver.as_mut(), &dr, &d),
                    None => {
                        let down = dr.hold(&d, rig.top, [0.0, 0.0, -1.0], None);
                        solver.hold_drum(&mut rig.world, &down)
                    }
                };
                (Some(dr), held)
            }
            _ => (None, false),
        };
        // The start-up check catches rapier's iterations not converging on a long
        // chain; the implicit solve is exact each step, so a departure from statics
        // there is the motion's own transient.
        let static_check_n = (line.prestretch && !solver.exact()).then_some(top_tension);
        // The first row's torque against the wire as built (an unstretched line
        // pulls nothing at t = 0).
        controller.after_step(rig.axial(0).tension_n);
        Ok(FlexibleSim {
            p: RunParams {
                rest,
                top_z,
                dt: dt_s,
                static_check_n,
                impedance: impedance_n_s_m,
                seabed_z: seabed_z_m,
                load_half_m: line.load.size_m.map(|x| x / 2.0),
                columns,
            },
            rig,
            solver,
            top,
            controller,
            steps: 0,
            last_load_vz: 0.0,
            load_az: 0.0,
            top_tension,
            slack: 0,
            top_speed: 0.0,
            contact,
            drum,
            drum_held,
            new_escape: None,
            last_slack_s: f64::NEG_INFINITY,
            now: d0,
            next: None,
        })
    }

    /// The output columns of this run.
    pub fn columns(&self) -> &[(&'static str, &'static str)] {
        &self.p.columns
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.p.dt
    }

    /// The time at the next step's end (s).
    fn next_time(&self) -> f64 {
        (self.steps + 1) as f64 * self.p.dt
    }

    /// One step: the top's motion → controller → slack → hydrodynamics → rapier.
    pub fn step(&mut self) -> Result<(), Error> {
        self.advance()?;
        self.check()
    }

    /// One step without the guards ([`FlexibleSim::step`] runs them after).
    pub(super) fn advance(&mut self) -> Result<(), Error> {
        self.new_escape = None;
        let t_next = self.next_time();
        let d = match self.next.take() {
            Some(d) => d,
            None => self.top.at(t_next, self.p.top_z),
        };
        self.top_speed = (d.v[0] * d.v[0] + d.v[1] * d.v[1] + d.v[2] * d.v[2]).sqrt()
            + self
                .drum
                .as_ref()
                .map_or(0.0, |dr| dr.speed_m_s(&self.rig.world).abs());
        let ws =
            self.controller
                .update(self.p.dt, d.p[2] - self.p.rest[2], d.v[2], self.top_tension);
        // With a drum body the controller's payout is a command to its motor, and
        // the rope moves with the drum.
        let payout = match &self.drum {
            // The solve moves the rope's end by the drum's turn: the top's
            // target is where it was at t = 0 (the contact model's end is told
            // so, and checks the stroke on the drum's payout).
            Some(dr) if self.drum_held => {
                let c = dr.drum_command(ws.payout_m, ws.speed_m_s);
                self.solver.set_drum_command(c);
                match self.contact {
                    Some(_) => dr.payout_m(),
                    None => dr.payout0_m(),
                }
            }
            Some(dr) => {
                dr.command(&mut self.rig.world, ws.payout_m, ws.speed_m_s);
                dr.pull(&mut self.rig.world, self.top_tension);
                dr.payout_next_m(&self.rig.world, self.p.dt)
            }
            None => ws.payout_m,
        };
        match &mut self.contact {
            Some(c) => {
                let hint = if c.rig.drum.is_some() {
                    "the drum model holds one turn: raise contact.drum_wound_m (paying out) or \
                     lower it (hauling in), or a larger drum diameter"
                } else {
                    "lengthen contact.drum_side_length_m (paying out) or \
                     contact.load_side_length_m (hauling in)"
                };
                c.prepare(&mut self.rig.world, &d.ship, payout, ws.speed_m_s)
                    .map_err(|what| Error::ModelLimit {
                        time_s: t_next,
                        what,
                        hint: hint.into(),
                    })?
            }
            None => {
                let speed = match &self.drum {
                    Some(_) if self.drum_held => 0.0,
                    Some(dr) => dr.speed_m_s(&self.rig.world),
                    None => ws.speed_m_s,
                };
                self.rig.set_top_motion(
                    V3::new(d.p[0], d.p[1], d.p[2] - payout),
                    V3::new(d.v[0], d.v[1], d.v[2] - speed),
                )
            }
        }
        step_rig(&mut self.rig, self.solver.as_mut(), self.contact.as_mut())
            .map_err(|body| solve_failed(t_next, body, self.solver.as_ref(), &self.rig))?;
        self.slack = self.solver.slack_joints(&self.rig);
        if let Some(dr) = &mut self.drum {
            if self.drum_held {
                dr.direct_torque_n_m = self.solver.drum_torque_n_m();
            }
            dr.after_step(&self.rig.world, self.p.dt);
        }
        self.steps += 1;
        let vz = self.rig.world.bodies[self.rig.load].linvel().z;
        self.load_az = (vz - self.last_load_vz) / self.p.dt;
        self.last_load_vz = vz;
        self.top_tension = self.rig.axial(0).tension_n;
        self.controller.after_step(self.top_tension);
        if let Some(c) = &mut self.contact {
            if self.slack > 0 {
                self.last_slack_s = t_next;
            }
            let slack = t_next - self.last_slack_s < 2.0;
            let world = &self.rig.world;
            if let Some(e) = c.after_step(world, t_next, &d.ship, self.top_tension, slack) {
                self.new_escape = Some(e);
            }
            if let Some(what) = c.check(world) {
                return Err(Error::Numerical {
                    time_s: t_next,
                    body: what,
                    quantity: "position or velocity".into(),
                    hint: format!("{} diverged: {}", self.solver_name(), self.remedy()),
                });
            }
        }
        self.now = d;
        Ok(())
    }

    /// What the controller is given on the next step: that step's end time
    /// (s), B's heave about its rest height (m) and its rate (m/s) there, and the
    /// top tension now (N).
    pub fn ahc_input(&mut self) -> crate::model::sim::AhcInput {
        let t_next = self.next_time();
        let (top, z) = (&mut self.top, self.p.top_z);
        let d = self.next.get_or_insert_with(|| top.at(t_next, z));
        crate::model::sim::AhcInput {
            time_s: crate::observe::output_time(t_next),
            b_heave_m: d.p[2] - self.p.rest[2],
            b_heave_rate_m_s: d.v[2],
            tension_n: self.top_tension,
        }
    }

    /// The output row at the current time.
    pub fn row(&self) -> Vec<f64> {
        let t = self.time();
        let d = &self.now;
        let load = &self.rig.world.bodies[self.rig.load];
        let lp = load.translation();
        let n = self.rig.joints.len();
        let ws = self
            .drum
            .as_ref()
            .map_or(self.controller.state, |dr| dr.state(&self.rig.world));
        let mut row = vec![
            crate::observe::output_time(t),
            self.top.wave(t),
            d.ship.heave[0],
            d.ship.pitch[0],
            d.ship.roll[0],
            d.p[2] - self.p.rest[2],
            d.v[2],
            ws.payout_m,
            ws.speed_m_s,
            ws.accel_m_s2,
            ws.torque_n_m,
            self.rig.axial(0).tension_n,
            self.rig.axial(n - 1).tension_n,
            lp.x,
            lp.y,
            lp.z - self.rig.load_static_z,
            load.linvel().z,
            self.load_az,
            self.slack as f64,
        ];
        if let Some(c) = &self.contact {
            row.extend(c.row(&self.rig.world));
            if let Some(d) = c.drum_row(&self.rig.world) {
                row.extend(d);
            }
        }
        row
    }
}
