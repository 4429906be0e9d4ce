//! Text helpers: UTF-8 input files, error locations, missing-file messages.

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

/// Bytes of a text input file as UTF-8, or an error that says what the file is
/// (UTF-16 is named: an editor on Windows may save it so).
pub(crate) fn utf8_text(bytes: Vec<u8>, path: &Path, what: &str) -> Result<String, InputErrors> {
    let utf16 = bytes.starts_with(&[0xFF, 0xFE])
        || bytes.starts_with(&[0xFE, 0xFF])
        || (bytes.len() >= 4 && (bytes[1] == 0 && bytes[3] == 0 || bytes[0] == 0 && bytes[2] == 0));
    if utf16 {
        return Err(InputErrors::single(
            path,
            "(file)",
            format!("the file is UTF-16 text, not UTF-8; save it as UTF-8 ({what})"),
        ));
    }
    if let Some(i) = bytes.iter().position(|&b| b == 0) {
        return Err(InputErrors::single(
            path,
            "(file)",
            format!("not a UTF-8 text file (a zero byte at offset {i}); {what}"),
        ));
    }
    // A UTF-8 byte-order mark (Windows editors write one) is not part of the text.
    let bytes = match bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]) {
        Some(rest) => rest.to_vec(),
        None => bytes,
    };
    String::from_utf8(bytes).map_err(|e| {
        InputErrors::single(
            path,
            "(file)",
            format!(
                "not a UTF-8 text file (invalid byte at offset {}); {what}",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Why a file a scene names cannot be read as one.
pub(super) fn missing_file(p: &Path) -> String {
    if p.is_dir() {
        format!("{} is a folder, not a file", p.display())
    } else {
        format!("file {} does not exist", p.display())
    }
}
