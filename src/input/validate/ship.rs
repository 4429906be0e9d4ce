//! Checks of `[sea]`, `[vessel]` and `[a_frame]`.

use super::Validator;
use crate::input::text::missing_file;
use crate::input::{Scene, SeaSource, SpectrumKind, sea_state_preset};

impl Scene {
    /// `[sea]`.
    pub(super) fn validate_sea(&self, v: &mut Validator) {
        let sea = &self.sea;
        if let Some(code) = sea.sea_state {
            v.check(
                sea_state_preset(code).is_some(),
                "sea.sea_state",
                format!("has no preset for {code}; presets exist for 3 and 4 (or give hs_m)"),
            );
        }
        if let Some(hs) = sea.hs_m {
            v.range("sea.hs_m", hs, 0.01, 20.0, "m");
            if let Some(p) = sea.sea_state.and_then(sea_state_preset)
                && hs.is_finite()
            {
                v.check(
                    hs >= p.hs_band_m.0 - 1e-9 && hs <= p.hs_band_m.1 + 1e-9,
                    "sea.hs_m",
                    format!(
                        "{hs} m is outside WMO sea state {}'s band {}–{} m",
                        p.code, p.hs_band_m.0, p.hs_band_m.1
                    ),
                );
            }
        }
        // The resolved scene is TOML again, whose integers are i64.
        v.check(
            i64::try_from(sea.seed).is_ok(),
            "sea.seed",
            format!(
                "{} is above 2^63 − 1, the largest seed the resolved scene (TOML, whose \
                 integers are i64) can hold",
                sea.seed
            ),
        );
        if let Some(tp) = sea.tp_s {
            v.range("sea.tp_s", tp, 1.0, 30.0, "s");
        }
        if let Some(g) = sea.gamma {
            v.range("sea.gamma", g, 1.0, 10.0, "");
        }
        v.range(
            "sea.omega_min_rad_s",
            sea.omega_min_rad_s,
            0.01,
            10.0,
            "rad/s",
        );
        v.range(
            "sea.omega_max_rad_s",
            sea.omega_max_rad_s,
            0.02,
            20.0,
            "rad/s",
        );
        if sea.omega_min_rad_s.is_finite() && sea.omega_max_rad_s.is_finite() {
            v.check(
                sea.omega_max_rad_s > sea.omega_min_rad_s,
                "sea.omega_max_rad_s",
                "must be greater than sea.omega_min_rad_s",
            );
        }
        // Only a spectrum sea has components (elsewhere the setting is refused
        // as not used).
        if sea.source == SeaSource::Spectrum {
            v.range_hint(
                "sea.components",
                sea.components as f64,
                crate::env::sea::MIN_COMPONENTS as f64,
                100_000.0,
                "",
                Some("fewer components do not make an irregular sea, only a few regular waves"),
            );
        }
        v.range("sea.heading_deg", sea.heading_deg, -360.0, 360.0, "deg");
        v.range("sea.ramp_s", sea.ramp_s, 0.0, 3600.0, "s");
        match sea.source {
            SeaSource::Spectrum => {
                v.check(
                    sea.hs_m.is_some() || sea.sea_state.is_some(),
                    "sea.hs_m",
                    "is required with source = \"spectrum\" (or give sea.sea_state = 3 or 4)",
                );
                v.check(
                    sea.record.is_none(),
                    "sea.record",
                    "is only used with source = \"record\"",
                );
                if sea.spectrum == SpectrumKind::PiersonMoskowitz {
                    v.check(
                        sea.tp_s.is_none() && sea.gamma.is_none(),
                        if sea.tp_s.is_some() {
                            "sea.tp_s"
                        } else {
                            "sea.gamma"
                        },
                        "the paper's P–M (Eq 2) has its peak fixed by Hs; use spectrum = \"jonswap\" to set tp_s or gamma",
                    );
                } else {
                    v.check(
                        sea.tp_s.is_some() || sea.sea_state.is_some(),
                        "sea.tp_s",
                        "is required with spectrum = \"jonswap\" (or give sea.sea_state)",
                    );
                }
            }
            SeaSource::Record => match &sea.record {
                None => v.problem("sea.record", "is required with source = \"record\""),
                Some(p) => v.check(p.is_file(), "sea.record", missing_file(p)),
            },
            SeaSource::Calm => {}
        }
    }
}

impl Scene {
    /// `[vessel]`.
    pub(super) fn validate_vessel(&self, v: &mut Validator) {
        let ve = &self.vessel;
        v.range("vessel.length_m", ve.length_m, 5.0, 500.0, "m");
        v.range("vessel.beam_m", ve.beam_m, 1.0, 100.0, "m");
        v.range("vessel.draft_m", ve.draft_m, 0.3, 30.0, "m");
        v.range("vessel.roll_period_s", ve.roll_period_s, 2.0, 60.0, "s");
        v.range(
            "vessel.roll_damping_ratio",
            ve.roll_damping_ratio,
            0.0,
            1.0,
            "(ratio of critical)",
        );
        v.range("vessel.gm_t_m", ve.gm_t_m, 0.05, 20.0, "m");
        if let Some(p) = &ve.rao_file {
            v.check(p.is_file(), "vessel.rao_file", missing_file(p));
        }
        v.range(
            "vessel.rao_wamit_ulen_m",
            ve.rao_wamit_ulen_m,
            0.001,
            10_000.0,
            "m",
        );
    }
}

impl Scene {
    /// `[a_frame]`.
    pub(super) fn validate_a_frame(&self, v: &mut Validator) {
        let a = &self.a_frame;
        v.range("a_frame.l_oa_m", a.l_oa_m, -500.0, 500.0, "m");
        v.range("a_frame.l_ab_m", a.l_ab_m, 0.0, 50.0, "m");
        v.range("a_frame.alpha_deg", a.alpha_deg, -90.0, 180.0, "deg");
    }
}
