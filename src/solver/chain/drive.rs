//! A drum's spin as an unknown of the implicit solve: the winch motor's speed
//! loop and torque limit.

use rapier3d_f64::prelude::*;

/// A drum's spin as an unknown of the direct solve
/// ([`Term::Drive`](super::Term::Drive)): the body turns on its axle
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
        let v3 = crate::math::v3;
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
