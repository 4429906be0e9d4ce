//! The winch drum as a rapier body: a revolute joint to a fixed mount, the drum's
//! inertia about its axle, and a motor. The motor is a speed loop (torque per unit
//! speed error, implicit in rapier's solver) on the commanded line speed plus a
//! payout-error correction, and its torque is limited to the winch's. The line's
//! top tension pulls the drum round with T·r. The payout is the drum's rotation
//! times the barrel radius, so a winch that cannot hold the load renders.

use rapier3d_f64::prelude::*;

use super::body::{axle_angle_rad, axle_speed_rad_s, substep_s};
use crate::control::WinchState;

/// Torque per unit speed error of the winch motor's speed loop, G (N·m·s/rad),
/// for the drum as a body and for the contact model's drum. The line's pull T·r
/// (40–90 kN·m for the paper's 55 kN load) holds the drum T·r/G ≈ 0.02–0.05
/// rad/s off the command, which the payout loop ([`POSITION_GAIN`]) takes to a
/// steady payout error of T·r²/(G·K_p), about 0.2 mm. The loop is implicit in
/// both solvers (rapier's motor, the implicit solve's spin), so it sets no time
/// step limit.
pub const SPEED_GAIN_N_M_S_RAD: f64 = 2.0e6;

/// Payout-error gain of the outer loop, K_p (1/s).
pub const POSITION_GAIN: f64 = 50.0;

/// The winch's command to a drum that a solve drives, for the next world step:
/// the commanded line speed, and the payout still to make up at the step's
/// start, which the payout loop closes (its gain [`POSITION_GAIN`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrumCommand {
    /// Commanded line speed (m/s, positive paying out).
    pub speed_m_s: f64,
    /// Commanded payout less the drum's at the step's start (m).
    pub lag_m: f64,
    /// Radius the rope runs at (m).
    pub radius_m: f64,
    /// The payout loop's gain (1/s).
    pub position_gain: f64,
}

impl Default for DrumCommand {
    /// No motion asked for.
    fn default() -> Self {
        DrumCommand {
            speed_m_s: 0.0,
            lag_m: 0.0,
            radius_m: 1.0,
            position_gain: 0.0,
        }
    }
}

impl DrumCommand {
    /// The commanded spin (rad/s).
    pub fn speed_rad_s(&self) -> f64 {
        self.speed_m_s / self.radius_m
    }

    /// The payout to make up as the drum's angle (rad).
    pub fn lag_rad(&self) -> f64 {
        self.lag_m / self.radius_m
    }

    /// The speed loop's target with the payout loop read at the step's start
    /// (rad/s), for a solve that holds it over the step (and rapier's motor).
    pub fn held_rad_s(&self) -> f64 {
        (self.speed_m_s + self.position_gain * self.lag_m) / self.radius_m
    }
}

/// The winch drum as a body of its own (`drum.body`), for a solve that takes it
/// in: its rapier body (on an axle along world Y, fixed in the world), the
/// rope's end that its payout moves, and its drive.
#[derive(Debug, Clone, Copy)]
pub struct DrumHold {
    /// The drum body.
    pub body: RigidBodyHandle,
    /// The rope's drum-side end (kinematic: the line's top, or the contact
    /// model's drum-side end), which the payout moves from its given motion.
    pub end: RigidBodyHandle,
    /// The direction (unit) paying out moves the end, in `frame`'s axes (none:
    /// the world's).
    pub dir: [f64; 3],
    /// The body whose axes `dir` is in (the sheave's mount).
    pub frame: Option<RigidBodyHandle>,
    /// Radius the rope runs at (m).
    pub radius_m: f64,
    /// Rotational inertia of drum and drive (kg·m²).
    pub inertia_kg_m2: f64,
    /// The motor's torque per unit speed error (N·m·s/rad).
    pub speed_gain_n_m_s_rad: f64,
    /// The motor's torque limit (N·m).
    pub max_torque_n_m: f64,
}

/// The winch drum as a body of its own (without the rope wound on it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrumBodySpec {
    /// Axle position (world, at rest; m).
    pub position_m: [f64; 3],
    /// Rotational inertia of drum and drive (kg·m²).
    pub inertia_kg_m2: f64,
    /// Radius the rope runs at (m).
    pub radius_m: f64,
    /// The motor's torque limit (N·m).
    pub max_torque_n_m: f64,
}

/// The drum in a rig's world.
#[derive(Debug, Clone)]
pub struct WinchDrum {
    /// The drum body.
    pub body: RigidBodyHandle,
    /// Its revolute joint (with the motor).
    pub joint: ImpulseJointHandle,
    mount: RigidBodyHandle,
    /// Radius the rope runs at (m).
    pub radius_m: f64,
    /// Torque per unit speed error of the motor's speed loop (N·m·s/rad).
    speed_gain: f64,
    /// Drum angle from t = 0, unwrapped (rad), and the last wrapped reading.
    angle: [f64; 2],
    /// Payout at t = 0 (m).
    payout0_m: f64,
    /// Line speed a step ago (m/s), for the acceleration.
    last_speed_m_s: f64,
    /// Line acceleration over the last step (m/s²).
    pub accel_m_s2: f64,
    /// The motor's torque on the drum over the last step along the axle (N·m),
    /// when a solve drives the drum (the direct solve's
    /// [`SpinDrive`](crate::solver::chain::SpinDrive), the generalized-α
    /// solve's drum); rapier's motor is not used then.
    pub direct_torque_n_m: Option<f64>,
}

impl WinchDrum {
    /// Adds the drum of `spec` to `world` (its axle along world y), turning at
    /// the line speed `speed0_m_s` with `payout0_m` paid out at t = 0.
    pub fn build(
        world: &mut PhysicsWorld,
        spec: &DrumBodySpec,
        payout0_m: f64,
        speed0_m_s: f64,
    ) -> WinchDrum {
        let [x, y, z] = spec.position_m;
        let position = Vector::new(x, y, z);
        let (inertia_kg_m2, radius_m, max_torque_n_m) =
            (spec.inertia_kg_m2, spec.radius_m, spec.max_torque_n_m);
        let mount = world
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(position).build());
        let body = world.bodies.insert(
            body_builder(Pose::from_translation(position), inertia_kg_m2)
                .gravity_scale(0.0)
                .angvel(Vector::Y * (speed0_m_s / radius_m))
                .build(),
        );
        let joint = world.impulse_joints.insert(
            mount,
            body,
            RevoluteJointBuilder::new(Vector::Y)
                .motor_model(MotorModel::ForceBased)
                .motor_velocity(0.0, SPEED_GAIN_N_M_S_RAD)
                .motor_max_force(max_torque_n_m)
                .contacts_enabled(false)
                .build(),
            true,
        );
        Self::attach(
            body,
            joint,
            mount,
            radius_m,
            SPEED_GAIN_N_M_S_RAD,
            payout0_m,
            speed0_m_s,
        )
    }

    /// Drives a drum built elsewhere (the contact model's, with the rope wound on
    /// it): `body` turns on the revolute `joint` (with a speed motor) relative to
    /// `mount`; the rope runs at `radius_m`; `speed_gain` is the motor's.
    pub fn attach(
        body: RigidBodyHandle,
        joint: ImpulseJointHandle,
        mount: RigidBodyHandle,
        radius_m: f64,
        speed_gain: f64,
        payout0_m: f64,
        speed0_m_s: f64,
    ) -> WinchDrum {
        WinchDrum {
            body,
            joint,
            mount,
            radius_m,
            speed_gain,
            angle: [0.0; 2],
            payout0_m,
            last_speed_m_s: speed0_m_s,
            accel_m_s2: 0.0,
            direct_torque_n_m: None,
        }
    }

    /// The motor's speed command (rad/s relative to the mount): the commanded
    /// line speed `speed_m_s`, corrected towards the commanded payout `payout_m`.
    pub fn speed_command_rad_s(&self, payout_m: f64, speed_m_s: f64) -> f64 {
        self.drum_command(payout_m, speed_m_s).held_rad_s()
    }

    /// The winch's command to the drum: the commanded line speed `speed_m_s`
    /// and payout `payout_m` (the latter from the drum's payout now).
    pub fn drum_command(&self, payout_m: f64, speed_m_s: f64) -> DrumCommand {
        DrumCommand {
            speed_m_s,
            lag_m: payout_m - self.payout_m(),
            radius_m: self.radius_m,
            position_gain: POSITION_GAIN,
        }
    }

    /// This drum of `spec` for a solve that takes it in, moving the rope's
    /// `end` along `dir` in `frame`'s axes ([`DrumHold`]).
    pub fn hold(
        &self,
        spec: &DrumBodySpec,
        end: RigidBodyHandle,
        dir: [f64; 3],
        frame: Option<RigidBodyHandle>,
    ) -> DrumHold {
        DrumHold {
            body: self.body,
            end,
            dir,
            frame,
            radius_m: self.radius_m,
            inertia_kg_m2: spec.inertia_kg_m2,
            speed_gain_n_m_s_rad: self.speed_gain,
            max_torque_n_m: spec.max_torque_n_m,
        }
    }

    /// Before a step: asks the motor for the commanded line speed `speed_m_s`,
    /// corrected towards the commanded payout `payout_m`.
    pub fn command(&self, world: &mut PhysicsWorld, payout_m: f64, speed_m_s: f64) {
        let omega = self.speed_command_rad_s(payout_m, speed_m_s);
        if let Some(j) = world.impulse_joints.get_mut(self.joint, true)
            && let Some(r) = j.data.as_revolute_mut()
        {
            r.set_motor_velocity(omega, self.speed_gain);
        }
    }

    /// Before a step, for a drum the rope does not touch: the line's pull
    /// `tension_n` on it, T·r (positive paying out).
    pub fn pull(&self, world: &mut PhysicsWorld, tension_n: f64) {
        let b = &mut world.bodies[self.body];
        b.reset_torques(false);
        b.add_torque(Vector::Y * (tension_n.max(0.0) * self.radius_m), true);
    }

    /// After a step: tracks the drum's angle.
    pub fn after_step(&mut self, world: &PhysicsWorld, dt: f64) {
        let a = axle_angle_rad(world, self.mount, self.body);
        let pi = std::f64::consts::PI;
        let step = (a - self.angle[1] + pi).rem_euclid(2.0 * pi) - pi;
        self.angle = [self.angle[0] + step, a];
        let v = self.speed_m_s(world);
        self.accel_m_s2 = (v - self.last_speed_m_s) / dt;
        self.last_speed_m_s = v;
    }

    /// Rope paid out at t = 0 (m).
    pub fn payout0_m(&self) -> f64 {
        self.payout0_m
    }

    /// Rope paid out (m).
    pub fn payout_m(&self) -> f64 {
        self.payout0_m + self.angle[0] * self.radius_m
    }

    /// Line speed, positive paying out (m/s).
    pub fn speed_m_s(&self, world: &PhysicsWorld) -> f64 {
        axle_speed_rad_s(world, self.mount, self.body) * self.radius_m
    }

    /// The payout expected at the end of the next step of length `dt`.
    pub fn payout_next_m(&self, world: &PhysicsWorld, dt: f64) -> f64 {
        self.payout_m() + self.speed_m_s(world) * dt
    }

    /// Torque the motor applied over the last substep, in the controller's sign
    /// (`WinchState::torque_n_m`): negative while it holds against the line.
    pub fn motor_torque_n_m(&self, world: &PhysicsWorld) -> f64 {
        if let Some(t) = self.direct_torque_n_m {
            return t;
        }
        world
            .impulse_joints
            .get(self.joint)
            .and_then(|j| j.data.as_revolute())
            .and_then(|r| r.motor().map(|m| -m.impulse / substep_s(world)))
            .unwrap_or(0.0)
    }

    /// The winch's state as the drum has it (the output row's payout, speed,
    /// acceleration and torque).
    pub fn state(&self, world: &PhysicsWorld) -> WinchState {
        WinchState {
            payout_m: self.payout_m(),
            speed_m_s: self.speed_m_s(world),
            accel_m_s2: self.accel_m_s2,
            torque_n_m: self.motor_torque_n_m(world),
        }
    }
}

/// A drum body at `pose` (its axle along local Y) with rotational inertia
/// `inertia_kg_m2` about the axle (half of it about the other axes).
pub fn body_builder(pose: Pose, inertia_kg_m2: f64) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .pose(pose)
        .can_sleep(false)
        .additional_mass_properties(MassProperties::new(
            Vector::ZERO,
            1000.0,
            Vector::new(0.5 * inertia_kg_m2, inertia_kg_m2, 0.5 * inertia_kg_m2),
        ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The speed loop against its closed form: a drum of 2000 kg·m² and radius
    /// 0.5 m pulled by T = 80 kN and commanded to hold its payout settles where
    /// the motor's torque is T·r, at the payout error T·r²/(G·K_p) (within 2 %:
    /// rapier's motor is solved per substep, the closed form is continuous).
    #[test]
    fn speed_loop_holds_the_pull_at_its_closed_form_error() {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = 0.002;
        let (r, t) = (0.5, 80.0e3);
        let spec = DrumBodySpec {
            position_m: [0.0; 3],
            inertia_kg_m2: 2000.0,
            radius_m: r,
            max_torque_n_m: f64::MAX,
        };
        let mut drum = WinchDrum::build(&mut world, &spec, 0.0, 0.0);
        for _ in 0..2000 {
            drum.command(&mut world, 0.0, 0.0);
            drum.pull(&mut world, t);
            world.step();
            drum.after_step(&world, 0.002);
        }
        let want = t * r * r / (SPEED_GAIN_N_M_S_RAD * POSITION_GAIN);
        let err = drum.payout_m();
        assert!(
            (err / want - 1.0).abs() < 0.02,
            "payout error {err} m, closed form {want} m"
        );
        let torque = drum.motor_torque_n_m(&world);
        assert!(
            (-torque / (t * r) - 1.0).abs() < 0.02,
            "motor torque {torque} N·m, T·r {}",
            t * r
        );
        assert!(drum.speed_m_s(&world).abs() < 1e-4 * t * r / SPEED_GAIN_N_M_S_RAD);
    }
}
