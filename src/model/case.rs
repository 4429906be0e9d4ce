//! The case of a scene in words ([`Case`]), for summary.json and the plots.

use crate::input::{Scene, SeaSource, SpectrumKind};
use crate::observe::case::Case;

/// The case of a validated scene.
pub fn describe(scene: &Scene) -> Case {
    let s = &scene.sea;
    let sea = if let Some(b) = &scene.bare_line {
        format!("{}, top motion {:?}", Case::BARE_LINE, b.top_motion).to_lowercase()
    } else {
        match s.source {
            SeaSource::Calm => "calm".to_string(),
            SeaSource::Record => {
                let name = s
                    .record
                    .as_ref()
                    .and_then(|p| p.file_name())
                    .map(|f| f.to_string_lossy().to_string())
                    .unwrap_or_default();
                format!("motion record {name}")
            }
            SeaSource::Spectrum => {
                let mut parts = vec![];
                if let Some(n) = s.sea_state {
                    parts.push(format!("sea state {n}"));
                }
                let kind = match s.spectrum {
                    SpectrumKind::PiersonMoskowitz => "P–M",
                    SpectrumKind::Jonswap => "JONSWAP",
                };
                let mut spec = kind.to_string();
                if let Some(h) = s.hs_m {
                    spec += &format!(" Hs {h:.2} m");
                }
                if let Some(t) = s.tp_s {
                    spec += &format!(" Tp {t:.1} s");
                }
                parts.push(spec);
                parts.push(format!("heading {:.0}°", s.heading_deg));
                parts.join(", ")
            }
        }
    };
    Case {
        sea,
        ahc_mode: format!("{:?}", scene.ahc.mode).to_lowercase(),
        duration_s: scene.simulation.duration_s,
    }
}
