//! `run`: a scene run into its run folder.

use std::path::{Path, PathBuf};

use crate::env::vessel::ShipMotion;
use crate::error::{Error, InputErrors, Result};
use crate::input::{Model, Scene, scene_hash};
use crate::model::resolved::resolved_toml;
use crate::model::summary::{static_tensions, summarize};
use crate::observe::along_line::AlongLine;
use crate::observe::{RunDir, Summary, summary_markdown};

use super::check;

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
    run_with(path, out, record, false)
}

/// As [`run`]; with `progress`, a progress bar (simulated time, ETA) on stderr
/// while it runs if stderr is a terminal, nothing otherwise. The outputs are
/// the same either way.
pub fn run_with(
    path: &Path,
    out: Option<&Path>,
    record: Option<&Path>,
    progress: bool,
) -> Result<RunReport> {
    let scene = check(path)?;
    crate::model::preflight::command_line_run(&scene, path)?;
    let (dir, field) = scene.run_dir_from(out);
    crate::observe::check_out_dir(&dir, crate::observe::RUN_FILES)
        .map_err(|m| InputErrors::single(path, field, m))?;
    if let Some(r) = record {
        check_recording_path(r, &dir).map_err(|m| InputErrors::single(path, "--record", m))?;
    }
    run_scene_with(&scene, &dir, record, progress)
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
    if abs(p).starts_with(abs(run_dir)) {
        return Err(format!(
            "`{}` is the run folder {} or inside it, which the run replaces; use output.record = \
             true for a recording there",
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
        Ok(_) if !is_recording(p) => Err(format!(
            "`{}` exists and is not a rerun recording; give a new name (the file is left as it \
             is)",
            p.display()
        )),
        _ => Ok(()),
    }
}

/// Whether the file at `p` begins as a rerun recording does (its "RRF" magic).
pub(crate) fn is_recording(p: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 3];
    std::fs::File::open(p)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && &head == b"RRF"
}

/// Runs an already validated scene into `dir`. A rerun recording goes to `record`
/// if given, else to `dir/run.rrd` when the scene's `output.record` is set. The time
/// series streams into the run folder as the run goes.
pub fn run_scene(scene: &Scene, dir: &Path, record: Option<&Path>) -> Result<RunReport> {
    run_scene_with(scene, dir, record, false)
}

/// As [`run_scene`], with a progress bar as [`run_with`] describes.
pub fn run_scene_with(
    scene: &Scene,
    dir: &Path,
    record: Option<&Path>,
    progress: bool,
) -> Result<RunReport> {
    let motion = ShipMotion::from_scene(scene)?;
    let hash = scene_hash(scene)?;
    let resolved = resolved_toml(scene)?;
    let run_dir = RunDir::create(dir)?;
    let rrd_path = match record {
        Some(p) => Some(p.to_path_buf()),
        None => scene.output.record.then(|| run_dir.path("run.rrd")),
    };
    let mut recorder = match &rrd_path {
        Some(p) => Some(crate::observe::recorder::Recorder::create(
            p,
            &crate::model::lower::stage(scene),
            &match scene.model {
                Model::Rigid => vec![],
                Model::Flexible => {
                    crate::rope::plan::segment_lengths(&scene.rope.segments, scene.rope.length_m)
                }
            },
            static_tensions(scene).1,
            scene.simulation.dt_s,
            scene.output.record_fps,
        )?),
        None => None,
    };
    let format = scene.output.series_format;
    let csv_path = run_dir.path("timeseries.csv");
    let parquet_path = run_dir.path("timeseries.parquet");
    let meta = series_metadata(scene, &hash);
    let mut along = along_line(scene, &run_dir, &meta)?;
    let files = crate::model::run::SeriesFiles {
        csv: format.csv().then_some(csv_path.as_path()),
        parquet: format
            .parquet()
            .then(|| (parquet_path.as_path(), meta.clone())),
        along_line: along.as_mut(),
    };
    let (mut series, failure) =
        crate::model::run::simulate(scene, &motion, recorder.as_mut(), files, progress);
    if let Some(Error::Input(_) | Error::Io { .. }) = &failure {
        // Nothing ran: leave nothing behind.
        return Err(failure.expect("matched"));
    }
    series.flush()?;
    if let Some(r) = recorder {
        r.finish()?;
    }
    let mut summary = summarize(scene, &series, &hash, failure.as_ref());
    let mut end = vec![("status", summary.status.clone())];
    end.extend(summary.error.clone().map(|e| ("error", e)));
    series.finish_parquet(&end)?;
    if let Some(a) = along {
        summary.along_line = a.finish(&end)?;
        if let Some(env) = &summary.along_line {
            crate::observe::plot::tension_envelope(
                env,
                &scene.name,
                &run_dir.path("tension-envelope.png"),
            )?;
        }
    }
    let md = summary_markdown(&summary);
    let json = serde_json::to_string_pretty(&summary).map_err(|e| Error::Other(e.to_string()))?;
    run_dir.commit(&[
        ("summary.json", json + "\n"),
        ("summary.md", md),
        ("scene.resolved.toml", resolved),
    ])?;
    match failure {
        Some(e) => Err(e),
        None => Ok(RunReport {
            dir: dir.to_path_buf(),
            summary,
        }),
    }
}

/// The key-value metadata of a run's `timeseries.parquet` (besides `status` and
/// `error`, added when the run ends): what the summary says of the run.
fn series_metadata(scene: &Scene, hash: &str) -> Vec<(&'static str, String)> {
    vec![
        ("ahcsim_version", env!("CARGO_PKG_VERSION").to_string()),
        ("scene_name", scene.name.clone()),
        ("scene_sha256", hash.to_string()),
        ("seed", scene.sea.seed.to_string()),
        ("dt_s", format!("{}", scene.simulation.dt_s)),
        (
            "output_interval_s",
            format!("{}", scene.simulation.output_interval_s),
        ),
    ]
}

/// The along-line observer a scene asks for (`output.along_line_interval_s`),
/// writing into the run folder; None when not asked for.
fn along_line(
    scene: &Scene,
    run_dir: &RunDir,
    meta: &[(&'static str, String)],
) -> Result<Option<AlongLine>> {
    let Some(interval) = scene.output.along_line_interval_s else {
        return Ok(None);
    };
    let every = (interval / scene.simulation.dt_s).round() as u64;
    let w = scene.analysis_window();
    let parquet = run_dir.path("along_line.parquet");
    let time = crate::model::lower::run_shape(scene)
        .columns
        .iter()
        .position(|c| c.0 == "time_s")
        .unwrap_or(0);
    AlongLine::create(
        every,
        time,
        (w.start_s, w.end_s),
        &run_dir.path("along_line.csv"),
        scene
            .output
            .series_format
            .parquet()
            .then_some((parquet.as_path(), meta)),
    )
    .map(Some)
}
