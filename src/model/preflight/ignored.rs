//! Settings the file gives that the chosen model would not use.

use crate::input::{AhcMode, MotionModel, RaoFormat, Scene, SeaSource, TopMotion};

use super::{Problems, written};

/// Settings the file gives that the chosen model would not use: refused, so no
/// one believes a result depends on them.
pub(super) fn ignored_settings(s: &Scene, doc: &toml::Table, p: &mut Problems) {
    // `drum.body = false` is the default written out, not a setting.
    let mut refuse = |field: &str, why: &str| {
        if written(doc, field) && (field != "drum.body" || s.drum.body) {
            p.push((field.to_string(), format!("is not used: {why}; remove it")));
        }
    };
    if s.bare_line.is_some() {
        for sec in ["sea", "vessel", "a_frame", "sheave", "drum"] {
            refuse(
                sec,
                "a bare line has no ship, sea, A-frame, sheave or drum (its top follows \
                 [bare_line])",
            );
        }
    }
    if s.model == crate::input::Model::Rigid {
        let why = "only the flexible model uses it (model = \"rigid\")";
        for f in [
            "rope.tangential_drag_coefficient",
            "simulation.substeps",
            "simulation.pgs_iterations",
            "simulation.stabilization_iterations",
            "simulation.line_solver",
            "rope.segments",
            "rope.damping",
            "rope.prestretch",
            "drum.body",
        ] {
            refuse(f, why);
        }
    } else {
        refuse(
            "simulation.initial_swing_deg",
            "only the rigid model starts from a swing angle",
        );
    }
    if s.ahc.mode != AhcMode::Realistic {
        for f in [
            "ahc.sensor_delay_s",
            "ahc.sensor_noise_m",
            "ahc.sensor_bias_m",
            "ahc.kp_per_s",
            "ahc.ki_per_s2",
            "ahc.kd",
            "ahc.feedforward_gain",
            "ahc.max_speed_m_s",
            "ahc.max_accel_m_s2",
            "ahc.max_torque_n_m",
            "ahc.sample_period_s",
        ] {
            refuse(
                f,
                "only the realistic compensator (ahc.mode = \"realistic\") has a sensor, gains \
                 and limits",
            );
        }
    }
    if s.simulation.line_solver != crate::input::LineSolver::GeneralizedAlpha {
        for f in ["simulation.rho_infinity", "simulation.step_tolerance_m"] {
            refuse(f, "only line_solver = \"generalized-alpha\" uses it");
        }
    }
    if s.model == crate::input::Model::Flexible {
        let direct = s.simulation.line_solver == crate::input::LineSolver::Direct;
        let galpha = s.simulation.line_solver == crate::input::LineSolver::GeneralizedAlpha;
        if s.contact.is_some() && s.bare_line.is_none() {
            for f in ["simulation.substeps", "simulation.pgs_iterations"] {
                refuse(
                    f,
                    "with [contact] the whole rig is one world stepped with contact.substeps and \
                     contact.pgs_iterations",
                );
            }
            if direct || galpha {
                for f in ["contact.substeps", "contact.pgs_iterations"] {
                    refuse(
                        f,
                        "the implicit solves (line_solver = \"direct\" and \
                         \"generalized-alpha\") step the rope themselves",
                    );
                }
            }
            if galpha {
                refuse(
                    "contact.mass_scale",
                    "line_solver = \"generalized-alpha\" steps the rope over the sheave with its \
                     own inertia (no mass scaling)",
                );
            }
        } else if direct {
            for f in [
                "simulation.pgs_iterations",
                "simulation.stabilization_iterations",
            ] {
                refuse(
                    f,
                    "the implicit solve (line_solver = \"direct\") has no PGS iterations",
                );
            }
        }
    }
    if s.contact.is_none() {
        for f in [
            "sheave.mass_kg",
            "sheave.groove_radius_ratio",
            "sheave.groove_depth_ratio",
            "sheave.throat_angle_deg",
        ] {
            refuse(f, "only the rope-sheave contact model ([contact]) uses it");
        }
    }
    // The drum's inertia: the realistic winch's dynamics, the drum body's, the
    // modelled drum's, and the torque column of a winch that follows its payout
    // (J·a/r − T·r); a held drum (AHC off) turns no inertia, nor does the rigid model.
    let drum_modelled = s.drum.body || s.contact.as_ref().is_some_and(|c| c.drum);
    if s.model == crate::input::Model::Rigid {
        refuse(
            "drum.inertia_kg_m2",
            "the rigid model has no drum dynamics (model = \"rigid\")",
        );
    } else if s.ahc.mode == AhcMode::Off && !drum_modelled {
        refuse(
            "drum.inertia_kg_m2",
            "with AHC off the drum is held (its torque the brake's −T·r); drum.body or \
             contact.drum model it",
        );
    }
    if let Some(c) = &s.contact {
        if !c.drum {
            for f in ["contact.drum_wound_m", "contact.span_segment_length_m"] {
                refuse(f, "only the modelled drum (contact.drum = true) uses it");
            }
        } else if s.drum.body {
            refuse(
                "drum.body",
                "contact.drum = true models the drum already (a second drum would pull the \
                 same rope)",
            );
        }
    }
    if let Some(b) = &s.bare_line
        && b.top_motion != TopMotion::Sinusoid
    {
        for f in [
            "bare_line.amplitude_m",
            "bare_line.lateral_amplitude_m",
            "bare_line.period_s",
            "bare_line.ramp_s",
        ] {
            refuse(f, "only top_motion = \"sinusoid\" uses it");
        }
    }
    if s.bare_line.is_none() {
        refuse(
            "vessel.gm_t_m",
            "the closed-form roll RAO takes its stiffness from vessel.roll_period_s, not from GM",
        );
        if s.sea.source == SeaSource::Calm {
            refuse("sea.ramp_s", "a calm sea has no motion to ramp");
        }
        if s.sea.source == SeaSource::Spectrum && s.vessel.rao_file.is_some() {
            let native = s.vessel.rao_format == RaoFormat::Native;
            for f in [
                "sea.heading_deg",
                "vessel.roll_period_s",
                "vessel.roll_damping_ratio",
                "vessel.draft_m",
            ] {
                if f != "sea.heading_deg" || native {
                    refuse(
                        f,
                        if native {
                            "vessel.rao_file gives the ship's response at its own heading; \
                             the closed-form RAOs these set are not built"
                        } else {
                            "vessel.rao_file gives the ship's response; the closed-form RAOs \
                             these set are not built"
                        },
                    );
                }
            }
        }
        if s.vessel.rao_file.is_none() {
            for f in ["vessel.rao_format", "vessel.rao_wamit_ulen_m"] {
                refuse(f, "it describes vessel.rao_file, and there is none");
            }
        } else if s.vessel.rao_format != RaoFormat::Wamit {
            refuse(
                "vessel.rao_wamit_ulen_m",
                "only a WAMIT file (vessel.rao_format = \"wamit\") is nondimensional",
            );
        }
        if s.sea.source != SeaSource::Spectrum {
            let why = "only a spectrum sea (sea.source = \"spectrum\") uses it";
            for f in [
                "sea.spectrum",
                "sea.sea_state",
                "sea.hs_m",
                "sea.tp_s",
                "sea.gamma",
                "sea.omega_min_rad_s",
                "sea.omega_max_rad_s",
                "sea.components",
                "sea.jitter",
                "sea.seed",
            ]
            .iter()
            .chain(RAO_SETTINGS)
            {
                refuse(f, why);
            }
            // A record is the ship's motion itself ("follow-wave" says as much);
            // RAOs would be silently unused.
            if s.vessel.motion == MotionModel::Rao {
                refuse("vessel.motion", why);
            }
        }
        if s.sea.source == SeaSource::Spectrum && s.vessel.motion == MotionModel::FollowWave {
            let why = "vessel.motion = \"follow-wave\" heaves the ship with the wave, with no \
                       RAO, pitch or roll";
            for f in RAO_SETTINGS {
                refuse(f, why);
            }
        }
    }
}

/// What sets the ship's RAOs: a table, or the closed form's heading and hull
/// (`vessel.gm_t_m` is refused everywhere: no RAO uses it).
const RAO_SETTINGS: &[&str] = &[
    "sea.heading_deg",
    "vessel.rao_file",
    "vessel.rao_format",
    "vessel.rao_wamit_ulen_m",
    "vessel.roll_period_s",
    "vessel.roll_damping_ratio",
    "vessel.draft_m",
];
