//! Checks of `[bare_line]`.

use super::Validator;
use crate::input::text::missing_file;
use crate::input::{AhcMode, Model, Scene, TopMotion};

impl Scene {
    /// `[bare_line]`.
    pub(super) fn validate_bare_line(&self, v: &mut Validator) {
        if let Some(b) = &self.bare_line {
            v.check(
                self.model == Model::Flexible,
                "bare_line",
                "a bare line needs model = \"flexible\"",
            );
            v.range("bare_line.amplitude_m", b.amplitude_m, 0.0, 20.0, "m");
            v.range(
                "bare_line.lateral_amplitude_m",
                b.lateral_amplitude_m,
                0.0,
                20.0,
                "m",
            );
            v.range("bare_line.period_s", b.period_s, 0.1, 100.0, "s");
            v.range("bare_line.top_z_m", b.top_z_m, -1000.0, 100.0, "m");
            v.range("bare_line.ramp_s", b.ramp_s, 0.0, 3600.0, "s");
            match (b.top_motion, &b.record) {
                (TopMotion::Record, None) => v.problem(
                    "bare_line.record",
                    "is required with top_motion = \"record\"",
                ),
                (TopMotion::Record, Some(p)) => {
                    v.check(p.is_file(), "bare_line.record", missing_file(p))
                }
                (_, Some(_)) => v.problem(
                    "bare_line.record",
                    "is only used with top_motion = \"record\"",
                ),
                _ => {}
            }
            v.check(
                self.ahc.mode == AhcMode::Off,
                "ahc.mode",
                "a bare line has no winch: use ahc.mode = \"off\"",
            );
        }
    }
}
