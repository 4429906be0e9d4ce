//! Quantities derived from a scene's data that validation and the physics both
//! use.

use std::f64::consts::PI;

use super::Scene;
use crate::contact::SheaveGeometry;
use crate::rope::{AxialDamping, RopeProps};

impl Scene {
    /// The rope's section and material properties.
    pub fn rope_props(&self) -> RopeProps {
        let r = &self.rope;
        RopeProps {
            diameter_m: r.diameter_m,
            area_m2: r.area_m2,
            e_pa: r.youngs_modulus_pa,
            g_pa: r.shear_modulus_pa,
            mass_per_m: r.mass_per_length_kg_m,
            displaced_per_m: self.simulation.water_density_kg_m3 * PI * r.diameter_m.powi(2) / 4.0,
            // Validation leaves exactly one of the two.
            axial_damping: match (r.damping.axial_n_s, r.damping.axial_n_s_m) {
                (Some(ba), _) => AxialDamping::Wire(ba),
                (None, c) => AxialDamping::PerJoint(c.unwrap_or(0.0)),
            },
            shear_damping_n_s_m: r.damping.shear_n_s_m,
            rotational_damping_n_m_s_rad: r.damping.rotational_n_m_s_rad,
        }
    }

    /// Static tension at the top of the hanging line (N): the load's submerged
    /// weight plus the rope's (the rope taken as all under water).
    pub fn static_top_tension_n(&self) -> f64 {
        self.load_submerged_weight_n()
            + self
                .rope_props()
                .wet_weight_per_m(self.simulation.gravity_m_s2)
                * self.rope.length_m
    }

    /// The hoisting sheave's groove and flanges for this rope.
    pub fn sheave_geometry(&self) -> SheaveGeometry {
        let s = &self.sheave;
        SheaveGeometry::new(
            s.diameter_m,
            s.groove_radius_ratio,
            s.groove_depth_ratio,
            s.throat_angle_deg,
            s.mass_kg,
            self.rope.diameter_m,
        )
    }
}
