//! `ahcsim plot`: the folders and the PNG checked before any drawing.

use std::path::{Path, PathBuf};

use crate::error::{InputErrors, Result};
use crate::observe::plot::{Folder, figure, is_our_plot};
use crate::observe::run_dir::is_ahcsim_output;
use crate::observe::{check_parent_dir, same_path};

/// Draws the plot of run, sweep or escape-study folders `dirs` into `out` (by
/// default the first folder's plot under its default name); returns the PNG's
/// path. The folders must be there, each once; an existing file is replaced
/// only if it is a plot of ours: a PNG whose Software text names this program,
/// or (earlier versions' plots) one under its default name in an output folder
/// of ours.
pub fn plot(dirs: &[PathBuf], out: Option<&Path>) -> Result<PathBuf> {
    let bad = |p: &Path, field: &str, msg: String| Err(InputErrors::single(p, field, msg).into());
    for (i, d) in dirs.iter().enumerate() {
        if !d.is_dir() {
            let what = if d.exists() {
                "is not a folder"
            } else {
                "does not exist"
            };
            return bad(
                d,
                "plot",
                format!("{what}: plot takes run, sweep or escape-study folders"),
            );
        }
        if let Some(j) = dirs[..i].iter().position(|e| same_path(e, d)) {
            return bad(
                d,
                "plot",
                format!(
                    "is given twice (folders {} and {}): each run is drawn once",
                    j + 1,
                    i + 1
                ),
            );
        }
    }
    let default = Folder::of(&dirs[0]).default_name();
    if let Some(o) = out
        && o.extension().is_none_or(|e| !e.eq_ignore_ascii_case("png"))
    {
        return bad(
            o,
            "--out",
            "does not end in .png; the plot is a PNG image".into(),
        );
    }
    let target = out.map_or_else(|| dirs[0].join(default), Path::to_path_buf);
    check_parent_dir(&target, "--out")?;
    let ours = |o: &Path| {
        is_our_plot(o)
            || (o.file_name().is_some_and(|f| f == default)
                && o.parent().is_some_and(is_ahcsim_output))
    };
    if target.exists() && (target.is_dir() || !ours(&target)) {
        return bad(
            &target,
            if out.is_some() { "--out" } else { "plot" },
            "exists and is not a plot this program wrote; give a new file's name with --out \
             (the file is left as it is)"
                .into(),
        );
    }
    figure(dirs, &target)?;
    Ok(target)
}
