//! Checks of `[rope]` and `[load]`.

use super::Validator;
use super::number;
use crate::input::{LineSolver, Model, Scene};

/// The longest rope (m).
const MAX_LENGTH_M: f64 = 12_000.0;

impl Scene {
    /// `[rope]`, and the step limit of the direct solve on its segments.
    pub(super) fn validate_rope(&self, v: &mut Validator) {
        let r = &self.rope;
        v.range_hint(
            "rope.diameter_m",
            r.diameter_m,
            1e-3,
            0.2,
            "m",
            (r.diameter_m > 0.2)
                .then_some("it looks like millimetres or centimetres; 32 mm is 0.032"),
        );
        v.range_hint(
            "rope.youngs_modulus_pa",
            r.youngs_modulus_pa,
            1e9,
            3e11,
            "Pa",
            (r.youngs_modulus_pa > 1e3 && r.youngs_modulus_pa < 1e7)
                .then_some("it looks like N/mm²; 140 000 N/mm² is 1.4e11 Pa"),
        );
        v.range("rope.shear_modulus_pa", r.shear_modulus_pa, 1e8, 2e11, "Pa");
        if r.area_m2 != 0.0 {
            v.range("rope.area_m2", r.area_m2, 1e-7, 0.05, "m² (0 = πd²/4)");
            if r.diameter_m.is_finite() && r.area_m2.is_finite() {
                v.check(
                    r.area_m2 <= std::f64::consts::PI * r.diameter_m.powi(2) / 4.0 * 1.0001,
                    "rope.area_m2",
                    "is larger than the full circle of rope.diameter_m",
                );
            }
        }
        v.range_hint(
            "rope.mass_per_length_kg_m",
            r.mass_per_length_kg_m,
            1e-3,
            500.0,
            "kg/m",
            None,
        );
        v.range("rope.length_m", r.length_m, 1.0, MAX_LENGTH_M, "m");
        v.range(
            "rope.normal_drag_coefficient",
            r.normal_drag_coefficient,
            0.0,
            3.0,
            "",
        );
        v.range(
            "rope.tangential_drag_coefficient",
            r.tangential_drag_coefficient,
            0.0,
            1.0,
            "",
        );
        let sp = &r.segments;
        v.range(
            "rope.segments.fine_length_m",
            sp.fine_length_m,
            0.01,
            100.0,
            "m",
        );
        v.range(
            "rope.segments.fine_span_m",
            sp.fine_span_m,
            0.0,
            1000.0,
            "m",
        );
        v.range("rope.segments.growth_ratio", sp.growth_ratio, 1.0, 3.0, "");
        v.range(
            "rope.segments.coarse_length_m",
            sp.coarse_length_m,
            0.01,
            1000.0,
            "m",
        );
        if sp.fine_length_m.is_finite() && sp.coarse_length_m.is_finite() {
            v.check(
                sp.coarse_length_m >= sp.fine_length_m,
                "rope.segments.coarse_length_m",
                "must be at least rope.segments.fine_length_m",
            );
        }
        if sp.fine_length_m.is_finite() && r.length_m.is_finite() {
            v.check(
                sp.fine_length_m <= r.length_m,
                "rope.segments.fine_length_m",
                "must not exceed rope.length_m",
            );
        }
        // The count on a length outside its range says nothing more.
        if self.model == Model::Flexible
            && r.length_m <= MAX_LENGTH_M
            && let Some(n) = crate::rope::plan::segment_count(&r.segments, r.length_m)
        {
            v.check(
                n <= 20_000,
                "rope.segments",
                format!(
                    "gives {n} segments (more than 20 000): raise fine_length_m or coarse_length_m"
                ),
            );
        }
        // The direct solve linearises about the geometry at the start of the step,
        // so a transverse wave must not cross a segment within a step: dt ≤ L/c
        // with c = √(T/m′) at the static top tension (snap loads raise c; the
        // implicit terms give the margin).
        if self.model == Model::Flexible
            && self.simulation.line_solver == LineSolver::Direct
            && crate::rope::plan::segment_count(&r.segments, r.length_m)
                .is_some_and(|n| n <= 20_000)
        {
            let shortest = crate::rope::plan::segment_lengths(&r.segments, r.length_m)
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            let c = self.transverse_wave_speed_m_s(r.mass_per_length_kg_m);
            let limit = shortest / c;
            if limit.is_finite() && limit > 0.0 {
                v.check(
                    self.simulation.dt_s <= limit,
                    "simulation.dt_s",
                    format!(
                        "{} s is too long for the direct solve: a transverse wave \
                         (c = {c:.0} m/s at the static tension) crosses the {shortest} m \
                         segments in {limit:.4} s; shorten dt_s or lengthen the segments \
                         (rope.segments.fine_length_m)",
                        self.simulation.dt_s
                    ),
                );
            }
        }
        let dmp = &r.damping;
        v.range_opt(
            "rope.damping.axial_n_s_m",
            dmp.axial_n_s_m,
            (0.0, 1e9),
            "N·s/m",
            None,
        );
        v.range_opt(
            "rope.damping.axial_n_s",
            dmp.axial_n_s,
            (0.0, 1e11),
            "N·s",
            None,
        );
        match (dmp.axial_n_s_m, dmp.axial_n_s) {
            (Some(_), None) | (None, Some(_)) => {}
            (Some(_), Some(_)) => v.problem(
                "rope.damping.axial_n_s",
                "given with rope.damping.axial_n_s_m: give one (axial_n_s_m, N·s/m, the same \
                 on every joint; axial_n_s, N·s, the wire's BA, divided by each joint's length)",
            ),
            (None, None) => v.problem(
                "rope.damping",
                "no axial damping: give axial_n_s_m (N·s/m per joint, Table 3's C11) or \
                 axial_n_s (N·s, the wire's BA as in MoorDyn)",
            ),
        }
        v.range(
            "rope.damping.shear_n_s_m",
            dmp.shear_n_s_m,
            0.0,
            1e9,
            "N·s/m",
        );
        v.range(
            "rope.damping.rotational_n_m_s_rad",
            dmp.rotational_n_m_s_rad,
            0.0,
            1e9,
            "N·m·s/rad",
        );
    }
}

impl Scene {
    /// `[load]`.
    pub(super) fn validate_load(&self, v: &mut Validator) {
        let s = &self.simulation;
        let l = &self.load;
        v.range_hint(
            "load.mass_kg",
            l.mass_kg,
            1.0,
            1e6,
            "kg",
            (l.mass_kg > 1e6).then_some("a mass in kg is expected, not grams or newtons"),
        );
        v.range("load.volume_m3", l.volume_m3, 0.0, 1e4, "m³");
        for (i, x) in l.size_m.iter().enumerate() {
            v.range(&format!("load.size_m[{i}]"), *x, 0.01, 100.0, "m");
        }
        let h = l.attachment_height_m;
        if v.range_opt("load.attachment_height_m", h, (0.0, 100.0), "m", None)
            && let Some(h) = h
        {
            // Above the top face the box hangs from a rigid offset (OrcaFlex's
            // 6D buoy connection): a sling set, taut. Slings longer than twice
            // the box's largest side swing apart from it: they are rope.
            let top = l.size_m[2] / 2.0;
            let side = l.size_m.iter().cloned().fold(0.0, f64::max);
            let most = top + 2.0 * side;
            if h > most * (1.0 + 1e-9) {
                v.problem(
                    "load.attachment_height_m",
                    format!(
                        "{} m is {:.3} m above the box's top face: the box would hang from a \
                         rigid arm {:.1} times its largest side ({} m); the attachment may be \
                         at most {:.3} m (the top face + 2 × the largest side, a taut sling \
                         set); count longer slings in rope.length_m",
                        number(h),
                        h - top,
                        (h - top) / side,
                        number(side),
                        most
                    ),
                );
            }
        }
        v.range(
            "load.drag_coefficient_x",
            l.drag_coefficient_x,
            0.0,
            10.0,
            "",
        );
        v.range("load.drag_area_x_m2", l.drag_area_x_m2, 0.0, 1e4, "m²");
        v.range(
            "load.drag_coefficient_z",
            l.drag_coefficient_z,
            0.0,
            10.0,
            "",
        );
        v.range("load.drag_area_z_m2", l.drag_area_z_m2, 0.0, 1e4, "m²");
        v.range(
            "load.added_mass_coefficient",
            l.added_mass_coefficient,
            0.0,
            5.0,
            "",
        );
        if [l.mass_kg, l.volume_m3, s.water_density_kg_m3]
            .iter()
            .all(|x| x.is_finite())
        {
            let buoyant = s.water_density_kg_m3 * l.volume_m3;
            v.check(
                l.mass_kg > buoyant,
                "load.mass_kg",
                format!(
                    "the load floats: {} kg in air against {:.1} kg of displaced water \
                     (load.volume_m3 × simulation.water_density_kg_m3); a hanging load must be \
                     heavier than the water it displaces{}",
                    l.mass_kg,
                    buoyant,
                    if l.volume_m3 > 100.0 {
                        " (load.volume_m3 in litres?)"
                    } else {
                        ""
                    }
                ),
            );
        }
    }
}
