//! The one step from a validated [`Scene`] to the plain parameters the physics is
//! built from: below `input`, nothing reads a [`Scene`].

use std::path::Path;
use std::sync::Arc;

use crate::env::hydro::{LoadHydro, RopeDrag, Water};
use crate::env::rao::{HullParticulars, RaoTable};
use crate::env::rao_import::RaoSet;
use crate::env::sea::{IrregularSea, MotionRecord, Spectrum};
use crate::env::vessel::ShipMotion;
use crate::error::{Error, InputErrors};
use rapier3d_f64::math::{Pose, Vector};

use crate::contact::ImpactLaw;
use crate::input::AhcMode;
use crate::input::{
    Contact, Model, MotionModel, RaoFormat, Scene, SeaSource, SpectrumKind, TopMotion,
    a_frame_points,
};
use crate::model::flexible::sheave::SheaveStationSpec;
use crate::model::flexible::spec::{AhcSpec, FlexibleSpec, TopSpec};
use crate::model::flexible::{self, FlexibleSim};
use crate::model::rigid::RigidParams;
use crate::observe::recorder::{SheaveStage, ShipStage, Stage, WinchStage};
use crate::rig::GenAlphaSpec;
use crate::rig::drum::{DrumBodySpec, SPEED_GAIN_N_M_S_RAD};
use crate::rig::line::{LineSpec, LoadSpec, WorldSpec};
use crate::rig::sheave::{DrumSpec, End, SheaveRopeSpec, tangent_angles};

impl ShipMotion {
    /// Builds the motion a validated scene asks for.
    pub fn from_scene(scene: &Scene) -> Result<Self, InputErrors> {
        Self::unramped(scene).map(|m| m.with_ramp(scene.sea.ramp_s))
    }

    fn unramped(scene: &Scene) -> Result<Self, InputErrors> {
        let sea = &scene.sea;
        match sea.source {
            SeaSource::Calm => Ok(ShipMotion::calm()),
            SeaSource::Record => {
                let path = sea.record.as_ref().expect("validated");
                let rec = MotionRecord::from_csv(path)?;
                if rec.duration_s + 1e-9 < scene.simulation.duration_s {
                    return Err(InputErrors::single(
                        path,
                        "time_s",
                        format!(
                            "the record lasts {} s but simulation.duration_s is {} s",
                            rec.duration_s, scene.simulation.duration_s
                        ),
                    ));
                }
                Ok(ShipMotion::from_record(rec))
            }
            SeaSource::Spectrum => {
                let irregular = IrregularSea::synthesize(
                    &spectrum_of(scene),
                    sea.omega_min_rad_s,
                    sea.omega_max_rad_s,
                    sea.components,
                    sea.seed,
                    sea.jitter,
                );
                let table = match scene.vessel.motion {
                    MotionModel::FollowWave => None,
                    MotionModel::Rao => Some(match &scene.vessel.rao_file {
                        Some(p) => rao_file_table(scene, p)?,
                        None => RaoTable::closed_form(
                            &hull_of(scene),
                            sea.heading_deg,
                            sea.omega_min_rad_s,
                            sea.omega_max_rad_s,
                            400,
                        ),
                    }),
                };
                ShipMotion::from_sea(irregular, table.as_ref()).map_err(|m| {
                    InputErrors::single(
                        scene
                            .vessel
                            .rao_file
                            .as_deref()
                            .unwrap_or(Path::new("(scene)")),
                        "omega_rad_s",
                        m,
                    )
                })
            }
        }
    }
}

/// The RAO table of the scene's `vessel.rao_file` at `path`: read in its
/// `vessel.rao_format`, and for a file of several headings taken at
/// `sea.heading_deg` (docs/vessel-data.md).
pub fn rao_file_table(scene: &Scene, path: &Path) -> Result<RaoTable, InputErrors> {
    let set = match scene.vessel.rao_format {
        RaoFormat::Native => return RaoTable::from_csv(path),
        RaoFormat::Wamit => RaoSet::from_wamit(path, scene.vessel.rao_wamit_ulen_m)?,
        RaoFormat::Orcaflex => RaoSet::from_orcaflex(path)?,
    };
    set.at_heading(scene.sea.heading_deg)
        .map_err(|m| InputErrors::single(path, "heading_deg", format!("{m} (sea.heading_deg)")))
}

/// The spectrum a validated scene with `source = "spectrum"` describes.
pub fn spectrum_of(scene: &Scene) -> Spectrum {
    let sea = &scene.sea;
    let hs = sea.hs_m.expect("validated");
    match sea.spectrum {
        SpectrumKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz {
            hs_m: hs,
            g: scene.simulation.gravity_m_s2,
        },
        SpectrumKind::Jonswap => Spectrum::Jonswap {
            hs_m: hs,
            tp_s: sea.tp_s.expect("validated"),
            gamma: sea.gamma.expect("filled"),
        },
    }
}

/// Hull particulars of a scene.
pub fn hull_of(scene: &Scene) -> HullParticulars {
    let v = &scene.vessel;
    HullParticulars {
        length_m: v.length_m,
        beam_m: v.beam_m,
        draft_m: v.draft_m,
        roll_period_s: v.roll_period_s,
        roll_damping_ratio: v.roll_damping_ratio,
        g: scene.simulation.gravity_m_s2,
    }
}

/// The line of a validated scene: the whole rope from B (or a bare line's top)
/// to the load.
pub fn line(scene: &Scene) -> LineSpec {
    let sim = &scene.simulation;
    let water = Water {
        rho: sim.water_density_kg_m3,
        g: sim.gravity_m_s2,
        surface_z: 0.0,
    };
    let load = &scene.load;
    LineSpec {
        world: WorldSpec {
            gravity_m_s2: sim.gravity_m_s2,
            dt_s: sim.dt_s,
            substeps: sim.substeps as usize,
            pgs_iterations: sim.pgs_iterations as usize,
            stabilization_iterations: sim.stabilization_iterations as usize,
        },
        rope: scene.rope_props(),
        plan: scene.rope.segments.clone(),
        length_m: scene.rope.length_m,
        prestretch: scene.rope.prestretch,
        galpha: GenAlphaSpec {
            rho_infinity: sim.rho_infinity,
            step_tolerance_m: sim.step_tolerance_m,
        },
        slack_damping: scene.rope.damping.in_slack,
        solver: sim.line_solver,
        water,
        rope_drag: RopeDrag {
            diameter_m: scene.rope.diameter_m,
            cn: scene.rope.normal_drag_coefficient,
            ct: scene.rope.tangential_drag_coefficient,
        },
        load: LoadSpec {
            size_m: load.size_m,
            attachment_height_m: load.attachment_height(),
            mass_kg: load.mass_kg,
            submerged_weight_n: scene.load_submerged_weight_n(),
        },
        load_hydro: LoadHydro {
            volume_m3: load.volume_m3,
            drag_x: 0.5 * water.rho * load.drag_coefficient_x * load.drag_area_x_m2,
            drag_z: 0.5 * water.rho * load.drag_coefficient_z * load.drag_area_z_m2,
            added_mass_kg: scene.load_added_mass_kg(),
            drag_law: load.drag_law,
        },
    }
}

/// The sheave contact model of a validated scene with a ship and `c` =
/// `[contact]`.
pub fn sheave_station(scene: &Scene, c: &Contact) -> SheaveStationSpec {
    let g = scene.sheave_geometry();
    let rp = g.pitch_radius_m;
    // The line hangs from B, so the wheel's centre is one pitch radius forward
    // of B and the rope leaves its rim at B.
    let b = a_frame_points(&scene.a_frame).1;
    let b = nalgebra::Vector3::new(b.x - rp, b.y, b.z);
    let b_local = Vector::new(b.x, b.y, b.z);
    // The rope leaves the top of the drum barrel and meets the sheave where the
    // line from there touches the pitch circle (all in the sheave plane).
    let d = scene.drum.position_m;
    let drum = [d[0] - b.x, d[2] + scene.drum.barrel_diameter_m / 2.0 - b.z];
    let (phi_a, _) = tangent_angles(drum, [rp, -1.0], rp);
    let ta = [rp * phi_a.cos(), rp * phi_a.sin()];
    let span = ((ta[0] - drum[0]).powi(2) + (ta[1] - drum[1]).powi(2)).sqrt();
    let u = [(ta[0] - drum[0]) / span, (ta[1] - drum[1]) / span];
    let leg = c.drum_side_length_m.min(span);
    let end_a = [ta[0] - u[0] * leg, ta[1] - u[1] * leg];
    let rope = scene.rope_props();
    // The generalized-α solve steps the rope over the sheave with its own
    // inertia; the others scale it (docs/contact.md).
    let mass_scale = if scene.simulation.line_solver == crate::input::LineSolver::GeneralizedAlpha {
        1.0
    } else {
        c.mass_scale
    };
    let drum_spec = c.drum.then(|| DrumSpec {
        centre: [d[0] - b.x, d[2] - b.z],
        barrel_radius_m: scene.drum.barrel_diameter_m / 2.0,
        width_m: scene.drum.width_m,
        inertia_kg_m2: scene.drum.inertia_kg_m2,
        wound_m: c.drum_wound_m,
        span_segment_m: c.span_segment_length_m,
        max_torque_n_m: scene.drum_torque_limit_n_m(),
        speed_gain_n_m_s: SPEED_GAIN_N_M_S_RAD,
    });
    let spec = SheaveRopeSpec {
        geometry: g,
        rope,
        bending_scale: c.bending_scale,
        axial_scale: 1.0,
        mass_scale,
        segment_length_m: c.segment_length_m,
        end_a: (end_a, End::Kinematic),
        // The junction with the line: as heavy as one (mass-scaled) segment,
        // and weightless like them (their weight is carried physically).
        end_b: (
            [rp, -c.load_side_length_m],
            End::Force {
                mass_kg: rope.mass_per_m * c.segment_length_m * mass_scale,
            },
        ),
        free_wheel: true,
        friction: c.friction,
        dt_s: scene.simulation.dt_s,
        substeps: c.substeps as usize,
        pgs_iterations: c.pgs_iterations as usize,
        gravity_m_s2: scene.simulation.gravity_m_s2,
        // Set when the rope is laid ([`SheaveStation::new`]).
        initial_tension_n: 0.0,
        origin: Pose::IDENTITY,
        mount_kinematic: true,
        drum: drum_spec,
        solver: scene.simulation.line_solver,
        law: ImpactLaw::standard(
            scene.rope.diameter_m,
            scene.rope.youngs_modulus_pa,
            rope.mass_per_m * c.segment_length_m * mass_scale,
            c.friction,
        ),
    };
    SheaveStationSpec {
        rig: spec,
        b_local,
        span_dir: Vector::new(u[0], 0.0, u[1]),
        geometric_wrap_rad: phi_a.rem_euclid(std::f64::consts::TAU),
        drum_side_leg_m: leg,
        load_side_length_m: c.load_side_length_m,
        drum_wound_m: c.drum_wound_m,
        segment_length_m: c.segment_length_m,
        on_escape: c.on_escape,
    }
}

impl FlexibleSim {
    /// Builds the run of a validated scene. `motion` drives the ship (ignored for
    /// a bare line); the run holds a copy.
    pub fn from_scene(scene: &Scene, motion: &ShipMotion) -> Result<Self, Error> {
        FlexibleSim::new(flexible(scene)?, Arc::new(motion.clone()))
    }
}

/// The flexible run of a validated scene; reads a bare line's record.
pub fn flexible(scene: &Scene) -> Result<FlexibleSpec, Error> {
    let s = &scene.simulation;
    let top = match &scene.bare_line {
        Some(b) => match b.top_motion {
            TopMotion::Still => TopSpec::Still { top_z_m: b.top_z_m },
            TopMotion::Sinusoid => TopSpec::Sinusoid {
                amplitude_m: b.amplitude_m,
                lateral_amplitude_m: b.lateral_amplitude_m,
                omega_rad_s: 2.0 * std::f64::consts::PI / b.period_s,
                ramp_s: b.ramp_s,
                top_z_m: b.top_z_m,
            },
            TopMotion::Record => TopSpec::Record {
                record: MotionRecord::from_csv(b.record.as_ref().expect("validated"))?,
                top_z_m: b.top_z_m,
            },
        },
        None => TopSpec::Ship {
            b_local: a_frame_points(&scene.a_frame).1,
        },
    };
    let ship = scene.bare_line.is_none();
    Ok(FlexibleSpec {
        dt_s: s.dt_s,
        top,
        ahc: AhcSpec {
            settings: scene.ahc.clone(),
            drum_radius_m: scene.drum.barrel_diameter_m / 2.0,
            drum_inertia_kg_m2: scene.drum.inertia_kg_m2,
            start_command: (0.0, 0.0),
        },
        seed: scene.sea.seed,
        static_top_n: scene.static_top_tension_n(),
        line: line(scene),
        sheave: match (&scene.contact, ship) {
            (Some(c), true) => Some(sheave_station(scene, c)),
            _ => None,
        },
        drum_body: (ship && scene.drum.body).then(|| DrumBodySpec {
            position_m: scene.drum.position_m,
            inertia_kg_m2: scene.drum.inertia_kg_m2,
            radius_m: scene.drum.barrel_diameter_m / 2.0,
            max_torque_n_m: scene.drum_torque_limit_n_m(),
        }),
        impedance_n_s_m: (scene.rope_props().ea() * scene.rope.mass_per_length_kg_m).sqrt(),
        columns: flexible_columns(scene),
        seabed_z_m: s.water_depth_m.map(|d| -d),
    })
}

/// What a recording of a validated scene draws.
pub fn stage(scene: &Scene) -> Stage {
    let ship = scene.bare_line.is_none().then(|| {
        let (a, b) = a_frame_points(&scene.a_frame);
        let (v, sh, d) = (&scene.vessel, &scene.sheave, &scene.drum);
        ShipStage {
            length_m: v.length_m,
            beam_m: v.beam_m,
            draft_m: v.draft_m,
            a,
            sheave: SheaveStage {
                groove_depth_ratio: sh.groove_depth_ratio,
                groove_radius_ratio: sh.groove_radius_ratio,
                throat_angle_deg: sh.throat_angle_deg,
            },
            drum_width_m: d.width_m,
            winch: WinchStage {
                b,
                sheave_radius_m: sh.diameter_m / 2.0,
                drum_position_m: d.position_m,
                drum_radius_m: d.barrel_diameter_m / 2.0,
            },
        }
    });
    Stage {
        rope_diameter_m: scene.rope.diameter_m,
        load_size_m: scene.load.size_m,
        ship,
        sheave_contact: scene.contact.is_some(),
        ahc: scene.ahc.mode != crate::input::AhcMode::Off,
    }
}

/// The rigid-rope model of a validated scene.
pub fn rigid(s: &Scene) -> RigidParams {
    let rho = s.simulation.water_density_kg_m3;
    let l = &s.load;
    RigidParams {
        mass_kg: l.mass_kg,
        added_mass_kg: s.load_added_mass_kg(),
        displaced_kg: rho * l.volume_m3,
        g: s.simulation.gravity_m_s2,
        rho,
        drag_x: 0.5 * rho * l.drag_coefficient_x * l.drag_area_x_m2,
        drag_z: 0.5 * rho * l.drag_coefficient_z * l.drag_area_z_m2,
        drag_law: l.drag_law,
        rope_drag: 0.5 * rho * s.rope.normal_drag_coefficient * s.rope.diameter_m,
        length0_m: s.rope.length_m,
        ideal_ahc: s.ahc.mode == AhcMode::Ideal,
        b_local: a_frame_points(&s.a_frame).1,
        dt_s: s.simulation.dt_s,
        initial_swing_rad: s.simulation.initial_swing_deg.to_radians(),
        seabed_z_m: s.simulation.water_depth_m.map(|d| -d),
        load_half_m: [l.size_m[0] / 2.0, l.size_m[2] / 2.0],
    }
}

/// How a run of a scene is stepped and what it outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunShape {
    /// Steps to run.
    pub steps: u64,
    /// Steps between output rows.
    pub output_every: u64,
    /// Output columns (name, unit).
    pub columns: Vec<(&'static str, &'static str)>,
    /// The load's weight in water (N), for the event log.
    pub load_submerged_weight_n: f64,
}

/// The run shape of a validated scene.
pub fn run_shape(scene: &Scene) -> RunShape {
    let s = &scene.simulation;
    RunShape {
        steps: (s.duration_s / s.dt_s).round() as u64,
        output_every: (s.output_interval_s / s.dt_s).round().max(1.0) as u64,
        columns: match scene.model {
            Model::Rigid => crate::model::rigid::COLUMNS.to_vec(),
            Model::Flexible => flexible_columns(scene),
        },
        load_submerged_weight_n: scene.load_submerged_weight_n(),
    }
}

/// The output columns of a flexible run of `scene`: [`COLUMNS`](crate::model::flexible::COLUMNS), and the contact
/// model's when it has a ship and `[contact]`.
fn flexible_columns(scene: &Scene) -> Vec<(&'static str, &'static str)> {
    let mut c = flexible::COLUMNS.to_vec();
    if let (Some(k), None) = (&scene.contact, &scene.bare_line) {
        c.extend_from_slice(flexible::sheave::COLUMNS);
        if k.drum {
            c.extend_from_slice(flexible::sheave::DRUM_COLUMNS);
        }
    }
    c
}
