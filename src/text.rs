//! Reading a user's file as text: UTF-8 (a byte-order mark dropped), with an
//! error that names the file and what it should be.

use std::io::Read;
use std::path::Path;

use crate::error::InputErrors;

/// The largest input file read (bytes): 256 MiB, far above any scene, record
/// or RAO table (a 3 h record at 100 Hz is about 40 MB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The bytes of the input file `path`: a regular file (not a device, a pipe or
/// a folder, which could be read without end) of at most [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    let invalid = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, m);
    if meta.is_dir() {
        return Err(invalid("it is a folder, not a file".into()));
    }
    if !meta.is_file() {
        return Err(invalid(
            "it is not a regular file (a device or a pipe)".into(),
        ));
    }
    let mut bytes = vec![];
    std::fs::File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(invalid(format!(
            "it is larger than the {} MiB an input file may be",
            MAX_INPUT_BYTES >> 20
        )));
    }
    Ok(bytes)
}

/// Bytes of a text input file as UTF-8, or an error that says what the file is
/// (UTF-16 is named: an editor on Windows may save it so).
pub fn utf8_text(bytes: Vec<u8>, path: &Path, what: &str) -> Result<String, InputErrors> {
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
