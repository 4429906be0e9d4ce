//! Checks of `[analysis]` and of the rope's breaking load it rates against.

use super::Validator;
use crate::input::{MIN_WINDOW_SAMPLES, Scene};

impl Scene {
    /// `[analysis]` and `rope.minimum_breaking_load_n`.
    pub(super) fn validate_analysis(&self, v: &mut Validator) {
        let a = &self.analysis;
        let run_end = self.simulation.duration_s;
        if let Some(e) = a.end_s {
            if !e.is_finite() {
                v.problem(
                    "analysis.end_s",
                    format!("must be a finite number (got {e})"),
                );
            } else if e <= 0.0 || e > run_end {
                v.problem(
                    "analysis.end_s",
                    format!(
                        "{e} s is not inside the run (0 to simulation.duration_s = {run_end} s)"
                    ),
                );
            }
        }
        let end = a.end_s.unwrap_or(run_end);
        if let Some(s) = a.start_s {
            if !s.is_finite() {
                v.problem(
                    "analysis.start_s",
                    format!("must be a finite number (got {s})"),
                );
            } else if s < 0.0 {
                v.problem("analysis.start_s", format!("{s} s: must be 0 or more"));
            } else if s >= end {
                let what = if a.end_s.is_some() {
                    "analysis.end_s"
                } else {
                    "the run's end, simulation.duration_s"
                };
                v.problem(
                    "analysis.start_s",
                    format!("{s} s is at or beyond {what} = {end} s: the window would be empty"),
                );
            }
        }
        // A window of a few samples has no statistics worth the name: at least
        // MIN_WINDOW_SAMPLES output intervals.
        let start = a.start_s.unwrap_or(0.0);
        let dt_out = self.simulation.output_interval_s;
        if (a.start_s.is_some() || a.end_s.is_some())
            && start < end
            && dt_out > 0.0
            && end - start < MIN_WINDOW_SAMPLES as f64 * dt_out
        {
            let field = if a.start_s.is_some() {
                "analysis.start_s"
            } else {
                "analysis.end_s"
            };
            v.problem(
                field,
                format!(
                    "the window {start} to {end} s holds fewer than {MIN_WINDOW_SAMPLES} output \
                     samples (simulation.output_interval_s = {dt_out} s): too short for \
                     statistics; widen it"
                ),
            );
        }
        if let Some(d) = a.reference_duration_s {
            v.range("analysis.reference_duration_s", d, 1.0, 1e8, "s");
        }
        if let Some(f) = a.design_factor {
            v.range("analysis.design_factor", f, 1.0, 100.0, "");
        }
        match (self.rope.minimum_breaking_load_n, a.design_factor) {
            (Some(m), f) => {
                v.range("rope.minimum_breaking_load_n", m, 1.0, 1e9, "N");
                v.check(
                    f.is_some(),
                    "analysis.design_factor",
                    "is required when rope.minimum_breaking_load_n is given (utilisation = \
                     MPM × design factor / MBL; ahcsim takes no factor on your behalf)",
                );
            }
            (None, Some(_)) => v.problem(
                "analysis.design_factor",
                "has no effect without rope.minimum_breaking_load_n (the wire's minimum \
                 breaking load it rates the top tension against)",
            ),
            (None, None) => {}
        }
    }
}
