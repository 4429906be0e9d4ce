//! Statics and strength: the wire's strain, the rope's density, the winch's torque.

use crate::input::{AhcMode, LineSolver, Model, Scene};

use super::Problems;

/// Static strain above which a steel wire (E ≥ 50 GPa) is past any working load:
/// a steel wire rope breaks near 0.7–1 % strain (its minimum breaking load over
/// EA), and a static load is kept below half of that.
pub const STEEL_STRAIN_LIMIT: f64 = 0.004;
/// The same for a fibre rope (E < 50 GPa): HMPE and aramid break near 3–4 %.
pub const FIBRE_STRAIN_LIMIT: f64 = 0.02;

/// The wire must carry its own weight and the load's at rest. `written_g`: the
/// file sets the shear modulus (the default is steel's).
pub(super) fn statics(s: &Scene, p: &mut Problems, written_g: bool) {
    let rope = s.rope_props();
    let top = s.static_top_tension_n();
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
    // A wire whose stated strength the static load already reaches breaks at
    // rest: every utilisation the summary would give is above 1.
    let (_, top_now) = crate::model::summary::static_tensions(s);
    if let Some(mbl) = s.rope.minimum_breaking_load_n
        && top_now >= mbl
    {
        p.push((
            "rope.minimum_breaking_load_n".into(),
            format!(
                "{:.1} kN is not above the static top tension {:.1} kN ({}): the wire breaks \
                 at rest; check the MBL (a value in kN or tonnes entered as N gives this) and \
                 load.mass_kg",
                mbl / 1e3,
                top_now / 1e3,
                match s.model {
                    Model::Rigid => "the load's submerged weight",
                    Model::Flexible => "the load's and the line's submerged weight",
                }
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

/// The most numerical damping (share of critical) the direct solve may put on
/// the load's axial mode.
pub const DIRECT_MAX_DAMPING: f64 = 0.05;

/// Backward Euler damps a mode of period T by ζ ≈ ωh/2 = π·dt/T: on the load's
/// axial mode that cuts snap loads and slack (at dt 50 ms on the level 4 slack
/// scene, 8 %: the peak 154 kN against 308 kN on the second-order solve).
pub(super) fn direct_step(s: &Scene, p: &mut Problems) {
    if s.model != Model::Flexible || s.simulation.line_solver != LineSolver::Direct {
        return;
    }
    let t0 = s.load_axial_period_s();
    let zeta = std::f64::consts::PI * s.simulation.dt_s / t0;
    if t0.is_finite() && zeta.is_finite() && zeta > DIRECT_MAX_DAMPING {
        p.push((
            "simulation.dt_s".into(),
            format!(
                "{} s is too long for the direct solve (backward Euler): it damps the load's \
                 axial mode (period {t0:.2} s) by about π·dt/T0 = {:.1} % of critical, which \
                 cuts snap loads and slack; use dt_s ≤ {:.4} s, or line_solver = \
                 \"generalized-alpha\" (second order, no such damping)",
                s.simulation.dt_s,
                100.0 * zeta,
                // Floored, so that the step suggested passes.
                (DIRECT_MAX_DAMPING * t0 / std::f64::consts::PI * 1e4).floor() / 1e4
            ),
        ));
    }
}
