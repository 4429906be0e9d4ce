//! Checks of `[sheave]`, `[drum]` and `[ahc]`.

use super::Validator;
use crate::input::{AhcMode, Model, Scene};

impl Scene {
    /// `[sheave]`.
    pub(super) fn validate_sheave(&self, v: &mut Validator) {
        let sh = &self.sheave;
        if sh.diameter_m != 0.0 {
            v.range(
                "sheave.diameter_m",
                sh.diameter_m,
                0.05,
                10.0,
                "m (0 = 40·d)",
            );
        }
        v.range("sheave.mass_kg", sh.mass_kg, 1.0, 1e5, "kg");
        v.range(
            "sheave.groove_radius_ratio",
            sh.groove_radius_ratio,
            0.5,
            0.7,
            "× rope diameter",
        );
        v.range(
            "sheave.groove_depth_ratio",
            sh.groove_depth_ratio,
            0.1,
            5.0,
            "× rope diameter",
        );
        v.range(
            "sheave.throat_angle_deg",
            sh.throat_angle_deg,
            10.0,
            90.0,
            "deg (wire-rope sheaves: 30–60°)",
        );
    }
}

impl Scene {
    /// `[drum]`.
    pub(super) fn validate_drum(&self, v: &mut Validator) {
        let dr = &self.drum;
        if dr.barrel_diameter_m != 0.0 {
            v.range(
                "drum.barrel_diameter_m",
                dr.barrel_diameter_m,
                0.05,
                10.0,
                "m (0 = 30·d)",
            );
        }
        v.range("drum.width_m", dr.width_m, 0.05, 20.0, "m");
        v.range("drum.inertia_kg_m2", dr.inertia_kg_m2, 0.01, 1e7, "kg·m²");
        for (i, x) in dr.position_m.iter().enumerate() {
            v.range(&format!("drum.position_m[{i}]"), *x, -500.0, 500.0, "m");
        }
    }
}

impl Scene {
    /// `[ahc]`.
    pub(super) fn validate_ahc(&self, v: &mut Validator) {
        let h = &self.ahc;
        v.range_hint(
            "ahc.sensor_delay_s",
            h.sensor_delay_s,
            0.0,
            1.0,
            "s",
            (h.sensor_delay_s > 1.0).then_some("motion sensors lag by milliseconds: 50 ms is 0.05"),
        );
        v.range("ahc.sensor_noise_m", h.sensor_noise_m, 0.0, 1.0, "m");
        v.range("ahc.sensor_bias_m", h.sensor_bias_m, -1.0, 1.0, "m");
        v.range("ahc.kp_per_s", h.kp_per_s, 0.0, 1e3, "1/s");
        v.range("ahc.ki_per_s2", h.ki_per_s2, 0.0, 1e3, "1/s²");
        v.range("ahc.kd", h.kd, 0.0, 1e3, "");
        v.range("ahc.feedforward_gain", h.feedforward_gain, 0.0, 2.0, "");
        v.range("ahc.max_speed_m_s", h.max_speed_m_s, 1e-3, 20.0, "m/s");
        v.range("ahc.max_accel_m_s2", h.max_accel_m_s2, 1e-3, 50.0, "m/s²");
        v.range("ahc.max_torque_n_m", h.max_torque_n_m, 1.0, 1e8, "N·m");
        v.range("ahc.sample_period_s", h.sample_period_s, 0.0, 1.0, "s");
        if h.sample_period_s > 0.0 && self.simulation.dt_s > 0.0 {
            let ratio = h.sample_period_s / self.simulation.dt_s;
            v.check(
                (ratio - ratio.round()).abs() < 1e-6 && ratio.round() >= 1.0,
                "ahc.sample_period_s",
                format!(
                    "must be a whole multiple of simulation.dt_s = {} s (got {} s, ratio {ratio:.4})",
                    self.simulation.dt_s, h.sample_period_s
                ),
            );
        }
        if self.model == Model::Rigid {
            v.check(
                h.mode != AhcMode::Realistic,
                "ahc.mode",
                "\"realistic\" needs model = \"flexible\"; the rigid model supports \"off\" and \"ideal\"",
            );
            // The rigid model's AHC acts inside each RK4 stage; a caller's command
            // is set between steps.
            v.check(
                h.mode != AhcMode::External,
                "ahc.mode",
                "\"external\" needs model = \"flexible\" (the rigid model's AHC acts inside \
                 each RK4 stage); the rigid model supports \"off\" and \"ideal\"",
            );
        }
    }
}
