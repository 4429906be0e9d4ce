//! Reading and checking a sweep file, and building each run's scene.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::error::{Error, InputErrors, Result};
use crate::input::Scene;

use super::{RunPlan, Sweep, SweepSpec, sweep_err};

impl Sweep {
    /// Reads and checks a sweep file: every run's scene is built and validated now,
    /// so a bad value stops the sweep before anything runs.
    pub fn load(path: &Path) -> Result<Sweep> {
        let bytes = crate::text::read_input(path)
            .map_err(|e| sweep_err(path, "(file)", format!("cannot read the sweep file: {e}")))?;
        let text = crate::text::utf8_text(bytes, path, "a sweep file is TOML text")?;
        if crate::input::file_kind(&text) == crate::input::FileKind::Scene {
            return Err(sweep_err(
                path,
                "(file)",
                "is a scene file, not a sweep or study file: run it with `ahcsim run`",
            )
            .into());
        }
        let spec: SweepSpec = toml::from_str(&text)
            .map_err(|e| crate::input::source::type_errors::<SweepSpec>(&text, &e, path))?;
        if let Some(st) = &spec.stop {
            if !(st.interval_width > 0.0 && st.interval_width <= 1.0) {
                return Err(sweep_err(
                    path,
                    "stop.interval_width",
                    format!(
                        "{} is outside the allowed range: above 0, at most 1 (the 95 % \
                         interval's full width, as a probability)",
                        st.interval_width
                    ),
                )
                .into());
            }
            if st.batch == 0 {
                return Err(sweep_err(path, "stop.batch", "must be at least 1").into());
            }
        }
        let name_ok = !spec.name.is_empty()
            && spec.name.len() <= 100
            && !matches!(spec.name.as_str(), "." | "..")
            && spec
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if !name_ok {
            return Err(sweep_err(
                path,
                "name",
                format!(
                    "`{}` cannot name the sweep's folder: use 1–100 letters, digits, '-', '_' or \
                     '.' (not `.` or `..`)",
                    spec.name
                ),
            )
            .into());
        }
        if let Some(&s) = spec.seeds.iter().find(|&&s| s > i64::MAX as u64) {
            return Err(sweep_err(
                path,
                "seeds",
                format!("{s} is above 2^63 − 1, the largest seed a scene file can hold"),
            )
            .into());
        }
        for (i, s) in spec.seeds.iter().enumerate() {
            if spec.seeds[..i].contains(s) {
                return Err(sweep_err(
                    path,
                    "seeds",
                    format!("seed {s} is listed twice: the same run would count as two"),
                )
                .into());
            }
        }
        if let Some(st) = &spec.stop
            && st.batch >= spec.seeds.len()
            && spec.seeds.len() >= 2
        {
            return Err(sweep_err(
                path,
                "stop.batch",
                format!(
                    "{} seeds a batch runs all {} seeds at once, so the stopping rule never acts; \
                     use a smaller batch",
                    st.batch,
                    spec.seeds.len()
                ),
            )
            .into());
        }
        for (i, a) in spec.axes.iter().enumerate() {
            if a.field == "name" || a.field.starts_with("output") {
                return Err(sweep_err(
                    path,
                    "axis.field",
                    format!(
                        "`{}` is not used by a sweep's runs (they write only results.jsonl and \
                         the tables); sweep a physical field",
                        a.field
                    ),
                )
                .into());
            }
            for (k, v) in a.values.iter().enumerate() {
                // 9000 and 9000.0 are one value of a number field (integers
                // compared as integers, an integer and a float as numbers).
                let same = |u: &toml::Value| match (u, v) {
                    (toml::Value::Integer(i), toml::Value::Float(f))
                    | (toml::Value::Float(f), toml::Value::Integer(i)) => *i as f64 == *f,
                    _ => u == v,
                };
                if a.values[..k].iter().any(same) {
                    return Err(sweep_err(
                        path,
                        "axis.values",
                        format!(
                            "`{}` takes {v} twice: the same run would count as two",
                            a.field
                        ),
                    )
                    .into());
                }
            }
            if spec.axes[..i].iter().any(|b| b.field == a.field) {
                return Err(sweep_err(
                    path,
                    "axis.field",
                    format!(
                        "`{}` is swept by two axes; give each field one axis",
                        a.field
                    ),
                )
                .into());
            }
            let clash = match a.field.as_str() {
                "sea.seed" if !spec.seeds.is_empty() => Some("seeds"),
                "simulation.duration_s" if spec.duration_s.is_some() => Some("duration_s"),
                _ => None,
            };
            if let Some(key) = clash {
                return Err(sweep_err(
                    path,
                    "axis.field",
                    format!(
                        "`{}` is swept by an axis and set for every run by `{key}`; keep one",
                        a.field
                    ),
                )
                .into());
            }
        }
        // The sweep file's own field, checked as the scene's duration is.
        if let Some(d) = spec.duration_s
            && !(1e-3..=86_400.0).contains(&d)
        {
            return Err(sweep_err(
                path,
                "duration_s",
                format!(
                    "{} is outside 0.001 to 86400 s (simulation.duration_s's range): it sets \
                     every run's simulation.duration_s",
                    crate::input::number(d)
                ),
            )
            .into());
        }
        if spec.stop.is_some() && spec.seeds.len() < 2 {
            return Err(sweep_err(
                path,
                "seeds",
                "a stopping rule ([stop]) runs seeds in batches until the interval is narrow: \
                 give at least two seeds",
            )
            .into());
        }
        if spec.axes.iter().any(|a| a.values.is_empty()) {
            return Err(
                sweep_err(path, "axis.values", "every axis needs at least one value").into(),
            );
        }
        let base_path = path.parent().unwrap_or(Path::new(".")).join(&spec.base);
        let base_text = crate::text::read_input(&base_path)
            .and_then(|b| {
                String::from_utf8(b).map_err(|_| {
                    std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        "stream did not contain valid UTF-8",
                    )
                })
            })
            .map_err(|e| {
                sweep_err(
                    path,
                    "base",
                    format!("cannot read {}: {e}", base_path.display()),
                )
            })?;
        if crate::input::file_kind(&base_text) == crate::input::FileKind::Sweep {
            return Err(sweep_err(
                path,
                "base",
                format!(
                    "{} is a sweep file; the base of a sweep is a scene",
                    base_path.display()
                ),
            )
            .into());
        }
        // Seeds draw a spectrum's phases: any other sea is the same for every seed,
        // and its runs would count as independent trials.
        let source = toml::from_str::<toml::Table>(&base_text)
            .ok()
            .and_then(|t| t.get("sea")?.get("source")?.as_str().map(str::to_string));
        if !spec.seeds.is_empty()
            && !spec.axes.iter().any(|a| a.field == "sea.source")
            && source.as_deref() != Some("spectrum")
        {
            return Err(sweep_err(
                path,
                "seeds",
                format!(
                    "vary a spectrum sea's phases, but the base's sea is {}: every seed would \
                     give the same run",
                    source.map_or("a bare line's or calm".to_string(), |s| format!("\"{s}\""))
                ),
            )
            .into());
        }
        let mut runs = vec![];
        let seeds: Vec<Option<u64>> = if spec.seeds.is_empty() {
            vec![None]
        } else {
            spec.seeds.iter().map(|&s| Some(s)).collect()
        };
        let mut combos: Vec<Vec<(String, toml::Value)>> = vec![vec![]];
        for a in &spec.axes {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    a.values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((a.field.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        for params in combos {
            for &seed in &seeds {
                runs.push(RunPlan {
                    index: runs.len(),
                    params: params.clone(),
                    seed,
                });
            }
        }
        let mut sweep = Sweep {
            spec,
            path: path.to_path_buf(),
            base_text,
            base_path,
            sha256: String::new(),
            runs,
        };
        // The hash covers the sweep file, the base scene and every file a run
        // reads (records, RAO tables), so shards and resumed runs of a changed
        // input never mix.
        let mut h = Sha256::new();
        h.update(text.as_bytes());
        h.update(sweep.base_text.as_bytes());
        let mut files = std::collections::BTreeSet::new();
        // Every run's problems at once (those of the first MAX_BAD_RUNS runs
        // that have any), not the first run's alone.
        let (mut problems, mut bad) = (vec![], 0usize);
        for r in &sweep.runs {
            match sweep.scene(r) {
                Ok(scene) => files.extend(crate::input::files_read(&scene)),
                Err(Error::Input(e)) => {
                    bad += 1;
                    if bad <= MAX_BAD_RUNS {
                        problems.extend(e.0);
                    }
                }
                Err(e) => return Err(e),
            }
        }
        if bad > 0 {
            if bad > MAX_BAD_RUNS {
                problems.push(crate::error::InputError {
                    file: sweep.path.clone(),
                    line: None,
                    column: None,
                    field: "(runs)".into(),
                    message: format!(
                        "{} more of the {} runs have problems (the first {MAX_BAD_RUNS} are above)",
                        bad - MAX_BAD_RUNS,
                        sweep.runs.len()
                    ),
                });
            }
            return Err(InputErrors(problems).into());
        }
        for f in &files {
            h.update(f.to_string_lossy().as_bytes());
            h.update(std::fs::read(f).map_err(|e| Error::io(f, e))?);
        }
        sweep.sha256 = format!("{:x}", h.finalize());
        Ok(sweep)
    }

    /// The validated scene of one run.
    pub fn scene(&self, run: &RunPlan) -> Result<Scene> {
        let mut doc: toml::Table = toml::from_str(&self.base_text)
            .map_err(|e| sweep_err(&self.base_path, "(document)", e.message().to_string()))?;
        let mut set = |field: &str, value: toml::Value| -> std::result::Result<(), InputErrors> {
            let parts: Vec<&str> = field.split('.').collect();
            let mut t = &mut doc;
            for p in &parts[..parts.len() - 1] {
                t = t
                    .entry(p.to_string())
                    .or_insert_with(|| toml::Value::Table(Default::default()))
                    .as_table_mut()
                    .ok_or_else(|| {
                        sweep_err(
                            &self.path,
                            field,
                            format!("`{p}` is not a table in the base scene"),
                        )
                    })?;
            }
            t.insert(parts[parts.len() - 1].to_string(), value);
            Ok(())
        };
        for (f, v) in &run.params {
            set(f, v.clone())?;
        }
        if let Some(seed) = run.seed {
            set("sea.seed", toml::Value::Integer(seed as i64))?;
        }
        if let Some(d) = self.spec.duration_s {
            set("simulation.duration_s", toml::Value::Float(d))?;
        }
        let text = toml::to_string(&doc).map_err(|e| Error::Other(e.to_string()))?;
        // Errors in the scene name the sweep file and the run, with the scene's
        // field; errors in a record or table the scene reads name that file.
        let relabel = |e: InputErrors| -> Error {
            let label = run_label(run);
            InputErrors(
                e.0.into_iter()
                    .map(|mut x| {
                        if x.file == self.base_path {
                            x.file = self.path.clone();
                            x.line = None;
                            x.column = None;
                        }
                        x.message = format!("{} (run {}: {label})", x.message, run.index);
                        x
                    })
                    .collect(),
            )
            .into()
        };
        let scene = Scene::from_toml_str(&text, &self.base_path).map_err(relabel)?;
        match crate::model::preflight::command_line_run(&scene, &self.base_path) {
            Err(Error::Input(e)) => return Err(relabel(e)),
            r => r?,
        }
        let varied: Vec<&str> = self.spec.axes.iter().map(|a| a.field.as_str()).collect();
        match crate::model::preflight::check_varied(&scene, &self.base_path, &text, &varied) {
            Ok(_) => Ok(scene),
            Err(Error::Input(e)) => Err(relabel(e)),
            Err(e) => Err(e),
        }
    }

    /// The base scene's `[output]` fields a sweep's runs do not use (they write
    /// only results.jsonl, the tables and, with `keep_series`, each series), by
    /// name: a note to the user that these are not written.
    pub fn unused_output_fields(&self) -> Vec<String> {
        let Ok(doc) = toml::from_str::<toml::Table>(&self.base_text) else {
            return vec![];
        };
        match doc.get("output").and_then(|o| o.as_table()) {
            Some(t) => t
                .iter()
                .filter(|(k, v)| !(k.as_str() == "record" && v.as_bool() == Some(false)))
                .map(|(k, _)| format!("output.{k}"))
                .collect(),
            None => vec![],
        }
    }

    /// The field that named the output folder `dir`: the sweep file's `out` (or
    /// its default, `runs/sweeps/<name>`) or the command's `--out`.
    pub fn out_field(&self, dir: &Path) -> &'static str {
        if self.out_dir(None) == dir {
            "out"
        } else {
            "--out"
        }
    }

    /// The output folder.
    pub fn out_dir(&self, out: Option<&Path>) -> PathBuf {
        out.map(|p| p.components().collect())
            .or_else(|| self.spec.out.clone())
            .unwrap_or_else(|| PathBuf::from("runs/sweeps").join(&self.spec.name))
    }
}

/// The most runs whose problems a sweep's check lists one by one.
const MAX_BAD_RUNS: usize = 10;

fn run_label(run: &RunPlan) -> String {
    let mut parts: Vec<String> = run
        .params
        .iter()
        .map(|(f, v)| format!("{f} = {v}"))
        .collect();
    if let Some(s) = run.seed {
        parts.push(format!("seed = {s}"));
    }
    parts.join(", ")
}
