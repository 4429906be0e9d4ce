//! The paper's rigid-rope reference model (§2): the load hangs from B on a
//! massless rigid rope of length l(t) and swings in the ship's Oxz plane.
//!
//! Generalized coordinate: the swing angle β from the downward vertical, with the
//! load at G = B + l·(sin β, 0, −cos β) (Eq 4). Lagrange's equation (Eq 6, 7, 9),
//! with the load's added mass A and buoyancy ρgV included:
//!   (m+A)·l·(l β̈ + 2 l̇ β̇ + a_B·e_β) + (m − ρV)·g·l·sin β = Q_β,
//! e_β = (cos β, sin β) in (x, z). Q_β (Eq 8) is the generalized force of the load
//! drag D = −½ρ C S |v|v on each axis (Eq 10's terms), l·(D·e_β), plus the rope's
//! normal drag integrated along the rope, −½ρ C_n d |β̇|β̇ l⁴/4 (Eq 8 writes this
//! term lumped at the tip, which overstates the moment fourfold). Rope tension
//! from Newton's law along the rope (Eq 10):
//!   F = (m − ρV)·g·cos β − (m+A)·a_G·e_r + D·e_r,  e_r = (sin β, −cos β).
//! The ship is still water's only disturbance: waves do not reach the load at depth.

use nalgebra::Vector3;

use std::sync::Arc;

use crate::env::vessel::{PointKinematics, ShipMotion, ShipState};
use crate::error::Error;
use crate::model::sim::Simulation;
use crate::observe::Drawable;
use crate::observe::recorder::Recorder;

/// Constant parameters of the rigid model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidParams {
    /// Load mass in air.
    pub mass_kg: f64,
    /// Added mass.
    pub added_mass_kg: f64,
    /// Mass of displaced water ρV.
    pub displaced_kg: f64,
    /// Gravity.
    pub g: f64,
    /// Water density.
    pub rho: f64,
    /// ½ρ C_x S_x.
    pub drag_x: f64,
    /// ½ρ C_z S_z.
    pub drag_z: f64,
    /// How the two drag axes combine.
    pub drag_law: crate::env::hydro::DragLaw,
    /// ½ρ C_n d (per metre of rope).
    pub rope_drag: f64,
    /// Rope length at t = 0.
    pub length0_m: f64,
    /// Ideal AHC: payout cancels the vertical motion of B.
    pub ideal_ahc: bool,
    /// B in the ship frame.
    pub b_local: Vector3<f64>,
    /// Time step (s).
    pub dt_s: f64,
    /// Swing angle at t = 0 (rad).
    pub initial_swing_rad: f64,
    /// The seabed's height (m, z up from the mean free surface), if the site
    /// has one: a load that reaches it stops the run.
    pub seabed_z_m: Option<f64>,
    /// Half the load box's length along x and its height (m): the box hangs
    /// from the rope, tilted with it by the swing β about the y axis.
    pub load_half_m: [f64; 2],
}

/// Everything known at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidSample {
    /// Swing angle and its rates [β, β̇, β̈].
    pub beta: [f64; 3],
    /// Rope length [l, l̇, l̈].
    pub length: [f64; 3],
    /// Load position (x, z), velocity, acceleration.
    pub load_p: [f64; 2],
    /// Load velocity.
    pub load_v: [f64; 2],
    /// Load acceleration.
    pub load_a: [f64; 2],
    /// Rope tension (N); negative means the rigid rope would have to push.
    pub tension_n: f64,
}

/// The rigid model bound to a ship motion (shared, so the model owns its run).
pub struct RigidModel {
    p: RigidParams,
    motion: Arc<ShipMotion>,
    zb0: f64,
}

impl RigidModel {
    /// Binds parameters to a motion.
    pub fn new(p: RigidParams, motion: Arc<ShipMotion>) -> Self {
        // B's height with the ship at rest: the reference for heave, payout and the
        // load's static position.
        let zb0 = p.b_local.z;
        RigidModel { p, motion, zb0 }
    }

    fn length(&self, bk: &crate::env::vessel::PointKinematics) -> [f64; 3] {
        if self.p.ideal_ahc {
            [self.p.length0_m + bk.p.z - self.zb0, bk.v.z, bk.a.z]
        } else {
            [self.p.length0_m, 0.0, 0.0]
        }
    }

    /// β̈ and the full sample at (t, β, β̇) — Eq 9 solved for β̈, Eq 10 for F.
    pub fn sample(&self, t: f64, beta: f64, beta_d: f64) -> RigidSample {
        self.sample_at(&self.motion.state(t), beta, beta_d)
    }

    /// [`Self::sample`] with the ship's state at that time given.
    fn sample_at(&self, ship: &ShipState, beta: f64, beta_d: f64) -> RigidSample {
        let p = &self.p;
        let bk = ship.point(&p.b_local);
        let [l, ld, ldd] = self.length(&bk);
        let (sb, cb) = beta.sin_cos();
        let e_r = [sb, -cb];
        let e_b = [cb, sb];
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let ab = [bk.a.x, bk.a.z];
        // Load velocity (Eq 5, planar): v_G = v_B + l̇ e_r + l β̇ e_β.
        let v = [
            bk.v.x + ld * e_r[0] + l * beta_d * e_b[0],
            bk.v.z + ld * e_r[1] + l * beta_d * e_b[1],
        ];
        let [sx, sz] = p.drag_law.speeds(v);
        let drag = [-p.drag_x * sx * v[0], -p.drag_z * sz * v[1]];
        let inertia = p.mass_kg + p.added_mass_kg;
        let wet_weight = (p.mass_kg - p.displaced_kg) * p.g;
        // Eq 8: generalized force of load drag plus the rope's distributed drag.
        let q_beta = l * dot(drag, e_b) - p.rope_drag * beta_d.abs() * beta_d * l.powi(4) / 4.0;
        // Eq 9 solved for β̈.
        let beta_dd = (q_beta - wet_weight * l * sb) / (inertia * l * l)
            - (2.0 * ld * beta_d + dot(ab, e_b)) / l;
        let radial = ldd - l * beta_d * beta_d;
        let tangential = 2.0 * ld * beta_d + l * beta_dd;
        let a = [
            ab[0] + radial * e_r[0] + tangential * e_b[0],
            ab[1] + radial * e_r[1] + tangential * e_b[1],
        ];
        // Eq 10 projected on the rope.
        let tension = wet_weight * cb - inertia * dot(a, e_r) + dot(drag, e_r);
        RigidSample {
            beta: [beta, beta_d, beta_dd],
            length: [l, ld, ldd],
            load_p: [bk.p.x + l * e_r[0], bk.p.z + l * e_r[1]],
            load_v: v,
            load_a: a,
            tension_n: tension,
        }
    }

    /// Static load height z_G with the ship at rest (β = 0, l = l₀).
    pub fn static_load_z(&self) -> f64 {
        self.zb0 - self.p.length0_m
    }

    /// One classical RK4 step of (β, β̇).
    pub fn rk4(&self, t: f64, y: [f64; 2], dt: f64) -> [f64; 2] {
        self.rk4_from(t, y, dt, &self.motion.state(t)).0
    }

    /// [`Self::rk4`] with the ship's state at `t` given; also the ship's state
    /// at the step's end, t + dt. The two middle stages share one ship state.
    fn rk4_from(&self, t: f64, y: [f64; 2], dt: f64, ship0: &ShipState) -> ([f64; 2], ShipState) {
        let (mid, end) = (self.motion.state(t + dt / 2.0), self.motion.state(t + dt));
        let f = |ship: &ShipState, y: [f64; 2]| [y[1], self.sample_at(ship, y[0], y[1]).beta[2]];
        let k1 = f(ship0, y);
        let k2 = f(&mid, [y[0] + dt / 2.0 * k1[0], y[1] + dt / 2.0 * k1[1]]);
        let k3 = f(&mid, [y[0] + dt / 2.0 * k2[0], y[1] + dt / 2.0 * k2[1]]);
        let k4 = f(&end, [y[0] + dt * k3[0], y[1] + dt * k3[1]]);
        let y1 = [
            y[0] + dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            y[1] + dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ];
        (y1, end)
    }
}

/// Column names and units of the rigid model's time series.
pub const COLUMNS: &[(&str, &str)] = &[
    ("time_s", "s"),
    ("wave_elevation_m", "m"),
    ("ship_heave_m", "m"),
    ("ship_heave_velocity_m_s", "m/s"),
    ("ship_heave_acceleration_m_s2", "m/s^2"),
    ("ship_pitch_rad", "rad"),
    ("ship_roll_rad", "rad"),
    ("b_x_m", "m"),
    ("b_heave_m", "m"),
    ("b_heave_velocity_m_s", "m/s"),
    ("b_heave_acceleration_m_s2", "m/s^2"),
    ("rope_length_m", "m"),
    ("payout_m", "m"),
    ("swing_angle_rad", "rad"),
    ("load_x_m", "m"),
    ("load_displacement_z_m", "m"),
    ("load_velocity_x_m_s", "m/s"),
    ("load_velocity_z_m_s", "m/s"),
    ("load_acceleration_z_m_s2", "m/s^2"),
    ("rope_tension_n", "N"),
];

/// The rigid model being stepped by RK4.
pub struct RigidSim {
    model: RigidModel,
    /// Swing angle β and its rate (rad, rad/s).
    y: [f64; 2],
    /// Steps taken.
    steps: u64,
    /// Time step (s).
    dt: f64,
    /// The load's static height, and B's at t = 0 (m).
    z_static: f64,
    zb0: f64,
    /// The ship's state at the last step's end, and that time as the step
    /// computed it (s): the next step and the row take it where their time is
    /// the same to the bit, instead of summing the waves again.
    ship_end: Option<(f64, ShipState)>,
}

impl RigidSim {
    /// The run of `p`, the ship moved by `motion`.
    pub fn new(p: RigidParams, motion: Arc<ShipMotion>) -> Self {
        let (dt, swing) = (p.dt_s, p.initial_swing_rad);
        let model = RigidModel::new(p, motion);
        RigidSim {
            z_static: model.static_load_z(),
            zb0: model.zb0,
            model,
            y: [swing, 0.0],
            steps: 0,
            dt,
            ship_end: None,
        }
    }

    /// The ship's state at `t` (s).
    fn ship_at(&self, t: f64) -> ShipState {
        match self.ship_end {
            Some((te, ship)) if te.to_bits() == t.to_bits() => ship,
            _ => self.model.motion.state(t),
        }
    }

    /// The state's sample, the ship's state and B's kinematics now.
    fn now(&self) -> (RigidSample, ShipState, PointKinematics) {
        let ship = self.ship_at(Simulation::time(self));
        let s = self.model.sample_at(&ship, self.y[0], self.y[1]);
        let bk = ship.point(&self.model.p.b_local);
        (s, ship, bk)
    }
}

impl Simulation for RigidSim {
    fn columns(&self) -> &[(&'static str, &'static str)] {
        COLUMNS
    }

    fn steps(&self) -> u64 {
        self.steps
    }

    fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    fn check(&self) -> Result<(), Error> {
        let y = self.y;
        if !(y[0].is_finite() && y[1].is_finite()) || y[0].abs() > 80f64.to_radians() {
            return Err(Error::Numerical {
                time_s: Simulation::time(self),
                body: "load (rigid pendulum)".into(),
                quantity: format!("swing angle β = {} rad, rate {} rad/s", y[0], y[1]),
                hint: "reduce simulation.dt_s, or check drag and mass values; a swing beyond 80° is outside the rigid model".into(),
            });
        }
        if self.model.p.seabed_z_m.is_some() {
            // The box hangs along the rope, tilted by the swing β.
            let s = self.now().0;
            let [hx, hz] = self.model.p.load_half_m;
            let (sb, cb) = s.beta[0].sin_cos();
            let low = s.load_p[1] - hx * sb.abs() - hz * cb.abs();
            let t = Simulation::time(self);
            crate::model::sim::seabed_reached(t, low, self.model.p.seabed_z_m)?;
        }
        Ok(())
    }

    fn step(&mut self) -> Result<(), Error> {
        let t = Simulation::time(self);
        let (y, end) = self.model.rk4_from(t, self.y, self.dt, &self.ship_at(t));
        self.y = y;
        self.ship_end = Some((t + self.dt, end));
        self.steps += 1;
        Ok(())
    }

    fn row(&self) -> Vec<f64> {
        let t = Simulation::time(self);
        let (s, ship, bk) = self.now();
        let model = &self.model;
        vec![
            crate::observe::output_time(t),
            model.motion.wave_elevation(t),
            ship.heave[0],
            ship.heave[1],
            ship.heave[2],
            ship.pitch[0],
            ship.roll[0],
            bk.p.x,
            bk.p.z - self.zb0,
            bk.v.z,
            bk.a.z,
            s.length[0],
            s.length[0] - model.p.length0_m,
            s.beta[0],
            s.load_p[0],
            s.load_p[1] - self.z_static,
            s.load_v[0],
            s.load_v[1],
            s.load_a[1],
            s.tension_n,
        ]
    }

    fn row_on_failure(&self) -> bool {
        false
    }
}

impl Drawable for RigidSim {
    fn draw(&self, r: &mut Recorder, row: &[f64]) {
        let t = Simulation::time(self);
        let (s, ship, bk) = self.now();
        r.time(t);
        r.ship(&ship);
        r.winch(s.length[0] - self.model.p.length0_m, None);
        r.compensation(bk.p.z - self.zb0, s.load_p[1] - self.z_static);
        let g = [s.load_p[0], 0.0, s.load_p[1]];
        r.rope(
            &[],
            &[],
            &[],
            &[[bk.p.x, bk.p.y, bk.p.z], g],
            &[s.tension_n],
        );
        r.load(g);
        r.scalars(COLUMNS, row);
    }
}
