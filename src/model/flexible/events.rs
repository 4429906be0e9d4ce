//! The events worth a line in the text log.

use super::COLUMNS;

/// Detects the events worth a line in the text log: slack onset and end, the snap
/// peak after a slack spell, and the first breach of the DNV slack criterion.
pub(super) struct Events {
    load_static: f64,
    slack: bool,
    since_retension: Option<(f64, f64)>,
    dnv_breached: bool,
}

impl Events {
    pub(super) fn new(load_static: f64) -> Self {
        Events {
            load_static,
            slack: false,
            since_retension: None,
            dnv_breached: false,
        }
    }

    fn col(row: &[f64], name: &str) -> f64 {
        row[COLUMNS
            .iter()
            .position(|(n, _)| *n == name)
            .expect("known column")]
    }

    pub(super) fn update(&mut self, row: &[f64]) -> Vec<(&'static str, String)> {
        let mut out = vec![];
        let t = Self::col(row, "time_s");
        let slack = Self::col(row, "slack_joints") > 0.0;
        let top = Self::col(row, "rope_tension_n");
        if slack && !self.slack {
            out.push((
                "WARN",
                format!(
                    "slack: {} joints slack at t = {t:.2} s",
                    Self::col(row, "slack_joints")
                ),
            ));
        }
        if !slack && self.slack {
            out.push(("INFO", format!("re-tensioned at t = {t:.2} s")));
            self.since_retension = Some((t, top));
        }
        if let Some((t0, peak)) = self.since_retension {
            let peak = peak.max(top);
            if t - t0 > 2.0 {
                out.push((
                    "WARN",
                    format!(
                        "snap peak {:.1} kN after the slack spell ending at t = {t0:.2} s",
                        peak / 1e3
                    ),
                ));
                self.since_retension = None;
            } else {
                self.since_retension = Some((t0, peak));
            }
        }
        if !self.dnv_breached && Self::col(row, "load_tension_n") < 0.1 * self.load_static {
            out.push(("WARN", format!("DNV slack criterion breached at t = {t:.2} s: load tension below 10 % of static")));
            self.dnv_breached = true;
        }
        self.slack = slack;
        out
    }
}
