//! Irregular sea: wave spectra, component synthesis (Eq 1–2) and measured records.
//!
//! Conventions: ω in rad/s, elevation ζ in m, spectra S(ω) in m²·s/rad, one-sided.

use std::f64::consts::PI;
use std::path::Path;

use rand::SeedableRng;
use rand_distr::{Distribution, Uniform};

use crate::error::{InputError, InputErrors};

/// Fewest wave components that make an irregular sea (fewer are a few regular
/// waves).
pub const MIN_COMPONENTS: usize = 32;

/// Standard gravity used by spectrum formulas that have g built in.
pub const G_STD: f64 = 9.81;

/// Pierson–Moskowitz spectrum in the paper's form, Eq 2:
/// S(ω) = 8.1e-3·g²/ω⁵ · exp(−3.11 / (H_s²·ω⁴)).
pub fn pm_density(omega: f64, hs_m: f64, g: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    8.1e-3 * g * g / omega.powi(5) * (-3.11 / (hs_m * hs_m * omega.powi(4))).exp()
}

/// Peak frequency of Eq 2: dS/dω = 0 gives ω_p = (4·3.11/5)^¼ / √Hs ≈ 1.256/√Hs.
pub fn pm_peak_omega(hs_m: f64) -> f64 {
    (4.0 * 3.11 / 5.0_f64).powf(0.25) / hs_m.sqrt()
}

/// Peak period of Eq 2 for a given Hs.
pub fn pm_peak_period(hs_m: f64) -> f64 {
    2.0 * PI / pm_peak_omega(hs_m)
}

/// JONSWAP peak enhancement per DNV-RP-C205 §3.5.5.5 from φ = Tp/√Hs:
/// γ = 5 for φ ≤ 3.6, exp(5.75 − 1.15φ) for 3.6 < φ < 5, 1 for φ ≥ 5.
pub fn dnv_gamma(hs_m: f64, tp_s: f64) -> f64 {
    let phi = tp_s / hs_m.sqrt();
    if phi <= 3.6 {
        5.0
    } else if phi < 5.0 {
        (5.75 - 1.15 * phi).exp()
    } else {
        1.0
    }
}

/// JONSWAP spectrum per DNV-RP-C205 Eq 3.5.5.1–3:
/// S_J = A_γ·S_PM·γ^exp(−½((ω−ω_p)/(σω_p))²), A_γ = 1 − 0.287 ln γ,
/// S_PM = (5/16)·Hs²·ω_p⁴·ω⁻⁵·exp(−(5/4)(ω/ω_p)⁻⁴), σ = 0.07 (ω ≤ ω_p) or 0.09.
pub fn jonswap_density(omega: f64, hs_m: f64, tp_s: f64, gamma: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * PI / tp_s;
    let s_pm = 5.0 / 16.0 * hs_m * hs_m * wp.powi(4) / omega.powi(5)
        * (-1.25 * (wp / omega).powi(4)).exp();
    let sigma = if omega <= wp { 0.07 } else { 0.09 };
    let a_gamma = 1.0 - 0.287 * gamma.ln();
    a_gamma * s_pm * gamma.powf((-0.5 * ((omega - wp) / (sigma * wp)).powi(2)).exp())
}

/// A spectrum with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// Eq 2.
    PiersonMoskowitz {
        /// Significant wave height.
        hs_m: f64,
        /// Gravity used in Eq 2.
        g: f64,
    },
    /// DNV JONSWAP.
    Jonswap {
        /// Significant wave height.
        hs_m: f64,
        /// Peak period.
        tp_s: f64,
        /// Peak enhancement.
        gamma: f64,
    },
}

impl Spectrum {
    /// S(ω).
    pub fn density(&self, omega: f64) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz { hs_m, g } => pm_density(omega, hs_m, g),
            Spectrum::Jonswap { hs_m, tp_s, gamma } => jonswap_density(omega, hs_m, tp_s, gamma),
        }
    }

    /// Peak frequency ω_p.
    pub fn peak_omega(&self) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz { hs_m, .. } => pm_peak_omega(hs_m),
            Spectrum::Jonswap { tp_s, .. } => 2.0 * PI / tp_s,
        }
    }

    /// Spectral moment m_n = ∫ ωⁿ S(ω) dω over [lo, hi] by composite Simpson.
    pub fn moment(&self, n: i32, lo: f64, hi: f64, intervals: usize) -> f64 {
        let m = intervals + intervals % 2;
        let h = (hi - lo) / m as f64;
        let f = |w: f64| w.powi(n) * self.density(w);
        let mut sum = f(lo) + f(hi);
        for i in 1..m {
            let w = lo + i as f64 * h;
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(w);
        }
        sum * h / 3.0
    }
}

/// One regular wave component (Eq 1): ζ_i(t) = a_i·cos(ω_i·t + ε_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Angular frequency.
    pub omega: f64,
    /// Amplitude a_i = √(2·S(ω_i)·Δω) (Eq 2).
    pub amplitude: f64,
    /// Phase ε_i, uniform in [0, 2π).
    pub phase: f64,
}

/// A sum of regular components: the irregular sea of Eq 1.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularSea {
    /// The components, in increasing frequency.
    pub components: Vec<WaveComponent>,
    /// Bin width Δω.
    pub d_omega: f64,
}

impl IrregularSea {
    /// Draws `n` components over [ω_min, ω_max] in equal bins (Eq 1–2). Phases are
    /// uniform on [0, 2π) from a seeded generator; with `jitter` each frequency is
    /// drawn uniformly inside its bin, otherwise it is the bin centre.
    pub fn synthesize(
        spectrum: &Spectrum,
        omega_min: f64,
        omega_max: f64,
        n: usize,
        seed: u64,
        jitter: bool,
    ) -> Self {
        let d_omega = (omega_max - omega_min) / n as f64;
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let phase_dist = Uniform::new(0.0, 2.0 * PI).expect("valid range");
        let unit = Uniform::new(0.0, 1.0).expect("valid range");
        let components = (0..n)
            .map(|i| {
                let frac = if jitter { unit.sample(&mut rng) } else { 0.5 };
                let omega = omega_min + (i as f64 + frac) * d_omega;
                let phase = phase_dist.sample(&mut rng);
                WaveComponent {
                    omega,
                    amplitude: (2.0 * spectrum.density(omega) * d_omega).sqrt(),
                    phase,
                }
            })
            .collect();
        IrregularSea {
            components,
            d_omega,
        }
    }

    /// Elevation at the origin and its first two time derivatives (Eq 1).
    pub fn elevation(&self, t: f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        for c in &self.components {
            let (s, co) = (c.omega * t + c.phase).sin_cos();
            out[0] += c.amplitude * co;
            out[1] -= c.amplitude * c.omega * s;
            out[2] -= c.amplitude * c.omega * c.omega * co;
        }
        out
    }

    /// Discrete spectral moment m_n = Σ ½a_i²·ω_iⁿ.
    pub fn moment(&self, n: i32) -> f64 {
        self.components
            .iter()
            .map(|c| 0.5 * c.amplitude * c.amplitude * c.omega.powi(n))
            .sum()
    }

    /// Significant wave height 4√m0 of the discrete sea.
    pub fn hs(&self) -> f64 {
        4.0 * self.moment(0).sqrt()
    }
}

/// A natural cubic spline through (t_i, y_i): C² interpolation, so velocity and
/// acceleration of a record are continuous.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>, // second derivatives at the knots
}

impl CubicSpline {
    /// Builds the spline; `t` strictly increasing, at least two points.
    pub fn new(t: Vec<f64>, y: Vec<f64>) -> Self {
        let n = t.len();
        assert!(n >= 2 && y.len() == n);
        let mut m = vec![0.0; n];
        if n > 2 {
            // Thomas algorithm for the tridiagonal system of the natural spline.
            let mut c_prime = vec![0.0; n];
            let mut d_prime = vec![0.0; n];
            for i in 1..n - 1 {
                let h0 = t[i] - t[i - 1];
                let h1 = t[i + 1] - t[i];
                let a = h0 / 6.0;
                let b = (h0 + h1) / 3.0;
                let c = h1 / 6.0;
                let d = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
                let denom = b - a * c_prime[i - 1];
                c_prime[i] = c / denom;
                d_prime[i] = (d - a * d_prime[i - 1]) / denom;
            }
            for i in (1..n - 1).rev() {
                m[i] = d_prime[i] - c_prime[i] * m[i + 1];
            }
        }
        CubicSpline { t, y, m }
    }

    /// Value, first and second derivative at `x` (clamped to the knot range).
    pub fn eval(&self, x: f64) -> [f64; 3] {
        let n = self.t.len();
        let x = x.clamp(self.t[0], self.t[n - 1]);
        let i = match self.t.partition_point(|&ti| ti <= x) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let h = t1 - t0;
        let a = (t1 - x) / h;
        let b = (x - t0) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let y = a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let dy = (self.y[i + 1] - self.y[i]) / h
            + (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let ddy = a * m0 + b * m1;
        [y, dy, ddy]
    }

    /// The last knot time.
    pub fn end(&self) -> f64 {
        *self.t.last().expect("non-empty")
    }
}

/// Longest sample interval of a motion record (s).
pub const MAX_RECORD_STEP_S: f64 = 1.0;

/// Largest pitch or roll a motion record may hold (45°).
pub const MAX_RECORD_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_4;

/// A motion record: time, heave and optionally pitch and roll, interpolated by
/// cubic splines.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionRecord {
    /// Heave (m).
    pub heave: CubicSpline,
    /// Pitch (rad), if the record has it.
    pub pitch: Option<CubicSpline>,
    /// Roll (rad), if the record has it.
    pub roll: Option<CubicSpline>,
    /// Record length (s), from the first sample.
    pub duration_s: f64,
    /// Number of samples.
    pub samples: usize,
}

impl MotionRecord {
    /// Reads a CSV record. Required columns `time_s` and `heave_m`; optional
    /// `pitch_rad` or `pitch_deg`, `roll_rad` or `roll_deg`. Lines starting with `#`
    /// are comments. Time must start at 0, increase strictly, and have no gap
    /// larger than 3× the median step.
    pub fn from_csv(path: &Path) -> Result<Self, InputErrors> {
        let bytes = crate::text::read_input(path).map_err(|e| {
            InputErrors::single(path, "(file)", format!("cannot read the record: {e}"))
        })?;
        let text = crate::text::utf8_text(bytes, path, "a record is CSV text")?;
        Self::from_csv_bytes(text.as_bytes(), path)
    }

    /// As [`MotionRecord::from_csv`], from bytes already read.
    pub fn from_csv_bytes(bytes: &[u8], path: &Path) -> Result<Self, InputErrors> {
        let err = |line: Option<usize>, field: &str, msg: String| {
            InputErrors(vec![InputError {
                file: path.to_path_buf(),
                line,
                column: None,
                field: field.to_string(),
                message: msg,
            }])
        };
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(bytes);
        let headers = rdr
            .headers()
            .map_err(|e| {
                err(
                    Some(1),
                    "(header)",
                    format!("cannot read the CSV header: {e}"),
                )
            })?
            .clone();
        // The columns read (any other is refused below).
        let read = [
            "time_s",
            "heave_m",
            "pitch_rad",
            "pitch_deg",
            "roll_rad",
            "roll_deg",
        ];
        if let Some(h) = super::twice_named(&headers, &read) {
            return Err(err(
                Some(1),
                h,
                "the column appears twice (which one to read?)".to_string(),
            ));
        }
        for (rad, deg) in [("pitch_rad", "pitch_deg"), ("roll_rad", "roll_deg")] {
            if headers.iter().any(|h| h == rad) && headers.iter().any(|h| h == deg) {
                return Err(err(
                    Some(1),
                    deg,
                    format!("`{rad}` is given too: give the angle in one unit"),
                ));
            }
        }
        let col = |names: &[&str]| headers.iter().position(|h| names.contains(&h));
        let t_col = col(&["time_s"]).ok_or_else(|| {
            err(
                None,
                "time_s",
                format!(
                    "missing column `time_s` (header is `{}`; expected time_s,heave_m[,pitch_rad|pitch_deg][,roll_rad|roll_deg])",
                    headers.iter().collect::<Vec<_>>().join(",")
                ),
            )
        })?;
        let z_col = col(&["heave_m"])
            .ok_or_else(|| err(None, "heave_m", "missing column `heave_m`".to_string()))?;
        let angle_col = |rad: &str, deg: &str| -> Option<(usize, f64)> {
            col(&[rad])
                .map(|c| (c, 1.0))
                .or_else(|| col(&[deg]).map(|c| (c, PI / 180.0)))
        };
        let pitch_col = angle_col("pitch_rad", "pitch_deg");
        let roll_col = angle_col("roll_rad", "roll_deg");
        for h in headers.iter() {
            if !read.contains(&h) {
                return Err(err(
                    Some(1),
                    h,
                    "unknown column (allowed: time_s, heave_m, pitch_rad|pitch_deg, roll_rad|roll_deg)"
                        .to_string(),
                ));
            }
        }
        let (mut t, mut z, mut p, mut r) = (vec![], vec![], vec![], vec![]);
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map(|p| p.line() as usize);
                err(line, "(row)", format!("malformed CSV row: {e}"))
            })?;
            let line = rec.position().map(|p| p.line() as usize);
            let get = |c: usize, name: &str| -> Result<f64, InputErrors> {
                let s = rec.get(c).unwrap_or("");
                if s.is_empty() {
                    return Err(err(line, name, "missing value (gap in the record)".into()));
                }
                let x: f64 = s
                    .parse()
                    .map_err(|_| err(line, name, format!("`{s}` is not a number")))?;
                if !x.is_finite() {
                    return Err(err(line, name, format!("`{s}` is not a finite number")));
                }
                Ok(x)
            };
            let ti = get(t_col, "time_s")?;
            if let Some(&prev) = t.last()
                && ti <= prev
            {
                return Err(err(
                    line,
                    "time_s",
                    format!("time must increase strictly ({ti} after {prev})"),
                ));
            }
            t.push(ti);
            let zi = get(z_col, "heave_m")?;
            if zi.abs() > 30.0 {
                return Err(err(
                    line,
                    "heave_m",
                    format!("{zi} m is outside ±30 m (is the unit right?)"),
                ));
            }
            z.push(zi);
            // A ship's pitch or roll beyond 45° is no operation a LARS works in:
            // such a value is an angle in the other unit, or another quantity.
            let angle = |c: usize, k: f64| -> Result<f64, InputErrors> {
                let name = headers.get(c).unwrap_or("angle");
                let x = get(c, name)? * k;
                if x.abs() > MAX_RECORD_ANGLE_RAD {
                    let shown = if k == 1.0 {
                        format!("{} rad ({:.0}°)", x, x.to_degrees())
                    } else {
                        format!("{}°", x.to_degrees())
                    };
                    let other = if k == 1.0 {
                        " (degrees in a _rad column? name the column *_deg)"
                    } else {
                        ""
                    };
                    return Err(err(
                        line,
                        name,
                        format!("{shown} is outside ±45°: not a ship's motion{other}"),
                    ));
                }
                Ok(x)
            };
            if let Some((c, k)) = pitch_col {
                p.push(angle(c, k)?);
            }
            if let Some((c, k)) = roll_col {
                r.push(angle(c, k)?);
            }
        }
        if t.len() < 4 {
            return Err(err(
                None,
                "(file)",
                format!("needs at least 4 samples, has {}", t.len()),
            ));
        }
        if t[0].abs() > 1e-9 {
            return Err(err(
                None,
                "time_s",
                format!("must start at 0 (starts at {})", t[0]),
            ));
        }
        let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let max_step = steps.iter().cloned().fold(0.0, f64::max);
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        if median > MAX_RECORD_STEP_S {
            return Err(err(
                None,
                "time_s",
                format!(
                    "samples every {median} s cannot follow sea waves (periods of 3–20 s need a \
                     sample every {MAX_RECORD_STEP_S} s or less; times in ms?)"
                ),
            ));
        }
        if max_step > 3.0 * median {
            let i = t
                .windows(2)
                .position(|w| w[1] - w[0] == max_step)
                .unwrap_or(0);
            return Err(err(
                None,
                "time_s",
                format!(
                    "gap of {max_step} s after t = {} s (median step {median} s); records must be evenly sampled",
                    t[i]
                ),
            ));
        }
        let duration_s = *t.last().expect("non-empty");
        let samples = t.len();
        Ok(MotionRecord {
            heave: CubicSpline::new(t.clone(), z),
            pitch: (!p.is_empty()).then(|| CubicSpline::new(t.clone(), p)),
            roll: (!r.is_empty()).then(|| CubicSpline::new(t, r)),
            duration_s,
            samples,
        })
    }
}

/// Writes a synthesized elevation record (time_s, heave_m) as CSV text.
pub fn record_csv(sea: &IrregularSea, duration_s: f64, dt_s: f64) -> String {
    let n = (duration_s / dt_s).round() as usize;
    let mut s = String::from("time_s,heave_m\n");
    for i in 0..=n {
        let t = i as f64 * dt_s;
        s.push_str(&format!("{:.3},{:.6}\n", t, sea.elevation(t)[0]));
    }
    s
}

/// Minimum and maximum elevation of a sea sampled every `dt_s` over `duration_s`.
pub fn elevation_range(sea: &IrregularSea, duration_s: f64, dt_s: f64) -> (f64, f64) {
    let n = (duration_s / dt_s).round() as usize;
    (0..=n)
        .map(|i| sea.elevation(i as f64 * dt_s)[0])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        })
}
