//! Rope–sheave contact in a flexible run: the rope over the sheave
//! ([`crate::rig::sheave`]) at the A-frame tip B, and the line hanging from its
//! load-side end, as one chain in one rapier world. The ship moves the wheel's
//! mount; the winch payout moves the drum-side end along the span, so the rope
//! runs over the wheel into the line.
//!
//! The rope over the sheave has mass-scaled inertia (docs/contact.md): about
//! 1.5 t of extra inertia for the default 5.5 m of local rope, which moves with
//! the ship and along its path. Against a 9 t load and a 4 t line that is below
//! 1 % of the tension at the ship accelerations of sea state 4 (about 1 m/s²).

use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::{PhysicsWorld, RigidBodyHandle};

use crate::env::vessel::ShipState;
use crate::input::OnEscape;
use crate::rig::sheave::{SheaveRope, SheaveRopeSpec};
use crate::rig::{Rig, WinchDrum};
use crate::solver::{DrumCommand, RopeSolver};

/// The sheave contact model's parameters, lowered from a scene with `[contact]`
/// ([`crate::model::lower::sheave_station`]): the rope over the sheave as built
/// at the rest pose, and how it sits on the ship.
#[derive(Debug, Clone, Copy)]
pub struct SheaveStationSpec {
    /// The rope over the sheave (its origin and initial tension are set at build).
    pub rig: SheaveRopeSpec,
    /// Sheave centre in the ship frame (one pitch radius forward of B).
    pub b_local: Vector,
    /// Unit vector, wheel frame, from the drum-side end towards the sheave.
    pub span_dir: Vector,
    /// Wrap angle of the rope path for the A-frame and drum geometry (rad).
    pub geometric_wrap_rad: f64,
    /// Length of the drum-side leg laid at t = 0 (m).
    pub drum_side_leg_m: f64,
    /// Length of the load-side leg (m).
    pub load_side_length_m: f64,
    /// Rope wound on a modelled drum at t = 0 (m).
    pub drum_wound_m: f64,
    /// Segment length of the rope over the sheave (m).
    pub segment_length_m: f64,
    /// What to do on an escape.
    pub on_escape: OnEscape,
}

/// Output columns the contact model adds to a flexible run.
pub const COLUMNS: &[(&str, &str)] = &[
    ("sheave_wrap_rad", "rad"),
    ("sheave_contact_force_n", "N"),
    ("sheave_normal_sum_n", "N"),
    ("sheave_speed_rad_s", "rad/s"),
    ("sheave_slip_m_s", "m/s"),
    ("rope_lateral_offset_m", "m"),
    ("escape_events", "1"),
];

/// Output columns a modelled drum (`contact.drum`) adds.
pub const DRUM_COLUMNS: &[(&str, &str)] = &[
    ("drum_wrap_rad", "rad"),
    ("drum_payout_m", "m"),
    ("drum_motor_torque_n_m", "N*m"),
    ("drum_speed_rad_s", "rad/s"),
];

/// A rope escape from the groove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeEvent {
    /// Simulated time.
    pub time_s: f64,
    /// Segment of the local model that left the groove (0 at the drum side).
    pub segment: usize,
    /// Line tension at B on the step before.
    pub tension_before_n: f64,
    /// Lateral offset of that segment from the groove mid-plane.
    pub lateral_m: f64,
    /// Ship heave, pitch and roll at that moment.
    pub ship: [f64; 3],
    /// Whether the line was slack then or within the 2 s before: such escapes are
    /// not to be trusted yet (docs/contact.md).
    pub line_slack: bool,
}

/// The contact model of a run: its bodies live in the run's one world
/// ([`crate::rig::Rig::world`]).
pub struct SheaveStation {
    /// The rope over the sheave.
    pub rig: SheaveRope,
    /// Sheave centre in the ship frame (one pitch radius forward of B).
    b_local: Vector,
    /// Unit vector, wheel frame, from the drum-side end towards the sheave.
    span_dir: Vector,
    /// Payout at t = 0 (the rope is laid for it).
    payout0_m: f64,
    /// Payout run from `payout0_m` (haul-in, pay-out) the local rope can take.
    stroke_m: [f64; 2],
    /// The modelled drum's drive (its motor and angle), with the payout counted
    /// from t = 0.
    drum: Option<WinchDrum>,
    /// What to do on an escape.
    pub on_escape: OnEscape,
    /// Wrap angle of the rope path for the A-frame and drum geometry.
    pub geometric_wrap_rad: f64,
    /// Escapes so far (one per spell out of the groove).
    pub escapes: Vec<EscapeEvent>,
    out_of_groove: bool,
    /// The winch's command to the drum for the next step, when the solve
    /// drives the drum.
    drum_command: DrumCommand,
    /// The mount's velocity and angular velocity at the end of the next step
    /// (the ship's), for a solve that follows it.
    mount_velocity: (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>),
    /// Whether a solve moves the drum-side end by a drum body's payout (then
    /// its target is its t = 0 place on the ship), and that place's velocity
    /// at the end of the next step (m/s).
    end_held: bool,
    end_velocity: nalgebra::Vector3<f64>,
    /// Whether the rope started from its statics (the solve's, before t = 0);
    /// false where it was relaxed from the layout instead, or not settled.
    pub from_statics: bool,
}

/// Rotation of the ship frame, R = R_z(ψ)·R_y(θ)·R_x(φ) (as
/// [`ShipState::rotation`]; without yaw R_y·R_x alone).
pub fn ship_rotation(st: &ShipState) -> Rotation {
    let pr = Rotation::from_rotation_y(st.pitch[0]) * Rotation::from_rotation_x(st.roll[0]);
    if st.yaw[0] == 0.0 {
        pr
    } else {
        Rotation::from_rotation_z(st.yaw[0]) * pr
    }
}

impl SheaveStation {
    /// Builds the rope over the sheave of `station`, the ship in the state `st0`,
    /// the winch payout `payout0_m` and the line's static top tension `tension_n`,
    /// in a new world with the contact model's integration parameters. The line is
    /// to hang from [`SheaveStation::junction`] in it.
    pub fn new(
        station: &SheaveStationSpec,
        st0: &ShipState,
        payout0_m: f64,
        tension_n: f64,
    ) -> (SheaveStation, PhysicsWorld) {
        let mut spec = station.rig;
        spec.initial_tension_n = tension_n;
        spec.origin = Pose::from_parts(Self::world_point(st0, station.b_local), ship_rotation(st0));
        let (b_local, leg) = (station.b_local, station.drum_side_leg_m);
        let c = station;
        let mut world = SheaveRope::world(&spec);
        let rig = SheaveRope::build(&mut world, &spec);
        // Two segments short of either end reaching the wheel.
        let margin = 2.0 * c.segment_length_m;
        let pay_out = match &rig.drum {
            // What is wound on the barrel; hauling in, at most one turn in all.
            Some(_) => c.drum_wound_m - margin,
            None => leg - margin,
        };
        let haul_in = match &rig.drum {
            Some(dr) => (c.load_side_length_m - margin)
                .min(std::f64::consts::TAU * dr.pitch_radius_m - c.drum_wound_m - margin),
            None => c.load_side_length_m - margin,
        };
        let drum = rig.drum.as_ref().map(|d| {
            WinchDrum::attach(
                d.body,
                d.joint,
                rig.mount,
                d.pitch_radius_m,
                d.spec.speed_gain_n_m_s,
                0.0,
                0.0,
            )
        });
        let contact = SheaveStation {
            rig,
            b_local,
            span_dir: station.span_dir,
            geometric_wrap_rad: station.geometric_wrap_rad,
            payout0_m,
            stroke_m: [-haul_in.max(0.0), pay_out.max(0.0)],
            drum,
            on_escape: c.on_escape,
            escapes: vec![],
            out_of_groove: false,
            drum_command: DrumCommand::default(),
            end_held: false,
            end_velocity: nalgebra::Vector3::zeros(),
            mount_velocity: (nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros()),
            from_statics: false,
        };
        (contact, world)
    }

    fn world_point(st: &ShipState, local: Vector) -> Vector {
        let k = st.point(&crate::math::v3(local));
        Vector::new(k.p.x, k.p.y, k.p.z)
    }

    /// The body the line hangs from (the rope's load-side end) and its position.
    pub fn junction(&self, world: &PhysicsWorld) -> (RigidBodyHandle, Vector) {
        let h = self.rig.ends[1];
        (h, world.bodies[h].translation())
    }

    /// Length of rope the local model holds below B at t = 0 (the line below it is
    /// that much shorter).
    pub fn leg_below_b_m(&self, world: &PhysicsWorld) -> f64 {
        let wheel = world.bodies[self.rig.wheel].position();
        let p = wheel.inverse_transform_point(self.junction(world).1);
        -p.z
    }

    /// Before the step to the ship state `st` with the winch payout `payout_m`:
    /// moves the wheel's mount with the ship and the drum-side end along the span.
    /// Fails when the payout has run the rope past what the local model holds.
    pub fn prepare(
        &mut self,
        world: &mut PhysicsWorld,
        st: &ShipState,
        payout_m: f64,
        speed_m_s: f64,
    ) -> Result<(), String> {
        let run = payout_m - self.payout0_m;
        if run < self.stroke_m[0] || run > self.stroke_m[1] {
            return Err(format!(
                "winch stroke {run:.2} m is outside the {:.2} to {:.2} m of rope the sheave \
                 contact model holds",
                self.stroke_m[0], self.stroke_m[1]
            ));
        }
        let rot = ship_rotation(st);
        // The sheave's point of the ship: its position, and its velocity and
        // the ship's rotation rate for a solve that follows the mount.
        let k = st.point(&crate::math::v3(self.b_local));
        self.mount_velocity = (k.v, st.angular_velocity());
        let pose = Pose::from_parts(Vector::new(k.p.x, k.p.y, k.p.z), rot);
        self.rig.set_mount_target(world, pose);
        if self.rig.implicit {
            self.rig.clear_forces(world);
        }
        match &self.drum {
            // The winch: a speed loop on the commanded line speed, corrected by
            // the payout error, turns the drum (the motor's torque limit holds).
            Some(dr) if self.rig.implicit => {
                self.drum_command = dr.drum_command(run, speed_m_s);
            }
            Some(dr) => dr.command(world, run, speed_m_s),
            // Paying out moves the drum-side end towards the sheave (where a
            // solve holds the drum body, it moves the end from its t = 0 place).
            None if self.end_held => {
                let p = pose.transform_point(self.rig.ends_local[0]);
                self.rig.set_end_target(world, 0, p);
                let arm = crate::math::v3(p) - k.p;
                self.end_velocity = k.v + st.angular_velocity().cross(&arm);
            }
            None => {
                let a = self.rig.ends_local[0] + self.span_dir * run;
                self.rig.set_end_target(world, 0, pose.transform_point(a));
            }
        }
        Ok(())
    }

    /// Around a step of `solver` when it holds this rope: the drum motor's
    /// command goes in before, its contact reports and the drum motor's torque
    /// come out after.
    pub fn step_in(&mut self, rig: &mut Rig, solver: &mut dyn RopeSolver) -> Result<(), String> {
        if self.drum.is_some() {
            solver.set_drum_command(self.drum_command);
        }
        let (v, w) = self.mount_velocity;
        solver.give_velocity(self.rig.mount, v, w);
        if self.end_held {
            let zero = nalgebra::Vector3::zeros();
            solver.give_velocity(self.rig.ends[0], self.end_velocity, zero);
        }
        solver.step(rig, &mut self.rig.joints)?;
        self.rig.solved_reports = solver.contact_reports();
        if let (Some(dr), Some(t)) = (&mut self.drum, solver.drum_torque_n_m()) {
            dr.direct_torque_n_m = Some(t);
        }
        Ok(())
    }

    /// The drum body `dr` of `spec` for `solver` to take in, moving the rope's
    /// drum-side end along the span (not with a drum of the contact model's
    /// own); whether it did.
    pub fn hold_end(
        &mut self,
        world: &mut PhysicsWorld,
        solver: &mut dyn RopeSolver,
        dr: &WinchDrum,
        spec: &crate::rig::drum::DrumBodySpec,
    ) -> bool {
        if self.drum.is_some() {
            return false;
        }
        let dir = [self.span_dir.x, self.span_dir.y, self.span_dir.z];
        let hold = dr.hold(spec, self.rig.ends[0], dir, Some(self.rig.mount));
        self.end_held = solver.hold_drum(world, &hold);
        self.end_held
    }

    /// Brakes the wheel (`on`) or frees it: in rapier, and in `solver` if it holds
    /// the wheel.
    pub fn brake_wheel(&self, world: &mut PhysicsWorld, solver: &mut dyn RopeSolver, on: bool) {
        self.rig.brake_wheel(world, on);
        solver.brake_wheel(on);
    }

    /// Rope paid out by the modelled drum since t = 0 (its angle × the rope's
    /// radius on it); 0 without a drum.
    pub fn drum_payout_m(&self) -> f64 {
        self.drum.as_ref().map_or(0.0, WinchDrum::payout_m)
    }

    /// After the step: records a new escape from the groove, if one began.
    /// `tension_n` is the line's top tension, `line_slack` whether the line was
    /// slack lately.
    pub fn after_step(
        &mut self,
        world: &PhysicsWorld,
        time_s: f64,
        st: &ShipState,
        tension_n: f64,
        line_slack: bool,
    ) -> Option<EscapeEvent> {
        if let Some(d) = &mut self.drum {
            d.after_step(world, world.integration_parameters.dt);
        }
        match self.rig.escape(world) {
            Some(e) if !self.out_of_groove => {
                self.out_of_groove = true;
                let ev = EscapeEvent {
                    time_s,
                    segment: e.segment,
                    tension_before_n: tension_n,
                    lateral_m: e.lateral_m,
                    ship: [st.heave[0], st.pitch[0], st.roll[0]],
                    line_slack,
                };
                self.escapes.push(ev);
                Some(ev)
            }
            Some(_) => None,
            None => {
                self.out_of_groove = false;
                None
            }
        }
    }

    /// The wheel's angle about its axle relative to its mount (rad, in (−2π, 2π]).
    pub fn wheel_angle_rad(&self, world: &PhysicsWorld) -> f64 {
        crate::rig::axle_angle_rad(world, self.rig.mount, self.rig.wheel)
    }

    /// Rope centreline of the local model (world frame), drum side first, and
    /// whether the rope is out of the groove now.
    pub fn rope_points(&self, world: &PhysicsWorld) -> (Vec<[f64; 3]>, bool) {
        let b = &world.bodies;
        let mut pts = vec![];
        if self.rig.drum.is_none() {
            let p = b[self.rig.ends[0]].translation();
            pts.push([p.x, p.y, p.z]);
        }
        for &s in &self.rig.segments {
            let p = b[s].translation();
            pts.push([p.x, p.y, p.z]);
        }
        let p = b[self.rig.ends[1]].translation();
        pts.push([p.x, p.y, p.z]);
        (pts, self.out_of_groove)
    }

    /// The values of [`COLUMNS`] now.
    pub fn row(&self, world: &PhysicsWorld) -> [f64; 7] {
        let report = self.rig.contact(world);
        [
            report.wrap_rad,
            report.force_n.length(),
            report.normal_sum_n,
            self.rig.wheel_speed_rad_s(world),
            report.slip_m_s,
            self.rig.max_lateral_on_wheel_m(world),
            self.escapes.len() as f64,
        ]
    }

    /// The values of [`DRUM_COLUMNS`] now, when the drum is modelled.
    /// The motor torque is the motor's, positive turning the drum to pay out.
    pub fn drum_row(&self, world: &PhysicsWorld) -> Option<[f64; 4]> {
        let (d, drive) = (self.rig.drum.as_ref()?, self.drum.as_ref()?);
        let report = self.rig.solved_reports[1].unwrap_or_else(|| {
            crate::contact::contact_report(
                world,
                d.collider,
                world.integration_parameters.dt,
                self.rig.segment_length_m,
            )
        });
        Some([
            report.wrap_rad,
            drive.payout_m(),
            -drive.motor_torque_n_m(world),
            drive.speed_m_s(world) / drive.radius_m,
        ])
    }

    /// Whether the run should end here.
    pub fn stop(&self) -> bool {
        self.on_escape == OnEscape::Stop && !self.escapes.is_empty()
    }

    /// Finds numerical trouble in the local model: a non-finite or runaway body.
    pub fn check(&self, world: &PhysicsWorld) -> Option<String> {
        for (k, &b) in self.rig.segments.iter().enumerate() {
            let body = &world.bodies[b];
            if !body.translation().is_finite() || !body.linvel().is_finite() {
                return Some(format!(
                    "sheave contact model, rope segment {k}: not a number"
                ));
            }
            if body.linvel().length() > 100.0 {
                return Some(format!(
                    "sheave contact model, rope segment {k}: speed {:.1} m/s",
                    body.linvel().length()
                ));
            }
        }
        None
    }
}
