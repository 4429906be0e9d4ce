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
    /// The time series' file format in the run folder: `csv` (`timeseries.csv`),
    /// `parquet` (`timeseries.parquet`: float64 columns, each with its unit in the
    /// field metadata) or `both`. docs/output-formats.md.
    #[serde(default)]
    pub series_format: SeriesFormat,
    /// Along-line results (flexible model): every this many seconds, a row per
    /// segment (arc length, position, tension, curvature) into `along_line.csv`
    /// (and `along_line.parquet` with Parquet output), the tension envelope along
    /// the line in summary.json and `tension-envelope.png`. Off when absent; a
    /// whole multiple of `simulation.dt_s`. docs/output-formats.md.
    pub along_line_interval_s: Option<f64>,
}

/// The file format of a run's time series.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum SeriesFormat {
    /// `timeseries.csv` only.
    #[default]
    Csv,
    /// `timeseries.parquet` only.
    Parquet,
    /// Both files, the same values.
    Both,
}

impl SeriesFormat {
    /// Whether `timeseries.csv` is written.
    pub fn csv(self) -> bool {
        self != SeriesFormat::Parquet
    }

    /// Whether `timeseries.parquet` is written.
    pub fn parquet(self) -> bool {
        self != SeriesFormat::Csv
    }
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
            series_format: SeriesFormat::default(),
            along_line_interval_s: None,
        }
    }
}
