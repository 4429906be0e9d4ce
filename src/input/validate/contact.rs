//! Checks of `[contact]`.

use super::Validator;
use crate::input::{LineSolver, Model, Scene};

impl Scene {
    /// `[contact]`.
    pub(super) fn validate_contact(&self, v: &mut Validator) {
        let r = &self.rope;
        if let Some(c) = &self.contact {
            v.check(
                self.model == Model::Flexible,
                "contact",
                "the contact model needs model = \"flexible\"",
            );
            v.check(
                self.bare_line.is_none(),
                "contact",
                "a bare line has no sheave: remove [contact] or [bare_line]",
            );
            v.range_hint(
                "contact.segment_length_m",
                c.segment_length_m,
                0.02,
                1.0,
                "m",
                Some("shorter than the groove arc it resolves, longer than 2 cm"),
            );
            v.range("contact.friction", c.friction, 0.0, 1.0, "");
            // The direct solve's step limit on the rope over the sheave: its
            // segments carry the line's tension with mass-scaled inertia.
            if self.simulation.line_solver == LineSolver::Direct
                && c.mass_scale > 0.0
                && r.mass_per_length_kg_m > 0.0
            {
                let c_wave = self.transverse_wave_speed_m_s(r.mass_per_length_kg_m * c.mass_scale);
                let limit = c.segment_length_m / c_wave;
                v.check(
                    limit.is_nan() || limit <= 0.0 || self.simulation.dt_s <= limit,
                    "simulation.dt_s",
                    format!(
                        "{} s is too long for the direct solve of the rope over the sheave: \
                         a transverse wave (c = {c_wave:.1} m/s) crosses its {} m segments in \
                         {limit:.4} s; shorten dt_s or raise contact.mass_scale",
                        self.simulation.dt_s, c.segment_length_m
                    ),
                );
            }
            v.range(
                "contact.drum_side_length_m",
                c.drum_side_length_m,
                0.5,
                50.0,
                "m",
            );
            v.range(
                "contact.load_side_length_m",
                c.load_side_length_m,
                0.5,
                50.0,
                "m",
            );
            v.range("contact.bending_scale", c.bending_scale, 0.0, 1.0, "");
            v.range("contact.mass_scale", c.mass_scale, 1.0, 1e4, "");
            v.range("contact.drum_wound_m", c.drum_wound_m, 0.5, 50.0, "m");
            // Bounded below by the contact segment, once that one is valid.
            v.range(
                "contact.span_segment_length_m",
                c.span_segment_length_m,
                if (0.02..=1.0).contains(&c.segment_length_m) {
                    c.segment_length_m
                } else {
                    0.02
                },
                5.0,
                "m",
            );
            v.range("contact.substeps", c.substeps as f64, 1.0, 256.0, "");
            v.range(
                "contact.pgs_iterations",
                c.pgs_iterations as f64,
                1.0,
                64.0,
                "",
            );
        }
    }
}
