//! Reading a scene file: parse, resolve paths, validate, fill defaults.

use std::path::Path;

use crate::error::InputErrors;
use crate::input::source::SourceMap;

use super::text::locate;
use super::{Scene, SeaSource, SpectrumKind, sea_state_preset};
use crate::text::utf8_text;

impl Scene {
    /// Reads, parses and validates a scene file. Paths inside are resolved
    /// relative to the scene's folder.
    pub fn load(path: &Path) -> Result<Scene, InputErrors> {
        let bytes = crate::text::read_input(path).map_err(|e| {
            InputErrors::single(path, "(file)", format!("cannot read the scene file: {e}"))
        })?;
        let text = utf8_text(bytes, path, "a scene is TOML text")?;
        Scene::from_toml_str(&text, path)
    }

    /// Parses and validates scene text; `path` names the file in errors and is the
    /// base for relative paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Scene, InputErrors> {
        let map = SourceMap::new(text);
        let has_content = text
            .lines()
            .any(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        if !has_content {
            return Err(InputErrors::single(
                path,
                "(file)",
                "the scene file is empty; it needs at least name, model, [simulation], [sea], \
                 [vessel], [a_frame], [rope] and [load]",
            ));
        }
        let mut scene: Scene = toml::from_str(text)
            .map_err(|e| crate::input::source::type_errors::<Scene>(text, &e, path))?;
        let base = path.parent().unwrap_or(Path::new("."));
        if let Some(r) = &scene.sea.record {
            scene.sea.record = Some(base.join(r));
        }
        if let Some(r) = &scene.vessel.rao_file {
            scene.vessel.rao_file = Some(base.join(r));
        }
        if let Some(b) = &mut scene.bare_line
            && let Some(r) = &b.record
        {
            b.record = Some(base.join(r));
        }
        let mut problems = scene.validate();
        if scene.bare_line.is_none() {
            for section in ["sea", "vessel", "a_frame"] {
                if map.span_of(section).is_none() {
                    problems.push((
                        section.to_string(),
                        format!(
                            "missing section [{section}] (required unless [bare_line] is given)"
                        ),
                    ));
                }
            }
        }
        if problems.is_empty() {
            scene.fill_defaults();
            Ok(scene)
        } else {
            Err(locate(&map, path, problems))
        }
    }

    /// Replaces "0 means default" values by the derived defaults and applies sea-state
    /// presets. Call only on a validated scene.
    fn fill_defaults(&mut self) {
        let d = self.rope.diameter_m;
        if self.rope.area_m2 == 0.0 {
            self.rope.area_m2 = std::f64::consts::PI * d * d / 4.0;
        }
        if self.sheave.diameter_m == 0.0 {
            self.sheave.diameter_m = 40.0 * d;
        }
        if self.drum.barrel_diameter_m == 0.0 {
            self.drum.barrel_diameter_m = 30.0 * d;
        }
        if let Some(p) = self.sea.sea_state.and_then(sea_state_preset) {
            if self.sea.hs_m.is_none() {
                self.sea.hs_m = Some(p.hs_m);
            }
            if self.sea.tp_s.is_none() && self.sea.spectrum == SpectrumKind::Jonswap {
                self.sea.tp_s = Some(p.tp_s);
            }
        }
        if self.sea.source == SeaSource::Spectrum
            && self.sea.spectrum == SpectrumKind::Jonswap
            && self.sea.gamma.is_none()
        {
            let (hs, tp) = (self.sea.hs_m.unwrap_or(1.0), self.sea.tp_s.unwrap_or(5.0));
            self.sea.gamma = Some(crate::env::sea::dnv_gamma(hs, tp));
        }
    }
}
