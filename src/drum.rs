//! The winch drum as a rapier body: a revolute joint to a fixed mount, the drum's
//! inertia about its axle, and a motor. The motor is a speed loop (torque per unit
//! speed error, implicit in rapier's solver) on the commanded line speed plus a
//! payout-error correction, and its torque is limited to the winch's. The line's
//! top tension pulls the drum round with T·r. The payout is the drum's rotation
//! times the barrel radius, so a winch that cannot hold the load renders.

use rapier3d_f64::prelude::*;

use crate::control::WinchState;
use crate::rig::{axle_angle_rad, axle_speed_rad_s, substep_s};

/// Torque per unit speed error of the motor's speed loop (N·m·s/rad).
const SPEED_GAIN: f64 = 2.0e7;
/// Payout-error gain of the outer loop (1/s).
const POSITION_GAIN: f64 = 50.0;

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
    /// The motor's torque over the last step when the direct solve drives the
    /// drum ([`SpinDrive`]), along the axle; rapier's motor is not used then.
    pub direct_torque_n_m: Option<f64>,
}

impl WinchDrum {
    /// Adds the drum to `world` at `position` (its axle along world y), with
    /// rotational inertia `inertia_kg_m2`, barrel radius `radius_m` and motor torque
    /// limit `max_torque_n_m`, turning at the line speed `speed0_m_s` with
    /// `payout0_m` paid out at t = 0.
    pub fn build(
        world: &mut PhysicsWorld,
        position: Vector,
        inertia_kg_m2: f64,
        radius_m: f64,
        max_torque_n_m: f64,
        payout0_m: f64,
        speed0_m_s: f64,
    ) -> WinchDrum {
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
                .motor_velocity(0.0, SPEED_GAIN)
                .motor_max_force(max_torque_n_m)
                .contacts_enabled(false)
                .build(),
            true,
        );
        Self::attach(
            body, joint, mount, radius_m, SPEED_GAIN, payout0_m, speed0_m_s,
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
        (speed_m_s + POSITION_GAIN * (payout_m - self.payout_m())) / self.radius_m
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
            return -t;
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

/// A drum's spin as an unknown of the direct solve
/// ([`crate::bushing::DirectChain::set_drive`]): the body turns on its axle
/// (local Y) relative to its mount, driven by the winch motor, a speed loop of
/// gain `gain` towards `target_rad_s` whose torque is limited to
/// `max_torque_n_m`. The loop is implicit in the solve (as rapier's motor is in
/// its); at the limit the torque is the limit.
#[derive(Debug, Clone)]
pub struct SpinDrive {
    /// The drum body (the chain's first).
    pub body: RigidBodyHandle,
    mount: RigidBodyHandle,
    inertia_kg_m2: f64,
    gain: f64,
    max_torque_n_m: f64,
    /// Commanded speed relative to the mount (rad/s), set before each step.
    pub target_rad_s: f64,
    /// Motor torque over the last step, along the axle (N·m).
    pub torque_n_m: f64,
    /// Per step: the axle, the spin now, the mount's spin about the axle, the
    /// body's velocity with its spin taken out, and the torque if at the limit.
    axle: nalgebra::Vector3<f64>,
    spin: f64,
    mount_spin: f64,
    known: nalgebra::Vector6<f64>,
    saturated: Option<f64>,
}

impl SpinDrive {
    /// The drive of `body` on its axle relative to `mount`.
    pub fn new(
        body: RigidBodyHandle,
        mount: RigidBodyHandle,
        inertia_kg_m2: f64,
        gain: f64,
        max_torque_n_m: f64,
    ) -> SpinDrive {
        SpinDrive {
            body,
            mount,
            inertia_kg_m2,
            gain,
            max_torque_n_m,
            target_rad_s: 0.0,
            torque_n_m: 0.0,
            axle: nalgebra::Vector3::zeros(),
            spin: 0.0,
            mount_spin: 0.0,
            known: nalgebra::Vector6::zeros(),
            saturated: None,
        }
    }

    /// At the start of a step of length `h`: the mount's motion (kinematic: from
    /// its target pose) and the drum's spin.
    pub fn gather(&mut self, world: &PhysicsWorld, h: f64) {
        let v3 = crate::bushing::v3;
        let body = &world.bodies[self.body];
        let m = crate::rig::body_motion(world, self.mount, h);
        let axle = v3(body.rotation() * Vector::Y);
        let lin = m.at(&v3(body.translation()));
        let ang = m.w - axle * m.w.dot(&axle);
        let w = m.w;
        self.axle = axle;
        self.spin = v3(body.angvel()).dot(&axle);
        self.mount_spin = w.dot(&axle);
        self.known = nalgebra::Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        self.saturated = None;
    }

    /// The drum's spin about its axle at the start of the step.
    pub fn spin(&self) -> f64 {
        self.spin
    }

    /// The drum's velocity with zero spin about its axle.
    pub fn known(&self) -> nalgebra::Vector6<f64> {
        self.known
    }

    /// The velocity per unit spin: (0, axle).
    pub fn axis(&self) -> nalgebra::Vector6<f64> {
        let a = self.axle;
        nalgebra::Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z)
    }

    /// The spin equation's own terms, (coefficient, right-hand side) of
    /// I·(s′ − s) = h·τ_motor: the speed loop τ = G·(target + mount spin − s′),
    /// or the limit's torque.
    pub fn own(&self, h: f64) -> (f64, f64) {
        let i = self.inertia_kg_m2;
        match self.saturated {
            None => (
                i + h * self.gain,
                i * self.spin + h * self.gain * (self.target_rad_s + self.mount_spin),
            ),
            Some(tau) => (i, i * self.spin + h * tau),
        }
    }

    /// After a solve with spin `spin`: holds the motor at its torque limit if the
    /// loop asked for more. Returns whether that changed.
    pub fn update(&mut self, spin: f64) -> bool {
        if self.saturated.is_some() {
            return false;
        }
        let tau = self.gain * (self.target_rad_s + self.mount_spin - spin);
        if tau.abs() > self.max_torque_n_m {
            self.saturated = Some(self.max_torque_n_m.copysign(tau));
            return true;
        }
        false
    }

    /// Gives the drum its solved spin and records the motor's torque.
    pub fn finish(&mut self, spin: f64, world: &mut PhysicsWorld) {
        self.torque_n_m = self
            .saturated
            .unwrap_or(self.gain * (self.target_rad_s + self.mount_spin - spin));
        let v = self.known + self.axis() * spin;
        let b = &mut world.bodies[self.body];
        b.set_linvel(Vector::new(v[0], v[1], v[2]), false);
        b.set_angvel(Vector::new(v[3], v[4], v[5]), false);
    }
}
