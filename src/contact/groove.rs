//! The exact narrow phase of a rope on a grooved wheel or a flanged drum.
//!
//! The groove is a surface of revolution, so the distance from a point to it is
//! the distance, in the meridional plane (lateral y, radius ρ), from (y, ρ) to the
//! groove's profile, the same polyline whose revolution the parry compound of
//! [`SheaveGeometry::shape`] approximates with 96-gons.

use super::geometry::SheaveGeometry;

/// The groove's profile in the meridional plane: points (y, ρ), the solid below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveProfile {
    pts: [[f64; 2]; 8],
}

/// A sphere touching the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Penetration (negative: a gap).
    pub depth_m: f64,
    /// Unit normal out of the wheel, (y, ρ).
    pub normal: [f64; 2],
}

impl GrooveProfile {
    /// The profile of `g`: outer flange face, flange top, flank, groove bottom,
    /// and the same mirrored.
    pub fn new(g: &SheaveGeometry) -> Self {
        Self::with(
            g.bottom_half_width_m,
            g.root_radius_m,
            g.lip_offset_m(),
            g.flange_radius_m(),
            g.flange_thickness_m,
        )
    }

    /// A drum: barrel of radius `barrel_m` between flanges `half_width_m` from
    /// the mid-plane, of radius `flange_m` and thickness `thickness_m`.
    pub fn drum(barrel_m: f64, half_width_m: f64, flange_m: f64, thickness_m: f64) -> Self {
        Self::with(half_width_m, barrel_m, half_width_m, flange_m, thickness_m)
    }

    /// Bottom of half width `b` at radius `r0`, straight sides out to the lips at
    /// `lip` and radius `rf`, flange tops `t` wide.
    fn with(b: f64, r0: f64, lip: f64, rf: f64, t: f64) -> Self {
        let o = lip + t;
        GrooveProfile {
            pts: [
                [-o, 0.0],
                [-o, rf],
                [-lip, rf],
                [-b, r0],
                [b, r0],
                [lip, rf],
                [o, rf],
                [o, 0.0],
            ],
        }
    }

    /// The largest radius of the profile (the flange tips).
    pub fn outer_radius_m(&self) -> f64 {
        self.pts.iter().map(|p| p[1]).fold(0.0, f64::max)
    }

    /// Every edge within `reach` of the point (y, ρ) (a sphere of that radius
    /// centred there), calling `f` with each. A corner shared by two edges counts
    /// once.
    pub fn touches(&self, y: f64, rho: f64, radius: f64, reach: f64, mut f: impl FnMut(Touch)) {
        let last = self.pts.len() - 2;
        for (i, w) in self.pts.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let e = [b[0] - a[0], b[1] - a[1]];
            let len2 = e[0] * e[0] + e[1] * e[1];
            let t = (((y - a[0]) * e[0] + (rho - a[1]) * e[1]) / len2).clamp(0.0, 1.0);
            // The end corner belongs to the next edge.
            if t >= 1.0 && i < last {
                continue;
            }
            let c = [a[0] + t * e[0], a[1] + t * e[1]];
            let d = [y - c[0], rho - c[1]];
            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if dist >= reach || dist < 1e-12 {
                continue;
            }
            f(Touch {
                depth_m: radius - dist,
                normal: [d[0] / dist, d[1] / dist],
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The narrow phase against hand geometry: a rope sphere sitting on the groove
    /// bottom touches it along +ρ with depth r − (ρ − r0); one against a flank
    /// touches along the flank's normal; one far from the wheel touches nothing.
    #[test]
    fn groove_narrow_phase_by_hand() {
        // Flat bottom 60 mm wide at r0 = 0.5 m (wider than the rope, so a rope on
        // it touches only it), flanks out to lips at ±50 mm and ρ = 0.55 m,
        // flanges 20 mm thick.
        let g = GrooveProfile::with(0.03, 0.5, 0.05, 0.55, 0.02);
        assert_eq!(g.outer_radius_m(), 0.55);
        let r = 0.016;
        let mut hits = vec![];
        g.touches(0.0, 0.5 + r - 1e-4, r, r, |t| hits.push(t));
        assert_eq!(hits.len(), 1, "{hits:?}");
        assert!((hits[0].depth_m - 1e-4).abs() < 1e-12);
        assert!((hits[0].normal[0]).abs() < 1e-12 && (hits[0].normal[1] - 1.0).abs() < 1e-12);

        // On the right flank, from (b, r0) to (lip, rf): its normal is
        // the edge's left normal (−Δρ, Δy)/|…|, out of the solid into the groove.
        let (ax, ay, bx, by): (f64, f64, f64, f64) = (0.03, 0.5, 0.05, 0.55);
        let (ex, ey) = (bx - ax, by - ay);
        let len = (ex * ex + ey * ey).sqrt();
        let n = [-ey / len, ex / len];
        let mid = [0.5 * (ax + bx), 0.5 * (ay + by)];
        let gap = 0.005;
        let centre = [mid[0] + n[0] * (r + gap), mid[1] + n[1] * (r + gap)];
        let mut hits = vec![];
        g.touches(centre[0], centre[1], r, 2.0 * r, |t| hits.push(t));
        let flank = hits
            .iter()
            .find(|t| (t.normal[0] - n[0]).abs() < 1e-9 && (t.normal[1] - n[1]).abs() < 1e-9)
            .expect("the flank is touched along its normal");
        assert!((flank.depth_m + gap).abs() < 1e-12, "{flank:?}");

        let mut hits = vec![];
        g.touches(0.0, 0.7, r, r, |t| hits.push(t));
        assert!(hits.is_empty());
    }
}
