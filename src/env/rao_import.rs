//! RAOs over several wave headings from other programs' files — WAMIT's motion
//! RAO file (`.4`) and an OrcaFlex-style table — converted to the axes and phase
//! of [`RaoTable`]. docs/vessel-data.md gives the formulas and their sources.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::Complex;

use super::rao::RaoTable;
use crate::error::{InputError, InputErrors};

/// RAOs of the six motions over frequency and wave heading, in ahcsim's axes
/// (x aft, y starboard, z up; rotations in rad per m of wave amplitude) and phase
/// (a lead on the wave crest at O, e^{iωt}).
#[derive(Debug, Clone, PartialEq)]
pub struct RaoSet {
    /// Headings (deg, in [0, 360), increasing; 180 = head seas).
    pub headings_deg: Vec<f64>,
    /// Frequencies (rad/s, increasing), the same at every heading.
    pub omega: Vec<f64>,
    /// `rao[h][i]`: [surge, sway, heave, roll, pitch, yaw] at heading h and ω_i.
    pub rao: Vec<Vec<[Complex<f64>; 6]>>,
}

/// Signs taking a motion from axes x forward, y port, z up (WAMIT, OrcaFlex)
/// to ahcsim's x aft, y starboard, z up: a half turn about z, which reverses
/// surge, sway, roll and pitch and keeps heave and yaw.
pub const AXIS_SIGNS: [f64; 6] = [-1.0, -1.0, 1.0, -1.0, -1.0, 1.0];

/// The OrcaFlex import header strings (Orcina, "Importing hydrodynamic data: RAO
/// table headers") of each motion's amplitude and phase, surge to yaw.
pub const ORCAFLEX_COLS: [[&str; 2]; 6] = [
    ["XA", "XP"],
    ["YA", "YP"],
    ["ZA", "ZP"],
    ["RXA", "RXP"],
    ["RYA", "RYP"],
    ["RZA", "RZP"],
];

/// One value read: its line, heading (deg, [0, 360)), ω (rad/s), and the
/// motions it gives (None: not in this row), already converted.
struct Row {
    line: usize,
    heading_deg: f64,
    omega: f64,
    values: [Option<Complex<f64>>; 6],
}

fn error(path: &Path, line: Option<usize>, field: &str, message: String) -> InputErrors {
    InputErrors(vec![InputError {
        file: path.to_path_buf(),
        line,
        column: None,
        field: field.into(),
        message,
    }])
}

/// A Fortran number (`0.1234E+01`, `0.1234D+01`), finite.
fn fortran_number(s: &str) -> Option<f64> {
    s.replace(['D', 'd'], "E")
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
}

/// The heading in [0, 360).
fn wrap_deg(h: f64) -> f64 {
    let w = h.rem_euclid(360.0);
    if w >= 360.0 - 1e-9 { 0.0 } else { w }
}

impl RaoSet {
    /// Reads WAMIT's motion RAO file (`.4`; lines `PER BETA I MOD PHA RE IM`,
    /// PER the period in s, BETA the heading in deg, I the mode 1–6), its values
    /// nondimensional by `ulen_m` (WAMIT's ULEN): surge, sway, heave per unit wave
    /// amplitude, roll, pitch, yaw in rad per (A/ULEN). Modes absent are 0.
    pub fn from_wamit(path: &Path, ulen_m: f64) -> Result<Self, InputErrors> {
        let text = read_text(path)?;
        let mut rows = vec![];
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let l = raw.trim();
            if l.is_empty() {
                continue;
            }
            let cols: Vec<&str> = l.split_whitespace().collect();
            let bad = |field: &str, msg: String| error(path, Some(line), field, msg);
            if cols.len() != 7 {
                return Err(bad(
                    "(row)",
                    format!(
                        "has {} columns; a WAMIT .4 line has 7: PER BETA I MOD PHA RE IM",
                        cols.len()
                    ),
                ));
            }
            let mut v = [0.0; 7];
            for (j, name) in ["PER", "BETA", "I", "MOD", "PHA", "RE", "IM"]
                .iter()
                .enumerate()
            {
                v[j] = fortran_number(cols[j])
                    .ok_or_else(|| bad(name, format!("`{}` is not a finite number", cols[j])))?;
            }
            if v[0] <= 0.0 {
                return Err(bad(
                    "PER",
                    format!(
                        "{} s: a motion RAO needs a period > 0 (PER = 0 and −1 are the \
                         infinite- and zero-frequency limits of the .1 file; periods, \
                         not frequencies: IPEROUT = 1)",
                        v[0]
                    ),
                ));
            }
            let mode = v[2] as usize;
            if v[2] != mode as f64 || !(1..=6).contains(&mode) {
                return Err(bad(
                    "I",
                    format!("mode {} is not 1–6 (one rigid body only)", v[2]),
                ));
            }
            let scale = if mode > 3 { 1.0 / ulen_m } else { 1.0 };
            let mut values = [None; 6];
            values[mode - 1] = Some(Complex::new(v[5], v[6]) * (scale * AXIS_SIGNS[mode - 1]));
            rows.push(Row {
                line,
                heading_deg: wrap_deg(v[1]),
                omega: 2.0 * PI / v[0],
                values,
            });
        }
        Self::from_rows(path, rows)
    }

    /// Reads an OrcaFlex-style table: CSV with a header naming `heading_deg`
    /// (OrcaFlex's vessel-relative wave direction: 0 = waves towards the bow,
    /// 180 = head seas), one of `WP` (period, s), `WFR` (rad/s), `WFH` (Hz), and
    /// amplitude/phase pairs of OrcaFlex's header strings (`XA, XP` … `RZA,
    /// RZP`; a pair absent is 0). Amplitudes in m/m and deg/m, phases a lag in
    /// degrees on the wave crest at the RAO origin, axes x forward, y port, z up:
    /// OrcaFlex's own conventions.
    pub fn from_orcaflex(path: &Path) -> Result<Self, InputErrors> {
        let text = read_text(path)?;
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let headers = rdr
            .headers()
            .map_err(|e| error(path, Some(1), "(header)", e.to_string()))?
            .clone();
        let pos = |c: &str| headers.iter().position(|h| h == c);
        let heading = pos("heading_deg")
            .ok_or_else(|| error(path, Some(1), "heading_deg", "missing column".into()))?;
        let freq = [("WP", 0), ("WFR", 1), ("WFH", 2)]
            .into_iter()
            .find_map(|(c, kind)| pos(c).map(|i| (c, i, kind)))
            .ok_or_else(|| {
                error(
                    path,
                    Some(1),
                    "WP",
                    "missing column: the period `WP` (s) or a frequency `WFR` (rad/s) or \
                     `WFH` (Hz)"
                        .into(),
                )
            })?;
        let mut pairs = [None; 6];
        for (j, [a, p]) in ORCAFLEX_COLS.iter().enumerate() {
            pairs[j] = match (pos(a), pos(p)) {
                (Some(ia), Some(ip)) => Some((ia, ip)),
                (None, None) => None,
                (Some(_), None) => {
                    return Err(error(path, Some(1), p, format!("`{a}` needs `{p}`")));
                }
                (None, Some(_)) => {
                    return Err(error(path, Some(1), a, format!("`{p}` needs `{a}`")));
                }
            };
        }
        if pairs.iter().all(Option::is_none) {
            return Err(error(
                path,
                Some(1),
                "(header)",
                "no motion columns: give amplitude/phase pairs such as `ZA, ZP`".into(),
            ));
        }
        let mut rows = vec![];
        for rec in rdr.records() {
            let rec = rec.map_err(|e| error(path, None, "(row)", e.to_string()))?;
            let line = rec.position().map_or(0, |p| p.line() as usize);
            let num = |i: usize, name: &str| {
                let s = rec.get(i).unwrap_or("");
                s.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        error(
                            path,
                            Some(line),
                            name,
                            format!("`{s}` is not a finite number"),
                        )
                    })
            };
            let f = num(freq.1, freq.0)?;
            if f <= 0.0 {
                return Err(error(path, Some(line), freq.0, format!("{f}: must be > 0")));
            }
            let omega = [2.0 * PI / f, f, 2.0 * PI * f][freq.2];
            let mut values = [None; 6];
            for (j, pair) in pairs.iter().enumerate() {
                let Some((ia, ip)) = *pair else { continue };
                let amp = num(ia, ORCAFLEX_COLS[j][0])?;
                if amp < 0.0 {
                    return Err(error(
                        path,
                        Some(line),
                        ORCAFLEX_COLS[j][0],
                        format!("{amp}: an amplitude must be ≥ 0"),
                    ));
                }
                let unit = if j > 2 { PI / 180.0 } else { 1.0 };
                let lag = num(ip, ORCAFLEX_COLS[j][1])?.to_radians();
                values[j] = Some(Complex::from_polar(amp * unit, -lag) * AXIS_SIGNS[j]);
            }
            rows.push(Row {
                line,
                heading_deg: wrap_deg(num(heading, "heading_deg")?),
                omega,
                values,
            });
        }
        Self::from_rows(path, rows)
    }

    /// The grid the rows fill: every heading at every frequency, each motion
    /// given at most once (a heading given as both 0° and 360° must agree).
    fn from_rows(path: &Path, rows: Vec<Row>) -> Result<Self, InputErrors> {
        let mut headings: Vec<f64> = rows.iter().map(|r| r.heading_deg).collect();
        headings.sort_by(f64::total_cmp);
        headings.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
        let mut omega: Vec<f64> = rows.iter().map(|r| r.omega).collect();
        omega.sort_by(f64::total_cmp);
        omega.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
        if omega.len() < 2 {
            return Err(error(
                path,
                None,
                "(file)",
                "needs at least 2 frequencies".into(),
            ));
        }
        let zero = Complex::new(0.0, 0.0);
        let mut rao = vec![vec![[zero; 6]; omega.len()]; headings.len()];
        let mut given = vec![vec![[false; 6]; omega.len()]; headings.len()];
        let find = |v: &[f64], x: f64, tol: f64| v.iter().position(|y| (y - x).abs() <= tol);
        for r in &rows {
            let h = find(&headings, r.heading_deg, 1e-6).expect("listed");
            let w = find(&omega, r.omega, 1e-9 * r.omega).expect("listed");
            for (j, v) in r.values.iter().enumerate() {
                let Some(v) = *v else { continue };
                if given[h][w][j] {
                    let old = rao[h][w][j];
                    if (old - v).norm() > 1e-9 * old.norm().max(v.norm()) {
                        return Err(error(
                            path,
                            Some(r.line),
                            "(row)",
                            format!(
                                "motion {} at heading {}° and {:.6} rad/s is given twice, \
                                 differently",
                                j + 1,
                                r.heading_deg,
                                r.omega
                            ),
                        ));
                    }
                }
                if j == 2 && v.norm() > 3.0 {
                    return Err(error(
                        path,
                        Some(r.line),
                        "(row)",
                        format!(
                            "heave RAO {} m/m: a ship's heave RAO is below about 2 m/m even \
                             at resonance (wrong file, or not per unit amplitude?)",
                            v.norm()
                        ),
                    ));
                }
                rao[h][w][j] = v;
                given[h][w][j] = true;
            }
        }
        for (h, hd) in headings.iter().enumerate() {
            if let Some(w) = given[h].iter().position(|g| !g.iter().any(|&x| x)) {
                return Err(error(
                    path,
                    None,
                    "(file)",
                    format!(
                        "heading {hd}° has no values at {:.6} rad/s (T = {:.4} s); every \
                         heading needs the same frequencies",
                        omega[w],
                        2.0 * PI / omega[w]
                    ),
                ));
            }
        }
        // A motion the file gives somewhere it gives everywhere (a mode absent
        // from the whole file is 0; a line missing here and there is refused).
        const MOTIONS: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
        for j in 0..6 {
            if !given.iter().flatten().any(|g| g[j]) {
                continue;
            }
            for (h, hd) in headings.iter().enumerate() {
                if let Some(w) = given[h].iter().position(|g| !g[j]) {
                    return Err(error(
                        path,
                        None,
                        "(file)",
                        format!(
                            "{} (mode {}) is missing at heading {hd}° and {:.6} rad/s (T = \
                             {:.4} s) but given elsewhere; a motion is given at every heading \
                             and frequency, or nowhere (then 0)",
                            MOTIONS[j],
                            j + 1,
                            omega[w],
                            2.0 * PI / omega[w]
                        ),
                    ));
                }
            }
        }
        Ok(RaoSet {
            headings_deg: headings,
            omega,
            rao,
        })
    }

    /// The table at wave heading `heading_deg` (180 = head seas): at a tabulated
    /// heading its values; between two, the linear interpolation of each
    /// complex RAO (real and imaginary parts) between the two nearest, round
    /// through 360° when the table goes round the circle (its gap from last to
    /// first heading no wider than its widest other gap). Errors outside a table
    /// that does not.
    pub fn at_heading(&self, heading_deg: f64) -> Result<RaoTable, String> {
        let b = wrap_deg(heading_deg);
        let hs = &self.headings_deg;
        let n = hs.len();
        let near = |x: f64, y: f64| {
            let d = (x - y).rem_euclid(360.0);
            d.min(360.0 - d) < 1e-6
        };
        let column: Vec<[Complex<f64>; 6]> = if let Some(h) = hs.iter().position(|&h| near(h, b)) {
            self.rao[h].clone()
        } else {
            let widest = hs.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
            let wrap_gap = hs[0] + 360.0 - hs[n - 1];
            let (i, j, lo, span) = match hs.iter().position(|&h| h > b) {
                Some(j) if j > 0 => (j - 1, j, hs[j - 1], hs[j] - hs[j - 1]),
                _ if n > 1 && wrap_gap <= widest + 1e-9 => (n - 1, 0, hs[n - 1], wrap_gap),
                _ => {
                    return Err(format!(
                        "the sea's heading {heading_deg}° is outside the RAO table's \
                         headings {}–{}°, which do not go round the circle",
                        hs[0],
                        hs[n - 1]
                    ));
                }
            };
            let u = (b - lo).rem_euclid(360.0) / span;
            (self.rao[i].iter().zip(&self.rao[j]))
                .map(|(a, c)| [0, 1, 2, 3, 4, 5].map(|k| a[k] + (c[k] - a[k]) * u))
                .collect()
        };
        let pick = |k: usize| column.iter().map(|c| c[k]).collect::<Vec<_>>();
        let moves = column
            .iter()
            .any(|c| [0, 1, 5].iter().any(|&k| c[k].norm() > 0.0));
        Ok(RaoTable {
            omega: self.omega.clone(),
            heave: pick(2),
            pitch: pick(4),
            roll: pick(3),
            horizontal: if moves {
                column.iter().map(|c| [c[0], c[1], c[5]]).collect()
            } else {
                vec![]
            },
        })
    }
}

fn read_text(path: &Path) -> Result<String, InputErrors> {
    let bytes = crate::text::read_input(path).map_err(|e| {
        error(
            path,
            None,
            "(file)",
            format!("cannot read the RAO file: {e}"),
        )
    })?;
    crate::text::utf8_text(bytes, path, "an RAO file is text")
}
