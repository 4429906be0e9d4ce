//! Mean up-crossings, the zero-up-crossing period and the peaks between
//! crossings (DNV-RP-C205 §3.5: a peak is the largest value between two
//! successive up-crossings of the mean).

/// The up-crossings of a record and its peaks.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossings {
    /// Up-crossings of the level (upward passes through it).
    pub upcrossings: usize,
    /// Mean zero-up-crossing period Tz (s): the time from the first to the last
    /// up-crossing over the cycles between them; None with fewer than two.
    pub tz_s: Option<f64>,
    /// The largest value of each complete cycle (between two successive
    /// up-crossings), in time order.
    pub peaks: Vec<f64>,
}

/// Up-crossings of `level` by the record (`t`, `x`), crossing times found by
/// linear interpolation between samples, and the maxima between successive
/// up-crossings. A sample equal to the level counts as at or above it.
pub fn upcrossing_peaks(t: &[f64], x: &[f64], level: f64) -> Crossings {
    assert_eq!(t.len(), x.len(), "record width");
    let mut times = Vec::new();
    let mut peaks = Vec::new();
    let mut cycle_max: Option<f64> = None;
    for i in 1..x.len() {
        if x[i - 1] < level && x[i] >= level {
            let f = (level - x[i - 1]) / (x[i] - x[i - 1]);
            times.push(t[i - 1] + f * (t[i] - t[i - 1]));
            if let Some(m) = cycle_max {
                peaks.push(m);
            }
            cycle_max = Some(x[i]);
        } else if let Some(m) = &mut cycle_max {
            *m = m.max(x[i]);
        }
    }
    let tz_s =
        (times.len() >= 2).then(|| (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64);
    Crossings {
        upcrossings: times.len(),
        tz_s,
        peaks,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine of period 10 s sampled at 0.01 s: Tz is its period and each peak
    /// its crest (a sample falls on each crest; 1e-5 allows for round-off).
    #[test]
    fn sine_period_and_peaks() {
        let t: Vec<f64> = (0..10_051).map(|i| i as f64 * 0.01).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| 3.0 + 2.0 * (2.0 * std::f64::consts::PI * t / 10.0).sin())
            .collect();
        // Starts at the mean going up: the crossing at t = 0 is not seen (no
        // sample before it); those at 10, 20, …, 100 s are.
        let c = upcrossing_peaks(&t, &x, 3.0);
        assert_eq!(c.upcrossings, 10);
        assert!((c.tz_s.unwrap() - 10.0).abs() < 1e-9, "{:?}", c.tz_s);
        assert_eq!(c.peaks.len(), 9);
        for p in &c.peaks {
            assert!((p - 5.0).abs() < 1e-5, "{p}");
        }
    }

    #[test]
    fn flat_record_has_no_crossings() {
        let t = [0.0, 1.0, 2.0];
        let c = upcrossing_peaks(&t, &[1.0; 3], 1.0);
        assert_eq!((c.upcrossings, c.tz_s, c.peaks.len()), (0, None, 0));
    }
}
