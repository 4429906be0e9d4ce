//! Error types and the process exit codes they map to.
//!
//! Input problems (scene, record, sweep files) are [`InputError`]s: each names the
//! file, the line and column where known, the field, and what is wrong. They map to
//! exit code 2 and are always raised before any simulation work starts.

use std::fmt;
use std::path::{Path, PathBuf};

/// One problem in an input file.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// The file the problem is in.
    pub file: PathBuf,
    /// 1-based line, where the problem has a place in the file.
    pub line: Option<usize>,
    /// 1-based column (in characters), with `line`.
    pub column: Option<usize>,
    /// Dotted field path (`rope.diameter_m`), CSV column, or `(file)`.
    pub field: String,
    /// What is wrong and, where it helps, the allowed range or type.
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": field `{}`: {}", self.field, self.message)
    }
}

/// All problems found in one round of input checking, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct InputErrors(pub Vec<InputError>);

impl fmt::Display for InputErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "error: {e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for InputErrors {}

impl InputErrors {
    /// A single error with no position in the file.
    pub fn single(file: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        InputErrors(vec![InputError {
            file: file.to_path_buf(),
            line: None,
            column: None,
            field: field.into(),
            message: message.into(),
        }])
    }
}

/// Every error the library returns.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: exit code 2, nothing written.
    #[error("{0}")]
    Input(#[from] InputErrors),
    /// The simulation became numerically unstable: exit code 3. Outputs written so far
    /// are kept and marked incomplete.
    #[error("numerical trouble at t = {time_s:.4} s in {body}: {quantity}. Likely cause: {hint}")]
    Numerical {
        /// Simulated time of detection.
        time_s: f64,
        /// The body or model part where it was detected.
        body: String,
        /// What was out of bounds.
        quantity: String,
        /// What to try.
        hint: String,
    },
    /// The run went past what the model holds (not a numerical failure): exit
    /// code 3, outputs so far kept and marked incomplete.
    #[error("model limit reached at t = {time_s:.4} s: {what}. Remedy: {hint}")]
    ModelLimit {
        /// Simulated time of detection.
        time_s: f64,
        /// What went past the limit.
        what: String,
        /// What to change in the scene.
        hint: String,
    },
    /// The run was interrupted (Ctrl-C): exit code 130. Outputs so far are kept and
    /// marked incomplete.
    #[error(
        "interrupted at t = {time_s:.4} s; the outputs so far are written and marked incomplete"
    )]
    Interrupted {
        /// Simulated time reached.
        time_s: f64,
    },
    /// A sweep or study was interrupted (Ctrl-C): exit code 130. The runs that
    /// finished are in `results`; the ones in flight are dropped, and `--resume`
    /// runs them.
    #[error(
        "interrupted: the runs that finished are in {}; the runs in flight were dropped and \
         `--resume` runs them (no summary tables were written)",
        results.display()
    )]
    BatchInterrupted {
        /// The sweep's `results.jsonl`.
        results: PathBuf,
    },
    /// A command other than a run was interrupted (Ctrl-C): exit code 130;
    /// `what` says where it stopped and that nothing was written.
    #[error("interrupted: {what}")]
    Stopped {
        /// Where it stopped.
        what: String,
    },
    /// A file could not be read or written: exit code 1.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Anything else that is not the user's input (exit code 1).
    #[error("{0}")]
    Other(String),
}

impl Error {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::Numerical { .. } | Error::ModelLimit { .. } => 3,
            Error::Interrupted { .. } | Error::BatchInterrupted { .. } | Error::Stopped { .. } => {
                130
            }
            Error::Io { .. } | Error::Other(_) => 1,
        }
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Set (by a Ctrl-C handler) to ask running simulations to stop after the current
/// step and write what they have.
pub static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether a stop was asked for.
pub fn stop_requested() -> bool {
    STOP.load(std::sync::atomic::Ordering::Relaxed)
}

/// Library result type.
pub type Result<T> = std::result::Result<T, Error>;
