//! The run folder: checked before a run, written completely or not at all.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The files a run folder holds: nothing else is ever replaced.
pub const RUN_FILES: &[&str] = &[
    "timeseries.csv",
    "timeseries.parquet",
    "summary.json",
    "summary.md",
    "scene.resolved.toml",
    "run.rrd",
    "time_histories.png",
    "along_line.csv",
    "along_line.parquet",
    "tension-envelope.png",
];

/// Whether `dir` may be written as an output folder holding `files`: it does not
/// exist, or it is a folder holding nothing but such files (an earlier output
/// of this program); `sub/*.ext` names a subfolder holding only such files. Refuses, with the reason, a path that is a file, the
/// working folder or one of its parents, a folder that holds anything else, or
/// a path whose last part cannot name a folder (`.`, `..`, empty).
pub fn check_out_dir(dir: &Path, files: &[&str]) -> std::result::Result<(), String> {
    let last = dir.components().next_back();
    if !matches!(last, Some(std::path::Component::Normal(_))) {
        return Err(format!(
            "`{}` does not name a folder of its own; give a new folder's name",
            dir.display()
        ));
    }
    if let Some(name) = dir.file_name()
        && name.len() > 200
    {
        return Err(format!(
            "the folder name is {} bytes long (at most 200)",
            name.len()
        ));
    }
    let text = dir.to_string_lossy();
    if text.contains('\\') {
        return Err(format!(
            "`{text}` holds a backslash: paths here are written with `/`"
        ));
    }
    if text.starts_with('~') {
        return Err(format!(
            "`{text}` starts with `~`, which only a shell expands; write the folder out"
        ));
    }
    let mut up = dir.parent();
    while let Some(a) = up {
        if a.as_os_str().is_empty() {
            break;
        }
        if a.exists() {
            if !a.is_dir() {
                return Err(format!(
                    "`{}` is a file, so no folder can be made under it",
                    a.display()
                ));
            }
            break;
        }
        up = a.parent();
    }
    if let (Ok(cwd), Ok(abs)) = (std::env::current_dir(), std::fs::canonicalize(dir))
        && cwd.starts_with(&abs)
    {
        return Err(format!(
            "`{}` is the working folder or one of its parents; give a new folder's name",
            dir.display()
        ));
    }
    match std::fs::symlink_metadata(dir) {
        Err(_) => Ok(()),
        Ok(m) if m.file_type().is_symlink() => Err(format!(
            "`{}` is a symbolic link; give the folder it names, or a new folder's name (the \
             link is left as it is)",
            dir.display()
        )),
        Ok(m) if !m.is_dir() => Err(format!(
            "`{}` is an existing file, not an output folder; give a folder's name (the file \
             is left as it is)",
            dir.display()
        )),
        Ok(_) => {
            let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let mut foreign = vec![];
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                let matches = |f: &str, name: &str| {
                    f.strip_prefix("*.")
                        .map_or(f == name, |ext| name.ends_with(&format!(".{ext}")))
                };
                let is_file = e.file_type().is_ok_and(|t| t.is_file());
                let known = if is_file {
                    files.iter().any(|f| matches(f, &name))
                } else {
                    // A subfolder of ours: only files its pattern names.
                    let pats: Vec<&str> = files
                        .iter()
                        .filter_map(|f| f.strip_prefix(&format!("{name}/")))
                        .collect();
                    e.file_type().is_ok_and(|t| t.is_dir())
                        && !pats.is_empty()
                        && std::fs::read_dir(e.path()).is_ok_and(|rd| {
                            rd.flatten().all(|s| {
                                let n = s.file_name().to_string_lossy().to_string();
                                s.file_type().is_ok_and(|t| t.is_file())
                                    && pats.iter().any(|p| matches(p, &n))
                            })
                        })
                };
                if !known {
                    foreign.push(name);
                }
            }
            if foreign.is_empty() {
                earlier_output(dir, files)
            } else {
                foreign.sort();
                Err(format!(
                    "`{}` holds files other than this command's outputs ({}{}); they would \
                     be replaced: give another folder, or move them away",
                    dir.display(),
                    foreign[..foreign.len().min(3)].join(", "),
                    if foreign.len() > 3 { ", …" } else { "" }
                ))
            }
        }
    }
}

/// Whether the folder `dir`, holding only names of `files`, is an earlier output
/// of this program: a run's `summary.json` naming its version and scene hash, or a
/// sweep's `results.jsonl`, empty (a shard with no runs, a sweep stopped before
/// its first result) or with a line naming its sweep's hash among its first MiB
/// (or begun as one, cut short by a kill). A user's own `timeseries.csv` or
/// `summary.md` is refused, not replaced.
fn earlier_output(dir: &Path, files: &[&str]) -> std::result::Result<(), String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    if names.is_empty() {
        return Ok(());
    }
    let (marker, keys): (&str, &[&str]) = if files.contains(&"summary.json") {
        ("summary.json", &["ahcsim_version", "scene_sha256"])
    } else {
        ("results.jsonl", &["sweep_sha256"])
    };
    let path = dir.join(marker);
    let has_keys = |json: &str| {
        serde_json::from_str::<serde_json::Value>(json).is_ok_and(|v| {
            keys.iter()
                .all(|k| v.get(*k).is_some_and(serde_json::Value::is_string))
        })
    };
    let ok = match std::fs::File::open(&path) {
        Err(_) => false,
        Ok(f) => {
            use std::io::Read;
            let mut head = vec![];
            f.take(1 << 20)
                .read_to_end(&mut head)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            let text = String::from_utf8_lossy(&head);
            if marker == "summary.json" {
                has_keys(&text)
            } else {
                text.is_empty() || text.lines().any(has_keys) || begun_as_a_result(&text)
            }
        }
    };
    if ok {
        return Ok(());
    }
    names.sort();
    Err(format!(
        "`{}` holds {}{} but no {marker} of an ahcsim output (naming its {}): they may be \
         yours and would be replaced; give another folder, or move them away",
        dir.display(),
        names[..names.len().min(3)].join(", "),
        if names.len() > 3 { ", …" } else { "" },
        keys.join(" and ")
    ))
}

/// Whether `dir` is an output folder this program wrote: a run's (its
/// summary.json) or a sweep's or study's (its results.jsonl).
pub fn is_ahcsim_output(dir: &Path) -> bool {
    dir.is_dir()
        && std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some())
        && (earlier_output(dir, &["summary.json"]).is_ok()
            || earlier_output(dir, &["results.jsonl"]).is_ok())
}

/// Whether two paths name one file or folder (after links and `..`; as
/// written where either is not there).
pub fn same_path(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// That the folder `out` is to be written in exists: an input error on
/// `field` if not, before any work.
pub fn check_parent_dir(out: &Path, field: &str) -> Result<()> {
    match out.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) if !dir.is_dir() => Err(crate::error::InputErrors::single(
            out,
            field,
            format!(
                "its folder `{}` does not exist; create it first",
                dir.display()
            ),
        )
        .into()),
        _ => Ok(()),
    }
}

/// Writes `bytes` to `path` through a hidden file beside it, renamed onto it
/// when written whole: a failure leaves neither a half file nor the hidden one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().to_string());
    let tmp = path.with_file_name(format!(".{name}.partial"));
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Error::io(path, e)
        })
}

/// Whether `text` begins as a sweep's result line does (`{"run":N,"sweep_sha256":"`),
/// however far it got.
fn begun_as_a_result(text: &str) -> bool {
    let Some(rest) = text.strip_prefix("{\"run\":") else {
        return false;
    };
    let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
    let tail = "\"sweep_sha256\":\"";
    let after = &rest[digits..];
    digits > 0
        && after
            .strip_prefix(',')
            .is_some_and(|t| t.starts_with(tail) || tail.starts_with(t))
}

/// A run folder written atomically: files go into a hidden sibling folder while
/// the run goes on, and [`RunDir::commit`] renames it onto the real name (replacing
/// an earlier run there, which [`check_out_dir`] allows). Dropped without a commit,
/// it leaves nothing behind, not even the parent folders it made; hidden folders
/// of killed runs are removed when the next run of the same folder starts.
#[derive(Debug)]
pub struct RunDir {
    dir: PathBuf,
    tmp: PathBuf,
    made: Vec<PathBuf>,
    committed: bool,
}

/// Whether the process `pid` is running (Linux `/proc`; elsewhere assumed so).
fn alive(pid: u32) -> bool {
    let proc_root = Path::new("/proc");
    !proc_root.is_dir() || proc_root.join(pid.to_string()).exists()
}

impl RunDir {
    /// Creates the temporary folder for `dir`, after checking that `dir` may be
    /// written ([`check_out_dir`]) and removing what killed runs left.
    pub fn create(dir: &Path) -> Result<RunDir> {
        check_out_dir(dir, RUN_FILES).map_err(Error::Other)?;
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut made = vec![];
        let mut p = parent.as_path();
        while !p.as_os_str().is_empty() && !p.exists() {
            made.push(p.to_path_buf());
            match p.parent() {
                Some(q) => p = q,
                None => break,
            }
        }
        std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
        let base = dir
            .file_name()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "run".into());
        let prefix = format!(".{base}.tmp-");
        if let Ok(entries) = std::fs::read_dir(&parent) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                let pid = name
                    .strip_prefix(&prefix)
                    .map(|r| r.strip_suffix(".old").unwrap_or(r))
                    .and_then(|r| r.parse::<u32>().ok());
                if let Some(pid) = pid
                    && (pid == std::process::id() || !alive(pid))
                {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let tmp = parent.join(format!("{prefix}{}", std::process::id()));
        let created = std::fs::create_dir(&tmp).map_err(|e| Error::io(&tmp, e));
        let run_dir = RunDir {
            dir: dir.to_path_buf(),
            tmp,
            made,
            committed: false,
        };
        created.map(|_| run_dir)
    }

    /// Where a file of the run goes while the run is in progress.
    pub fn path(&self, name: &str) -> PathBuf {
        self.tmp.join(name)
    }

    /// Writes the remaining files and moves the folder into place.
    pub fn commit(mut self, files: &[(&str, String)]) -> Result<()> {
        for (name, contents) in files {
            let p = self.tmp.join(name);
            let mut f = std::fs::File::create(&p).map_err(|e| Error::io(&p, e))?;
            f.write_all(contents.as_bytes())
                .and_then(|_| f.sync_all())
                .map_err(|e| Error::io(&p, e))?;
        }
        let dir = self.dir.clone();
        // Checked again: the folder may have changed while the run went on.
        check_out_dir(&dir, RUN_FILES).map_err(Error::Other)?;
        if dir.exists() {
            let old = self.tmp.with_file_name(format!(
                "{}.old",
                self.tmp.file_name().expect("named").to_string_lossy()
            ));
            std::fs::rename(&dir, &old).map_err(|e| Error::io(&dir, e))?;
            if let Err(e) = std::fs::rename(&self.tmp, &dir) {
                // Put the earlier run back where it was.
                let _ = std::fs::rename(&old, &dir);
                return Err(Error::io(&dir, e));
            }
            std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))?;
        } else {
            std::fs::rename(&self.tmp, &dir).map_err(|e| Error::io(&dir, e))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
            // The parents this run made, innermost first, if still empty.
            for p in &self.made {
                let _ = std::fs::remove_dir(p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::check_out_dir;

    /// A subfolder pattern (`series/*.parquet`) admits that subfolder holding only
    /// such files, and nothing else: another file in it, or another subfolder,
    /// makes the folder foreign.
    #[test]
    fn a_subfolder_pattern_admits_only_its_files() {
        let files = &["results.jsonl", "series/*.parquet"];
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("sweep");
        std::fs::create_dir_all(dir.join("series")).unwrap();
        std::fs::write(dir.join("results.jsonl"), "{\"sweep_sha256\":\"ab\"}\n").unwrap();
        std::fs::write(dir.join("series/run-0.parquet"), "").unwrap();
        assert_eq!(check_out_dir(&dir, files), Ok(()));
        std::fs::write(dir.join("series/notes.txt"), "").unwrap();
        assert!(check_out_dir(&dir, files).unwrap_err().contains("series"));
        std::fs::remove_file(dir.join("series/notes.txt")).unwrap();
        std::fs::create_dir(dir.join("other")).unwrap();
        assert!(check_out_dir(&dir, files).unwrap_err().contains("other"));
        std::fs::remove_dir(dir.join("other")).unwrap();
        assert!(check_out_dir(&dir, &["results.jsonl"]).is_err());
    }

    /// A folder holding only names this program writes is replaced only where it
    /// is this program's output: a run's summary.json with its version and scene
    /// hash, a sweep's results.jsonl naming its sweep; a user's own
    /// `timeseries.csv` or `summary.md` under those names is refused.
    #[test]
    fn a_folder_is_replaced_only_where_this_program_wrote_it() {
        let run = &["timeseries.csv", "summary.json", "summary.md"];
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("measured");
        std::fs::create_dir(&dir).unwrap();
        assert_eq!(check_out_dir(&dir, run), Ok(()));
        std::fs::write(dir.join("timeseries.csv"), "time_s,heave_m\n0,1\n").unwrap();
        let e = check_out_dir(&dir, run).unwrap_err();
        assert!(
            e.contains("timeseries.csv") && e.contains("summary.json"),
            "{e}"
        );
        std::fs::write(dir.join("summary.json"), "{\"ahcsim_version\": \"0\"}").unwrap();
        assert!(check_out_dir(&dir, run).is_err());
        std::fs::write(
            dir.join("summary.json"),
            "{\"ahcsim_version\": \"0\", \"scene_sha256\": \"ab\"}",
        )
        .unwrap();
        assert_eq!(check_out_dir(&dir, run), Ok(()));

        let batch = &["results.jsonl", "summary.md", "series/*.parquet"];
        let dir = tmp.path().join("study");
        std::fs::create_dir_all(dir.join("series")).unwrap();
        std::fs::write(dir.join("summary.md"), "# my notes").unwrap();
        assert!(
            check_out_dir(&dir, batch)
                .unwrap_err()
                .contains("summary.md")
        );
        std::fs::remove_file(dir.join("summary.md")).unwrap();
        // A shard with no runs: an empty results.jsonl beside its tables.
        std::fs::write(dir.join("results.jsonl"), "").unwrap();
        std::fs::write(dir.join("summary.md"), "| run |").unwrap();
        assert_eq!(check_out_dir(&dir, batch), Ok(()));
        std::fs::write(dir.join("results.jsonl"), "{\"sweep_sha256\":\"ab\"}\n").unwrap();
        assert_eq!(check_out_dir(&dir, batch), Ok(()));
        // A first line cut short by a kill, and a user's log of another shape.
        std::fs::write(dir.join("results.jsonl"), "{\"run\":12,\"sweep_sha2").unwrap();
        assert_eq!(check_out_dir(&dir, batch), Ok(()));
        std::fs::write(dir.join("results.jsonl"), "{\"run\":12,\"user\":1}\n").unwrap();
        assert!(check_out_dir(&dir, batch).is_err());
    }
}
