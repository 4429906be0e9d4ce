//! The ship's response amplitude operators: a table read from a file, or the
//! closed form of a box hull (Eq 1–2).

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::Complex;

use crate::error::{InputError, InputErrors};

/// Response amplitude operators at one wave heading: complex response per unit
/// wave amplitude at O, tabulated over ω (heave m/m, pitch rad/m, roll rad/m;
/// surge and sway m/m, yaw rad/m where given), in the ship axes of
/// [`crate::env::vessel`] (x aft, y starboard, z up) with the phase a lead on the
/// wave crest at O: response = Re(H·a·e^{i(ωt + ε)}) for a wave a·cos(ωt + ε).
#[derive(Debug, Clone, PartialEq)]
pub struct RaoTable {
    /// Frequencies, increasing.
    pub omega: Vec<f64>,
    /// Heave response.
    pub heave: Vec<Complex<f64>>,
    /// Pitch response.
    pub pitch: Vec<Complex<f64>>,
    /// Roll response.
    pub roll: Vec<Complex<f64>>,
    /// Surge, sway and yaw responses, one value per ω each; empty when the
    /// table has none (the ship neither surges, sways nor yaws).
    pub horizontal: Vec<[Complex<f64>; 3]>,
}

/// Inputs of the closed-form RAOs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullParticulars {
    /// Length.
    pub length_m: f64,
    /// Breadth.
    pub beam_m: f64,
    /// Draught.
    pub draft_m: f64,
    /// Natural roll period.
    pub roll_period_s: f64,
    /// Roll damping ratio.
    pub roll_damping_ratio: f64,
    /// Gravity.
    pub g: f64,
}

/// Closed-form RAOs of a homogeneously loaded box-shaped hull at zero speed.
///
/// Heave and pitch: Jensen, Mansour & Olsen, "Estimation of ship motions using
/// closed-form expressions", Ocean Eng. 31 (2004) 61–85, with Fn = 0:
/// k = ω²/g, k_e = |k cos β|, σ = k_e·L/2, κ = e^(−k_e·T), A = 2 sin(kB/2)·e^(−kT),
/// f = √((1−kT)² + (A²/(kB))²), F = κ f sin σ/σ, G = κ f (6/L)(1/σ)(sin σ/σ − cos σ),
/// heave = F / (1 − 2kT + i·A²/(kB)), pitch = i·sgn(d_x)·G / (same), so that in
/// long waves heave → 1 and pitch → the wave slope.
///
/// Roll (not from Jensen et al.): the effective-wave-slope model, a linear
/// oscillator with natural period T₄ and damping ratio ζ₄ forced by the beam-wise
/// slope k·d_y, reduced by e^(−kT) and by sinc(k·|d_y|·B/2) for waves short against
/// the beam: roll = −i·k·d_y·e^(−kT)·sinc / (1 − (ω/ω₄)² + 2iζ₄ω/ω₄).
pub fn closed_form_rao(hull: &HullParticulars, heading_deg: f64, omega: f64) -> [Complex<f64>; 3] {
    let HullParticulars {
        length_m: l,
        beam_m: b,
        draft_m: t,
        ..
    } = *hull;
    let beta = heading_deg.to_radians();
    let (dx, dy) = (-beta.cos(), -beta.sin());
    let k = omega * omega / hull.g;
    let ke = k * dx.abs();
    let sigma = ke * l / 2.0;
    let kappa = (-ke * t).exp();
    let a = 2.0 * (k * b / 2.0).sin() * (-k * t).exp();
    let damp = if k > 0.0 { a * a / (k * b) } else { 0.0 };
    let f = ((1.0 - k * t).powi(2) + damp * damp).sqrt();
    let (sinc, g_shape) = if sigma < 1e-4 {
        (1.0, 2.0 * sigma / l)
    } else {
        let s = sigma.sin() / sigma;
        (s, (6.0 / l) / sigma * (s - sigma.cos()))
    };
    let big_f = kappa * f * sinc;
    let big_g = kappa * f * g_shape;
    let denom = Complex::new(1.0 - 2.0 * k * t, damp);
    let heave = Complex::new(big_f, 0.0) / denom;
    let pitch = Complex::new(0.0, dx.signum() * big_g) / denom;
    let w4 = 2.0 * PI / hull.roll_period_s;
    let r = omega / w4;
    let kb = k * dy.abs() * b / 2.0;
    let beam_sinc = if kb < 1e-6 { 1.0 } else { kb.sin() / kb };
    let roll = Complex::new(0.0, -k * dy * (-k * t).exp() * beam_sinc)
        / Complex::new(1.0 - r * r, 2.0 * hull.roll_damping_ratio * r);
    [heave, pitch, roll]
}

/// The optional surge, sway and yaw (amplitude, phase) columns of the native CSV.
const HORIZONTAL_COLS: [[&str; 2]; 3] = [
    ["surge_amp_m_m", "surge_phase_deg"],
    ["sway_amp_m_m", "sway_phase_deg"],
    ["yaw_amp_deg_m", "yaw_phase_deg"],
];

/// Linear interpolation at fraction `u` from `a` to `b` of the amplitude and of
/// the phase the shortest way round.
fn lerp_polar(a: Complex<f64>, b: Complex<f64>, u: f64) -> Complex<f64> {
    let amp = a.norm() + u * (b.norm() - a.norm());
    let mut dp = b.arg() - a.arg();
    if dp > PI {
        dp -= 2.0 * PI;
    } else if dp < -PI {
        dp += 2.0 * PI;
    }
    Complex::from_polar(amp, a.arg() + u * dp)
}

/// The phase of `z` in degrees as [`RaoTable::to_csv`] writes it: 0 when the
/// amplitude written (six decimals) is 0.
fn phase_deg(z: Complex<f64>, written_amplitude: f64) -> f64 {
    if written_amplitude < 5e-7 {
        0.0
    } else {
        z.arg().to_degrees()
    }
}

impl RaoTable {
    /// Tabulates [`closed_form_rao`] at `n` frequencies over [lo, hi].
    pub fn closed_form(
        hull: &HullParticulars,
        heading_deg: f64,
        lo: f64,
        hi: f64,
        n: usize,
    ) -> Self {
        let mut t = RaoTable {
            omega: vec![],
            heave: vec![],
            pitch: vec![],
            roll: vec![],
            horizontal: vec![],
        };
        for i in 0..n {
            let w = lo + (hi - lo) * i as f64 / (n - 1) as f64;
            let [h, p, r] = closed_form_rao(hull, heading_deg, w);
            t.omega.push(w);
            t.heave.push(h);
            t.pitch.push(p);
            t.roll.push(r);
        }
        t
    }

    /// Reads a table from CSV with columns `omega_rad_s, heave_amp_m_m,
    /// heave_phase_deg, pitch_amp_deg_m, pitch_phase_deg, roll_amp_deg_m,
    /// roll_phase_deg` and, optionally, any of the pairs `surge_amp_m_m,
    /// surge_phase_deg`, `sway_amp_m_m, sway_phase_deg`, `yaw_amp_deg_m,
    /// yaw_phase_deg` (phase: response = amp·cos(ωt + ε + phase) for a wave
    /// a·cos(ωt + ε) at O; axes x aft, y starboard, z up).
    pub fn from_csv(path: &Path) -> Result<Self, InputErrors> {
        let err = |line: Option<usize>, field: &str, msg: String| {
            InputErrors(vec![InputError {
                file: path.to_path_buf(),
                line,
                column: None,
                field: field.into(),
                message: msg,
            }])
        };
        let bytes = crate::text::read_input(path)
            .map_err(|e| err(None, "(file)", format!("cannot read the RAO table: {e}")))?;
        let bytes = crate::text::utf8_text(bytes, path, "an RAO table is CSV text")?.into_bytes();
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(&bytes[..]);
        const COLS: [&str; 7] = [
            "omega_rad_s",
            "heave_amp_m_m",
            "heave_phase_deg",
            "pitch_amp_deg_m",
            "pitch_phase_deg",
            "roll_amp_deg_m",
            "roll_phase_deg",
        ];
        let headers = rdr
            .headers()
            .map_err(|e| err(Some(1), "(header)", e.to_string()))?
            .clone();
        let read: Vec<&str> = COLS
            .iter()
            .chain(HORIZONTAL_COLS.iter().flatten())
            .copied()
            .collect();
        if let Some(h) = super::twice_named(&headers, &read) {
            return Err(err(
                Some(1),
                h,
                "the column appears twice (which one to read?)".to_string(),
            ));
        }
        let idx: Vec<usize> = COLS
            .iter()
            .map(|c| {
                headers
                    .iter()
                    .position(|h| h == *c)
                    .ok_or_else(|| err(Some(1), c, format!("missing column `{c}`")))
            })
            .collect::<Result<_, _>>()?;
        // The optional pairs: (amplitude, phase) column indices, None if absent.
        let pos = |c: &str| headers.iter().position(|h| h == c);
        let mut extra = [[None; 2]; 3];
        for (k, [amp, ph]) in HORIZONTAL_COLS.iter().enumerate() {
            extra[k] = [pos(amp), pos(ph)];
            if extra[k][0].is_some() != extra[k][1].is_some() {
                let (have, lack) = if extra[k][0].is_some() {
                    (amp, ph)
                } else {
                    (ph, amp)
                };
                return Err(err(
                    Some(1),
                    lack,
                    format!("`{have}` needs `{lack}` beside it"),
                ));
            }
        }
        let has_horizontal = extra.iter().any(|e| e[0].is_some());
        let mut t = RaoTable {
            omega: vec![],
            heave: vec![],
            pitch: vec![],
            roll: vec![],
            horizontal: vec![],
        };
        let d2r = PI / 180.0;
        for rec in rdr.records() {
            let rec = rec.map_err(|e| err(None, "(row)", e.to_string()))?;
            let line = rec.position().map(|p| p.line() as usize);
            let mut vals = [0.0; 7];
            for (k, &c) in idx.iter().enumerate() {
                let s = rec.get(c).unwrap_or("");
                vals[k] = s
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| err(line, COLS[k], format!("`{s}` is not a finite number")))?;
            }
            if let Some(&prev) = t.omega.last()
                && vals[0] <= prev
            {
                return Err(err(line, "omega_rad_s", "must increase strictly".into()));
            }
            if vals[1] > 3.0 {
                return Err(err(
                    line,
                    "heave_amp_m_m",
                    format!(
                        "{} m/m: a ship's heave RAO is below about 2 m/m even at resonance \
                         (amplitudes in cm/m or ×10?)",
                        vals[1]
                    ),
                ));
            }
            if let Some(k) = [0, 1, 3, 5].into_iter().find(|&k| vals[k] < 0.0) {
                return Err(err(
                    line,
                    COLS[k],
                    format!(
                        "{} is negative: frequencies and amplitudes are ≥ 0 (a sign is a \
                         phase of 180°)",
                        vals[k]
                    ),
                ));
            }
            t.omega.push(vals[0]);
            t.heave.push(Complex::from_polar(vals[1], vals[2] * d2r));
            t.pitch
                .push(Complex::from_polar(vals[3] * d2r, vals[4] * d2r));
            t.roll
                .push(Complex::from_polar(vals[5] * d2r, vals[6] * d2r));
            if has_horizontal {
                let mut h = [Complex::new(0.0, 0.0); 3];
                for (k, e) in extra.iter().enumerate() {
                    let [Some(ia), Some(ip)] = *e else { continue };
                    let num = |i: usize, name: &str| {
                        let s = rec.get(i).unwrap_or("");
                        s.parse::<f64>()
                            .ok()
                            .filter(|x| x.is_finite())
                            .ok_or_else(|| err(line, name, format!("`{s}` is not a finite number")))
                    };
                    let amp = num(ia, HORIZONTAL_COLS[k][0])?;
                    if amp < 0.0 {
                        return Err(err(line, HORIZONTAL_COLS[k][0], "must be ≥ 0".into()));
                    }
                    let unit = if k == 2 { d2r } else { 1.0 };
                    h[k] = Complex::from_polar(amp * unit, num(ip, HORIZONTAL_COLS[k][1])? * d2r);
                }
                t.horizontal.push(h);
            }
        }
        if t.omega.len() < 2 {
            return Err(err(None, "(file)", "needs at least 2 rows".into()));
        }
        Ok(t)
    }

    /// Writes the table as CSV (the format [`RaoTable::from_csv`] reads). A phase
    /// is written 0 where its amplitude is 0 at the written precision (e.g. roll in
    /// head seas): there it is undefined, and the rounding noise's angle means nothing.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "omega_rad_s,heave_amp_m_m,heave_phase_deg,pitch_amp_deg_m,pitch_phase_deg,roll_amp_deg_m,roll_phase_deg",
        );
        for c in HORIZONTAL_COLS
            .iter()
            .filter(|_| !self.horizontal.is_empty())
        {
            s.push_str(&format!(",{},{}", c[0], c[1]));
        }
        s.push('\n');
        for i in 0..self.omega.len() {
            let (h, p, r) = (self.heave[i], self.pitch[i], self.roll[i]);
            s.push_str(&format!(
                "{:.4},{:.6},{:.3},{:.6},{:.3},{:.6},{:.3}",
                self.omega[i],
                h.norm(),
                phase_deg(h, h.norm()),
                p.norm().to_degrees(),
                phase_deg(p, p.norm().to_degrees()),
                r.norm().to_degrees(),
                phase_deg(r, r.norm().to_degrees())
            ));
            for (k, z) in self.horizontal.get(i).into_iter().flatten().enumerate() {
                let amp = if k == 2 {
                    z.norm().to_degrees()
                } else {
                    z.norm()
                };
                s.push_str(&format!(",{amp:.6},{:.3}", phase_deg(*z, amp)));
            }
            s.push('\n');
        }
        s
    }

    /// Linear interpolation of amplitude and (shortest-way) phase at ω of heave,
    /// pitch and roll; None outside the table.
    pub fn at(&self, omega: f64) -> Option<[Complex<f64>; 3]> {
        let (i, u) = self.bracket(omega)?;
        Some([
            lerp_polar(self.heave[i], self.heave[i + 1], u),
            lerp_polar(self.pitch[i], self.pitch[i + 1], u),
            lerp_polar(self.roll[i], self.roll[i + 1], u),
        ])
    }

    /// Surge, sway and yaw at ω as [`RaoTable::at`] interpolates; None outside
    /// the table or when it has none.
    pub fn horizontal_at(&self, omega: f64) -> Option<[Complex<f64>; 3]> {
        if self.horizontal.is_empty() {
            return None;
        }
        let (i, u) = self.bracket(omega)?;
        let (a, b) = (self.horizontal[i], self.horizontal[i + 1]);
        Some([0, 1, 2].map(|k| lerp_polar(a[k], b[k], u)))
    }

    /// The interval [ω_i, ω_i+1] holding ω and the fraction u along it.
    fn bracket(&self, omega: f64) -> Option<(usize, f64)> {
        let n = self.omega.len();
        if omega < self.omega[0] || omega > self.omega[n - 1] {
            return None;
        }
        let i = self.omega.partition_point(|&w| w <= omega).clamp(1, n - 1) - 1;
        Some((
            i,
            (omega - self.omega[i]) / (self.omega[i + 1] - self.omega[i]),
        ))
    }
}
