//! What a run hands out: the time series and its summary, the run folder, the
//! Markdown tables, the rerun recorder and the plots.

pub mod plot;
pub mod recorder;
pub mod run_dir;
pub mod series;
pub mod summary;
pub mod tables;

pub use run_dir::{RUN_FILES, RunDir, check_out_dir};
pub use series::{SlackStats, Stats, Summary, TimeSeries};
pub use tables::{range_text, table2_markdown, write_table};
