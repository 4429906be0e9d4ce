//! Geometry and solver limits: the A-frame, the hanging load, rapier's chain.

use crate::input::a_frame_points;
use crate::input::{Scene, TopMotion};
use crate::rope::AxialDamping;

use super::Problems;

/// Most segments per rapier substep × PGS iteration that rapier's joints hold a
/// chain started in static equilibrium with (measured: 25 hold, 125 do not;
/// docs/preflight.md).
pub const MAX_SEGMENTS_PER_ITERATION: f64 = 50.0;

/// Largest axial bushing damping rapier's joints get right, as a multiple of the
/// rope's impedance √(EA·m) (a bushing's local damping ratio c/(2√(k·m_seg)) of
/// 0.5, whatever the segment length). Measured on a 200 m line's axial mode:
/// right within 0.1 % at 0.93 of it, 6 % over-damped at 2.3×, twice at 4.7×; the
/// direct solve within 0.1 % throughout (docs/testing.md).
pub const MAX_RAPIER_AXIAL_DAMPING_PER_IMPEDANCE: f64 = 1.0;

/// The A-frame on the ship, and the load in the water.
pub(super) fn geometry(s: &Scene, p: &mut Problems) {
    if s.model == crate::input::Model::Flexible
        && s.simulation.line_solver == crate::input::LineSolver::Rapier
    {
        let r = s.rope_props();
        let impedance = (r.ea() * r.mass_per_m).sqrt();
        // The largest joint dashpot: on the shortest joint (no joint is shorter
        // than half the shortest segment, an end joint's length).
        let shortest = crate::rope::plan::segment_lengths(&s.rope.segments, s.rope.length_m)
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        let c = r.axial_damping.of_joint(shortest / 2.0);
        let field = match r.axial_damping {
            AxialDamping::Wire(_) => "rope.damping.axial_n_s",
            AxialDamping::PerJoint(_) => "rope.damping.axial_n_s_m",
        };
        if c > MAX_RAPIER_AXIAL_DAMPING_PER_IMPEDANCE * impedance {
            p.push((
                field.into(),
                format!(
                    "{c:.0} N·s/m on a joint is more than rapier's joints damp correctly: above the rope's \
                     √(EA·m) = {impedance:.0} N·s/m they over-damp the line (6 % at 2.3×, twice \
                     the damping at 4.7×); use line_solver = \"direct\" or less damping"
                ),
            ));
        }
    }
    if s.model == crate::input::Model::Flexible
        && s.simulation.line_solver == crate::input::LineSolver::Rapier
        && s.contact.is_none()
        && let Some(n) = crate::rope::plan::segment_count(&s.rope.segments, s.rope.length_m)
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
    // The box's top above the line's end.
    let top_above_end = s.load.size_m[2] / 2.0 - s.load.attachment_height();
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
            let load_top = b.top_z_m - s.rope.length_m + top_above_end;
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
            // At or below the waterline, round-off included (alpha_deg = 180°
            // leaves B at 1e-15 m).
            let above = b.z > 1e-9 * s.a_frame.l_ab_m.max(1.0);
            if !above {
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
            // Stern A-frames stand about a fifth of their ship's length at most:
            // a longer one is a slip of units or of the ship.
            if s.a_frame.l_ab_m > s.vessel.length_m / 4.0 {
                let beyond = b.x.abs() - s.vessel.length_m / 2.0;
                p.push((
                    "a_frame.l_ab_m".into(),
                    format!(
                        "{} m is more than a quarter of vessel.length_m = {} m (at most {}): \
                         stern A-frames stand about a fifth of their ship's length{}",
                        s.a_frame.l_ab_m,
                        s.vessel.length_m,
                        s.vessel.length_m / 4.0,
                        if beyond > 0.0 {
                            format!(
                                ", and this one would reach {beyond:.1} m beyond the hull's end"
                            )
                        } else {
                            String::new()
                        }
                    ),
                ));
            }
            if s.contact.is_some() && above {
                let g = s.sheave_geometry();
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
            let load_top = b.z - s.rope.length_m + top_above_end;
            if above && load_top > 0.0 {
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

/// The most a bare line's prescribed top may accelerate (5 g): a test rig may
/// drive harder than a ship (the MoorDyn cross-check's 1.5 m / 1.5 s case is
/// 2.7 g), but beyond this the input is a unit slip (a period in Hz, say).
pub const MAX_TOP_ACCEL_M_S2: f64 = 5.0 * 9.81;
