//! The events worth a line in the text log, found in a run's rows.

use super::{Drawable, Event, Observer};

/// Detects the events worth a line in the text log: slack onset and end, the snap
/// peak after a slack spell, and the first breach of the DNV slack criterion.
/// Samples every step.
pub struct EventLog {
    /// Columns of `time_s`, `slack_joints`, `rope_tension_n`, `load_tension_n`.
    at: [usize; 4],
    load_static: f64,
    slack: bool,
    since_retension: Option<(f64, f64)>,
    dnv_breached: bool,
}

impl EventLog {
    /// The log of a run with output `columns` whose load weighs `load_static` in
    /// water (N); none if the columns lack time, slack joints or the tensions.
    pub fn new(columns: &[(&str, &str)], load_static: f64) -> Option<Self> {
        let at = |name: &str| columns.iter().position(|(n, _)| *n == name);
        Some(EventLog {
            at: [
                at("time_s")?,
                at("slack_joints")?,
                at("rope_tension_n")?,
                at("load_tension_n")?,
            ],
            load_static,
            slack: false,
            since_retension: None,
            dnv_breached: false,
        })
    }

    fn update(&mut self, row: &[f64]) -> Vec<(&'static str, String)> {
        let mut out = vec![];
        let t = row[self.at[0]];
        let slack = row[self.at[1]] > 0.0;
        let top = row[self.at[2]];
        if slack && !self.slack {
            out.push((
                "WARN",
                format!("slack: {} joints slack at t = {t:.2} s", row[self.at[1]]),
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
        if !self.dnv_breached && row[self.at[3]] < 0.1 * self.load_static {
            out.push(("WARN", format!("DNV slack criterion breached at t = {t:.2} s: load tension below 10 % of static")));
            self.dnv_breached = true;
        }
        self.slack = slack;
        out
    }
}

impl Observer for EventLog {
    fn wants(&self, _step: u64) -> bool {
        true
    }

    fn sample(&mut self, _step: u64, row: &[f64], _state: &dyn Drawable) -> Vec<Event> {
        let time_s = row[self.at[0]];
        self.update(row)
            .into_iter()
            .map(|(level, text)| Event {
                time_s,
                level,
                text,
            })
            .collect()
    }
}
