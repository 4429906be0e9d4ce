//! The `[analysis]` section: the window a run's lift-analysis statistics are
//! taken over, the reference duration of their most probable maxima, and the
//! design factor of the wire's utilisation (docs/statistics.md).

use serde::{Deserialize, Serialize};

use super::Scene;

/// Start-up allowance after the sea ramp (s) the default window skips: the
/// load's start-up transient (a 1000 m pendulum's period is about 63 s).
pub const START_UP_ALLOWANCE_S: f64 = 60.0;

/// Default reference duration of the most probable maxima (s): 3 h, the
/// duration of a short-term sea state (DNV-RP-C205 §3.5, DNV-RP-H103).
pub const DEFAULT_REFERENCE_DURATION_S: f64 = 10_800.0;

/// The fewest output intervals an analysis window the file sets may span
/// (fewer is refused); a default window shorter than that is noted in the
/// summary.
pub const MIN_WINDOW_SAMPLES: usize = 100;

/// The analysis window and the extreme-value settings. Every field is optional.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Start of the window (s). Default: the sea ramp (`sea.ramp_s`, or
    /// `bare_line.ramp_s`) plus a 60 s start-up (`START_UP_ALLOWANCE_S`), at most half the
    /// window's end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_s: Option<f64>,
    /// End of the window (s). Default: the run's end, `simulation.duration_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_s: Option<f64>,
    /// Duration the most probable maxima refer to (s). Default: 10 800 (3 h).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_duration_s: Option<f64>,
    /// Design factor on the top tension's MPM for the utilisation against
    /// `rope.minimum_breaking_load_n` (dimensionless, ≥ 1). Required when the
    /// breaking load is given, not allowed without it: ahcsim takes no factor
    /// on the user's behalf (DNV-ST-N001 makes it depend on the operation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_factor: Option<f64>,
}

impl Analysis {
    /// True when no field is given (the section is then left out of the hash).
    pub fn is_default(&self) -> bool {
        *self == Analysis::default()
    }
}

/// The analysis window resolved against a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisWindow {
    /// Start (s).
    pub start_s: f64,
    /// End (s).
    pub end_s: f64,
    /// Reference duration of the MPMs (s).
    pub reference_duration_s: f64,
    /// How the start was chosen.
    pub start_from: String,
}

impl Scene {
    /// The sea ramp (s): `bare_line.ramp_s` for a bare line, else `sea.ramp_s`.
    pub fn ramp_s(&self) -> f64 {
        self.bare_line
            .as_ref()
            .map_or(self.sea.ramp_s, |b| b.ramp_s)
    }

    /// The window the lift-analysis statistics are taken over, the defaults
    /// filled (the fields validated).
    pub fn analysis_window(&self) -> AnalysisWindow {
        let a = &self.analysis;
        let end_s = a.end_s.unwrap_or(self.simulation.duration_s);
        let (start_s, start_from) = match a.start_s {
            Some(s) => (s, "analysis.start_s".to_string()),
            None => {
                let want = self.ramp_s() + START_UP_ALLOWANCE_S;
                if want <= 0.5 * end_s {
                    (
                        want,
                        format!(
                            "default: ramp {} s + start-up allowance {START_UP_ALLOWANCE_S} s",
                            self.ramp_s()
                        ),
                    )
                } else {
                    (
                        0.5 * end_s,
                        format!(
                            "default: ramp {} s + start-up allowance {START_UP_ALLOWANCE_S} s \
                             = {want} s, clamped to half the window's end",
                            self.ramp_s()
                        ),
                    )
                }
            }
        };
        AnalysisWindow {
            start_s,
            end_s,
            reference_duration_s: a
                .reference_duration_s
                .unwrap_or(DEFAULT_REFERENCE_DURATION_S),
            start_from,
        }
    }
}
