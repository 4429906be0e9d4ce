//! A figure of a run summary as JSON should read it: a count as an integer, a
//! flag as a boolean, a measured value as a number, an undefined figure as null.

use serde::{Deserialize, Serialize};

/// One figure of a summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Metric {
    /// Yes or no.
    Flag(bool),
    /// A number of things.
    Count(u64),
    /// A measured or derived value.
    Value(f64),
    /// Not defined for this run (null; the summary says why).
    Undefined,
}

impl Metric {
    /// The figure as a number: a flag as 1 or 0; None when undefined.
    pub fn number(&self) -> Option<f64> {
        match *self {
            Metric::Flag(b) => Some(if b { 1.0 } else { 0.0 }),
            Metric::Count(n) => Some(n as f64),
            Metric::Value(v) => Some(v),
            Metric::Undefined => None,
        }
    }

    /// The figure as a table cell: a value to four decimals (no "-0.0000"),
    /// a count as an integer, a flag as yes/no, "undefined".
    pub fn cell(&self) -> String {
        match *self {
            Metric::Flag(b) => if b { "yes" } else { "no" }.into(),
            Metric::Count(n) => n.to_string(),
            // Four decimals, or three significant digits below 10⁻³ (a step of
            // 1.95e-5 s printed as 0.0000 said nothing).
            Metric::Value(v) if v != 0.0 && v.abs() < 1e-3 => format!("{v:.2e}"),
            Metric::Value(v) if v == 0.0 => "0.0000".into(),
            Metric::Value(v) => format!("{v:.4}"),
            Metric::Undefined => "undefined".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each kind keeps its JSON type through a round trip; an old summary's
    /// float (`0.0`) reads as a value.
    #[test]
    fn json_types() {
        let m = [
            Metric::Flag(true),
            Metric::Count(3),
            Metric::Value(0.25),
            Metric::Undefined,
        ];
        let j = serde_json::to_string(&m).unwrap();
        assert_eq!(j, "[true,3,0.25,null]");
        assert_eq!(serde_json::from_str::<Vec<Metric>>(&j).unwrap(), m);
        assert_eq!(
            serde_json::from_str::<Metric>("0.0").unwrap(),
            Metric::Value(0.0)
        );
    }

    /// A cell keeps a small value's digits: four decimals, or three significant
    /// digits below 10⁻³.
    #[test]
    fn small_values_keep_their_digits() {
        assert_eq!(Metric::Value(0.25).cell(), "0.2500");
        assert_eq!(Metric::Value(0.0).cell(), "0.0000");
        assert_eq!(Metric::Value(-0.0).cell(), "0.0000");
        assert_eq!(Metric::Value(1.953125e-5).cell(), "1.95e-5");
        assert_eq!(Metric::Value(-4e-4).cell(), "-4.00e-4");
        assert_eq!(Metric::Count(40).cell(), "40");
    }
}
