//! What the command-line verbs do, as library functions: each takes paths and
//! options and returns a report or an [`Error`] with its exit code.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::error::{Error, InputErrors, Result};
use crate::observe::{RunDir, Summary, TimeSeries, table2_markdown};
use crate::input::{Model, Scene, SpectrumKind};
use crate::env::sea::{IrregularSea, Spectrum, elevation_range, record_csv};
use crate::env::rao::RaoTable;
use crate::env::vessel::{ShipMotion, hull_of};

/// Validates a scene file and everything it refers to (records, RAO tables),
/// without running it.
pub fn check(path: &Path) -> Result<Scene> {
    // One read: the file's kind is told before it is parsed as a scene.
    let bytes = std::fs::read(path).map_err(|e| {
        InputErrors::single(path, "(file)", format!("cannot read the scene file: {e}"))
    })?;
    let text = crate::input::utf8_text(bytes, path, "a scene is TOML text")?;
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    if first.contains(',') && !first.contains('=') && !first.starts_with('[') {
        return Err(InputErrors::single(
            path,
            "(file)",
            "looks like a CSV table (a record or RAO table), not a scene; a scene names it \
             in sea.record, bare_line.record or vessel.rao_file",
        )
        .into());
    }
    if file_kind(&text) == FileKind::Sweep {
        return Err(InputErrors::single(
            path,
            "(file)",
            "is a sweep or study file, not a scene: run it with `ahcsim sweep` or \
             `ahcsim escape-study`",
        )
        .into());
    }
    let scene = Scene::from_toml_str(&text, path)?;
    // Statics, geometry, capacities, and the records and RAO tables read whole.
    crate::model::preflight::check(&scene, path, &text)?;
    Ok(scene)
}

/// What kind of input file a text is, by its top-level keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A scene (`model`, `[simulation]`).
    Scene,
    /// A sweep or escape-study file (`base`, `[[axis]]`).
    Sweep,
    /// Neither, or not TOML.
    Unknown,
}

/// The kind of an input file's text.
pub fn file_kind(text: &str) -> FileKind {
    match toml::from_str::<toml::Table>(text) {
        Ok(t) if t.contains_key("base") || t.contains_key("axis") => FileKind::Sweep,
        Ok(t) if t.contains_key("model") || t.contains_key("simulation") => FileKind::Scene,
        Ok(_) => FileKind::Unknown,
        // Not TOML this parser takes: tell by the top-level keys' lines.
        Err(_) => {
            let has = |k: &str| {
                text.lines().any(|l| {
                    let l = l.trim_start();
                    l.starts_with(k) && l[k.len()..].trim_start().starts_with(['=', ']'])
                })
            };
            if has("base") || text.contains("[[axis]]") {
                FileKind::Sweep
            } else {
                FileKind::Unknown
            }
        }
    }
}

/// Checks a scene, sweep or study file as `run`, `sweep` or `escape-study`
/// would before running anything (a sweep's every run), and says what it holds.
pub fn check_file(path: &Path) -> Result<String> {
    let kind = std::fs::read(path)
        .map(|b| file_kind(&String::from_utf8_lossy(&b)))
        .unwrap_or(FileKind::Unknown);
    if kind == FileKind::Sweep {
        let sw = crate::study::sweep::Sweep::load(path)?;
        crate::study::sweep::check_fresh_dir(&sw, &sw.out_dir(None))?;
        let contact = match sw.runs.first() {
            Some(r) => sw.scene(r)?.contact.is_some(),
            None => false,
        };
        if sw.spec.stop.is_some() && !contact {
            return Err(InputErrors::single(
                path,
                "stop",
                "a stopping rule is for `escape-study`, whose base needs [contact]: without the \
                 contact model no escape can happen",
            )
            .into());
        }
        let what = match (sw.spec.stop.is_some(), contact) {
            (true, _) => "escape study with a stopping rule",
            (false, true) => "sweep or escape study",
            (false, false) => "sweep; no [contact], so not an escape study",
        };
        return Ok(format!(
            "ok ({what} {}, {} runs checked)",
            sw.spec.name,
            sw.runs.len()
        ));
    }
    let scene = check(path)?;
    // The run folder the scene names, as `run` without `--out` checks it.
    let (dir, field) = scene.run_dir_from(None);
    crate::observe::check_out_dir(&dir, crate::observe::RUN_FILES)
        .map_err(|m| InputErrors::single(path, field, m))?;
    Ok(format!("ok ({}, {:?} model)", scene.name, scene.model))
}

/// The files a scene reads: motion records (sea or bare-line top) and RAO tables.
pub fn files_read(scene: &Scene) -> Vec<PathBuf> {
    [
        scene.sea.record.clone(),
        scene.vessel.rao_file.clone(),
        scene.bare_line.as_ref().and_then(|b| b.record.clone()),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// SHA-256 over the canonical scene (file paths left out) and the bytes of the
/// files it reads, so the hash does not depend on the working directory.
pub fn scene_hash(scene: &Scene) -> Result<String> {
    let files = files_read(scene);
    let mut canon = scene.clone();
    canon.sea.record = None;
    canon.vessel.rao_file = None;
    if let Some(b) = &mut canon.bare_line {
        b.record = None;
    }
    canon.output.dir = None;
    let mut h = Sha256::new();
    h.update(serde_json::to_vec(&canon).map_err(|e| Error::Other(e.to_string()))?);
    for f in files {
        h.update(std::fs::read(&f).map_err(|e| Error::io(&f, e))?);
    }
    Ok(format!("{:x}", h.finalize()))
}

/// What a finished (or stopped) run produced.
#[derive(Debug)]
pub struct RunReport {
    /// The run folder.
    pub dir: PathBuf,
    /// The summary written there.
    pub summary: Summary,
}

/// Runs a scene and writes its run folder (`out`, else the scene's `output.dir`,
/// else `runs/<name>`). A run that goes numerically unstable still writes what it
/// has, marked incomplete, and returns the error.
pub fn run(path: &Path, out: Option<&Path>, record: Option<&Path>) -> Result<RunReport> {
    let scene = check(path)?;
    let (dir, field) = scene.run_dir_from(out);
    crate::observe::check_out_dir(&dir, crate::observe::RUN_FILES)
        .map_err(|m| InputErrors::single(path, field, m))?;
    if let Some(r) = record {
        check_recording_path(r, &dir).map_err(|m| InputErrors::single(path, "--record", m))?;
    }
    run_scene(&scene, &dir, record)
}

/// A recording may go to a new path or replace an earlier `.rrd`, nothing else.
fn check_recording_path(p: &Path, run_dir: &Path) -> std::result::Result<(), String> {
    let parent = p
        .parent()
        .filter(|q| !q.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(format!("the folder {} does not exist", parent.display()));
    }
    let abs = |q: &Path| std::path::absolute(q).unwrap_or_else(|_| q.to_path_buf());
    if abs(parent).starts_with(abs(run_dir)) {
        return Err(format!(
            "`{}` is inside the run folder {}, which the run replaces; use output.record = true \
             for a recording there",
            p.display(),
            run_dir.display()
        ));
    }
    if p.extension().is_none_or(|e| e != "rrd") {
        return Err(format!(
            "`{}` does not end in .rrd; a rerun recording is written there",
            p.display()
        ));
    }
    match std::fs::symlink_metadata(p) {
        Ok(m) if !m.is_file() => Err(format!("`{}` exists and is not a file", p.display())),
        _ => Ok(()),
    }
}

/// Runs an already validated scene into `dir`. A rerun recording goes to `record`
/// if given, else to `dir/run.rrd` when the scene's `output.record` is set. The time
/// series streams into the run folder as the run goes.
pub fn run_scene(scene: &Scene, dir: &Path, record: Option<&Path>) -> Result<RunReport> {
    let motion = ShipMotion::from_scene(scene)?;
    let hash = scene_hash(scene)?;
    let run_dir = RunDir::create(dir)?;
    let rrd_path = match record {
        Some(p) => Some(p.to_path_buf()),
        None => scene.output.record.then(|| run_dir.path("run.rrd")),
    };
    let mut recorder = match &rrd_path {
        Some(p) => Some(crate::observe::recorder::Recorder::create(
            p,
            scene,
            &match scene.model {
                Model::Rigid => vec![],
                Model::Flexible => crate::rope::plan::segment_lengths(&scene.rope),
            },
            static_tensions(scene).1,
            scene.simulation.dt_s,
            scene.output.record_fps,
        )?),
        None => None,
    };
    let csv_path = run_dir.path("timeseries.csv");
    let (mut series, failure) = match scene.model {
        Model::Rigid => crate::model::rigid::run_streamed(scene, &motion, recorder.as_mut(), &csv_path),
        Model::Flexible => {
            crate::model::flexible::run_streamed(scene, &motion, recorder.as_mut(), &csv_path)
        }
    };
    if let Some(Error::Input(_) | Error::Io { .. }) = &failure {
        // Nothing ran: leave nothing behind.
        return Err(failure.expect("matched"));
    }
    series.flush()?;
    if let Some(r) = recorder {
        r.finish()?;
    }
    let summary = summarize(scene, &series, &hash, failure.as_ref());
    let md = table2_markdown(&summary);
    let json = serde_json::to_string_pretty(&summary).map_err(|e| Error::Other(e.to_string()))?;
    run_dir.commit(&[("summary.json", json + "\n"), ("summary.md", md)])?;
    match failure {
        Some(e) => Err(e),
        None => Ok(RunReport {
            dir: dir.to_path_buf(),
            summary,
        }),
    }
}

/// Static tension at the load and at the top of the wire (with its submerged
/// weight for the flexible rope).
pub fn static_tensions(scene: &Scene) -> (f64, f64) {
    let load = scene.load_submerged_weight_n();
    let top = match scene.model {
        Model::Rigid => load,
        Model::Flexible => crate::rope::static_top_tension_n(scene),
    };
    (load, top)
}

/// The summary of a run's series.
pub fn summarize(
    scene: &Scene,
    series: &TimeSeries,
    hash: &str,
    failure: Option<&Error>,
) -> Summary {
    let quantities = series.stats();
    let mut metrics = BTreeMap::new();
    let (load_static, top_static) = static_tensions(scene);
    metrics.insert("static_load_tension_n".into(), load_static);
    metrics.insert("static_top_tension_n".into(), top_static);
    if let Some(s) = series.slack() {
        metrics.insert(
            "slack_fraction".into(),
            s.slack_samples as f64 / s.samples.max(1) as f64,
        );
        metrics.insert("slack_events".into(), s.events as f64);
        metrics.insert("snap_peak_n".into(), s.snap_peak_n);
        if let Some(t) = quantities.get("rope_tension_n") {
            metrics.insert("dynamic_amplification_factor".into(), t.max / top_static);
        }
        // DNV-RP-H103 §4.7.2: slack when the hydrodynamic force exceeds 0.9 × the
        // static submerged weight, i.e. the load tension falls below 0.1 × static.
        metrics.insert(
            "dnv_slack_criterion_breached".into(),
            if s.min_load_tension_n < 0.1 * load_static {
                1.0
            } else {
                0.0
            },
        );
    }
    if let (Some(b), Some(l)) = (
        quantities.get("b_heave_m"),
        quantities.get("load_displacement_z_m"),
    ) && b.std > 0.0
    {
        metrics.insert("compensation_efficiency_std".into(), 1.0 - l.std / b.std);
        metrics.insert(
            "compensation_efficiency_range".into(),
            1.0 - (l.max - l.min) / (b.max - b.min),
        );
    }
    for (k, v) in &series.events {
        metrics.insert(k.clone(), *v);
    }
    let stopped_by_escape = series.events.get("stopped_by_escape") == Some(&1.0);
    Summary {
        ahcsim_version: env!("CARGO_PKG_VERSION").into(),
        scene_name: scene.name.clone(),
        scene_sha256: hash.into(),
        seed: scene.sea.seed,
        model: format!("{:?}", scene.model).to_lowercase(),
        status: if failure.is_some() {
            "incomplete".into()
        } else if stopped_by_escape {
            "stopped: sheave escape".into()
        } else {
            "complete".into()
        },
        error: failure.map(|e| e.to_string()),
        simulated_s: series.time_span(),
        samples: series.len(),
        metrics,
        quantities,
    }
}

/// Opens a recording in the rerun viewer (`rerun FILE`), which must be on PATH:
/// the PyPI package `rerun-sdk` at the version of the crate that wrote it.
pub fn replay(path: &Path) -> Result<()> {
    if !path.is_file() {
        return Err(InputErrors::single(path, "(file)", "no such recording").into());
    }
    match std::process::Command::new("rerun").arg(path).status() {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(Error::Other(format!("the rerun viewer exited with {s}"))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(Error::Other(format!(
            "the rerun viewer is not installed (no `rerun` on PATH). Install the version that \
             matches this build with: python3 -m pip install rerun-sdk=={}",
            RERUN_VERSION
        ))),
        Err(e) => Err(Error::Other(format!("cannot start the rerun viewer: {e}"))),
    }
}

/// The rerun SDK version this build writes (pinned in Cargo.toml).
pub const RERUN_VERSION: &str = "0.36.3";

/// The RAO table a scene's ship uses, as CSV (closed form unless the scene names a
/// table file).
pub fn rao_csv(path: &Path) -> Result<String> {
    let scene = Scene::load(path)?;
    let table = match &scene.vessel.rao_file {
        Some(p) => RaoTable::from_csv(p)?,
        None => RaoTable::closed_form(
            &hull_of(&scene),
            scene.sea.heading_deg,
            scene.sea.omega_min_rad_s,
            scene.sea.omega_max_rad_s,
            60,
        ),
    };
    Ok(table.to_csv())
}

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
        if errs.is_empty() {
            Ok(())
        } else {
            Err(InputErrors(errs))
        }
    }

    fn sea(&self) -> IrregularSea {
        let spectrum = match self.spectrum {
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
        };
        IrregularSea::synthesize(
            &spectrum,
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

/// Finds, among seeds `first..first+count`, the one whose record comes closest to
/// a target elevation range (sum of the two end errors).
pub fn search_seed(
    params: &RecordParams,
    target: (f64, f64),
    first: u64,
    count: u64,
) -> (u64, (f64, f64)) {
    let mut best = (first, (0.0, 0.0), f64::INFINITY);
    for seed in first..first + count {
        let p = RecordParams {
            seed,
            ..params.clone()
        };
        let r = p.range();
        let e = (r.0 - target.0).abs() + (r.1 - target.1).abs();
        if e < best.2 {
            best = (seed, r, e);
        }
    }
    (best.0, best.1)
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
    // Only a record (and parameters) this program wrote may be replaced.
    for p in [out.to_path_buf(), out.with_extension("meta.toml")] {
        if let Ok(old) = std::fs::read(&p) {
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
    let write = |p: &Path, s: &str| std::fs::write(p, s).map_err(|e| Error::io(p, e));
    write(out, &(header + &csv))?;
    write(&out.with_extension("meta.toml"), &meta)?;
    Ok(range)
}
