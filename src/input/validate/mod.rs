//! Field checks of a parsed scene, one function per section, in file order.

mod analysis;
mod bare_line;
mod contact;
mod output;
mod rope;
mod ship;
mod simulation;
mod winch;

use super::Scene;

impl Scene {
    /// Checks every field; returns (field path, message) pairs.
    /// A field outside its range is reported once: the field's other problems
    /// that quote the same value first (`-5 s is shorter than one step`) are
    /// dropped; every other problem is kept.
    pub(super) fn validate(&self) -> Vec<(String, String)> {
        let v = self.validator();
        v.problems
            .iter()
            .enumerate()
            .filter(|(i, (field, message))| {
                v.range_failed.iter().all(|(j, value)| {
                    i == j || v.problems[*j].0 != *field || !message.starts_with(value)
                })
            })
            .map(|(_, p)| p.clone())
            .collect()
    }

    /// The range checks the validator makes on this scene: (dotted field,
    /// least, most, unit), for the scene reference.
    pub fn checked_ranges(&self) -> Vec<(String, f64, f64, String)> {
        self.validator().ranges
    }

    fn validator(&self) -> Validator {
        let mut v = Validator::default();
        self.validate_name(&mut v);
        self.validate_simulation(&mut v);
        self.validate_sea(&mut v);
        self.validate_vessel(&mut v);
        self.validate_a_frame(&mut v);
        self.validate_rope(&mut v);
        self.validate_sheave(&mut v);
        self.validate_drum(&mut v);
        self.validate_load(&mut v);
        self.validate_contact(&mut v);
        self.validate_bare_line(&mut v);
        self.validate_output(&mut v);
        self.validate_ahc(&mut v);
        self.validate_analysis(&mut v);
        v
    }

    /// The scene's name, which names the run folder.
    fn validate_name(&self, v: &mut Validator) {
        v.check(!self.name.trim().is_empty(), "name", "must not be empty");
        v.check(
            self.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)),
            "name",
            "may hold only letters, digits, '-', '_' and '.' (it names the run folder)",
        );
        v.check(
            !matches!(self.name.as_str(), "." | ".."),
            "name",
            format!(
                "`{}` cannot name a run folder; give the scene a name",
                self.name
            ),
        );
        v.check(
            self.name.len() <= 100,
            "name",
            format!(
                "is {} characters long; at most 100 (it names the run folder)",
                self.name.len()
            ),
        );
    }
}

/// Collects validation problems.
#[derive(Default)]
struct Validator {
    problems: Vec<(String, String)>,
    /// Every range checked: (field, least, most, unit).
    ranges: Vec<(String, f64, f64, String)>,
    /// The problems that are a value outside its range: (index, the value as
    /// the field's other messages print it, with the space after it).
    range_failed: Vec<(usize, String)>,
}

/// A number as a message gives it: plain, or in exponent form where plain
/// would run to many digits (1e300, not 301 of them).
pub(crate) fn number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e9).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

impl Validator {
    fn problem(&mut self, field: &str, msg: impl Into<String>) {
        self.problems.push((field.to_string(), msg.into()));
    }

    /// A count (an integer field) in `lo..=hi`, its range in the scene
    /// reference.
    fn count(&mut self, field: &str, n: u64, lo: u64, hi: u64) {
        self.ranges
            .push((field.into(), lo as f64, hi as f64, String::new()));
        if !(lo..=hi).contains(&n) {
            self.problem(field, format!("must be {lo}..={hi} (got {n})"));
        }
    }

    /// An optional field, checked as [`Self::range_hint`] when given (its range
    /// in the scene reference either way); whether it is absent or in range.
    fn range_opt(
        &mut self,
        field: &str,
        x: Option<f64>,
        (lo, hi): (f64, f64),
        unit: &str,
        hint: Option<&str>,
    ) -> bool {
        match x {
            Some(x) => self.range_hint(field, x, lo, hi, unit, hint),
            None => {
                self.ranges.push((field.into(), lo, hi, unit.into()));
                true
            }
        }
    }

    fn check(&mut self, ok: bool, field: &str, msg: impl Into<String>) {
        if !ok {
            self.problem(field, msg);
        }
    }

    fn range(&mut self, field: &str, x: f64, lo: f64, hi: f64, unit: &str) {
        self.range_hint(field, x, lo, hi, unit, None);
    }

    /// `field`'s value `x` in `lo..=hi` (`unit` and `hint` for the message);
    /// whether it is.
    fn range_hint(
        &mut self,
        field: &str,
        x: f64,
        lo: f64,
        hi: f64,
        unit: &str,
        hint: Option<&str>,
    ) -> bool {
        self.ranges.push((field.into(), lo, hi, unit.into()));
        if !x.is_finite() {
            self.range_failed
                .push((self.problems.len(), format!("{x} ")));
            self.problem(field, format!("must be a finite number (got {x})"));
            false
        } else if x < lo || x > hi {
            self.range_failed
                .push((self.problems.len(), format!("{x} ")));
            let mut m = format!(
                "{} is outside the allowed range {} to {}",
                number(x),
                number(lo),
                number(hi)
            );
            if !unit.is_empty() {
                m.push_str(&format!(" {unit}"));
            }
            if let Some(h) = hint {
                m.push_str(&format!(" ({h})"));
            }
            self.problem(field, m);
            false
        } else {
            true
        }
    }
}
