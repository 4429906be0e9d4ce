//! Active heave compensation: the drum pays out and hauls in so that the vertical
//! motion of the hoisting point B does not reach the load.
//!
//! Payout p > 0 lengthens the wire below B. The ideal controller is the paper's:
//! p(t) = z_B(t) − z_B,rest exactly. The realistic one measures B's heave through a
//! motion sensor (delay, white noise, bias), runs PID on the payout error plus
//! feed-forward of the measured heave velocity, and is bounded by the winch's line
//! speed, line acceleration and drum torque.

use std::collections::VecDeque;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

use serde::{Deserialize, Serialize};

/// Winch state and what the controller asked of it in the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WinchState {
    /// Payout (m).
    pub payout_m: f64,
    /// Line speed (m/s), positive paying out.
    pub speed_m_s: f64,
    /// Line acceleration (m/s²).
    pub accel_m_s2: f64,
    /// Drum motor torque (N·m); the wire tension pulls with T·r. The realistic
    /// winch's own; otherwise the torque that follows the payout, J·a/r − T·r
    /// (the brake's −T·r with AHC off).
    pub torque_n_m: f64,
}

/// The realistic controller run at its own sample period (`ahc.sample_period_s`
/// > 0): the sensor, PID and limits act at the sample instants, whatever the
/// simulation's step; between them the winch ramps its line speed at constant
/// acceleration to the speed asked for at the next instant (a first-order hold
/// of the command, the acceleration held as a PLC's drive reference is), and the
/// payout is its exact integral. The delay is read between samples by linear
/// interpolation. The run's step must divide the sample period.
#[derive(Debug, Clone)]
struct Sampled {
    /// Steps per sample.
    steps: u64,
    /// Steps taken since the first sample (the call at t = 0).
    taken: u64,
    /// Whether the first sample (t = 0) was taken.
    started: bool,
    /// Sample period (s).
    period_s: f64,
    /// The winch's acceleration until the next sample (m/s²).
    accel_m_s2: f64,
}

/// Settings of the realistic controller.
#[derive(Debug, Clone)]
struct Realistic {
    cfg: Ahc,
    sampled: Option<Sampled>,
    drum_radius_m: f64,
    drum_inertia: f64,
    delay_steps: usize,
    history: VecDeque<(f64, f64)>,
    noise: Option<Normal<f64>>,
    rng: rand::rngs::StdRng,
    integral: f64,
    last_error: f64,
}

/// The AHC controller of one run.
#[derive(Debug, Clone)]
pub struct Controller {
    mode: AhcMode,
    realistic: Option<Realistic>,
    /// External mode: the caller's payout (m) and line speed (m/s), held until
    /// changed.
    command: (f64, f64),
    /// Winch state after the last update.
    pub state: WinchState,
    /// The drum's barrel radius (m) and inertia (kg·m²), for the torque.
    drum_radius_m: f64,
    drum_inertia_kg_m2: f64,
}

impl Controller {
    /// A controller for `cfg`; `seed` drives the sensor noise.
    pub fn new(cfg: &Ahc, dt: f64, drum_radius_m: f64, drum_inertia: f64, seed: u64) -> Self {
        let sampled = (cfg.sample_period_s > 0.0).then(|| Sampled {
            steps: ((cfg.sample_period_s / dt).round() as u64).max(1),
            taken: 0,
            started: false,
            period_s: cfg.sample_period_s,
            accel_m_s2: 0.0,
        });
        let period = sampled.as_ref().map_or(dt, |s| s.period_s);
        let realistic = (cfg.mode == AhcMode::Realistic).then(|| Realistic {
            cfg: cfg.clone(),
            sampled,
            drum_radius_m,
            drum_inertia,
            // Sampled: samples spanning the delay, read between by interpolation.
            delay_steps: if cfg.sample_period_s > 0.0 {
                (cfg.sensor_delay_s / period).ceil() as usize
            } else {
                (cfg.sensor_delay_s / dt).round() as usize
            },
            history: VecDeque::new(),
            noise: (cfg.sensor_noise_m > 0.0)
                .then(|| Normal::new(0.0, cfg.sensor_noise_m).expect("validated σ ≥ 0")),
            rng: rand::rngs::StdRng::seed_from_u64(seed ^ 0x5eed_a4c0),
            integral: 0.0,
            last_error: 0.0,
        });
        Controller {
            mode: cfg.mode,
            realistic,
            command: (0.0, 0.0),
            state: WinchState::default(),
            drum_radius_m,
            drum_inertia_kg_m2: drum_inertia,
        }
    }

    /// External mode: the payout (m) and line speed (m/s, positive paying out)
    /// the next updates give, until changed (both 0, the drum held, until then).
    pub fn set_command(&mut self, payout_m: f64, speed_m_s: f64) {
        self.command = (payout_m, speed_m_s);
    }

    /// The mode.
    pub fn mode(&self) -> AhcMode {
        self.mode
    }

    /// The winch state at t = 0 from B's heave about its rest height and its
    /// rate then, and the wire tension at the top: the ideal and external
    /// winches already moving with B or the command (no acceleration from rest
    /// in no time), the realistic one's first update.
    pub fn start(
        &mut self,
        dt: f64,
        b_heave: f64,
        b_heave_rate: f64,
        tension_n: f64,
    ) -> WinchState {
        self.state.speed_m_s = match self.mode {
            AhcMode::Ideal => b_heave_rate,
            AhcMode::External => self.command.1,
            AhcMode::Off | AhcMode::Realistic => 0.0,
        };
        self.update(dt, b_heave, b_heave_rate, tension_n)
    }

    /// After a step, the wire's pull at its end `tension_n`: the torque of a
    /// winch that follows its payout exactly (off, ideal, external) is the one
    /// at the step's end; the realistic motor's is its own.
    pub fn after_step(&mut self, tension_n: f64) {
        if self.mode != AhcMode::Realistic {
            self.state.torque_n_m = self.needed_torque_n_m(self.state.accel_m_s2, tension_n);
        }
    }

    /// The drum torque that moves the line at `accel_m_s2` against the wire's
    /// pull `tension_n` (N·m, the controller's sign): J·a/r − T·r, the brake's
    /// −T·r with the drum held.
    fn needed_torque_n_m(&self, accel_m_s2: f64, tension_n: f64) -> f64 {
        self.drum_inertia_kg_m2 * accel_m_s2 / self.drum_radius_m - tension_n * self.drum_radius_m
    }

    /// Advances by `dt` given B's heave about its rest height and its rate, and the
    /// wire tension at the top (for the torque). Returns the new winch state.
    pub fn update(
        &mut self,
        dt: f64,
        b_heave: f64,
        b_heave_rate: f64,
        tension_n: f64,
    ) -> WinchState {
        let prev = self.state;
        let mut state = match self.mode {
            AhcMode::Off => WinchState::default(),
            AhcMode::Ideal => WinchState {
                payout_m: b_heave,
                speed_m_s: b_heave_rate,
                accel_m_s2: (b_heave_rate - prev.speed_m_s) / dt,
                torque_n_m: 0.0,
            },
            // As Ideal, from the caller's payout and speed.
            AhcMode::External => WinchState {
                payout_m: self.command.0,
                speed_m_s: self.command.1,
                accel_m_s2: (self.command.1 - prev.speed_m_s) / dt,
                torque_n_m: 0.0,
            },
            AhcMode::Realistic => {
                let r = self.realistic.as_mut().expect("realistic settings");
                r.step(dt, b_heave, b_heave_rate, tension_n, prev)
            }
        };
        if self.mode != AhcMode::Realistic {
            state.torque_n_m = self.needed_torque_n_m(state.accel_m_s2, tension_n);
        }
        self.state = state;
        self.state
    }

    /// The realistic controller's limits (speed, acceleration, torque), if any.
    pub fn limits(&self) -> Option<(f64, f64, f64)> {
        self.realistic.as_ref().map(|r| {
            (
                r.cfg.max_speed_m_s,
                r.cfg.max_accel_m_s2,
                r.cfg.max_torque_n_m,
            )
        })
    }
}

impl Realistic {
    /// The line speed asked for after an interval `dt` (a step, or a sample
    /// period), from the delayed heave `zm` and rate `zdm` and the payout now:
    /// the sensor's bias and noise, PID on the payout error plus feed-forward of
    /// the measured heave rate, within the speed limit.
    fn command(&mut self, dt: f64, zm: f64, zdm: f64, payout_m: f64) -> f64 {
        let noise = self.noise.map_or(0.0, |n| n.sample(&mut self.rng));
        let zm = zm + self.cfg.sensor_bias_m + noise;
        let error = zm - payout_m;
        self.integral += error * dt;
        let deriv = (error - self.last_error) / dt;
        self.last_error = error;
        let c = &self.cfg;
        (c.feedforward_gain * zdm + c.kp_per_s * error + c.ki_per_s2 * self.integral + c.kd * deriv)
            .clamp(-c.max_speed_m_s, c.max_speed_m_s)
    }

    /// One step of the controller run at its own sample period: a sample (the
    /// sensor, PID and limits) when one falls at the end of this step, else the
    /// winch's ramp towards the last command.
    fn step_sampled(
        &mut self,
        dt: f64,
        z: f64,
        zd: f64,
        tension: f64,
        prev: WinchState,
    ) -> WinchState {
        let s = self.sampled.as_mut().expect("sampled");
        // The first call is the sample at t = 0; each later one steps the ramp
        // by dt, then samples if a sample instant t = k·T ends the step.
        let state = if s.started {
            let a = s.accel_m_s2;
            let c = &self.cfg;
            let v = (prev.speed_m_s + a * dt).clamp(-c.max_speed_m_s, c.max_speed_m_s);
            s.taken += 1;
            WinchState {
                payout_m: prev.payout_m + 0.5 * (prev.speed_m_s + v) * dt,
                speed_m_s: v,
                accel_m_s2: (v - prev.speed_m_s) / dt,
                torque_n_m: self.drum_inertia * (v - prev.speed_m_s) / dt / self.drum_radius_m
                    - tension * self.drum_radius_m,
            }
        } else {
            s.started = true;
            prev
        };
        if s.taken % s.steps != 0 {
            return state;
        }
        let period = s.period_s;
        // Sensor: the heave τ ago, between the samples that hold it.
        self.history.push_back((z, zd));
        while self.history.len() > self.delay_steps + 2 {
            self.history.pop_front();
        }
        let lag = self.cfg.sensor_delay_s / period;
        let newest = self.history.len() - 1;
        let back = lag.min(newest as f64);
        let i0 = newest - back.ceil() as usize;
        let frac = back.ceil() - back;
        let (z0, zd0) = self.history[i0];
        let (z1, zd1) = self.history[(i0 + 1).min(newest)];
        let (zm, zdm) = (z0 + (z1 - z0) * frac, zd0 + (zd1 - zd0) * frac);
        let v_cmd = self.command(period, zm, zdm, state.payout_m);
        let c = &self.cfg;
        // The ramp to the command over one period, within the acceleration and
        // torque limits (τ = J·a/r − T·r within ±τ_max).
        let r = self.drum_radius_m;
        let a_lo = (-c.max_torque_n_m + tension * r) * r / self.drum_inertia;
        let a_hi = (c.max_torque_n_m + tension * r) * r / self.drum_inertia;
        let a = ((v_cmd - state.speed_m_s) / period)
            .clamp(-c.max_accel_m_s2, c.max_accel_m_s2)
            .clamp(a_lo.min(a_hi), a_hi.max(a_lo));
        self.sampled.as_mut().expect("sampled").accel_m_s2 = a;
        state
    }

    fn step(&mut self, dt: f64, z: f64, zd: f64, tension: f64, prev: WinchState) -> WinchState {
        if self.sampled.is_some() {
            return self.step_sampled(dt, z, zd, tension, prev);
        }
        // Sensor: delayed, biased, noisy heave; delayed heave rate.
        self.history.push_back((z, zd));
        while self.history.len() > self.delay_steps + 1 {
            self.history.pop_front();
        }
        let (zm, zdm) = *self.history.front().expect("just pushed");
        let v_cmd = self.command(dt, zm, zdm, prev.payout_m);
        let c = &self.cfg;
        // Acceleration limit, then the torque limit: motor torque
        // τ = J·a/r − T·r must stay within ±τ_max (the wire pulls to pay out).
        let r = self.drum_radius_m;
        let mut a = ((v_cmd - prev.speed_m_s) / dt).clamp(-c.max_accel_m_s2, c.max_accel_m_s2);
        let a_lo = (-c.max_torque_n_m + tension * r) * r / self.drum_inertia;
        let a_hi = (c.max_torque_n_m + tension * r) * r / self.drum_inertia;
        a = a.clamp(a_lo.min(a_hi), a_hi.max(a_lo));
        let mut v = prev.speed_m_s + a * dt;
        if v.abs() > c.max_speed_m_s {
            v = v.clamp(-c.max_speed_m_s, c.max_speed_m_s);
            // The torque limit is the motor's physics, the speed limit the
            // controller's: a motor that cannot hold the wire at the speed limit
            // renders past it.
            a = ((v - prev.speed_m_s) / dt).clamp(a_lo.min(a_hi), a_hi.max(a_lo));
            v = prev.speed_m_s + a * dt;
        }
        WinchState {
            payout_m: prev.payout_m + v * dt,
            speed_m_s: v,
            accel_m_s2: a,
            torque_n_m: self.drum_inertia * a / r - tension * r,
        }
    }
}

/// AHC mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum AhcMode {
    /// Drum held.
    Off,
    /// The paper's ideal compensation: payout cancels the vertical motion of B.
    Ideal,
    /// Sensor + PID + feed-forward + winch limits (flexible model).
    Realistic,
    /// The payout and line speed set by the caller at each step, as the Python
    /// package's `Simulation.set_ahc_command` does (flexible model; no command
    /// line run sets them).
    External,
}

/// Active heave compensation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Ahc {
    /// Mode.
    #[serde(default = "default_ahc_mode")]
    pub mode: AhcMode,
    /// Motion sensor delay.
    #[serde(default = "default_delay")]
    pub sensor_delay_s: f64,
    /// Motion sensor white noise (standard deviation) on heave.
    #[serde(default)]
    pub sensor_noise_m: f64,
    /// Motion sensor bias on heave.
    #[serde(default)]
    pub sensor_bias_m: f64,
    /// Proportional gain on payout error (1/s: m/s per m).
    #[serde(default = "default_kp")]
    pub kp_per_s: f64,
    /// Integral gain (1/s²).
    #[serde(default)]
    pub ki_per_s2: f64,
    /// Derivative gain (dimensionless).
    #[serde(default)]
    pub kd: f64,
    /// Feed-forward of the measured heave velocity into the line speed (1: all of
    /// it; 0 to 2).
    #[serde(default = "default_ff")]
    pub feedforward_gain: f64,
    /// Winch line-speed limit.
    #[serde(default = "default_vmax")]
    pub max_speed_m_s: f64,
    /// Winch line-acceleration limit.
    #[serde(default = "default_amax")]
    pub max_accel_m_s2: f64,
    /// Drum torque limit.
    #[serde(default = "default_tmax")]
    pub max_torque_n_m: f64,
    /// The realistic controller's own sample period (s): the sensor, PID and
    /// limits act every this often, whatever `simulation.dt_s` (a whole multiple
    /// of it), and the winch ramps between samples. 0: at every simulation step
    /// (its behaviour then depends on dt).
    #[serde(default)]
    pub sample_period_s: f64,
}

fn default_ahc_mode() -> AhcMode {
    AhcMode::Off
}
fn default_delay() -> f64 {
    0.05
}
fn default_kp() -> f64 {
    2.0
}
fn default_ff() -> f64 {
    1.0
}
fn default_vmax() -> f64 {
    2.0
}
fn default_amax() -> f64 {
    2.0
}
fn default_tmax() -> f64 {
    2.0e5
}

impl Default for Ahc {
    fn default() -> Self {
        Ahc {
            mode: default_ahc_mode(),
            sensor_delay_s: default_delay(),
            sensor_noise_m: 0.0,
            sensor_bias_m: 0.0,
            kp_per_s: default_kp(),
            ki_per_s2: 0.0,
            kd: 0.0,
            feedforward_gain: default_ff(),
            max_speed_m_s: default_vmax(),
            max_accel_m_s2: default_amax(),
            max_torque_n_m: default_tmax(),
            sample_period_s: 0.0,
        }
    }
}
