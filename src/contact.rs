//! Rope–sheave contact in a flexible run: the local sheave model
//! ([`crate::sheave_rig`]) placed at the A-frame tip B and driven every step by
//! the ship (the wheel's mount moves with it), the winch payout (the drum-side
//! end moves along the span) and the line below (its top tension, along its top
//! segment, pulls the load-side end).
//!
//! The coupling is one way: the line does not feel the local model. The rope
//! and wheel inertia the local model adds (a few kg of rope, I/r² ≈ 240 kg for
//! the default wheel) against a 9 t load and a 4 t line is below 1 % of the
//! tension at AHC accelerations of 1 m/s².

use rapier3d_f64::math::{Pose, Rotation, Vector};

use crate::rope::RopeProps;
use crate::scene::{Contact, OnEscape, Scene};
use crate::sheave::SheaveGeometry;
use crate::sheave_rig::{End, SheaveRig, SheaveRigSpec, tangent_angles};
use crate::vessel::{ShipState, a_frame_points};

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

/// The contact model of a run.
pub struct SheaveContact {
    /// The local rapier model.
    pub rig: SheaveRig,
    /// Sheave centre in the ship frame (one pitch radius forward of B).
    b_local: Vector,
    /// Unit vector, wheel frame, from the drum-side end towards the sheave.
    span_dir: Vector,
    /// Payout at t = 0 (the rope is laid for it).
    payout0_m: f64,
    /// What to do on an escape.
    pub on_escape: OnEscape,
    /// Wrap angle of the rope path for the A-frame and drum geometry.
    pub geometric_wrap_rad: f64,
    /// Escapes so far (one per spell out of the groove).
    pub escapes: Vec<EscapeEvent>,
    out_of_groove: bool,
}

/// Rotation of the ship frame, R = R_y(θ)·R_x(φ) (as [`ShipState::rotation`]).
pub fn ship_rotation(st: &ShipState) -> Rotation {
    Rotation::from_rotation_y(st.pitch[0]) * Rotation::from_rotation_x(st.roll[0])
}

impl SheaveContact {
    /// Builds the local model for a scene with a `[contact]` section, the ship in
    /// the state `st0`, the winch payout `payout0_m` and the line's static top
    /// tension `tension_n`.
    pub fn new(
        scene: &Scene,
        c: &Contact,
        st0: &ShipState,
        payout0_m: f64,
        tension_n: f64,
    ) -> SheaveContact {
        let g = SheaveGeometry::new(&scene.sheave, scene.rope.diameter_m);
        let rp = g.pitch_radius_m;
        // The line hangs from B (the flexible rig's top), so the wheel's centre is
        // one pitch radius forward of B and the rope leaves its rim at B.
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
        let spec = SheaveRigSpec {
            geometry: g,
            rope: RopeProps::from_scene(scene),
            bending_scale: c.bending_scale,
            axial_scale: 1.0,
            mass_scale: c.mass_scale,
            segment_length_m: c.segment_length_m,
            end_a: (end_a, End::Kinematic),
            end_b: (
                [rp, -c.load_side_length_m],
                End::Force {
                    mass_kg: c.end_mass_kg,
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
        };
        // The line below carries the slack: its tension, hence the pull on the end,
        // falls to zero.
        let rig = SheaveRig::build(&spec);
        let span_dir = Vector::new(u[0], 0.0, u[1]);
        SheaveContact {
            rig,
            b_local,
            span_dir,
            geometric_wrap_rad: phi_a.rem_euclid(std::f64::consts::TAU),
            payout0_m,
            on_escape: c.on_escape,
            escapes: vec![],
            out_of_groove: false,
        }
    }

    fn world_point(st: &ShipState, local: Vector) -> Vector {
        let k = st.point(&nalgebra::Vector3::new(local.x, local.y, local.z));
        Vector::new(k.p.x, k.p.y, k.p.z)
    }

    /// One step to the ship state `st` at the end of the step, with the winch
    /// payout `payout_m` and the line's top tension `tension_n` along the unit
    /// vector `down` (from B into the line). Returns a new escape, if one began.
    pub fn step(
        &mut self,
        time_s: f64,
        st: &ShipState,
        payout_m: f64,
        tension_n: f64,
        down: Vector,
        line_slack: bool,
    ) -> Option<EscapeEvent> {
        let rot = ship_rotation(st);
        let pose = Pose::from_parts(Self::world_point(st, self.b_local), rot);
        self.rig.set_mount_target(pose);
        // Paying out moves the drum-side end towards the sheave.
        let a = self.rig.ends_local[0] + self.span_dir * (payout_m - self.payout0_m);
        self.rig.set_end_target(0, pose.transform_point(a));
        self.rig.set_end_force(1, down * tension_n);
        self.rig.step();
        match self.rig.escape() {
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

    /// The wheel's angle about its axle relative to its mount (rad, in (−π, π]).
    pub fn wheel_angle_rad(&self) -> f64 {
        let w = &self.rig.world.bodies[self.rig.wheel];
        let m = &self.rig.world.bodies[self.rig.mount];
        let q = m.rotation().inverse() * *w.rotation();
        2.0 * q.y.atan2(q.w)
    }

    /// Rope centreline of the local model (world frame), drum side first, and
    /// whether the rope is out of the groove now.
    pub fn rope_points(&self) -> (Vec<[f64; 3]>, bool) {
        let b = &self.rig.world.bodies;
        let mut pts = vec![];
        let p = b[self.rig.ends[0]].translation();
        pts.push([p.x, p.y, p.z]);
        for &s in &self.rig.segments {
            let p = b[s].translation();
            pts.push([p.x, p.y, p.z]);
        }
        let p = b[self.rig.ends[1]].translation();
        pts.push([p.x, p.y, p.z]);
        (pts, self.out_of_groove)
    }

    /// The values of [`COLUMNS`] now.
    pub fn row(&self) -> [f64; 7] {
        let report = self.rig.contact();
        [
            report.wrap_rad,
            report.force_n.length(),
            report.normal_sum_n,
            self.rig.wheel_speed_rad_s(),
            report.slip_m_s,
            self.rig.max_lateral_on_wheel_m(),
            self.escapes.len() as f64,
        ]
    }

    /// Whether the run should end here.
    pub fn stop(&self) -> bool {
        self.on_escape == OnEscape::Stop && !self.escapes.is_empty()
    }

    /// Finds numerical trouble in the local model: a non-finite or runaway body.
    pub fn check(&self) -> Option<String> {
        for (k, &b) in self.rig.segments.iter().enumerate() {
            let body = &self.rig.world.bodies[b];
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
