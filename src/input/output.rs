//! The `[output]` section.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// Outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Run folder; default `runs/<name>`. Relative to the working directory.
    pub dir: Option<PathBuf>,
    /// Also write a rerun recording `run.rrd` into the run folder.
    #[serde(default)]
    pub record: bool,
    /// Frames per simulated second in the recording.
    #[serde(default = "default_fps")]
    pub record_fps: f64,
}

fn default_fps() -> f64 {
    25.0
}

impl Default for Output {
    fn default() -> Self {
        Output {
            dir: None,
            record: false,
            record_fps: default_fps(),
        }
    }
}
