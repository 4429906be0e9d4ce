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

use crate::contact::{ImpactLaw, SheaveGeometry};
use crate::env::vessel::{ShipState, a_frame_points};
use crate::input::{Contact, OnEscape, Scene};
use crate::rig::sheave::{DrumSpec, End, SheaveRig, SheaveRigSpec, tangent_angles};
use crate::rig::{Rig, WinchDrum};
use crate::rope::RopeProps;
use crate::solver::RopeSolver;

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

/// Speed-loop gain of the winch motor (N·m per rad/s of speed error): stiff
/// enough that the line's 40–90 kN·m hold the drum within a few rad/s·1e-2.
const DRUM_SPEED_GAIN: f64 = 2.0e6;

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
pub struct SheaveContact {
    /// The rope over the sheave.
    pub rig: SheaveRig,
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
    /// The drum motor's speed command for the next step, when the direct solve
    /// drives the drum.
    drum_command_rad_s: f64,
}

/// Rotation of the ship frame, R = R_y(θ)·R_x(φ) (as [`ShipState::rotation`]).
pub fn ship_rotation(st: &ShipState) -> Rotation {
    Rotation::from_rotation_y(st.pitch[0]) * Rotation::from_rotation_x(st.roll[0])
}

impl SheaveContact {
    /// Builds the rope over the sheave for a scene with a `[contact]` section, the
    /// ship in the state `st0`, the winch payout `payout0_m` and the line's static
    /// top tension `tension_n`, in a new world with the contact model's integration
    /// parameters. The line is to hang from [`SheaveContact::junction`] in it.
    pub fn new(
        scene: &Scene,
        c: &Contact,
        st0: &ShipState,
        payout0_m: f64,
        tension_n: f64,
    ) -> (SheaveContact, PhysicsWorld) {
        let g = SheaveGeometry::new(&scene.sheave, scene.rope.diameter_m);
        let rp = g.pitch_radius_m;
        // The line hangs from B, so the wheel's centre is one pitch radius forward
        // of B and the rope leaves its rim at B.
        let b = a_frame_points(&scene.a_frame).1;
        let b = nalgebra::Vector3::new(b.x - rp, b.y, b.z);
        let b_local = Vector::new(b.x, b.y, b.z);
        // The rope leaves the top of the drum barrel and meets the sheave where the
        // line from there touches the pitch circle (all in the sheave plane).
        let d = scene.drum.position_m;
        let drum = [d[0] - b.x, d[2] + scene.drum.barrel_diameter_m / 2.0 - b.z];
        let (phi_a, _) = tangent_angles(drum, [rp, -1.0], rp);
        let ta = [rp * phi_a.cos(), rp * phi_a.sin()];
        let span = ((ta[0] - drum[0]).powi(2) + (ta[1] - drum[1]).powi(2)).sqrt();
        let u = [(ta[0] - drum[0]) / span, (ta[1] - drum[1]) / span];
        let leg = c.drum_side_length_m.min(span);
        let end_a = [ta[0] - u[0] * leg, ta[1] - u[1] * leg];
        let rope = RopeProps::from_scene(scene);
        let drum_spec = c.drum.then(|| DrumSpec {
            centre: [d[0] - b.x, d[2] - b.z],
            barrel_radius_m: scene.drum.barrel_diameter_m / 2.0,
            width_m: scene.drum.width_m,
            inertia_kg_m2: scene.drum.inertia_kg_m2,
            wound_m: c.drum_wound_m,
            span_segment_m: c.span_segment_length_m,
            max_torque_n_m: scene.drum_torque_limit_n_m(),
            speed_gain_n_m_s: DRUM_SPEED_GAIN,
        });
        let spec = SheaveRigSpec {
            geometry: g,
            rope,
            bending_scale: c.bending_scale,
            axial_scale: 1.0,
            mass_scale: c.mass_scale,
            segment_length_m: c.segment_length_m,
            end_a: (end_a, End::Kinematic),
            // The junction with the line: as heavy as one (mass-scaled) segment,
            // and weightless like them (their weight is carried physically).
            end_b: (
                [rp, -c.load_side_length_m],
                End::Force {
                    mass_kg: rope.mass_per_m * c.segment_length_m * c.mass_scale,
                },
            ),
            free_wheel: true,
            friction: c.friction,
            dt_s: scene.simulation.dt_s,
            substeps: c.substeps as usize,
            pgs_iterations: c.pgs_iterations as usize,
            gravity_m_s2: scene.simulation.gravity_m_s2,
            initial_tension_n: tension_n,
            origin: Pose::from_parts(Self::world_point(st0, b_local), ship_rotation(st0)),
            mount_kinematic: true,
            drum: drum_spec,
            solver: scene.simulation.line_solver,
            law: ImpactLaw::standard(
                scene.rope.diameter_m,
                scene.rope.youngs_modulus_pa,
                rope.mass_per_m * c.segment_length_m * c.mass_scale,
                c.friction,
            ),
        };
        let mut world = SheaveRig::world(&spec);
        let rig = SheaveRig::build(&mut world, &spec);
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
                DRUM_SPEED_GAIN,
                0.0,
                0.0,
            )
        });
        let contact = SheaveContact {
            rig,
            b_local,
            span_dir: Vector::new(u[0], 0.0, u[1]),
            geometric_wrap_rad: phi_a.rem_euclid(std::f64::consts::TAU),
            payout0_m,
            stroke_m: [-haul_in.max(0.0), pay_out.max(0.0)],
            drum,
            on_escape: c.on_escape,
            escapes: vec![],
            out_of_groove: false,
            drum_command_rad_s: 0.0,
        };
        (contact, world)
    }

    fn world_point(st: &ShipState, local: Vector) -> Vector {
        let k = st.point(&nalgebra::Vector3::new(local.x, local.y, local.z));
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
        let pose = Pose::from_parts(Self::world_point(st, self.b_local), rot);
        self.rig.set_mount_target(world, pose);
        if self.rig.implicit {
            self.rig.clear_forces(world);
        }
        match &self.drum {
            // The winch: a speed loop on the commanded line speed, corrected by
            // the payout error, turns the drum (the motor's torque limit holds).
            Some(dr) if self.rig.implicit => {
                self.drum_command_rad_s = dr.speed_command_rad_s(run, speed_m_s);
            }
            Some(dr) => dr.command(world, run, speed_m_s),
            // Paying out moves the drum-side end towards the sheave.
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
        solver.set_drum_command(self.drum_command_rad_s);
        solver.step(rig, &mut self.rig.joints)?;
        self.rig.solved_reports = solver.contact_reports();
        if let (Some(dr), Some(t)) = (&mut self.drum, solver.drum_torque_n_m()) {
            dr.direct_torque_n_m = Some(t);
        }
        Ok(())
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
