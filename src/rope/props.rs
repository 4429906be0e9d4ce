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
    /// The axial dashpot.
    pub axial_damping: AxialDamping,
    /// Shear damping per joint (N·s/m).
    pub shear_damping_n_s_m: f64,
    /// Rotational damping per joint (N·m·s/rad).
    pub rotational_damping_n_m_s_rad: f64,
}

/// How the axial dashpot is given (`rope.damping`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxialDamping {
    /// The same on every joint (N·s/m; Table 3's C11, `axial_n_s_m`).
    PerJoint(f64),
    /// The wire's BA (N·s, force per unit strain rate; MoorDyn's, `axial_n_s`):
    /// a joint of elastic length l gets BA / l, as its stiffness is EA / l.
    Wire(f64),
}

impl AxialDamping {
    /// The dashpot of a joint of elastic length `l` (m), N·s/m.
    pub fn of_joint(self, l: f64) -> f64 {
        match self {
            AxialDamping::PerJoint(c) => c,
            AxialDamping::Wire(ba) => ba / l,
        }
    }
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

    /// Bushing damping (Table 3, force-based) of a joint of elastic length `l`
    /// (m), in the same axis order.
    pub fn bushing_damping(&self, l: f64) -> [f64; 6] {
        let (s, r) = (self.shear_damping_n_s_m, self.rotational_damping_n_m_s_rad);
        [self.axial_damping.of_joint(l), s, s, r, r, r]
    }

    /// Submerged weight per metre (N/m).
    pub fn wet_weight_per_m(&self, g: f64) -> f64 {
        (self.mass_per_m - self.displaced_per_m) * g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Given as the wire's BA, the axial dashpot divides by the joint's elastic
    /// length as the spring does: c/k is the same on a half-length end joint, and
    /// BA = c·20 m gives c on a 20 m joint. The other axes stay per joint.
    #[test]
    fn axial_damping_from_ba_scales_as_the_stiffness() {
        let mut r = RopeProps {
            diameter_m: 0.032,
            area_m2: 8.0425e-4,
            e_pa: 1.4e11,
            g_pa: 8.0e10,
            mass_per_m: 4.0,
            displaced_per_m: 0.8,
            axial_damping: AxialDamping::PerJoint(1000.0),
            shear_damping_n_s_m: 500.0,
            rotational_damping_n_m_s_rad: 10.0,
        };
        assert_eq!(r.bushing_damping(10.0), r.bushing_damping(20.0));
        r.axial_damping = AxialDamping::Wire(2.0e4);
        let (full, half) = (r.bushing_damping(20.0), r.bushing_damping(10.0));
        assert_eq!(full[0], 1000.0);
        assert_eq!(half[0], 2000.0);
        let ratio = |l: f64| r.bushing_damping(l)[0] / r.bushing_stiffness(l)[0];
        assert!((ratio(10.0) / ratio(20.0) - 1.0).abs() < 1e-12);
        assert_eq!(&half[1..], &full[1..]);
        assert_eq!(full[1], 500.0);
    }
}
