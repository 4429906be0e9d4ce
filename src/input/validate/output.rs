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
    }
}
