//! Preflight: what can be known about a validated scene before the dynamics —
//! statics, geometry, capacities, the records it reads, and settings the chosen
//! model would ignore. `ahcsim check` and every run call it, so a scene that
//! passes `check` does not fail on input at `run` (exit 2), and a run that stops
//! with exit 3 stopped for a reason only the dynamics could show. Each rule's
//! reference or measurement: docs/preflight.md.

use std::path::Path;

use crate::error::{InputErrors, Result};
use crate::input::{AhcMode, MotionModel, Scene, SeaSource, TopMotion, locate};
use crate::env::sea::MotionRecord;
use crate::contact::SheaveGeometry;
use crate::source::SourceMap;
use crate::env::vessel::{ShipMotion, a_frame_points};

/// Static strain above which a steel wire (E ≥ 50 GPa) is past any working load:
/// a steel wire rope breaks near 0.7–1 % strain (its minimum breaking load over
/// EA), and a static load is kept below half of that.
pub const STEEL_STRAIN_LIMIT: f64 = 0.004;
/// The same for a fibre rope (E < 50 GPa): HMPE and aramid break near 3–4 %.
pub const FIBRE_STRAIN_LIMIT: f64 = 0.02;
/// How much harder than the motion's own peak a start-up ramp may accelerate the
/// driven point before it counts as a shock.
pub const RAMP_SHOCK_FACTOR: f64 = 2.0;
/// Floor on the motion's peak acceleration in that comparison (m/s²): a ramp
/// that accelerates the driven point by no more than twice 0.1 g is no shock to
/// a LARS whatever the motion.
pub const MIN_SHOCK_M_S2: f64 = 0.981;
/// Fewest contact-model segments on each leg beside the wheel: two are kept
/// clear of either end, so a leg of fewer has no stroke.
pub const MIN_LEG_SEGMENTS: f64 = 5.0;
/// Largest contact segment as a fraction of the sheave's pitch radius (about
/// 29° of arc per segment): coarser segments cannot follow the groove
/// (measured: docs/preflight.md).
pub const MAX_SEGMENT_PER_RADIUS: f64 = 0.5;

/// Problems of one scene: (dotted field, message).
type Problems = Vec<(String, String)>;

/// Runs every preflight check on a validated scene read from `path`, whose text
/// is `text` (it tells which fields the file sets). Errors in a record file name
/// that file; all others name the scene's field with its line and column.
pub fn check(scene: &Scene, path: &Path, text: &str) -> Result<ShipMotion> {
    check_varied(scene, path, text, &[])
}

/// Fields that choose what the model uses: a sweep that varies one of them
/// shares its base's settings between runs that use them and runs that do not.
pub const SELECTORS: &[&str] = &[
    "model",
    "ahc.mode",
    "sea.source",
    "vessel.motion",
    "simulation.line_solver",
    "contact.drum",
    "drum.body",
    "bare_line.top_motion",
];

/// As [`check`], for a run of a sweep whose axes vary `varied`: if one of them is
/// a [`SELECTORS`] field, settings unused by this run are not refused.
pub fn check_varied(scene: &Scene, path: &Path, text: &str, varied: &[&str]) -> Result<ShipMotion> {
    let map = SourceMap::new(text);
    let doc: toml::Table = toml::from_str(text).unwrap_or_default();
    let mut p = Problems::new();
    if !varied.iter().any(|f| SELECTORS.contains(f)) {
        ignored_settings(scene, &doc, &mut p);
    }
    statics(scene, &mut p, written(&doc, "rope.shear_modulus_pa"));
    geometry(scene, &mut p);
    if scene.bare_line.is_none() && scene.sea.source == SeaSource::Spectrum {
        spectrum(scene, &mut p);
    }
    // The default frame rate is met as nearly as the step allows; a rate the
    // file asks for is met or refused.
    if written(&doc, "output.record_fps")
        && scene.output.record_fps * scene.simulation.dt_s > 1.0 + 1e-9
    {
        p.push((
            "output.record_fps".into(),
            format!(
                "{} frames per simulated second is more than one a step (simulation.dt_s = \
                 {} s gives at most {:.0})",
                scene.output.record_fps,
                scene.simulation.dt_s,
                1.0 / scene.simulation.dt_s
            ),
        ));
    }
    if scene.bare_line.is_none() && scene.contact.is_some() {
        contact_geometry(scene, &mut p);
    }
    if !p.is_empty() {
        return Err(locate(&map, path, p).into());
    }
    // Records: read whole, so what `run` would refuse `check` refuses.
    let motion = ShipMotion::from_scene(scene)?;
    if let Some(b) = &scene.bare_line
        && b.top_motion == TopMotion::Record
    {
        let file = b.record.as_deref().expect("validated");
        let rec = MotionRecord::from_csv(file)?;
        if rec.pitch.is_some() || rec.roll.is_some() {
            return Err(InputErrors::single(
                file,
                "(header)",
                "has pitch or roll columns, which a bare line does not use (its top follows \
                 heave_m only); remove them or drive a ship with [sea] source = \"record\"",
            )
            .into());
        }
        if rec.duration_s + 1e-9 < scene.simulation.duration_s {
            return Err(InputErrors::single(
                file,
                "time_s",
                format!(
                    "the record lasts {} s but simulation.duration_s is {} s (the top would be \
                     held still for the rest)",
                    rec.duration_s, scene.simulation.duration_s
                ),
            )
            .into());
        }
    }
    ramp_shock(scene, &motion, &mut p);
    if scene.bare_line.is_none() {
        ship_bounds(scene, &motion, &mut p);
    }
    if scene.bare_line.is_none() && scene.contact.is_some() {
        stroke(scene, &motion, &mut p);
    }
    if !p.is_empty() {
        return Err(locate(&map, path, p).into());
    }
    Ok(motion)
}

/// Whether the file sets the dotted `field` (a key or a table).
fn written(doc: &toml::Table, field: &str) -> bool {
    let mut t = doc;
    let parts: Vec<&str> = field.split('.').collect();
    for (i, k) in parts.iter().enumerate() {
        match t.get(*k) {
            None => return false,
            Some(_) if i + 1 == parts.len() => return true,
            Some(toml::Value::Table(sub)) => t = sub,
            Some(_) => return false,
        }
    }
    true
}

/// Settings the file gives that the chosen model would not use: refused, so no
/// one believes a result depends on them.
fn ignored_settings(s: &Scene, doc: &toml::Table, p: &mut Problems) {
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
        ] {
            refuse(
                f,
                "only the realistic compensator (ahc.mode = \"realistic\") has a sensor, gains \
                 and limits",
            );
        }
    }
    if s.model == crate::input::Model::Flexible {
        let direct = s.simulation.line_solver == crate::input::LineSolver::Direct;
        if s.contact.is_some() && s.bare_line.is_none() {
            for f in ["simulation.substeps", "simulation.pgs_iterations"] {
                refuse(
                    f,
                    "with [contact] the whole rig is one world stepped with contact.substeps and \
                     contact.pgs_iterations",
                );
            }
            if direct {
                for f in ["contact.substeps", "contact.pgs_iterations"] {
                    refuse(
                        f,
                        "the implicit solve (line_solver = \"direct\") steps the rope itself",
                    );
                }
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
            for f in [
                "sea.heading_deg",
                "vessel.roll_period_s",
                "vessel.roll_damping_ratio",
                "vessel.draft_m",
            ] {
                refuse(
                    f,
                    "vessel.rao_file gives the ship's response at its own heading; the \
                     closed-form RAOs these set are not built",
                );
            }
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
    "vessel.roll_period_s",
    "vessel.roll_damping_ratio",
    "vessel.draft_m",
];

/// A start-up ramp (smoothstep 3u² − 2u³ on the motion, u = t/T) adds x·6/T² of
/// acceleration to a motion that is at x when the run starts: a short ramp is a
/// shock, not a gentle start. Refused where the ramp accelerates the driven point
/// harder than the motion itself ever does ([`RAMP_SHOCK_FACTOR`] times its peak).
fn ramp_shock(s: &Scene, motion: &ShipMotion, p: &mut Problems) {
    let (field, ramp) = match &s.bare_line {
        Some(b) if b.top_motion != TopMotion::Sinusoid => return,
        Some(b) => ("bare_line.ramp_s", b.ramp_s),
        None => ("sea.ramp_s", s.sea.ramp_s),
    };
    if ramp <= 0.0 {
        return;
    }
    let duration = s.simulation.duration_s;
    // Vertical acceleration of the driven point (B, or the bare line's top), with
    // and without the ramp.
    let b = a_frame_points(&s.a_frame).1;
    let full = motion.clone().with_ramp(0.0);
    let accel = |t: f64, ramped: bool| -> f64 {
        match &s.bare_line {
            Some(l) => {
                let w = std::f64::consts::TAU / l.period_s;
                let (a, x) = (l.amplitude_m, w * t);
                if !ramped || t >= ramp {
                    return -a * w * w * x.sin();
                }
                let u = t / ramp;
                let g = 3.0 * u * u - 2.0 * u * u * u;
                let gd = (6.0 * u - 6.0 * u * u) / ramp;
                let gdd = (6.0 - 12.0 * u) / (ramp * ramp);
                a * (gdd * x.sin() + 2.0 * gd * w * x.cos() - g * w * w * x.sin())
            }
            None if ramped => motion.state(t).point(&b).a.z,
            None => full.state(t).point(&b).a.z,
        }
    };
    // The motion's own peak over the run, or over 10 minutes of a sea for a shorter
    // run (a short run need not show the sea's character).
    let window = match (&s.bare_line, s.sea.source) {
        (None, SeaSource::Spectrum) => duration.max(600.0),
        _ => duration,
    };
    let mut peak = 0.0f64;
    let n = ((window / 0.05).ceil() as usize).min(200_000);
    for i in 0..=n {
        peak = peak.max(accel(window * i as f64 / n as f64, false).abs());
    }
    let mut worst = (0.0f64, 0.0);
    let m = ((ramp.min(duration) / s.simulation.dt_s).ceil() as usize).clamp(10, 20_000);
    for i in 0..=m {
        let t = ramp.min(duration) * i as f64 / m as f64;
        let a = accel(t, true).abs();
        if a > worst.0 {
            worst = (a, t);
        }
    }
    let limit = RAMP_SHOCK_FACTOR * peak.max(MIN_SHOCK_M_S2);
    if worst.0 > limit {
        p.push((
            field.into(),
            format!(
                "a ramp of {ramp} s accelerates the driven point at {:.2} m/s² (t = {:.3} s), \
                 more than {RAMP_SHOCK_FACTOR} times what the motion itself reaches ({:.2} m/s² \
                 over {window:.0} s; 0.1 g at least): a shock the rope meets as an impact; use 0 \
                 (start at full motion) or a ramp of a wave period or more",
                worst.0, worst.1, peak
            ),
        ));
    }
}

/// Most segments per rapier substep × PGS iteration that rapier's joints hold a
/// chain started in static equilibrium with (measured: 25 hold, 125 do not;
/// docs/preflight.md).
pub const MAX_SEGMENTS_PER_ITERATION: f64 = 50.0;

/// The A-frame on the ship, and the load in the water.
fn geometry(s: &Scene, p: &mut Problems) {
    if s.model == crate::input::Model::Flexible
        && s.simulation.line_solver == crate::input::LineSolver::Rapier
        && s.contact.is_none()
        && let Some(n) = crate::rope::plan::segment_count(&s.rope)
    {
        let it = (s.simulation.substeps * s.simulation.pgs_iterations) as f64;
        if n as f64 > MAX_SEGMENTS_PER_ITERATION * it {
            p.push((
                "rope.segments".into(),
                format!(
                    "gives {n} segments, more than rapier's joints hold with simulation.substeps \
                     × pgs_iterations = {it:.0} (about {MAX_SEGMENTS_PER_ITERATION:.0} segments \
                     each); use fewer, longer segments, more substeps, or line_solver = \
                     \"direct\""
                ),
            ));
        }
    }
    let half_height = s.load.size_m[2] / 2.0;
    match &s.bare_line {
        Some(b) => {
            let w = std::f64::consts::TAU / b.period_s;
            let acc = b.amplitude_m * w * w;
            if b.top_motion == TopMotion::Sinusoid && acc > MAX_TOP_ACCEL_M_S2 {
                p.push((
                    "bare_line.period_s".into(),
                    format!(
                        "{} s with bare_line.amplitude_m = {} m accelerates the top at {acc:.1} m/s² \
                         ({:.1} g) and moves it at {:.1} m/s: beyond any LARS or test rig (at \
                         most 5 g); lengthen the period or lower the amplitude",
                        b.period_s,
                        b.amplitude_m,
                        acc / 9.81,
                        b.amplitude_m * w
                    ),
                ));
            }
            let load_top = b.top_z_m - s.rope.length_m + half_height;
            if load_top > 0.0 {
                p.push((
                    "rope.length_m".into(),
                    format!(
                        "{} m of rope from bare_line.top_z_m = {} m leaves the load's top {load_top:.2} m \
                         above the sea surface; the model hangs a submerged load",
                        s.rope.length_m, b.top_z_m
                    ),
                ));
            }
        }
        None => {
            let (a, b) = a_frame_points(&s.a_frame);
            if b.z <= 0.0 {
                p.push((
                    if s.a_frame.l_ab_m == 0.0 {
                        "a_frame.l_ab_m"
                    } else {
                        "a_frame.alpha_deg"
                    }
                    .into(),
                    format!(
                        "puts the A-frame tip B at z = {:.2} m, at or below the waterline at O \
                         (z = 0): the sheave must stand above the deck (0° < alpha_deg < 180°)",
                        b.z
                    ),
                ));
            }
            if a.x.abs() > s.vessel.length_m / 2.0 {
                p.push((
                    "a_frame.l_oa_m".into(),
                    format!(
                        "{} m puts the A-frame's pivot A off the ship: O is amidships and the hull \
                         is vessel.length_m = {} m long (|l_oa_m| at most {})",
                        s.a_frame.l_oa_m,
                        s.vessel.length_m,
                        s.vessel.length_m / 2.0
                    ),
                ));
            }
            if s.contact.is_some() && b.z > 0.0 {
                let g = SheaveGeometry::new(&s.sheave, s.rope.diameter_m);
                if b.z < g.flange_radius_m() + g.pitch_radius_m {
                    p.push((
                        "a_frame.alpha_deg".into(),
                        format!(
                            "puts B at z = {:.2} m, so the sheave (flange radius {:.2} m, its \
                             axle {:.2} m forward of B) dips into the sea; raise the A-frame \
                             (alpha_deg is in degrees)",
                            b.z,
                            g.flange_radius_m(),
                            g.pitch_radius_m
                        ),
                    ));
                }
            }
            let load_top = b.z - s.rope.length_m + half_height;
            if b.z > 0.0 && load_top > 0.0 {
                p.push((
                    "rope.length_m".into(),
                    format!(
                        "{} m of rope below the sheave (B at z = {:.2} m) leaves the load's top \
                         {load_top:.2} m above the sea surface; the model hangs a submerged load \
                         (the paper's §2)",
                        s.rope.length_m, b.z
                    ),
                ));
            }
        }
    }
}

/// The most the ship may accelerate the A-frame tip B (2 g): no ship moves
/// harder.
pub const MAX_SHIP_ACCEL_M_S2: f64 = 2.0 * 9.81;
/// The most a bare line's prescribed top may accelerate (5 g): a test rig may
/// drive harder than a ship (the MoorDyn cross-check's 1.5 m / 1.5 s case is
/// 2.7 g), but beyond this the input is a unit slip (a period in Hz, say).
pub const MAX_TOP_ACCEL_M_S2: f64 = 5.0 * 9.81;

/// Limiting steepness of a sea state (DNV-RP-C205 §3.5.5.4): S_p = 2π·Hs/(g·Tp²)
/// at most 1/15 for Tp ≤ 8 s and 1/25 for Tp ≥ 15 s, linear in between.
pub fn limiting_steepness(tp_s: f64) -> f64 {
    let u = ((tp_s - 8.0) / 7.0).clamp(0.0, 1.0);
    1.0 / 15.0 + u * (1.0 / 25.0 - 1.0 / 15.0)
}

/// Fewest wave components that make an irregular sea.
pub const MIN_COMPONENTS: usize = 32;

/// Smallest share of the spectrum's variance the frequency band must hold.
pub const MIN_BAND_ENERGY: f64 = 0.9;

/// The spectrum: a sea that can exist, a band that holds it, and components
/// that do not repeat within the run.
fn spectrum(s: &Scene, p: &mut Problems) {
    let sea = &s.sea;
    let spec = crate::env::vessel::spectrum_of(s);
    if let crate::env::sea::Spectrum::Jonswap { hs_m, tp_s, .. } = spec {
        let steep = std::f64::consts::TAU * hs_m / (s.simulation.gravity_m_s2 * tp_s * tp_s);
        let limit = limiting_steepness(tp_s);
        if steep > limit {
            p.push((
                "sea.tp_s".into(),
                format!(
                    "{tp_s} s with Hs = {hs_m} m is a sea steeper than waves can stand: \
                     steepness 2π·Hs/(g·Tp²) = {steep:.3} against DNV-RP-C205's limit {limit:.3} \
                     (1/15 to 1/25); at this Hs Tp is at least {:.2} s",
                    (std::f64::consts::TAU * hs_m / (s.simulation.gravity_m_s2 * limit)).sqrt()
                ),
            ));
        }
    }
    let total = spec.moment(0, 1e-3, 50.0, 200_000);
    let band = spec.moment(0, sea.omega_min_rad_s, sea.omega_max_rad_s, 20_000);
    if total > 0.0 && band < MIN_BAND_ENERGY * total {
        p.push((
            if sea.omega_min_rad_s > spec.peak_omega() {
                "sea.omega_min_rad_s"
            } else {
                "sea.omega_max_rad_s"
            }
            .into(),
            format!(
                "the band {}–{} rad/s holds {:.0} % of the spectrum's energy (peak at {:.3} \
                 rad/s), so the sea would have Hs = {:.2} m, not {:.2} m; widen the band to hold \
                 at least {:.0} %",
                sea.omega_min_rad_s,
                sea.omega_max_rad_s,
                100.0 * band / total,
                spec.peak_omega(),
                4.0 * band.sqrt(),
                4.0 * total.sqrt(),
                100.0 * MIN_BAND_ENERGY
            ),
        ));
    }
    if sea.components < MIN_COMPONENTS {
        p.push((
            "sea.components".into(),
            format!(
                "{} components do not make an irregular sea (a few regular waves); use at least \
                 {MIN_COMPONENTS}",
                sea.components
            ),
        ));
    }
    if !sea.jitter {
        let d_omega = (sea.omega_max_rad_s - sea.omega_min_rad_s) / sea.components as f64;
        let repeat = std::f64::consts::TAU / d_omega;
        if repeat < s.simulation.duration_s {
            p.push((
                "sea.components".into(),
                format!(
                    "{} components on an even grid (sea.jitter = false) repeat the sea every \
                     {repeat:.0} s, within the {} s run: its statistics would count the same \
                     waves again; use at least {} components or sea.jitter = true",
                    sea.components,
                    s.simulation.duration_s,
                    (s.simulation.duration_s * d_omega * sea.components as f64
                        / std::f64::consts::TAU)
                        .ceil() as usize
                ),
            ));
        }
    }
}

/// Most a ship may pitch or roll (45°), heave (±30 m, as records) or accelerate
/// B (2 g) in a run: beyond them the motion is a unit slip (an RAO in rad typed
/// as deg, a record in cm) or a sea no LARS works in.
fn ship_bounds(s: &Scene, motion: &ShipMotion, p: &mut Problems) {
    let b = a_frame_points(&s.a_frame).1;
    let dt = s.simulation.output_interval_s.min(0.05);
    let n = ((s.simulation.duration_s / dt).ceil() as usize).min(2_000_000);
    let (mut angle, mut heave, mut accel) = ((0.0f64, 0.0, ""), (0.0f64, 0.0), (0.0f64, 0.0));
    for i in 0..=n {
        let t = (i as f64 * dt).min(s.simulation.duration_s);
        let st = motion.state(t);
        for (x, name) in [(st.pitch[0], "pitch"), (st.roll[0], "roll")] {
            if x.abs() > angle.0 {
                angle = (x.abs(), t, name);
            }
        }
        if st.heave[0].abs() > heave.0 {
            heave = (st.heave[0].abs(), t);
        }
        let a = st.point(&b).a.z.abs();
        if a > accel.0 {
            accel = (a, t);
        }
    }
    let source = match (s.sea.source, &s.vessel.rao_file) {
        (SeaSource::Record, _) => "sea.record",
        (_, Some(_)) => "vessel.rao_file",
        _ => "sea.hs_m",
    };
    if angle.0 > crate::env::sea::MAX_RECORD_ANGLE_RAD {
        p.push((
            if s.sea.source == SeaSource::Spectrum && s.vessel.rao_file.is_none() {
                "vessel.roll_damping_ratio"
            } else {
                source
            }
            .into(),
            format!(
                "the ship would {} {:.0}° (t = {:.1} s): beyond 45° no LARS works (an RAO in rad \
                 typed as deg, or a roll resonance with little damping)",
                angle.2,
                angle.0.to_degrees(),
                angle.1
            ),
        ));
    }
    if heave.0 > 30.0 {
        p.push((
            source.into(),
            format!(
                "the ship would heave {:.1} m (t = {:.1} s): beyond ±30 m (heave in cm?)",
                heave.0, heave.1
            ),
        ));
    }
    if accel.0 > MAX_SHIP_ACCEL_M_S2 {
        p.push((
            source.into(),
            format!(
                "the A-frame tip B would accelerate at {:.1} m/s² ({:.1} g, t = {:.1} s): beyond \
                 2 g no ship moves (a record in cm, or RAOs far too large?)",
                accel.0,
                accel.0 / 9.81,
                accel.1
            ),
        ));
    }
}

/// The wire must carry its own weight and the load's at rest. `written_g`: the
/// file sets the shear modulus (the default is steel's).
fn statics(s: &Scene, p: &mut Problems, written_g: bool) {
    let rope = crate::rope::RopeProps::from_scene(s);
    let top = crate::rope::static_top_tension_n(s);
    let strain = top / rope.ea();
    let (limit, kind) = if rope.e_pa >= 5e10 {
        (
            STEEL_STRAIN_LIMIT,
            "a steel wire rope breaks near 0.7–1 % and a static load stays below half of that (0.4 %)",
        )
    } else {
        (
            FIBRE_STRAIN_LIMIT,
            "a fibre rope breaks near 3–4 % and a static load stays below half of that (2 %)",
        )
    };
    if strain > limit {
        p.push((
            "load.mass_kg".into(),
            format!(
                "the wire cannot carry this load: the static top tension {:.1} kN stretches it \
                 by {:.2} % (EA = {:.3e} N from rope.youngs_modulus_pa × rope.area_m2), and {kind}; \
                 check the load and the rope's section and modulus (an area in mm² or a modulus in \
                 N/mm² gives this)",
                top / 1e3,
                strain * 100.0,
                rope.ea()
            ),
        ));
    }
    // A rope's density: steel wire rope 4000–9000 kg/m³ over its nominal circle
    // (a 32 mm 6×36 IWRC: 5100), fibre rope 500–2000.
    let density = rope.mass_per_m / (std::f64::consts::PI * rope.diameter_m.powi(2) / 4.0);
    let (lo, hi, what) = if rope.e_pa >= 5e10 {
        (
            3000.0,
            10_000.0,
            "a steel wire rope (E ≥ 50 GPa) weighs 4000–9000",
        )
    } else {
        (500.0, 2500.0, "a fibre rope weighs 500–2000")
    };
    if !(lo..=hi).contains(&density) {
        p.push((
            "rope.mass_per_length_kg_m".into(),
            format!(
                "{} kg/m on a {} m rope is {density:.0} kg/m³ over its circle, and {what} kg/m³ \
                 (a mass in t/m or g/m, or a diameter in another unit, gives this)",
                rope.mass_per_m, rope.diameter_m
            ),
        ));
    }
    if s.rope.shear_modulus_pa >= s.rope.youngs_modulus_pa
        && s.model == crate::input::Model::Flexible
        && written_g
    {
        p.push((
            "rope.shear_modulus_pa".into(),
            format!(
                "{} Pa is not below rope.youngs_modulus_pa = {} Pa: G = E/(2(1+ν)) is less than E \
                 for any material (swapped?)",
                s.rope.shear_modulus_pa, s.rope.youngs_modulus_pa
            ),
        ));
    }
    let [bx, by, bz] = s.load.size_m;
    if s.load.volume_m3 > bx * by * bz * 1.0001 {
        p.push((
            "load.volume_m3".into(),
            format!(
                "{} m³ is more water than the load's box of {:.3} m³ (load.size_m = [{bx}, {by}, \
                 {bz}]) displaces",
                s.load.volume_m3,
                bx * by * bz
            ),
        ));
    }
    // A winch that cannot hold the load at rest lets it fall: no operation.
    if s.ahc.mode == AhcMode::Realistic && s.bare_line.is_none() {
        let r = s.drum.barrel_diameter_m / 2.0;
        let need = top * r;
        if s.ahc.max_torque_n_m < need {
            p.push((
                "ahc.max_torque_n_m".into(),
                format!(
                    "{} N·m cannot hold the load: the static top tension {:.1} kN on the {r} m \
                     drum radius needs {:.1} kN·m (a limit in kN·m entered as N·m gives this)",
                    s.ahc.max_torque_n_m,
                    top / 1e3,
                    need / 1e3
                ),
            ));
        }
    }
    if top <= 0.0 {
        p.push((
            "rope.mass_per_length_kg_m".into(),
            format!(
                "the line does not hang: its static top tension is {:.1} kN (the rope floats \
                 more than the load sinks)",
                top / 1e3
            ),
        ));
    }
}

/// The rope over the sheave, its legs, the drum and the free span between them.
fn contact_geometry(s: &Scene, p: &mut Problems) {
    let c = s.contact.as_ref().expect("contact scene");
    let g = SheaveGeometry::new(&s.sheave, s.rope.diameter_m);
    let mut bad = |field: &str, msg: String| p.push((field.into(), msg));
    // The groove is cut into the wheel: there must be wheel under it.
    if g.root_radius_m <= g.depth_m {
        bad(
            "sheave.diameter_m",
            format!(
                "a pitch diameter of {} m is smaller than its own groove: the groove bottom \
                 (radius {:.4} m) is not above the groove depth ({:.4} m, \
                 sheave.groove_depth_ratio × rope.diameter_m); wire-rope sheaves are 18–40 rope \
                 diameters",
                s.sheave.diameter_m, g.root_radius_m, g.depth_m
            ),
        );
        return;
    }
    let max_seg = MAX_SEGMENT_PER_RADIUS * g.pitch_radius_m;
    if c.segment_length_m > max_seg {
        bad(
            "contact.segment_length_m",
            format!(
                "{} m segments cannot follow a sheave of pitch radius {:.3} m (at most {:.3} m, \
                 {:.0}° of arc a segment)",
                c.segment_length_m,
                g.pitch_radius_m,
                max_seg,
                MAX_SEGMENT_PER_RADIUS.to_degrees()
            ),
        );
    }
    let min_leg = MIN_LEG_SEGMENTS * c.segment_length_m;
    for (field, leg) in [
        ("contact.load_side_length_m", c.load_side_length_m),
        ("contact.drum_side_length_m", c.drum_side_length_m),
    ] {
        if leg < min_leg {
            bad(
                field,
                format!(
                    "{leg} m holds fewer than {MIN_LEG_SEGMENTS} segments of \
                     contact.segment_length_m = {} m (at least {min_leg} m)",
                    c.segment_length_m
                ),
            );
        }
    }
    let line = s.rope.length_m - c.load_side_length_m;
    if line < 2.0 * s.rope.segments.fine_length_m {
        bad(
            "rope.length_m",
            format!(
                "{} m of rope is not longer than the contact model's load-side leg \
                 (contact.load_side_length_m = {} m) plus two line segments \
                 (rope.segments.fine_length_m = {} m): no line is left to hang the load",
                s.rope.length_m, c.load_side_length_m, s.rope.segments.fine_length_m
            ),
        );
    }
    // Drum and sheave in the sheave plane (x aft, z up), as the contact model lays
    // them: the wheel's centre one pitch radius forward of B, the rope arriving
    // over its top from the drum forward of it.
    let d = s.drum.position_m;
    if d[1] != 0.0 {
        bad(
            "drum.position_m",
            format!(
                "y = {} m: the contact model lays drum and sheave in one vertical plane (no \
                 fleet angle); use y = 0",
                d[1]
            ),
        );
    }
    let rb = s.drum.barrel_diameter_m / 2.0;
    let sheave = sheave_centre(s, &g);
    let dist = ((d[0] - sheave[0]).powi(2) + (d[2] - sheave[1]).powi(2)).sqrt();
    let flange = rb + crate::rig::sheave::DRUM_FLANGE_HEIGHT_M;
    let clear = flange + g.flange_radius_m() + 2.0 * s.rope.diameter_m;
    if d[0] >= sheave[0] {
        bad(
            "drum.position_m",
            format!(
                "x = {} m is not forward of the sheave's axle (x = {:.3} m): the rope comes \
                 from the drum forward of the sheave, over its top, and down to the load",
                d[0], sheave[0]
            ),
        );
        return;
    }
    if dist < clear {
        bad(
            "drum.position_m",
            format!(
                "the drum's axis is {dist:.3} m from the sheave's, so drum and sheave overlap \
                 (they need {clear:.3} m: barrel and flange radius {flange:.3} m, sheave flange \
                 radius {:.3} m and the rope between)",
                g.flange_radius_m()
            ),
        );
        return;
    }
    let span = free_span_m(s, &g);
    let need = if c.drum { 2.0 * min_leg } else { min_leg };
    if span < need {
        bad(
            "drum.position_m",
            format!(
                "the free span from the drum to the sheave is {span:.3} m, too short to lay \
                 the rope from one to the other (at least {need:.3} m); move the drum away \
                 from the sheave"
            ),
        );
    }
    if c.drum {
        let rd = rb + s.rope.diameter_m / 2.0;
        let layer = std::f64::consts::TAU * rd;
        let room = layer - 2.0 * MIN_LEG_SEGMENTS * c.segment_length_m;
        if c.drum_wound_m > room {
            bad(
                "contact.drum_wound_m",
                format!(
                    "{} m does not fit on the drum: the model winds one layer, one turn of \
                     {layer:.3} m on the {:.3} m barrel (drum.barrel_diameter_m), and keeps \
                     {:.3} m of it free to haul in; at most {room:.3} m",
                    c.drum_wound_m,
                    s.drum.barrel_diameter_m,
                    layer - room
                ),
            );
        }
    }
}

/// The sheave's axle in the ship's x–z plane: one pitch radius forward of B.
fn sheave_centre(s: &Scene, g: &SheaveGeometry) -> [f64; 2] {
    let b = a_frame_points(&s.a_frame).1;
    [b.x - g.pitch_radius_m, b.z]
}

/// Length of the free span from the top of the drum's barrel to where it meets
/// the sheave's pitch circle (the contact model's drum-side direction).
fn free_span_m(s: &Scene, g: &SheaveGeometry) -> f64 {
    let c = sheave_centre(s, g);
    let d = s.drum.position_m;
    let top = [d[0] - c[0], d[2] + s.drum.barrel_diameter_m / 2.0 - c[1]];
    (top[0] * top[0] + top[1] * top[1] - g.pitch_radius_m.powi(2))
        .max(0.0)
        .sqrt()
}

/// The winch stroke the compensator asks for against what the contact model
/// holds: ideal AHC pays out B's heave, which the ship motion gives before the
/// dynamics. Realistic AHC tracks it within its limits, so its stroke is taken as
/// B's heave with 10 % allowance before a scene is refused.
fn stroke(s: &Scene, motion: &ShipMotion, p: &mut Problems) {
    let c = s.contact.as_ref().expect("contact scene");
    let allowance = match s.ahc.mode {
        AhcMode::Off => return,
        AhcMode::Ideal => 1.0,
        AhcMode::Realistic => 1.1,
    };
    let b = a_frame_points(&s.a_frame).1;
    let rest = b.z;
    let dt = s.simulation.output_interval_s.min(0.05);
    let n = (s.simulation.duration_s / dt).ceil() as usize;
    let (mut lo, mut hi) = ((0.0, 0.0), (0.0, 0.0));
    for i in 0..=n {
        let t = (i as f64 * dt).min(s.simulation.duration_s);
        let z = motion.state(t).point(&b).p.z - rest;
        if z > hi.0 {
            hi = (z, t);
        }
        if z < lo.0 {
            lo = (z, t);
        }
    }
    // As the contact model keeps them: two segments short of either end.
    let margin = 2.0 * c.segment_length_m;
    let g = SheaveGeometry::new(&s.sheave, s.rope.diameter_m);
    let (pay_out, pay_field) = if c.drum {
        (c.drum_wound_m - margin, "contact.drum_wound_m")
    } else {
        (
            c.drum_side_length_m.min(free_span_m(s, &g)) - margin,
            "contact.drum_side_length_m",
        )
    };
    let turn = std::f64::consts::TAU * (s.drum.barrel_diameter_m + s.rope.diameter_m) / 2.0;
    let (haul_in, haul_field) = if c.drum && turn - c.drum_wound_m < c.load_side_length_m {
        (turn - c.drum_wound_m - margin, "contact.drum_wound_m")
    } else {
        (c.load_side_length_m - margin, "contact.load_side_length_m")
    };
    // A constant sensor bias shifts the realistic compensator's payout by itself.
    if s.ahc.mode == AhcMode::Realistic {
        hi.0 = (hi.0 + s.ahc.sensor_bias_m).max(0.0);
        lo.0 = (lo.0 + s.ahc.sensor_bias_m).min(0.0);
    }
    if hi.0 > allowance * pay_out {
        p.push((
            pay_field.into(),
            format!(
                "the compensator pays out {:.3} m at t = {:.2} s (B's heave above rest), more \
                 than the contact model holds ({pay_out:.3} m); raise {pay_field}",
                hi.0, hi.1
            ),
        ));
    }
    if -lo.0 > allowance * haul_in {
        p.push((
            haul_field.into(),
            format!(
                "the compensator hauls in {:.3} m at t = {:.2} s (B's heave below rest), more \
                 than the contact model holds ({haul_in:.3} m); {}",
                -lo.0,
                lo.1,
                if haul_field == "contact.drum_wound_m" {
                    "lower contact.drum_wound_m or use a larger drum.barrel_diameter_m"
                } else {
                    "raise contact.load_side_length_m"
                }
            ),
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// DNV-RP-C205 §3.5.5.4's limits at and between their ends.
    #[test]
    fn limiting_steepness_follows_dnv() {
        assert!((limiting_steepness(5.0) - 1.0 / 15.0).abs() < 1e-15);
        assert!((limiting_steepness(8.0) - 1.0 / 15.0).abs() < 1e-15);
        assert!((limiting_steepness(15.0) - 1.0 / 25.0).abs() < 1e-15);
        assert!((limiting_steepness(30.0) - 1.0 / 25.0).abs() < 1e-15);
        let mid = limiting_steepness(11.5);
        assert!((mid - 0.5 * (1.0 / 15.0 + 1.0 / 25.0)).abs() < 1e-15);
    }

    /// A field is written when its key or its table is in the file, not when a
    /// default fills it.
    #[test]
    fn written_tells_set_fields_from_defaults() {
        let doc: toml::Table =
            toml::from_str("[sea]\nsource = \"record\"\n[rope.segments]\nfine_length_m = 1.0\n")
                .unwrap();
        assert!(written(&doc, "sea"));
        assert!(written(&doc, "sea.source"));
        assert!(!written(&doc, "sea.hs_m"));
        assert!(written(&doc, "rope.segments"));
        assert!(written(&doc, "rope.segments.fine_length_m"));
        assert!(!written(&doc, "rope.damping"));
        assert!(!written(&doc, "sea.source.x"));
    }
}
