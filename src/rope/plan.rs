//! The segment plan of the flexible rope: fine segments near sheave and drum,
//! graded geometrically into coarse segments in the water column.

use serde::{Deserialize, Serialize};

/// How the rope is cut into capsule segments: fine near sheave and drum, growing
/// geometrically by `growth_ratio` into the water column up to `coarse_length_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SegmentPlan {
    /// Segment length where the rope touches sheave and drum (paper: 0.1 m).
    pub fine_length_m: f64,
    /// Length of rope, below the sheave, cut into fine segments.
    pub fine_span_m: f64,
    /// Ratio of successive segment lengths in the grading zone (≥ 1).
    pub growth_ratio: f64,
    /// Largest segment length, in the water column.
    pub coarse_length_m: f64,
}

impl Default for SegmentPlan {
    fn default() -> Self {
        SegmentPlan {
            fine_length_m: 0.1,
            fine_span_m: 5.0,
            growth_ratio: 1.2,
            coarse_length_m: 20.0,
        }
    }
}

/// Lengths of the segments of a rope `length_m` long from the sheave down to the
/// load, summing to `length_m`. Fine segments over `fine_span_m`, then each segment
/// `growth_ratio` times the previous up to `coarse_length_m`; the last segment
/// absorbs the remainder (never shorter than half a fine segment).
pub fn segment_lengths(p: &SegmentPlan, length_m: f64) -> Vec<f64> {
    let mut out = Vec::new();
    plan(p, length_m, |l| out.push(l));
    out
}

/// Number of segments [`segment_lengths`] would give, without allocating; None if
/// the plan's numbers are not finite and positive.
pub fn segment_count(p: &SegmentPlan, length_m: f64) -> Option<usize> {
    let ok = |x: f64| x.is_finite() && x > 0.0;
    let finite = ok(p.fine_length_m)
        && ok(p.coarse_length_m)
        && ok(length_m)
        && p.growth_ratio.is_finite()
        && p.fine_span_m.is_finite();
    if !finite || p.growth_ratio < 1.0 {
        return None;
    }
    // A plan that cannot exceed the cap without running away: bound the count.
    if length_m / p.fine_length_m.min(p.coarse_length_m) > 1e9 {
        return Some(usize::MAX);
    }
    let mut n = 0usize;
    plan(p, length_m, |_| n += 1);
    Some(n)
}

fn plan(p: &SegmentPlan, total: f64, mut emit: impl FnMut(f64)) {
    let mut done = 0.0;
    let mut len = p.fine_length_m;
    let tiny = 0.5 * p.fine_length_m;
    while total - done > 1e-9 {
        let remaining = total - done;
        let mut l = len.min(remaining);
        if remaining - l < tiny {
            l = remaining;
        }
        emit(l);
        done += l;
        if done >= p.fine_span_m {
            len = (len * p.growth_ratio).min(p.coarse_length_m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(fine: f64, span: f64, growth: f64, coarse: f64) -> SegmentPlan {
        SegmentPlan {
            fine_length_m: fine,
            fine_span_m: span,
            growth_ratio: growth,
            coarse_length_m: coarse,
        }
    }

    /// The plan covers the rope exactly, fine segments first, growing by the
    /// ratio (the last one absorbing the remainder) up to the coarse length, and
    /// its count agrees with the count that does not allocate.
    #[test]
    fn plan_sums_to_the_rope_and_grades_geometrically() {
        let r = plan(0.1, 5.0, 1.2, 20.0);
        let l = segment_lengths(&r, 1000.0);
        let total: f64 = l.iter().sum();
        assert!((total - 1000.0).abs() < 1e-9, "{total}");
        assert_eq!(segment_count(&r, 1000.0), Some(l.len()));
        let fine = l.iter().take_while(|&&x| (x - 0.1).abs() < 1e-12).count();
        assert_eq!(
            fine,
            50 + 1,
            "fine span of 5 m in 0.1 m segments, then growth"
        );
        for w in l[fine..l.len() - 1].windows(2) {
            let ratio = w[1] / w[0];
            assert!(
                (ratio - 1.2).abs() < 1e-9 || (w[1] - 20.0).abs() < 1e-12,
                "{w:?}"
            );
        }
        assert!(l.iter().all(|&x| x <= 20.0 + 1e-12));
        // The last segment is never shorter than half a fine one.
        assert!(*l.last().unwrap() >= 0.05);
        // Uniform plan: 50 segments of 20 m.
        let u = segment_lengths(&plan(20.0, 0.0, 1.0, 20.0), 1000.0);
        assert_eq!(u.len(), 50);
        assert!(u.iter().all(|&x| (x - 20.0).abs() < 1e-12));
        // Numbers that cannot make a plan have no count.
        assert_eq!(segment_count(&plan(0.1, 5.0, 0.5, 20.0), 1000.0), None);
    }
}
