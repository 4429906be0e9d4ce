//! What the command-line verbs do, as library functions: each takes paths and
//! options and returns a report or an [`Error`](crate::Error) with its exit code.

mod check;
mod memory;
mod plot;
mod record;
pub mod reference;
mod replay;
mod run;

pub use check::{check, check_file, check_text};
pub use memory::{MemoryRun, run_chunked, run_in_memory};
pub use plot::plot;
pub use record::{RecordParams, check_record_out, search_seed, write_record};
pub use replay::{RERUN_VERSION, rao_csv, replay};
pub use run::{RunReport, run, run_scene, run_scene_with, run_with};
