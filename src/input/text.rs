//! Error locations in a scene file and missing-file messages.

use std::path::Path;

use crate::error::{InputError, InputErrors};
use crate::input::source::SourceMap;

/// (field, message) problems of the scene file `path` as input errors with the
/// line and column of each field in `map`, in file order.
pub(crate) fn locate(map: &SourceMap, path: &Path, problems: Vec<(String, String)>) -> InputErrors {
    let mut errs: Vec<(usize, InputError)> = problems
        .into_iter()
        .map(|(field, message)| {
            let span = map.span_of(&field);
            let (line, column) = match &span {
                Some(s) => {
                    let (l, c) = map.line_col(s.start);
                    (Some(l), Some(c))
                }
                None => (None, None),
            };
            let order = span.map_or(usize::MAX, |s| s.start);
            (
                order,
                InputError {
                    file: path.to_path_buf(),
                    line,
                    column,
                    field,
                    message,
                },
            )
        })
        .collect();
    errs.sort_by_key(|(o, _)| *o);
    InputErrors(errs.into_iter().map(|(_, e)| e).collect())
}

/// Why a file a scene names cannot be read as one.
pub(super) fn missing_file(p: &Path) -> String {
    if p.is_dir() {
        format!("{} is a folder, not a file", p.display())
    } else if p.exists() {
        format!(
            "{} is not a regular file (a device or a pipe); give a file's path",
            p.display()
        )
    } else {
        format!("file {} does not exist", p.display())
    }
}
