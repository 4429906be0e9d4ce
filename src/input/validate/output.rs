//! Checks of `[output]`.

use super::Validator;
use crate::input::Scene;

impl Scene {
    /// `[output]`.
    pub(super) fn validate_output(&self, v: &mut Validator) {
        if let Some(d) = &self.output.dir {
            let t = d.to_string_lossy();
            v.check(
                !t.contains('\\'),
                "output.dir",
                format!("`{t}` holds a backslash: paths here are written with `/`"),
            );
            v.check(
                !t.starts_with('~'),
                "output.dir",
                format!("`{t}` starts with `~`, which only a shell expands; write the folder out"),
            );
            v.check(
                matches!(
                    d.components().next_back(),
                    Some(std::path::Component::Normal(_))
                ),
                "output.dir",
                format!("`{t}` does not name a folder of its own"),
            );
        }
        v.range(
            "output.record_fps",
            self.output.record_fps,
            0.1,
            1000.0,
            "frames per simulated second",
        );
        if let Some(x) = self.output.along_line_interval_s {
            let f = "output.along_line_interval_s";
            v.check(
                self.model == crate::input::Model::Flexible,
                f,
                "along-line results need the flexible model's segments; model = \"rigid\" \
                 has none (remove the field, or use model = \"flexible\")",
            );
            let dt = self.simulation.dt_s;
            let n = x / dt;
            v.check(
                x.is_finite() && x > 0.0 && x <= self.simulation.duration_s.max(dt),
                f,
                format!(
                    "{x} s: must be positive and at most simulation.duration_s = {} s",
                    self.simulation.duration_s
                ),
            );
            v.check(
                !(x.is_finite() && dt > 0.0) || (n >= 1.0 - 1e-9 && (n - n.round()).abs() < 1e-6),
                f,
                format!("must be a whole multiple of simulation.dt_s = {dt} s (got {x} s)"),
            );
        }
    }
}
