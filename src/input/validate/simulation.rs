//! Checks of `[simulation]`.

use super::Validator;
use crate::input::Scene;

impl Scene {
    /// `[simulation]`.
    pub(super) fn validate_simulation(&self, v: &mut Validator) {
        let s = &self.simulation;
        v.range("simulation.duration_s", s.duration_s, 1e-3, 86_400.0, "s");
        if let Some(d) = s.water_depth_m {
            // The deepest trench is under 11 km.
            v.range("simulation.water_depth_m", d, 1.0, 11_000.0, "m");
        }
        v.range("simulation.dt_s", s.dt_s, 1e-6, 0.1, "s");
        v.range(
            "simulation.output_interval_s",
            s.output_interval_s,
            1e-6,
            60.0,
            "s",
        );
        if s.dt_s.is_finite() && s.output_interval_s.is_finite() && s.dt_s > 0.0 {
            let n = s.output_interval_s / s.dt_s;
            v.check(
                n >= 1.0 - 1e-9 && (n - n.round()).abs() < 1e-6,
                "simulation.output_interval_s",
                format!(
                    "must be a whole multiple of simulation.dt_s = {} s (got {} s, ratio {n:.4})",
                    s.dt_s, s.output_interval_s
                ),
            );
        }
        if s.duration_s.is_finite() && s.dt_s.is_finite() && s.dt_s > 0.0 {
            v.check(
                s.duration_s >= s.dt_s,
                "simulation.duration_s",
                format!(
                    "{} s is shorter than one step (simulation.dt_s = {} s): the run would \
                     take no step",
                    s.duration_s, s.dt_s
                ),
            );
            v.check(
                s.output_interval_s <= s.duration_s || s.output_interval_s.is_nan(),
                "simulation.output_interval_s",
                format!(
                    "{} s is longer than the run (simulation.duration_s = {} s): the series \
                     would hold only its first sample",
                    s.output_interval_s, s.duration_s
                ),
            );
            let n = s.duration_s / s.dt_s;
            v.check(
                n < 1.0 || (n - n.round()).abs() < 1e-6 * n.max(1.0),
                "simulation.duration_s",
                format!(
                    "{} s is not a whole number of steps of simulation.dt_s = {} s ({n:.4}); the \
                     run would end {:.4} s early or late",
                    s.duration_s,
                    s.dt_s,
                    (n - n.round()).abs() * s.dt_s
                ),
            );
            v.check(
                s.duration_s / s.dt_s <= 2.0e8,
                "simulation.dt_s",
                "gives more than 2e8 steps for simulation.duration_s; raise dt_s or shorten the run",
            );
        }
        v.range("simulation.gravity_m_s2", s.gravity_m_s2, 9.7, 9.9, "m/s²");
        v.range(
            "simulation.water_density_kg_m3",
            s.water_density_kg_m3,
            990.0,
            1060.0,
            "kg/m³ (seawater ≈ 1025; a value near 1.025 is g/cm³)",
        );
        v.range(
            "simulation.initial_swing_deg",
            s.initial_swing_deg,
            -60.0,
            60.0,
            "deg",
        );
        v.count("simulation.substeps", s.substeps.into(), 1, 1000);
        v.count(
            "simulation.pgs_iterations",
            s.pgs_iterations.into(),
            1,
            1000,
        );
        v.count(
            "simulation.stabilization_iterations",
            s.stabilization_iterations.into(),
            0,
            100,
        );
        v.range("simulation.rho_infinity", s.rho_infinity, 0.0, 1.0, "");
        v.range_opt(
            "simulation.step_tolerance_m",
            s.step_tolerance_m,
            (1e-9, 0.1),
            "m",
            Some(
                "the local position error allowed per step; 1e-4 m at dt 20 ms gives the \
                 MoorDyn cross-check's slack cases, docs/convergence.md",
            ),
        );
    }
}
