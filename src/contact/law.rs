//! The rope–wheel contact force law (Eq 13–15): Hertz stiffness, the Adams IMPACT
//! function with STEP-ramped damping, and regularised Coulomb friction.

/// Eq 13–15's parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactLaw {
    /// K_c: the force is K_c·x^e (N/m^e).
    pub stiffness: f64,
    /// e, the nonlinear collision index (Table 4: 1.5).
    pub exponent: f64,
    /// x_c max: the penetration at which the damping reaches c_max (Table 4: 0.1 mm).
    pub depth_m: f64,
    /// c_max (N·s/m).
    pub damping_n_s_m: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Slip speed below which friction is viscous (the regularisation, m/s).
    pub transition_speed_m_s: f64,
}

/// Eq 14: the Hertz contact stiffness K_c = 4/3·√R_c·E* of two bodies of radii
/// `r1`, `r2` (infinite for a flat one), Young's moduli `e1`, `e2` and Poisson's
/// ratios `nu1`, `nu2`.
pub fn hertz_stiffness(r1: f64, r2: f64, e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    let rc = 1.0 / (1.0 / r1 + 1.0 / r2);
    let e_star = 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
    4.0 / 3.0 * rc.sqrt() * e_star
}

/// Young's modulus and Poisson's ratio of the sheave's steel.
pub const SHEAVE_STEEL: (f64, f64) = (2.1e11, 0.3);

impl ImpactLaw {
    /// The defaults for a wire of `rope_diameter_m` and Young's modulus
    /// `rope_youngs_pa` (Poisson 0.3) on a steel sheave, and segments of
    /// `segment_mass_kg`:
    /// - K_c by Eq 14, the rope's radius on a flat face (the groove bottom is
    ///   flat across, and its curvature along the wrap is 40 times the rope's).
    ///   For the 32 mm wire this is 1.6·10¹⁰ N/m^1.5, which sinks a 0.1 m
    ///   segment under the wrap's 14 kN (87 kN line) by 0.09 mm: Table 4's
    ///   0.1 mm.
    /// - e = 1.5 and x_c max = 0.1 mm (Table 4).
    /// - c_max: critical damping of one segment on the spring's stiffness at
    ///   x_c max. (The paper's guideline of 0.1–1 % of K_c is in Adams' mm
    ///   units; taken in SI it is 80 times critical.)
    /// - v_s = 1 mm/s, Adams' default friction transition speed.
    pub fn standard(
        rope_diameter_m: f64,
        rope_youngs_pa: f64,
        segment_mass_kg: f64,
        friction: f64,
    ) -> ImpactLaw {
        let (e2, nu2) = SHEAVE_STEEL;
        let stiffness = hertz_stiffness(
            rope_diameter_m / 2.0,
            f64::INFINITY,
            rope_youngs_pa,
            0.3,
            e2,
            nu2,
        );
        let (exponent, depth_m): (f64, f64) = (1.5, 1e-4);
        let k_lin = exponent * stiffness * depth_m.powf(exponent - 1.0);
        ImpactLaw {
            stiffness,
            exponent,
            depth_m,
            damping_n_s_m: 2.0 * (k_lin * segment_mass_kg).sqrt(),
            friction,
            transition_speed_m_s: 1e-3,
        }
    }

    /// (x^e, x^(e−1)), with a square root for Table 4's e = 1.5.
    pub fn powers(&self, x: f64) -> (f64, f64) {
        if self.exponent == 1.5 {
            let r = x.sqrt();
            (x * r, r)
        } else {
            (x.powf(self.exponent), x.powf(self.exponent - 1.0))
        }
    }

    /// STEP(x, 0, 0, x_max, c_max): Adams' cubic ramp of the damping.
    pub fn damping_at(&self, x: f64) -> f64 {
        let s = (x / self.depth_m).clamp(0.0, 1.0);
        self.damping_n_s_m * s * s * (3.0 - 2.0 * s)
    }

    /// Penetration under the normal force `f` (the inverse of the spring part).
    pub fn depth_for(&self, f: f64) -> f64 {
        (f.max(0.0) / self.stiffness).powf(1.0 / self.exponent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq 14 for two equal steel spheres of radius R against the closed form
    /// K = (4/3)·E*·√(R*), E* = E/(2(1 − ν²)), R* = R/2.
    #[test]
    fn hertz_stiffness_closed_form() {
        let (e, nu, r) = (2.1e11, 0.3, 0.016);
        let k = hertz_stiffness(r, r, e, nu, e, nu);
        let want = 4.0 / 3.0 * (e / (2.0 * (1.0 - nu * nu))) * (r / 2.0).sqrt();
        assert!((k / want - 1.0).abs() < 1e-12, "{k} vs {want}");
    }
}
