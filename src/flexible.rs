//! The flexible-rope simulation: each step runs sea → ship → controller →
//! hydrodynamic forces → rapier step, then samples the observers' quantities.
//!
//! The rope hangs from the hoisting point B (or a bare line's top). AHC payout is
//! applied by lowering the rope's attachment below B by the payout, which equals
//! paying wire out over the sheave for the vertical water column.

use rapier3d_f64::math::Vector as V3;

use crate::contact::SheaveContact;
use crate::control::Controller;
use crate::drum::WinchDrum;
use crate::error::Error;
use crate::output::TimeSeries;
use crate::record::Recorder;
use crate::rig::Rig;
use crate::scene::{Scene, TopMotion};
use crate::sea::MotionRecord;
use crate::vessel::{MotionStepper, ShipMotion, ShipState, a_frame_points};

/// A speed no part of the rig reaches unless the integration is unstable.
const MAX_SPEED_M_S: f64 = 100.0;

/// Steps over which the top tension must stay near its static value when the rope
/// starts in static equilibrium (50 ms at dt = 2 ms): a solver that cannot hold
/// the chain shows it there, long before the strain limit.
const CONVERGENCE_STEPS: u64 = 25;

/// Allowed departure of the top tension from static over those steps, on top of
/// the physical change a moving start causes: the line's impedance √(EA·m)
/// (2.1·10⁴ N·s/m for the paper's wire) times the top's speed, counted twice.
const CONVERGENCE_TOLERANCE: f64 = 0.05;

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

/// Where the top of the rope is driven from.
enum Drive<'a> {
    Ship {
        motion: &'a ShipMotion,
        b_local: nalgebra::Vector3<f64>,
        stepper: MotionStepper,
    },
    Sinusoid {
        amplitude: f64,
        omega: f64,
        ramp: f64,
    },
    Record(MotionRecord),
    Still,
}

/// One state of the driven point: position, velocity (inertial frame), and the
/// ship's state (for a bare line: its top's heave as the ship's).
struct DriveState {
    p: [f64; 3],
    v: [f64; 3],
    ship: ShipState,
}

/// A ship state that only heaves.
fn heaving(z: f64, zd: f64) -> ShipState {
    ShipState {
        heave: [z, zd, 0.0],
        ..ShipState::default()
    }
}

impl Drive<'_> {
    fn at(&mut self, t: f64, top_z: f64) -> DriveState {
        match self {
            Drive::Ship {
                motion,
                b_local,
                stepper,
            } => {
                let st = motion.state_stepped(stepper, t);
                let k = st.point(b_local);
                DriveState {
                    p: [k.p.x, k.p.y, k.p.z],
                    v: [k.v.x, k.v.y, k.v.z],
                    ship: st,
                }
            }
            &mut Drive::Sinusoid {
                amplitude,
                omega,
                ramp,
            } => {
                // Amplitude ramp g(t) = 3u² − 2u³, u = t/ramp: z = A·g·sin ωt.
                let (g, gd) = if ramp > 0.0 && t < ramp {
                    let u = t / ramp;
                    (
                        3.0 * u * u - 2.0 * u * u * u,
                        (6.0 * u - 6.0 * u * u) / ramp,
                    )
                } else {
                    (1.0, 0.0)
                };
                let (s, c) = (omega * t).sin_cos();
                let z = amplitude * g * s;
                let zd = amplitude * (gd * s + g * omega * c);
                DriveState {
                    p: [0.0, 0.0, top_z + z],
                    v: [0.0, 0.0, zd],
                    ship: heaving(z, zd),
                }
            }
            Drive::Record(r) => {
                let [z, zd, _] = r.heave.eval(t);
                DriveState {
                    p: [0.0, 0.0, top_z + z],
                    v: [0.0, 0.0, zd],
                    ship: heaving(z, zd),
                }
            }
            Drive::Still => DriveState {
                p: [0.0, 0.0, top_z],
                v: [0.0; 3],
                ship: ShipState::default(),
            },
        }
    }

    /// Wave elevation for the outputs (a bare line's record: its heave).
    fn wave(&self, t: f64) -> f64 {
        match self {
            Drive::Ship { motion, .. } => motion.wave_elevation(t),
            Drive::Record(r) => r.heave.eval(t)[0],
            Drive::Sinusoid { .. } | Drive::Still => 0.0,
        }
    }
}

/// A flexible-rope run in progress.
pub struct FlexibleSim<'a> {
    /// The rapier rig.
    pub rig: Rig,
    drive: Drive<'a>,
    /// The AHC controller.
    pub controller: Controller,
    rest: [f64; 3],
    top_z: f64,
    dt: f64,
    /// Steps taken.
    pub steps: u64,
    last_load_vz: f64,
    load_az: f64,
    top_tension: f64,
    slack: usize,
    /// Static top tension to hold over the first steps (None: the rope does not
    /// start in equilibrium, or the implicit solve moves it).
    static_check_n: Option<f64>,
    /// √(EA·m) of the rope and the top's speed on the last step.
    impedance: f64,
    top_speed: f64,
    /// The rope–sheave contact model, when the scene has `[contact]`.
    pub contact: Option<SheaveContact>,
    /// The winch drum as a rapier body, when the scene has `drum.body`.
    pub drum: Option<WinchDrum>,
    /// An escape that began on the last step.
    pub new_escape: Option<crate::contact::EscapeEvent>,
    /// Last time a joint of the line was slack.
    last_slack_s: f64,
    /// The driven point now.
    now: DriveState,
    /// Output columns.
    columns: Vec<(&'static str, &'static str)>,
}

/// Steps the rig; the rope over the sheave is in the direct solve when it has no
/// rapier joints (then the contact model's drum command goes in and its contact
/// readings come out).
fn step_rig(rig: &mut Rig, contact: Option<&mut SheaveContact>) -> Result<(), String> {
    match (contact, &mut rig.chain) {
        (Some(c), Some(chain)) if c.rig.direct.is_some() => {
            c.to_chain(chain);
            rig.step(&mut c.rig.joints)?;
            if let Some(chain) = &rig.chain {
                c.from_chain(chain);
            }
            Ok(())
        }
        _ => rig.step(&mut []),
    }
}

/// The line's direct solve broke down at `body` ([`Rig::step`]).
fn solve_failed(time_s: f64, body: String) -> Error {
    Error::Numerical {
        time_s,
        body,
        quantity: "the implicit line solve's bushing matrix is not positive definite \
                   (line_solver = \"direct\")"
            .into(),
        hint: "the linearised step lost its stiffness: a state is not a number or a segment \
               turned through more than the step can follow; reduce simulation.dt_s"
            .into(),
    }
}

/// Steps of dynamic relaxation of the contact model before t = 0 (0.2 s at the
/// default 2 ms).
const RELAX_STEPS: usize = 100;

/// The output columns of a flexible run of `scene`: [`COLUMNS`], and the contact
/// model's when it has a ship and `[contact]`.
pub fn columns_for(scene: &Scene) -> Vec<(&'static str, &'static str)> {
    let mut c = COLUMNS.to_vec();
    if let (Some(k), None) = (&scene.contact, &scene.bare_line) {
        c.extend_from_slice(crate::contact::COLUMNS);
        if k.drum {
            c.extend_from_slice(crate::contact::DRUM_COLUMNS);
        }
    }
    c
}

impl<'a> FlexibleSim<'a> {
    /// Builds the rig for a validated scene. `motion` drives the ship (ignored for a
    /// bare line).
    pub fn new(scene: &Scene, motion: &'a ShipMotion) -> Result<Self, Error> {
        let (mut drive, top_z) = match &scene.bare_line {
            Some(b) => (
                match b.top_motion {
                    TopMotion::Still => Drive::Still,
                    TopMotion::Sinusoid => Drive::Sinusoid {
                        amplitude: b.amplitude_m,
                        omega: 2.0 * std::f64::consts::PI / b.period_s,
                        ramp: b.ramp_s,
                    },
                    TopMotion::Record => Drive::Record(MotionRecord::from_csv(
                        b.record.as_ref().expect("validated"),
                    )?),
                },
                b.top_z_m,
            ),
            None => (
                Drive::Ship {
                    motion,
                    b_local: a_frame_points(&scene.a_frame).1,
                    stepper: MotionStepper::new(scene.simulation.dt_s),
                },
                0.0,
            ),
        };
        // Rest position of the driven point: ship at rest / top at rest.
        let rest = match &drive {
            Drive::Ship { b_local, .. } => [b_local.x, b_local.y, b_local.z],
            _ => [0.0, 0.0, top_z],
        };
        let mut controller = Controller::new(
            &scene.ahc,
            scene.simulation.dt_s,
            scene.drum.barrel_diameter_m / 2.0,
            scene.drum.inertia_kg_m2,
            scene.sea.seed,
        );
        // The rope starts in static equilibrium below where the top is at t = 0, so
        // a run starts without a transient; the load's static height is referred to
        // the rest position.
        let d0 = drive.at(0.0, top_z);
        let static_top = crate::rope::static_top_tension_n(scene);
        let ws = controller.update(
            scene.simulation.dt_s,
            d0.p[2] - rest[2],
            d0.v[2],
            static_top,
        );
        let (mut rig, contact) = match (&scene.contact, &drive) {
            // One world: the rope over the sheave, and the line hanging from it.
            (Some(c), Drive::Ship { .. }) => {
                let (contact, world) =
                    SheaveContact::new(scene, c, &d0.ship, ws.payout_m, static_top);
                let (junction, p) = contact.junction(&world);
                let leg = contact.leg_below_b_m(&world);
                let above = contact.rig.direct.map(|_| &contact.rig.joints[..]);
                let mut rig =
                    Rig::build_hanging(scene, world, junction, p, scene.rope.length_m - leg, above);
                rig.load_static_z -= p.z - (rest[2] - leg);
                // The direct solve spans the rope over the sheave and the line, and
                // computes their contacts with the wheel and the drum.
                if let Some(chain) = &mut rig.chain {
                    contact.rig.attach_direct(chain);
                }
                // With the drum: dynamic relaxation before t = 0 (as line codes do
                // for their initial conditions). The solver starts cold, and on the
                // long drum-side chain its first steps would run rope over the free
                // wheel. Wheel braked, drum held, ship at its t = 0 state.
                let mut contact = contact;
                if c.drum {
                    contact.brake_wheel(&mut rig.world, rig.chain.as_mut(), true);
                    for _ in 0..RELAX_STEPS {
                        contact
                            .prepare(&mut rig.world, &d0.ship, ws.payout_m, 0.0)
                            .expect("no payout while relaxing");
                        rig.update_slack();
                        rig.apply_hydro();
                        step_rig(&mut rig, Some(&mut contact))
                            .map_err(|body| solve_failed(0.0, body))?;
                        contact.after_step(&rig.world, 0.0, &d0.ship, static_top, false);
                    }
                    contact.brake_wheel(&mut rig.world, rig.chain.as_mut(), false);
                }
                (rig, Some(contact))
            }
            _ => {
                let top0 = V3::new(d0.p[0], d0.p[1], d0.p[2] - ws.payout_m);
                let mut rig = Rig::build(scene, top0);
                rig.load_static_z -= top0.z - rest[2];
                (rig, None)
            }
        };
        let top_tension = rig.static_tension_n[0];
        let drum = match (&drive, scene.drum.body) {
            (Drive::Ship { .. }, true) => {
                let p = scene.drum.position_m;
                Some(WinchDrum::build(
                    &mut rig.world,
                    V3::new(p[0], p[1], p[2]),
                    scene.drum.inertia_kg_m2,
                    scene.drum.barrel_diameter_m / 2.0,
                    scene.drum_torque_limit_n_m(),
                    ws.payout_m,
                    ws.speed_m_s,
                ))
            }
            _ => None,
        };
        // The start-up check catches rapier's iterations not converging on a long
        // chain; the implicit solve is exact each step, so a departure from statics
        // there is the motion's own transient.
        let static_check_n = (scene.rope.prestretch && rig.chain.is_none()).then_some(top_tension);
        Ok(FlexibleSim {
            rig,
            drive,
            controller,
            rest,
            top_z,
            dt: scene.simulation.dt_s,
            steps: 0,
            last_load_vz: 0.0,
            load_az: 0.0,
            top_tension,
            slack: 0,
            static_check_n,
            impedance: (crate::rope::RopeProps::from_scene(scene).ea()
                * scene.rope.mass_per_length_kg_m)
                .sqrt(),
            top_speed: 0.0,
            contact,
            drum,
            new_escape: None,
            last_slack_s: f64::NEG_INFINITY,
            now: d0,
            columns: columns_for(scene),
        })
    }

    /// The output columns of this run.
    pub fn columns(&self) -> &[(&'static str, &'static str)] {
        &self.columns
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// One step: drive → controller → slack → hydrodynamics → rapier.
    pub fn step(&mut self) -> Result<(), Error> {
        self.new_escape = None;
        let t_next = (self.steps + 1) as f64 * self.dt;
        let d = self.drive.at(t_next, self.top_z);
        self.top_speed = (d.v[0] * d.v[0] + d.v[1] * d.v[1] + d.v[2] * d.v[2]).sqrt()
            + self
                .drum
                .as_ref()
                .map_or(0.0, |dr| dr.speed_m_s(&self.rig.world).abs());
        let ws = self
            .controller
            .update(self.dt, d.p[2] - self.rest[2], d.v[2], self.top_tension);
        // With a drum body the controller's payout is a command to its motor, and
        // the rope moves with the drum.
        let payout = match &self.drum {
            Some(dr) => {
                dr.command(&mut self.rig.world, ws.payout_m, ws.speed_m_s);
                dr.pull(&mut self.rig.world, self.top_tension);
                dr.payout_next_m(&self.rig.world, self.dt)
            }
            None => ws.payout_m,
        };
        match &mut self.contact {
            Some(c) => {
                let hint = if c.rig.drum.is_some() {
                    "the drum holds one layer: raise contact.drum_wound_m (paying out) or \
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
            None => self
                .rig
                .set_top_target(V3::new(d.p[0], d.p[1], d.p[2] - payout)),
        }
        self.rig.update_slack();
        self.rig.apply_hydro();
        step_rig(&mut self.rig, self.contact.as_mut())
            .map_err(|body| solve_failed(t_next, body))?;
        self.slack = self.rig.slack_joints();
        if let Some(dr) = &mut self.drum {
            dr.after_step(&self.rig.world, self.dt);
        }
        self.steps += 1;
        let vz = self.rig.world.bodies[self.rig.load].linvel().z;
        self.load_az = (vz - self.last_load_vz) / self.dt;
        self.last_load_vz = vz;
        self.top_tension = self.rig.axial(0).tension_n;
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
        self.check()
    }

    /// The solver that moves the rope in this run, as the diagnostics name it.
    fn solver_name(&self) -> &'static str {
        match (&self.rig.chain, &self.contact) {
            (Some(_), _) => "the implicit line solve (line_solver = \"direct\")",
            (None, Some(_)) => "rapier's iterative solver of the contact model",
            (None, None) => "rapier's iterative joint solver (line_solver = \"rapier\")",
        }
    }

    /// The settings to change for the solver in use.
    fn remedy(&self) -> String {
        match (&self.rig.chain, &self.contact) {
            (Some(_), _) => "reduce simulation.dt_s; the implicit solve is first order and made \
                 for taut lines, so for a line that goes slack and snaps use line_solver = \
                 \"rapier\"; check the load, the wire and the segment plan (rope.segments) for \
                 values far from a LARS"
                .into(),
            (None, Some(_)) => "increase contact.substeps or contact.pgs_iterations, or reduce \
                 simulation.dt_s"
                .into(),
            (None, None) => format!(
                "increase simulation.substeps (about in proportion to the {} segments) or \
                 reduce simulation.dt_s, or use fewer, longer segments (rope.segments)",
                self.rig.segments.len()
            ),
        }
    }

    /// Stops on NaN, on a speed no part of a LARS reaches (energy growth: 100 m/s),
    /// or on a stretch no steel wire survives (2 % strain).
    fn check(&self) -> Result<(), Error> {
        let t = self.time();
        if let Some(t0) = self.static_check_n
            && self.steps <= CONVERGENCE_STEPS
            && (self.top_tension - t0).abs()
                > CONVERGENCE_TOLERANCE * t0 + 2.0 * self.impedance * self.top_speed
        {
            return Err(Error::Numerical {
                time_s: t,
                body: "rope joint 0".into(),
                quantity: format!(
                    "top tension {:.1} kN against {:.1} kN static after {} steps from equilibrium",
                    self.top_tension / 1e3,
                    t0 / 1e3,
                    self.steps
                ),
                hint: format!(
                    "{} is not converging on this chain of {} segments started in static \
                     equilibrium: {}",
                    self.solver_name(),
                    self.rig.segments.len(),
                    self.remedy()
                ),
            });
        }
        let bodies = &self.rig.world.bodies;
        for (i, s) in self.rig.segments.iter().enumerate() {
            let p = bodies[s.body].translation();
            let v = bodies[s.body].linvel();
            if !p.is_finite() || !v.is_finite() {
                return Err(Error::Numerical {
                    time_s: t,
                    body: format!("rope segment {i}"),
                    quantity: "position or velocity is not a number".into(),
                    hint: format!("{} diverged: {}", self.solver_name(), self.remedy()),
                });
            }
            if v.length() > MAX_SPEED_M_S {
                return Err(Error::Numerical {
                    time_s: t,
                    body: format!("rope segment {i}"),
                    quantity: format!("speed {:.1} m/s (energy growth)", v.length()),
                    hint: format!(
                        "{} is unstable (energy grows): {}",
                        self.solver_name(),
                        self.remedy()
                    ),
                });
            }
        }
        if !bodies[self.rig.load].translation().is_finite() {
            return Err(Error::Numerical {
                time_s: t,
                body: "load".into(),
                quantity: "position is not a number".into(),
                hint: format!("{} diverged: {}", self.solver_name(), self.remedy()),
            });
        }
        for (j, jt) in self.rig.joints.iter().enumerate() {
            let strain = self.rig.axial(j).stretch_m / jt.elastic_length_m;
            if strain > 0.02 {
                return Err(Error::Numerical {
                    time_s: t,
                    body: format!("rope joint {j}"),
                    quantity: format!(
                        "axial strain {:.2} % (steel wire fails near 1 %)",
                        strain * 100.0
                    ),
                    hint: format!(
                        "the wire is stretched past breaking: a snap load after slack, or {} \
                         failing: {}",
                        self.solver_name(),
                        self.remedy()
                    ),
                });
            }
        }
        Ok(())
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
            t,
            self.drive.wave(t),
            d.ship.heave[0],
            d.ship.pitch[0],
            d.ship.roll[0],
            d.p[2] - self.rest[2],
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

/// Runs a validated flexible scene. Returns the series written so far and, if the
/// run stopped early, the error that stopped it.
pub fn run(scene: &Scene, motion: &ShipMotion) -> (TimeSeries, Option<Error>) {
    run_with(scene, motion, None)
}

/// As [`run`], logging frames and events to a rerun recorder.
pub fn run_with(
    scene: &Scene,
    motion: &ShipMotion,
    rec: Option<&mut Recorder>,
) -> (TimeSeries, Option<Error>) {
    simulate(scene, motion, rec, TimeSeries::new(&columns_for(scene)))
}

/// As [`run_with`], streaming the series to a CSV file instead of keeping it.
pub fn run_streamed(
    scene: &Scene,
    motion: &ShipMotion,
    rec: Option<&mut Recorder>,
    csv: &std::path::Path,
) -> (TimeSeries, Option<Error>) {
    let cols = columns_for(scene);
    match TimeSeries::streaming(&cols, csv) {
        Ok(series) => simulate(scene, motion, rec, series),
        Err(e) => (TimeSeries::new(&cols), Some(e)),
    }
}

fn simulate(
    scene: &Scene,
    motion: &ShipMotion,
    mut rec: Option<&mut Recorder>,
    mut series: TimeSeries,
) -> (TimeSeries, Option<Error>) {
    let mut sim = match FlexibleSim::new(scene, motion) {
        Ok(s) => s,
        Err(e) => return (series, Some(e)),
    };
    let s = &scene.simulation;
    let steps = (s.duration_s / s.dt_s).round() as u64;
    let every = (s.output_interval_s / s.dt_s).round().max(1.0) as u64;
    let mut events = Events::new(scene.load_submerged_weight_n());
    series.push(&sim.row());
    if let Some(r) = rec.as_deref_mut() {
        sim.record_row(r, motion, scene, &sim.row());
    }
    while sim.steps < steps {
        let result = if crate::error::stop_requested() {
            Err(Error::Interrupted { time_s: sim.time() })
        } else {
            sim.step()
        };
        if let Err(e) = result {
            series.push(&sim.row());
            if let Some(r) = rec.as_deref_mut() {
                r.time(sim.time());
                r.event("ERROR", &e.to_string());
            }
            escape_metrics(&sim, &mut series);
            return (series, Some(e));
        }
        if let (Some(e), Some(r)) = (sim.new_escape, rec.as_deref_mut()) {
            r.time(e.time_s);
            r.event(
                "WARN",
                &format!(
                    "sheave escape at t = {:.3} s: segment {}, lateral offset {:.1} mm, tension before {:.1} kN, ship heave {:.2} m pitch {:.2}° roll {:.2}°{}",
                    e.time_s,
                    e.segment,
                    e.lateral_m * 1e3,
                    e.tension_before_n / 1e3,
                    e.ship[0],
                    e.ship[1].to_degrees(),
                    e.ship[2].to_degrees(),
                    if e.line_slack {
                        " (line slack within 2 s: not to be trusted yet)"
                    } else {
                        ""
                    }
                ),
            );
        }
        if sim.contact.as_ref().is_some_and(|c| c.stop()) {
            series.push(&sim.row());
            series.events.insert("stopped_by_escape".into(), 1.0);
            escape_metrics(&sim, &mut series);
            return (series, None);
        }
        // The row is built only on steps that output or record.
        let output_now = sim.steps % every == 0;
        if rec.is_none() && !output_now {
            continue;
        }
        let row = sim.row();
        if let Some(r) = rec.as_deref_mut() {
            for (level, text) in events.update(&row) {
                r.time(sim.time());
                r.event(level, &text);
            }
            if sim.steps % r.every == 0 {
                sim.record_row(r, motion, scene, &row);
            }
        }
        if output_now {
            series.push(&row);
        }
    }
    escape_metrics(&sim, &mut series);
    (series, None)
}

/// Puts the contact model's escape record into the series' event figures.
fn escape_metrics(sim: &FlexibleSim, series: &mut TimeSeries) {
    let Some(c) = &sim.contact else {
        return;
    };
    let ev = &mut series.events;
    ev.insert("escape_events".into(), c.escapes.len() as f64);
    ev.insert(
        "escape_events_near_slack".into(),
        c.escapes.iter().filter(|e| e.line_slack).count() as f64,
    );
    if let Some(e) = c.escapes.first() {
        ev.insert("first_escape_time_s".into(), e.time_s);
        ev.insert("first_escape_segment".into(), e.segment as f64);
        ev.insert("first_escape_tension_before_n".into(), e.tension_before_n);
        ev.insert("first_escape_lateral_offset_m".into(), e.lateral_m);
        ev.insert("first_escape_ship_heave_m".into(), e.ship[0]);
        ev.insert("first_escape_ship_pitch_rad".into(), e.ship[1]);
        ev.insert("first_escape_ship_roll_rad".into(), e.ship[2]);
    }
}

impl FlexibleSim<'_> {
    /// Logs the current frame: ship, rope, load and the scalar series.
    fn record_row(&self, r: &mut Recorder, motion: &ShipMotion, scene: &Scene, row: &[f64]) {
        let t = self.time();
        r.time(t);
        if let Drive::Ship { .. } = self.drive {
            r.ship(&motion.state(t));
            r.winch(
                scene,
                self.drum
                    .as_ref()
                    .map_or(self.controller.state.payout_m, |d| d.payout_m()),
                self.contact
                    .as_ref()
                    .map(|c| c.wheel_angle_rad(&self.rig.world)),
            );
            if let Some(c) = &self.contact {
                let (pts, out) = c.rope_points(&self.rig.world);
                r.sheave_rope(&pts, out);
            }
        }
        let bodies = &self.rig.world.bodies;
        let mut centres = Vec::with_capacity(self.rig.segments.len());
        let mut quats = Vec::with_capacity(self.rig.segments.len());
        let mut lengths = Vec::with_capacity(self.rig.segments.len());
        let mut points = vec![];
        let mut tensions = vec![];
        for (i, seg) in self.rig.segments.iter().enumerate() {
            let b = &bodies[seg.body];
            let p = b.translation();
            let q = b.rotation();
            centres.push([p.x, p.y, p.z]);
            quats.push([q.x, q.y, q.z, q.w]);
            lengths.push(seg.length_m);
            let top = b
                .position()
                .transform_point(V3::new(0.0, seg.length_m / 2.0, 0.0));
            points.push([top.x, top.y, top.z]);
            tensions.push(self.rig.axial(i).tension_n);
        }
        if let Some(last) = self.rig.segments.last() {
            let b = &bodies[last.body];
            let bot = b
                .position()
                .transform_point(V3::new(0.0, -last.length_m / 2.0, 0.0));
            points.push([bot.x, bot.y, bot.z]);
        }
        r.rope(&centres, &quats, &lengths, &points, &tensions);
        let lp = bodies[self.rig.load].translation();
        r.load([lp.x, lp.y, lp.z]);
        let col = |name: &str| {
            row[COLUMNS
                .iter()
                .position(|(n, _)| *n == name)
                .expect("known column")]
        };
        r.compensation(col("b_heave_m"), col("load_displacement_z_m"));
        r.scalars(&self.columns, row);
    }
}

/// Detects the events worth a line in the text log: slack onset and end, the snap
/// peak after a slack spell, and the first breach of the DNV slack criterion.
struct Events {
    load_static: f64,
    slack: bool,
    since_retension: Option<(f64, f64)>,
    dnv_breached: bool,
}

impl Events {
    fn new(load_static: f64) -> Self {
        Events {
            load_static,
            slack: false,
            since_retension: None,
            dnv_breached: false,
        }
    }

    fn col(row: &[f64], name: &str) -> f64 {
        row[COLUMNS
            .iter()
            .position(|(n, _)| *n == name)
            .expect("known column")]
    }

    fn update(&mut self, row: &[f64]) -> Vec<(&'static str, String)> {
        let mut out = vec![];
        let t = Self::col(row, "time_s");
        let slack = Self::col(row, "slack_joints") > 0.0;
        let top = Self::col(row, "rope_tension_n");
        if slack && !self.slack {
            out.push((
                "WARN",
                format!(
                    "slack: {} joints slack at t = {t:.2} s",
                    Self::col(row, "slack_joints")
                ),
            ));
        }
        if !slack && self.slack {
            out.push(("INFO", format!("re-tensioned at t = {t:.2} s")));
            self.since_retension = Some((t, top));
        }
        if let Some((t0, peak)) = self.since_retension {
            let peak = peak.max(top);
            if t - t0 > 2.0 {
                out.push((
                    "WARN",
                    format!(
                        "snap peak {:.1} kN after the slack spell ending at t = {t0:.2} s",
                        peak / 1e3
                    ),
                ));
                self.since_retension = None;
            } else {
                self.since_retension = Some((t0, peak));
            }
        }
        if !self.dnv_breached && Self::col(row, "load_tension_n") < 0.1 * self.load_static {
            out.push(("WARN", format!("DNV slack criterion breached at t = {t:.2} s: load tension below 10 % of static")));
            self.dnv_breached = true;
        }
        self.slack = slack;
        out
    }
}
