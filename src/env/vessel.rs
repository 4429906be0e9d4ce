//! Ship motion in the sea and the kinematics of the A-frame (Eq 3–5).
//!
//! Ship frame: origin O, x aft (towards the A-frame at the stern), z up, y = z × x.
//! Attitude R = R_z(yaw)·R_y(pitch)·R_x(roll) (the Euler angles applied as a
//! rotation matrix, not linearised); positive pitch lowers points at +x (Eq 3).
//! O moves by (surge, sway, heave) along the ship's mean axes.
//! Wave heading β: 180° = head seas (waves travel aft, +x), 90° = beam seas
//! (waves travel along −y); the propagation direction is d = (−cos β, −sin β).

use nalgebra::{Complex, Matrix3, Vector3};

use super::rao::RaoTable;
use super::sea::{IrregularSea, MotionRecord};

/// The ship's six motions: value, rate, acceleration of each (surge, sway
/// and yaw are 0 unless an RAO table gives them).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShipState {
    /// Heave of O: [m, m/s, m/s²].
    pub heave: [f64; 3],
    /// Pitch: [rad, rad/s, rad/s²].
    pub pitch: [f64; 3],
    /// Roll: [rad, rad/s, rad/s²].
    pub roll: [f64; 3],
    /// Surge of O along x (aft): [m, m/s, m/s²].
    pub surge: [f64; 3],
    /// Sway of O along y (starboard): [m, m/s, m/s²].
    pub sway: [f64; 3],
    /// Yaw about z (up): [rad, rad/s, rad/s²].
    pub yaw: [f64; 3],
}

/// Position, velocity and acceleration of a point in the inertial frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointKinematics {
    /// Position (m).
    pub p: Vector3<f64>,
    /// Velocity (m/s).
    pub v: Vector3<f64>,
    /// Acceleration (m/s²).
    pub a: Vector3<f64>,
}

fn ry(t: f64) -> [Matrix3<f64>; 3] {
    let (s, c) = t.sin_cos();
    [
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        Matrix3::new(-s, 0.0, c, 0.0, 0.0, 0.0, -c, 0.0, -s),
        Matrix3::new(-c, 0.0, -s, 0.0, 0.0, 0.0, s, 0.0, -c),
    ]
}

fn rx(t: f64) -> [Matrix3<f64>; 3] {
    let (s, c) = t.sin_cos();
    [
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s),
        Matrix3::new(0.0, 0.0, 0.0, 0.0, -c, s, 0.0, -s, -c),
    ]
}

fn rz(t: f64) -> [Matrix3<f64>; 3] {
    let (s, c) = t.sin_cos();
    [
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0),
        Matrix3::new(-c, s, 0.0, -s, -c, 0.0, 0.0, 0.0, 0.0),
    ]
}

impl ShipState {
    /// R, Ṙ and R̈ of the ship attitude R = R_z(ψ)·R_y(θ)·R_x(φ) (without yaw
    /// the product R_y·R_x alone, the same bytes as before yaw existed).
    pub fn rotation(&self) -> [Matrix3<f64>; 3] {
        let p = self.pitch_roll();
        if self.yaw == [0.0; 3] {
            return p;
        }
        let [ps, psd, psdd] = self.yaw;
        let z = rz(ps);
        let zd = z[1] * psd;
        let zdd = z[2] * psd * psd + z[1] * psdd;
        [
            z[0] * p[0],
            zd * p[0] + z[0] * p[1],
            zdd * p[0] + 2.0 * zd * p[1] + z[0] * p[2],
        ]
    }

    /// R_y(θ)·R_x(φ) and its first two time derivatives.
    fn pitch_roll(&self) -> [Matrix3<f64>; 3] {
        let [th, thd, thdd] = self.pitch;
        let [ph, phd, phdd] = self.roll;
        let y = ry(th);
        let x = rx(ph);
        let yd = y[1] * thd;
        let xd = x[1] * phd;
        let ydd = y[2] * thd * thd + y[1] * thdd;
        let xdd = x[2] * phd * phd + x[1] * phdd;
        [
            y[0] * x[0],
            yd * x[0] + y[0] * xd,
            ydd * x[0] + 2.0 * yd * xd + y[0] * xdd,
        ]
    }

    /// The ship frame's angular velocity (world axes, rad/s): the axial vector
    /// of Ṙ·Rᵀ, from [`Self::rotation`].
    pub fn angular_velocity(&self) -> Vector3<f64> {
        let [r, rd, _] = self.rotation();
        let w = rd * r.transpose();
        Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)])
    }

    /// Kinematics of a point fixed in the ship frame at `local` (the homogeneous
    /// transform of Eq 3 and its time derivatives, Eq 5).
    pub fn point(&self, local: &Vector3<f64>) -> PointKinematics {
        let [r, rd, rdd] = self.rotation();
        let o = Vector3::new(self.surge[0], self.sway[0], self.heave[0]);
        let od = Vector3::new(self.surge[1], self.sway[1], self.heave[1]);
        let odd = Vector3::new(self.surge[2], self.sway[2], self.heave[2]);
        PointKinematics {
            p: o + r * local,
            v: od + rd * local,
            a: odd + rdd * local,
        }
    }
}

/// One wave component's share of the motion channels (heave, pitch, roll,
/// and surge, sway, yaw where the RAOs have them): Re(A·e^{i(ωt + phase)})
/// each, with A the component's amplitude times the channel's RAO.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Harmonic {
    omega: f64,
    phase: f64,
    /// Per channel A, A·ω and A·ω² (m or rad, per s, per s²).
    amp: [[Complex<f64>; 3]; 6],
    /// The channels held: 3, or 6 with the horizontal ones.
    channels: usize,
}

impl Harmonic {
    fn new(omega: f64, phase: f64, amps: impl IntoIterator<Item = Complex<f64>>) -> Self {
        let mut amp = [[Complex::new(0.0, 0.0); 3]; 6];
        let mut channels = 0;
        for (slot, a) in amp.iter_mut().zip(amps) {
            let w = a * omega;
            *slot = [a, w, w * omega];
            channels += 1;
        }
        Harmonic {
            omega,
            phase,
            amp,
            channels,
        }
    }
}

/// Displacement, velocity and acceleration of the channels at `t` (the
/// horizontal ones zero where the RAOs have none): one sin_cos per component.
fn sum_harmonics(h: &[Harmonic], t: f64) -> [[f64; 3]; 6] {
    let mut out = [[0.0; 3]; 6];
    for c in h {
        let sc = (c.omega * t + c.phase).sin_cos();
        add_harmonic(&mut out, c, sc);
    }
    out
}

/// One component's share, with (sin, cos) of its phase ωt + φ.
fn add_harmonic(out: &mut [[f64; 3]; 6], c: &Harmonic, (s, co): (f64, f64)) {
    for (o, [a, w, w2]) in out.iter_mut().zip(&c.amp[..c.channels]) {
        // Re(A·e^{iθ}) = A_re·cos θ − A_im·sin θ, and its derivatives (in this
        // order, a real A gives exactly the elevation's sums).
        o[0] += a.re * co - a.im * s;
        o[1] -= w.re * s + w.im * co;
        o[2] -= w2.re * co - w2.im * s;
    }
}

/// The state the six channels of [`sum_harmonics`] describe.
fn state_of([heave, pitch, roll, surge, sway, yaw]: [[f64; 3]; 6]) -> ShipState {
    ShipState {
        heave,
        pitch,
        roll,
        surge,
        sway,
        yaw,
    }
}

/// Evaluates a ship motion at times one step apart without a sin_cos per wave
/// component: each component's phasor e^{i(ωt + φ)} is turned by e^{iωh} per
/// step, and recomputed exactly every `RESYNC_STEPS` steps or whenever the time
/// is not the next step. Over 60 s at 2 ms it stays within 2e-14 of the exact
/// sums (test `phasor_stepped_motion_equals_the_exact_sums`).
#[derive(Debug, Clone)]
pub struct MotionStepper {
    h: f64,
    t: f64,
    count: usize,
    phasors: Vec<(f64, f64)>,
    turns: Vec<(f64, f64)>,
}

/// Steps between exact phasors in a [`MotionStepper`].
const RESYNC_STEPS: usize = 1000;

impl MotionStepper {
    /// For steps of `h` seconds.
    pub fn new(h: f64) -> Self {
        MotionStepper {
            h,
            t: f64::NAN,
            count: 0,
            phasors: vec![],
            turns: vec![],
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Source {
    Calm,
    Spectral {
        sea: IrregularSea,
        harmonics: Vec<Harmonic>,
    },
    Record(MotionRecord),
}

/// The ship's motion over time, from a sea (through RAOs or "follow the wave") or
/// from a record.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipMotion {
    source: Source,
    /// Start-up ramp length (0: none).
    ramp_s: f64,
}

impl ShipMotion {
    /// A ship at rest.
    pub fn calm() -> Self {
        ShipMotion {
            source: Source::Calm,
            ramp_s: 0.0,
        }
    }

    /// From an irregular sea through an RAO table (None: follow the wave — heave
    /// equals the elevation at O, no pitch or roll).
    pub fn from_sea(sea: IrregularSea, rao: Option<&RaoTable>) -> Result<Self, String> {
        let mut harmonics = vec![];
        for c in &sea.components {
            let horizontal = rao.and_then(|t| t.horizontal_at(c.omega));
            let h = match rao {
                None => [Complex::new(1.0, 0.0), Complex::new(0.0, 0.0), Complex::new(0.0, 0.0)],
                Some(t) => t.at(c.omega).ok_or_else(|| {
                    format!(
                        "the RAO table covers {:.3}–{:.3} rad/s but the sea has a component at {:.3} rad/s",
                        t.omega[0],
                        t.omega[t.omega.len() - 1],
                        c.omega
                    )
                })?,
            };
            let amps = h.iter().chain(horizontal.iter().flatten());
            harmonics.push(Harmonic::new(
                c.omega,
                c.phase,
                amps.map(|r| r * c.amplitude),
            ));
        }
        Ok(ShipMotion {
            source: Source::Spectral { sea, harmonics },
            ramp_s: 0.0,
        })
    }

    /// Straight from a motion record.
    pub fn from_record(rec: MotionRecord) -> Self {
        ShipMotion {
            source: Source::Record(rec),
            ramp_s: 0.0,
        }
    }

    /// The same motion, grown from rest over `ramp_s` seconds.
    pub fn with_ramp(mut self, ramp_s: f64) -> Self {
        self.ramp_s = ramp_s;
        self
    }

    /// Ship state at time t.
    pub fn state(&self, t: f64) -> ShipState {
        self.ramped(self.full_state(t), t)
    }

    /// `full` grown from rest over the ramp.
    fn ramped(&self, full: ShipState, t: f64) -> ShipState {
        if self.ramp_s <= 0.0 || t >= self.ramp_s {
            return full;
        }
        // x·g(t) with g = 3u² − 2u³: (x g)' = ẋ g + x g', (x g)'' = ẍ g + 2 ẋ g' + x g''.
        let r = self.ramp_s;
        let u = (t / r).max(0.0);
        let g = 3.0 * u * u - 2.0 * u * u * u;
        let gd = (6.0 * u - 6.0 * u * u) / r;
        let gdd = (6.0 - 12.0 * u) / (r * r);
        let ramp = |[x, v, a]: [f64; 3]| [x * g, v * g + x * gd, a * g + 2.0 * v * gd + x * gdd];
        ShipState {
            heave: ramp(full.heave),
            pitch: ramp(full.pitch),
            roll: ramp(full.roll),
            surge: ramp(full.surge),
            sway: ramp(full.sway),
            yaw: ramp(full.yaw),
        }
    }

    fn full_state(&self, t: f64) -> ShipState {
        match &self.source {
            Source::Calm => ShipState::default(),
            Source::Spectral { harmonics, .. } => state_of(sum_harmonics(harmonics, t)),
            Source::Record(r) => ShipState {
                heave: r.heave.eval(t),
                pitch: r.pitch.as_ref().map_or([0.0; 3], |s| s.eval(t)),
                roll: r.roll.as_ref().map_or([0.0; 3], |s| s.eval(t)),
                ..ShipState::default()
            },
        }
    }

    /// As [`ShipMotion::state`], through `stepper`: cheaper when `t` is one step
    /// after the last call's.
    pub fn state_stepped(&self, stepper: &mut MotionStepper, t: f64) -> ShipState {
        let Source::Spectral { harmonics, .. } = &self.source else {
            return self.state(t);
        };
        let st = stepper;
        let next = (t - (st.t + st.h)).abs() <= 1e-9 * st.h;
        if next && st.count < RESYNC_STEPS && st.phasors.len() == harmonics.len() {
            for (p, r) in st.phasors.iter_mut().zip(&st.turns) {
                // (s, c)·e^{iωh}: sin(x + y) = s·cy + c·sy, cos(x + y) = c·cy − s·sy.
                *p = (p.0 * r.1 + p.1 * r.0, p.1 * r.1 - p.0 * r.0);
            }
            st.count += 1;
        } else {
            st.phasors.clear();
            st.phasors
                .extend(harmonics.iter().map(|c| (c.omega * t + c.phase).sin_cos()));
            st.turns.clear();
            st.turns
                .extend(harmonics.iter().map(|c| (c.omega * st.h).sin_cos()));
            st.count = 0;
        }
        st.t = t;
        let mut out = [[0.0; 3]; 6];
        for (c, &p) in harmonics.iter().zip(&st.phasors) {
            add_harmonic(&mut out, c, p);
        }
        self.ramped(state_of(out), t)
    }

    /// The states at t = i·h for i = 0 … n, each t no later than `end` (s): even
    /// samples, the harmonics turned by a phasor each ([`MotionStepper`]), a
    /// clipped last one exact.
    pub fn sampled(
        &self,
        h: f64,
        n: usize,
        end: f64,
    ) -> impl Iterator<Item = (f64, ShipState)> + '_ {
        let mut stepper = MotionStepper::new(h);
        (0..=n).map(move |i| {
            let t = (i as f64 * h).min(end);
            (t, self.state_stepped(&mut stepper, t))
        })
    }

    /// Wave elevation at O (for a record: its heave column).
    pub fn wave_elevation(&self, t: f64) -> f64 {
        match &self.source {
            Source::Calm => 0.0,
            Source::Spectral { sea, .. } => sea.elevation(t)[0],
            Source::Record(r) => r.heave.eval(t)[0],
        }
    }

    /// As [`ShipMotion::wave_elevation`], from the phasors `stepper` holds
    /// when its last state was at `t` (the harmonics are the sea's components,
    /// in order): no cosine per component (within round-off of the direct sum:
    /// the phasors are turned, and made exact every [`RESYNC_STEPS`] steps).
    pub fn wave_elevation_stepped(&self, stepper: &MotionStepper, t: f64) -> f64 {
        match &self.source {
            Source::Spectral { sea, .. }
                if stepper.t.to_bits() == t.to_bits()
                    && stepper.phasors.len() == sea.components.len() =>
            {
                sea.components
                    .iter()
                    .zip(&stepper.phasors)
                    .map(|(c, p)| c.amplitude * p.1)
                    .sum()
            }
            _ => self.wave_elevation(t),
        }
    }

    /// The irregular sea, when the motion comes from one.
    pub fn sea(&self) -> Option<&IrregularSea> {
        match &self.source {
            Source::Spectral { sea, .. } => Some(sea),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angular velocity against the attitude's central difference:
    /// R(t + δ)·R(t − δ)ᵀ as a rotation vector over 2δ, to 1e-8 rad/s.
    #[test]
    fn angular_velocity_is_the_attitudes_rate() {
        let at = |t: f64| ShipState {
            heave: [0.0; 3],
            pitch: [0.1 * (0.7 * t).sin(), 0.07 * (0.7 * t).cos(), 0.0],
            roll: [
                0.2 * (0.45 * t + 0.3).sin(),
                0.09 * (0.45 * t + 0.3).cos(),
                0.0,
            ],
            yaw: [0.15 * (0.3 * t).sin(), 0.045 * (0.3 * t).cos(), 0.0],
            ..ShipState::default()
        };
        for t in [0.0, 1.3, 4.0] {
            let d = 1e-5;
            let r = at(t + d).rotation()[0] * at(t - d).rotation()[0].transpose();
            // Through the quaternion: its log is exact at small angles (the
            // rotation matrix's goes through acos of its trace).
            let q = nalgebra::UnitQuaternion::from_matrix(&r);
            let v = q.scaled_axis() / (2.0 * d);
            let w = at(t).angular_velocity();
            let err = (v - w).norm();
            assert!(err < 1e-8, "t {t}: {err:e} rad/s off ({w:?})");
        }
    }
}
