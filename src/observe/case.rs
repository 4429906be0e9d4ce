//! The case a run is, in words, for figure captions: its sea, AHC mode and
//! requested length (`case` in summary.json; [`crate::model::case::describe`]
//! makes it from a scene).

use serde::{Deserialize, Serialize};

/// What a run is, as a plot's caption names it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// The sea in words: "sea state 4, JONSWAP Hs 1.9 m Tp 8.0 s, heading 110°",
    /// "motion record level3.csv", "calm", or the bare line's top motion.
    pub sea: String,
    /// `ahc.mode`: "off", "ideal" or "realistic".
    pub ahc_mode: String,
    /// Requested run length `simulation.duration_s` (s).
    pub duration_s: f64,
}

impl Case {
    /// Whether the case is a bare line (its top driven, no ship).
    pub fn is_bare_line(&self) -> bool {
        self.sea.starts_with(Case::BARE_LINE)
    }

    /// How a bare line's `sea` begins.
    pub const BARE_LINE: &'static str = "bare line";
}
