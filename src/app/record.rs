//! `sea-record`: synthesized elevation records and their parameters.

use std::path::Path;

use crate::env::sea::{IrregularSea, Spectrum, elevation_range, record_csv};
use crate::error::{Error, InputErrors, Result};
use crate::input::SpectrumKind;

/// Parameters of a synthesized elevation record.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RecordParams {
    /// Spectrum.
    pub spectrum: SpectrumKind,
    /// Significant wave height.
    pub hs_m: f64,
    /// Peak period (JONSWAP).
    pub tp_s: Option<f64>,
    /// Gravity in Eq 2.
    pub gravity_m_s2: f64,
    /// Band.
    pub omega_min_rad_s: f64,
    /// Band.
    pub omega_max_rad_s: f64,
    /// Components.
    pub components: usize,
    /// Frequency jitter.
    pub jitter: bool,
    /// Seed.
    pub seed: u64,
    /// Record length.
    pub duration_s: f64,
    /// Sample interval.
    pub dt_s: f64,
}

impl RecordParams {
    /// Checks the parameters as a scene's sea is checked; errors name the option
    /// and the output file.
    pub fn validate(&self, out: &Path) -> std::result::Result<(), InputErrors> {
        let mut errs = vec![];
        let mut bad = |field: &str, msg: String| {
            errs.push(crate::error::InputError {
                file: out.to_path_buf(),
                line: None,
                column: None,
                field: field.into(),
                message: msg,
            })
        };
        let range = |x: f64, lo: f64, hi: f64| x.is_finite() && x >= lo && x <= hi;
        if !range(self.hs_m, 0.01, 20.0) {
            bad("--hs", format!("{} is outside 0.01 to 20 m", self.hs_m));
        }
        if !range(self.gravity_m_s2, 9.7, 9.9) {
            bad(
                "--gravity",
                format!("{} is outside 9.7 to 9.9 m/s²", self.gravity_m_s2),
            );
        }
        if !range(self.omega_min_rad_s, 0.01, 10.0)
            || !range(self.omega_max_rad_s, 0.02, 20.0)
            || self.omega_max_rad_s <= self.omega_min_rad_s
        {
            bad(
                "--omega-max",
                format!(
                    "the band {}–{} rad/s must be increasing, within 0.01–20 rad/s",
                    self.omega_min_rad_s, self.omega_max_rad_s
                ),
            );
        }
        if self.components < crate::model::preflight::MIN_COMPONENTS || self.components > 100_000 {
            bad(
                "--components",
                format!(
                    "{} is outside {} to 100000",
                    self.components,
                    crate::model::preflight::MIN_COMPONENTS
                ),
            );
        }
        if !range(self.dt_s, 1e-3, crate::env::sea::MAX_RECORD_STEP_S) {
            bad(
                "--dt",
                format!(
                    "{} is outside 0.001 to {} s",
                    self.dt_s,
                    crate::env::sea::MAX_RECORD_STEP_S
                ),
            );
        }
        // Sampled at dt, a component above the Nyquist frequency π/dt is aliased
        // onto a lower one: the record would not be the spectrum asked for.
        let nyquist = std::f64::consts::PI / self.dt_s;
        if range(self.dt_s, 1e-3, crate::env::sea::MAX_RECORD_STEP_S)
            && self.omega_max_rad_s > nyquist
        {
            bad(
                "--omega-max",
                format!(
                    "{} rad/s is above the Nyquist frequency of --dt = {} s (π/dt = {nyquist:.3} \
                     rad/s): those components would be aliased onto lower ones; lower \
                     --omega-max or --dt",
                    self.omega_max_rad_s, self.dt_s
                ),
            );
        }
        if !range(self.duration_s, 1.0, 86_400.0) {
            bad(
                "--duration",
                format!("{} is outside 1 to 86400 s", self.duration_s),
            );
        }
        match (self.spectrum, self.tp_s) {
            (SpectrumKind::PiersonMoskowitz, Some(_)) => bad(
                "--tp",
                "the paper's P–M (Eq 2) has its peak fixed by Hs; use --spectrum jonswap to set \
                 the peak period"
                    .into(),
            ),
            (SpectrumKind::Jonswap, None) => bad(
                "--tp",
                "is required with --spectrum jonswap (its peak period; the P–M default \
                 --spectrum pm takes it from Hs)"
                    .into(),
            ),
            (SpectrumKind::Jonswap, Some(tp)) if !range(tp, 1.0, 30.0) => {
                bad("--tp", format!("{tp} is outside 1 to 30 s"))
            }
            (SpectrumKind::Jonswap, Some(tp)) if self.hs_m.is_finite() => {
                let steep = std::f64::consts::TAU * self.hs_m / (self.gravity_m_s2 * tp * tp);
                if steep > crate::model::preflight::limiting_steepness(tp) {
                    bad(
                        "--tp",
                        format!(
                            "{tp} s with Hs {} m is steeper than waves stand (DNV-RP-C205 \
                             §3.5.5.4)",
                            self.hs_m
                        ),
                    )
                }
            }
            _ => {}
        }
        // The band must hold the spectrum, as a scene's sea.omega_* must: else the
        // record's Hs is not --hs (with the default band, above about 15 m).
        if errs.is_empty()
            && let Some((below, why)) = crate::model::preflight::band_shortfall(
                &self.spectrum(),
                self.omega_min_rad_s,
                self.omega_max_rad_s,
            )
        {
            let field = if below { "--omega-min" } else { "--omega-max" };
            errs.push(crate::error::InputError {
                file: out.to_path_buf(),
                line: None,
                column: None,
                field: field.into(),
                message: why,
            });
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(InputErrors(errs))
        }
    }

    fn spectrum(&self) -> Spectrum {
        match self.spectrum {
            SpectrumKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz {
                hs_m: self.hs_m,
                g: self.gravity_m_s2,
            },
            SpectrumKind::Jonswap => {
                let tp = self
                    .tp_s
                    .unwrap_or_else(|| crate::env::sea::pm_peak_period(self.hs_m));
                Spectrum::Jonswap {
                    hs_m: self.hs_m,
                    tp_s: tp,
                    gamma: crate::env::sea::dnv_gamma(self.hs_m, tp),
                }
            }
        }
    }

    fn sea(&self) -> IrregularSea {
        IrregularSea::synthesize(
            &self.spectrum(),
            self.omega_min_rad_s,
            self.omega_max_rad_s,
            self.components,
            self.seed,
            self.jitter,
        )
    }

    /// The record's CSV text.
    pub fn csv(&self) -> String {
        record_csv(&self.sea(), self.duration_s, self.dt_s)
    }

    /// The record's elevation range.
    pub fn range(&self) -> (f64, f64) {
        elevation_range(&self.sea(), self.duration_s, self.dt_s)
    }
}

/// The seed in `first..first + count` whose record's elevation range is nearest
/// `target` (min, max), and that range; a progress bar on a terminal, and
/// Ctrl-C stops the search with nothing written.
pub fn search_seed(
    params: &RecordParams,
    target: (f64, f64),
    first: u64,
    count: u64,
) -> Result<(u64, (f64, f64))> {
    let bar = crate::observe::progress_bar(count, "{bar:30} {pos}/{len} seeds, ETA {eta}");
    let mut best = (first, (0.0, 0.0), f64::INFINITY);
    for seed in first..first + count {
        if crate::error::stop_requested() {
            bar.abandon();
            return Err(Error::Stopped {
                what: format!(
                    "the seed search stopped before seed {seed} ({} of {count} tried); nothing \
                     was written",
                    seed - first
                ),
            });
        }
        let p = RecordParams {
            seed,
            ..params.clone()
        };
        let r = p.range();
        let e = (r.0 - target.0).abs() + (r.1 - target.1).abs();
        if e < best.2 {
            best = (seed, r, e);
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok((best.0, best.1))
}

/// Writes a record CSV and, beside it, `<stem>.meta.toml` with the parameters
/// that regenerate it and its measured range.
pub fn write_record(
    params: &RecordParams,
    out: &Path,
    target: Option<(f64, f64)>,
) -> Result<(f64, f64)> {
    let csv = params.csv();
    let range = params.range();
    let mut meta = toml::to_string(params).map_err(|e| Error::Other(e.to_string()))?;
    meta.push_str(&format!(
        "\n# Measured on the written samples:\nmin_elevation_m = {:.4}\nmax_elevation_m = {:.4}\n",
        range.0, range.1
    ));
    if let Some((lo, hi)) = target {
        meta.push_str(&format!(
            "target_min_elevation_m = {lo}\ntarget_max_elevation_m = {hi}\n"
        ));
    }
    let header = format!(
        "# Synthesized by ahcsim {} (not measured): see {} for the parameters.\n",
        env!("CARGO_PKG_VERSION"),
        out.with_extension("meta.toml")
            .file_name()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default()
    );
    check_record_out(out)?;
    let write = |p: &Path, s: &str| std::fs::write(p, s).map_err(|e| Error::io(p, e));
    write(out, &(header + &csv))?;
    write(&out.with_extension("meta.toml"), &meta)?;
    Ok(range)
}

/// Whether `out` (and `<stem>.meta.toml` beside it) may be written as a record:
/// in an existing folder, not a folder or device, and new or a record this
/// program wrote. Checked before any work.
pub fn check_record_out(out: &Path) -> Result<()> {
    crate::observe::check_parent_dir(out, "--out")?;
    // Only a record (and parameters) this program wrote may be replaced.
    for p in [out.to_path_buf(), out.with_extension("meta.toml")] {
        if p.is_dir() {
            return Err(InputErrors::single(
                &p,
                "--out",
                "is a folder; give the record's file name (e.g. sea.csv)",
            )
            .into());
        }
        if p.exists() && !p.is_file() {
            return Err(InputErrors::single(
                &p,
                "--out",
                "is not a regular file (a device or a pipe); give the record's file name",
            )
            .into());
        }
        if let Ok(old) = crate::text::read_input(&p) {
            let ours = if p == out {
                old.starts_with(b"# Synthesized by ahcsim")
            } else {
                String::from_utf8_lossy(&old).contains("\n# Measured on the written samples:")
            };
            if !ours {
                return Err(InputErrors::single(
                    &p,
                    "--out",
                    "exists and was not written by `ahcsim sea-record`; give a new name (the file \
                     is left as it is)",
                )
                .into());
            }
        }
    }
    Ok(())
}
