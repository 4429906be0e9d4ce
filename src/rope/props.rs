//! Wire rope properties and the bushing stiffness of one segment (Eq 12).

use std::f64::consts::PI;

/// Section and material properties of the rope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RopeProps {
    /// Nominal diameter d.
    pub diameter_m: f64,
    /// Metallic area A.
    pub area_m2: f64,
    /// Young's modulus E.
    pub e_pa: f64,
    /// Shear modulus G_r.
    pub g_pa: f64,
    /// Mass per metre in air.
    pub mass_per_m: f64,
    /// Displaced water per metre, ρπd²/4.
    pub displaced_per_m: f64,
    /// Bushing damping: axial, shear, rotational.
    pub damping: [f64; 3],
}

impl RopeProps {
    /// EA.
    pub fn ea(&self) -> f64 {
        self.e_pa * self.area_m2
    }

    /// Bushing stiffness of a rope length `l` (Eq 12), ordered as rapier's joint
    /// axes [LinX (axial), LinY, LinZ (shear), AngX (torsion), AngY, AngZ (bending)]:
    /// K11 = EA/L, K22 = K33 = G_r·A/L, K44 = G_r·πR⁴/(2L), K55 = K66 = E·πR⁴/(4L).
    pub fn bushing_stiffness(&self, l: f64) -> [f64; 6] {
        let r4 = (self.diameter_m / 2.0).powi(4);
        let shear = self.g_pa * self.area_m2 / l;
        let bend = self.e_pa * PI * r4 / (4.0 * l);
        [
            self.ea() / l,
            shear,
            shear,
            self.g_pa * PI * r4 / (2.0 * l),
            bend,
            bend,
        ]
    }

    /// Bushing damping (Table 3, force-based) in the same axis order.
    pub fn bushing_damping(&self) -> [f64; 6] {
        let [a, s, r] = self.damping;
        [a, s, s, r, r, r]
    }

    /// Submerged weight per metre (N/m).
    pub fn wet_weight_per_m(&self, g: f64) -> f64 {
        (self.mass_per_m - self.displaced_per_m) * g
    }
}
