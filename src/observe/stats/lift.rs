//! The lift-analysis section of a run summary.

use std::collections::BTreeMap;

use serde::Serialize;

use super::WindowStats;
use crate::observe::Metric;

/// Statistics over the analysis window and the lift figures derived from them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LiftAnalysis {
    /// Window start (s).
    pub start_s: f64,
    /// Window end (s): the last sample's time where the run stopped before the
    /// window's end.
    pub end_s: f64,
    /// How the start was chosen.
    pub start_from: String,
    /// How the end was chosen.
    pub end_from: String,
    /// Samples in the window.
    pub samples: usize,
    /// Duration D the most probable maxima refer to (s).
    pub reference_duration_s: f64,
    /// The wire's minimum breaking load (N), when given.
    pub minimum_breaking_load_n: Option<f64>,
    /// The design factor of the utilisation, when given.
    pub design_factor: Option<f64>,
    /// Statistics per quantity over the window.
    pub quantities: BTreeMap<String, WindowStats>,
    /// Lift figures over the window: DAFs, slack margins, utilisation.
    pub figures: BTreeMap<String, Metric>,
    /// Why each null figure is null.
    pub undefined: BTreeMap<String, String>,
}
