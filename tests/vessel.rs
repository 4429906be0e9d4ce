//! Vessel: Eq 3–5 kinematics written out by hand, finite differences, RAO limits.

use ahcsim::env::rao::*;
use ahcsim::env::sea::{IrregularSea, WaveComponent};
use ahcsim::env::vessel::*;
use ahcsim::input::{AFrame, a_frame_points};
use nalgebra::{Complex, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

use crate::common::rel;

fn paper_frame() -> AFrame {
    AFrame {
        l_oa_m: 35.0,
        l_ab_m: 6.0,
        alpha_deg: 45.0,
    }
}

#[test]
fn b_at_rest_is_eq3_with_zero_motion() {
    let (_, b) = a_frame_points(&paper_frame());
    let k = ShipState::default().point(&b);
    let a = 45f64.to_radians();
    assert!((k.p.x - (35.0 + 6.0 * a.cos())).abs() < 1e-12);
    assert!(k.p.y.abs() < 1e-12);
    assert!((k.p.z - 6.0 * a.sin()).abs() < 1e-12);
}

/// Eq 3 expanded: x_B = x + L_OA cos θ + L_AB cos α cos θ + L_AB sin α sin θ,
/// z_B = z − L_OA sin θ − L_AB cos α sin θ + L_AB sin α cos θ; and Eq 5's ż_B.
#[test]
fn pure_pitch_rotates_b_as_eq3_and_eq5() {
    let (_, b) = a_frame_points(&paper_frame());
    let (loa, lab, al) = (35.0, 6.0, 45f64.to_radians());
    for (th, thd) in [(0.05, 0.02), (-0.1, -0.03), (0.2, 0.1)] {
        let st = ShipState {
            heave: [0.3, 0.4, 0.0],
            pitch: [th, thd, 0.0],
            roll: [0.0; 3],
            ..ShipState::default()
        };
        let k = st.point(&b);
        let xb = loa * th.cos() + lab * al.cos() * th.cos() + lab * al.sin() * th.sin();
        let zb = 0.3 - loa * th.sin() - lab * al.cos() * th.sin() + lab * al.sin() * th.cos();
        assert!((k.p.x - xb).abs() < 1e-12 && (k.p.z - zb).abs() < 1e-12);
        let zbd = 0.4
            - loa * thd * th.cos()
            - lab * thd * al.cos() * th.cos()
            - lab * thd * al.sin() * th.sin();
        let xbd = -loa * thd * th.sin() - lab * thd * al.cos() * th.sin()
            + lab * thd * al.sin() * th.cos();
        assert!((k.v.z - zbd).abs() < 1e-12 && (k.v.x - xbd).abs() < 1e-12);
    }
}

/// Velocity and acceleration of B under combined heave, pitch and roll equal
/// central differences of its position (checks Ṙ and R̈).
#[test]
fn b_velocity_and_acceleration_match_finite_differences() {
    // Against central differences of B's position, with and without the ramp.
    let sea = IrregularSea {
        components: vec![
            WaveComponent {
                omega: 0.7,
                amplitude: 1.0,
                phase: 0.3,
            },
            WaveComponent {
                omega: 1.3,
                amplitude: 0.5,
                phase: 2.0,
            },
        ],
        d_omega: 0.1,
    };
    let table = RaoTable::closed_form(&hull(), 135.0, 0.1, 2.0, 200);
    let plain = ShipMotion::from_sea(sea, Some(&table)).unwrap();
    // The start-up ramp (8 s) included: t = 1 and 7.3 s lie inside it.
    let motion = plain.clone().with_ramp(8.0);
    assert_eq!(motion.state(20.0), plain.state(20.0));
    assert_eq!(
        motion.state(0.0).point(&Vector3::zeros()).v,
        Vector3::zeros()
    );
    let b = Vector3::new(39.2, 1.5, 4.2);
    let h = 1e-4;
    for t in [1.0, 7.3, 20.0] {
        let p = |t: f64| motion.state(t).point(&b).p;
        let k = motion.state(t).point(&b);
        let v_fd = (p(t + h) - p(t - h)) / (2.0 * h);
        let a_fd = (p(t + h) - 2.0 * p(t) + p(t - h)) / (h * h);
        assert!((k.v - v_fd).norm() < 1e-6, "v {} vs {}", k.v, v_fd);
        assert!((k.a - a_fd).norm() < 1e-3, "a {} vs {}", k.a, a_fd);
        let st = motion.state(t);
        assert!(st.roll[0].abs() > 0.0 && st.pitch[0].abs() > 0.0);
    }
}

fn hull() -> HullParticulars {
    HullParticulars {
        length_m: 73.3,
        beam_m: 10.2,
        draft_m: 3.5,
        roll_period_s: 8.0,
        roll_damping_ratio: 0.1,
        g: 9.81,
    }
}

/// Long waves: the ship follows the surface (heave → 1, pitch → wave slope k in
/// head seas, roll → slope in beam seas); short waves: no response.
#[test]
fn closed_form_rao_limits() {
    let w = 0.15;
    let k = w * w / 9.81;
    let [h, p, r] = closed_form_rao(&hull(), 180.0, w);
    assert!(rel(h.norm(), 1.0) < 0.01, "heave {h}");
    assert!(rel(p.norm(), k) < 0.02, "pitch {} vs k {k}", p.norm());
    assert!(r.norm() < 1e-12);
    // Roll far below its natural frequency (r = 0.064: dynamic amplification 0.4 %).
    let w4 = 0.05;
    let k4 = w4 * w4 / 9.81;
    let [_, p, r] = closed_form_rao(&hull(), 90.0, w4);
    assert!(p.norm() < 1e-12);
    assert!(rel(r.norm(), k4) < 0.01, "roll {} vs k {k4}", r.norm());
    let [h, p, _] = closed_form_rao(&hull(), 180.0, 4.0);
    assert!(h.norm() < 1e-3 && p.norm() < 1e-3);
    // Long-wave phase: heave in phase with the wave at O but for the radiation
    // damping lag A²/(kB) ≈ kB = 0.010 rad; pitch leads by 90° in head seas
    // (θ = −∂ζ/∂x for waves travelling aft).
    let [h, p, _] = closed_form_rao(&hull(), 180.0, 0.1);
    assert!(h.arg().abs() < 0.02, "heave phase {}", h.arg());
    assert!(
        (p.arg() - std::f64::consts::FRAC_PI_2).abs() < 0.02,
        "pitch phase {}",
        p.arg()
    );
}

/// Composite Simpson's rule of a complex integrand over [a, b] (2000 intervals:
/// for e^{−ikx} over a 73 m hull the error is of order (k·h)⁴/180 < 1e-12).
fn simpson(f: impl Fn(f64) -> Complex<f64>, a: f64, b: f64) -> Complex<f64> {
    let n = 2000;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * (h / 3.0)
}

/// Heave and pitch of the homogeneously loaded box as 1-DOF strip oscillators,
/// built here from the hull's particulars (per metre of length, ρ cancels):
/// - mass m = ρBT (it floats: mass = displacement), heave added mass
///   a₃₃ = ρBT (the closed form's assumption, Jensen et al. 2004: it is what
///   puts resonance at ω_n² = c₃₃/(m + a₃₃) = g/2T), waterplane stiffness
///   c₃₃ = ρgB;
/// - damping from the energy the section radiates: heaving at amplitude z it
///   sends a wave of amplitude Ā·z to each side, Ā = 2 sin(kB/2)·e^{−kT} (the
///   amplitude ratio of the closed form), each carrying ½ρg(Āz)²·c_g with
///   c_g = g/2ω; equating that to the dashpot's mean power ½·b₃₃ω²z² gives
///   b₃₃ = ρg²Ā²/ω³;
/// - exciting force per metre on the wave ζ(x) = e^{−ik·d_x·x} at the hull's
///   centreline (d the propagation direction): the relative-motion force
///   |c₃₃ − ω²a₃₃ + iωb₃₃|·ζ(x), reduced to the keel by e^{−k_e·T}, k_e = k|d_x|
///   (the closed form keeps the modulus: the diffraction phase is dropped);
/// - heave: F = ∫f dx over D·L, D = c₃₃ − ω²(m + a₃₃) + iωb₃₃; pitch (positive
///   lowers points at +x, so a section moves by −x·θ): the generalized force
///   −∫x·f dx over D·L³/12 (stiffness, inertia and damping all ∫x²·(…)dx).
///
/// Integrals by quadrature. Returns (heave, pitch, F/(c₃₃L), M/(c₃₃L³/12)).
fn box_heave_pitch(hull: &HullParticulars, heading_deg: f64, omega: f64) -> [Complex<f64>; 4] {
    let (l, b, t, g) = (hull.length_m, hull.beam_m, hull.draft_m, hull.g);
    let rho = 1025.0;
    let k = omega * omega / g;
    let dx = -heading_deg.to_radians().cos();
    let (m, a33, c33) = (rho * b * t, rho * b * t, rho * g * b);
    let amp_ratio = 2.0 * (k * b / 2.0).sin() * (-k * t).exp();
    let b33 = rho * g * g * amp_ratio * amp_ratio / omega.powi(3);
    let i = Complex::i();
    let d = c33 - omega * omega * (m + a33) + i * omega * b33;
    let relative = (c33 - omega * omega * a33 + i * omega * b33).norm();
    let keel = (-k * dx.abs() * t).exp();
    let f = |x: f64| Complex::from_polar(relative * keel, -k * dx * x);
    let force = simpson(f, -l / 2.0, l / 2.0);
    let moment = -simpson(|x| f(x) * x, -l / 2.0, l / 2.0);
    let inertia = l.powi(3) / 12.0;
    [
        force / (d * l),
        moment / (d * inertia),
        force / (c33 * l),
        moment / (c33 * inertia),
    ]
}

/// Catches: the heave or pitch resonance in the wrong place (added mass or
/// stiffness mis-scaled: 2kT → kT), a damping term mis-scaled or of the wrong
/// sign (the peak height and the phase at resonance), and a wrong pitch moment.
///
/// Reference: `box_heave_pitch`, the 1-DOF strip oscillators built here from L, B,
/// T and g (natural frequency from c₃₃/(m + a₃₃), damping from the radiated
/// energy, excitation by quadrature along the hull). At ω_n = √(g/2T) the
/// response lags the excitation by 90° and its size is F/(ω_n·b₃₃), the damping
/// alone holding it; checked there in head and beam seas (heave) and head seas
/// (pitch), and mid-band at 0.8·ω_n.
///
/// Tolerance: 1e-9 relative on the complex RAO and 1e-9 rad on the phase: the
/// reference is the same linear model reached from the physics, its only
/// numerical error the quadrature's (< 1e-12).
#[test]
fn closed_form_rao_heave_and_pitch_resonance_are_the_strip_oscillators() {
    let hull = hull();
    let wn = (hull.g / (2.0 * hull.draft_m)).sqrt();
    for (heading, w) in [
        (180.0, wn),
        (90.0, wn),
        (180.0, 0.8 * wn),
        (150.0, 0.8 * wn),
    ] {
        let [h, p, _] = closed_form_rao(&hull, heading, w);
        let [h_ref, p_ref, force, moment] = box_heave_pitch(&hull, heading, w);
        eprintln!(
            "β {heading}° ω {w:.4}: heave {:.5} m/m at {:.3}° (reference {:.5} at {:.3}°, \
             lag behind force {:.3}°); pitch {:.5} rad/m at {:.3}° (reference {:.5} at {:.3}°)",
            h.norm(),
            h.arg().to_degrees(),
            h_ref.norm(),
            h_ref.arg().to_degrees(),
            (h / force).arg().to_degrees(),
            p.norm(),
            p.arg().to_degrees(),
            p_ref.norm(),
            p_ref.arg().to_degrees()
        );
        assert!(
            (h - h_ref).norm() < 1e-9 * h_ref.norm(),
            "heave {h} vs {h_ref}"
        );
        if heading != 90.0 {
            assert!(
                (p - p_ref).norm() < 1e-9 * p_ref.norm(),
                "pitch {p} vs {p_ref}"
            );
        } else {
            assert!(p.norm() < 1e-12, "beam seas: pitch {p}");
        }
        if w == wn {
            // The 1-DOF oscillator at resonance: −90° behind the excitation.
            let lag = (h / force).arg();
            assert!(
                (lag + FRAC_PI_2).abs() < 1e-9,
                "heave lag {}°",
                lag.to_degrees()
            );
            if heading == 180.0 {
                let lag = (p / moment).arg();
                assert!(
                    (lag + FRAC_PI_2).abs() < 1e-9,
                    "pitch lag {}°",
                    lag.to_degrees()
                );
            }
        }
    }
}

/// Catches: the roll resonance misplaced, its damping mis-scaled (the missing 2
/// of 2ζ doubles the peak) or of the wrong sign (+90° instead of −90°), and the
/// beam-wise wave slope that drives it.
///
/// Reference: a box hull's roll as a 1-DOF oscillator from first principles:
/// C₄₄ = ρg∇·GM with GM = KB + BM − KG (KB = T/2, BM = B²/12T, KG = 3.2 m:
/// GM = 1.03 m), I₄₄ = Δ·(0.4B)² and added inertia A₄₄ = 0.2·I₄₄ (the usual
/// design estimates), so ω₄² = C₄₄/(I₄₄ + A₄₄) (T₄ = 8.85 s, given to the code as
/// its roll period), and a damping B₄₄ = 0.2·√(C₄₄(I₄₄ + A₄₄)) (ζ₄ = 0.1). The
/// excitation is C₄₄ times the wave slope ∂ζ/∂y (positive roll raises +y, so
/// the ship follows the slope in long waves) averaged over the beam by
/// quadrature and reduced to the keel by e^{−kT}. At ω₄ the roll lags it by 90°
/// and is 1/(2ζ₄) = 5 times it; mid-band (0.7·ω₄, and β = 120°) the complex
/// response C₄₄/(C₄₄ − ω²(I₄₄ + A₄₄) + iωB₄₄) times the slope.
///
/// Tolerance: 1e-9 relative (quadrature < 1e-12, rounding).
#[test]
fn closed_form_rao_roll_resonance_is_the_damped_oscillator() {
    let mut hull = hull();
    let (l, b, t, g, rho) = (hull.length_m, hull.beam_m, hull.draft_m, hull.g, 1025.0);
    let vol = l * b * t;
    let gm = t / 2.0 + b * b / (12.0 * t) - 3.2;
    let c44 = rho * g * vol * gm;
    let i44 = rho * vol * (0.4 * b).powi(2);
    let a44 = 0.2 * i44;
    let w4 = (c44 / (i44 + a44)).sqrt();
    let b44 = 2.0 * 0.1 * (c44 * (i44 + a44)).sqrt();
    hull.roll_period_s = 2.0 * PI / w4;
    hull.roll_damping_ratio = b44 / (2.0 * (c44 * (i44 + a44)).sqrt());
    eprintln!("box roll: GM {gm:.3} m, T₄ {:.3} s", hull.roll_period_s);
    for (heading, w) in [(90.0, w4), (120.0, w4), (90.0, 0.7 * w4)] {
        let k = w * w / g;
        let dy = -f64::to_radians(heading).sin();
        // Beam-averaged slope of ζ(y) = e^{−ik·d_y·y}, at the keel.
        let slope = simpson(
            |y| Complex::new(0.0, -k * dy) * Complex::from_polar(1.0, -k * dy * y),
            -b / 2.0,
            b / 2.0,
        ) / b
            * (-k * t).exp();
        let i = Complex::i();
        let r_ref = slope * c44 / (c44 - w * w * (i44 + a44) + i * w * b44);
        let [_, _, r] = closed_form_rao(&hull, heading, w);
        eprintln!(
            "β {heading}° ω {w:.4}: roll {:.6} rad/m at {:.3}° (reference {:.6} at {:.3}°), \
             {:.4} × the slope, lag {:.3}°",
            r.norm(),
            r.arg().to_degrees(),
            r_ref.norm(),
            r_ref.arg().to_degrees(),
            r.norm() / slope.norm(),
            (r / slope).arg().to_degrees()
        );
        assert!(
            (r - r_ref).norm() < 1e-9 * r_ref.norm(),
            "roll {r} vs {r_ref}"
        );
        if w == w4 {
            assert!(
                ((r / slope).norm() - 5.0).abs() < 1e-9,
                "peak {}",
                r.norm() / slope.norm()
            );
            let lag = (r / slope).arg();
            assert!(
                (lag + FRAC_PI_2).abs() < 1e-9,
                "roll lag {}°",
                lag.to_degrees()
            );
        }
    }
}

#[test]
fn rao_table_round_trips_through_csv() {
    let t = RaoTable::closed_form(&hull(), 150.0, 0.2, 3.0, 50);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("rao.csv");
    std::fs::write(&p, t.to_csv()).unwrap();
    let back = RaoTable::from_csv(&p).unwrap();
    for w in [0.25, 0.8, 1.33, 2.9] {
        let (a, b) = (t.at(w).unwrap(), back.at(w).unwrap());
        for i in 0..3 {
            assert!(
                (a[i] - b[i]).norm() < 1e-4,
                "ω {w} dof {i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }
    assert!(t.at(3.5).is_none());
}

#[test]
fn follow_wave_heaves_with_the_elevation() {
    let sea = IrregularSea {
        components: vec![WaveComponent {
            omega: 0.9,
            amplitude: 0.7,
            phase: 1.0,
        }],
        d_omega: 0.1,
    };
    let m = ShipMotion::from_sea(sea.clone(), None).unwrap();
    for t in [0.0, 3.3, 10.0] {
        let st = m.state(t);
        assert_eq!(st.heave, sea.elevation(t));
        assert_eq!(st.pitch, [0.0; 3]);
    }
}

/// The phasor-stepped ship motion (`state_stepped`, what a flexible run uses)
/// against the exact sums (`state`), over 60 s at dt 2 ms of the sea state 4
/// contact scene's RAO ship (512 components, roll included): the rotations'
/// rounding stays far below anything physical (1e-9 of each channel's range);
/// the wave elevation from the same phasors (`wave_elevation_stepped`, the
/// rows' `wave_elevation_m`) likewise, and the direct sum where the stepper's
/// time is not the one asked.
#[test]
fn phasor_stepped_motion_equals_the_exact_sums() {
    let s = crate::common::scene("scenes/contact/ss4-55kN-no-ahc-contact.toml");
    let m = ShipMotion::from_scene(&s).unwrap();
    let dt = 0.002;
    let mut stepper = MotionStepper::new(dt);
    let (mut worst, mut range) = (0.0f64, [0.0f64; 3]);
    for k in 0..30_000 {
        let t = k as f64 * dt;
        let (a, b) = (m.state_stepped(&mut stepper, t), m.state(t));
        let (ea, eb) = (m.wave_elevation_stepped(&stepper, t), m.wave_elevation(t));
        worst = worst.max((ea - eb).abs());
        assert_eq!(
            m.wave_elevation_stepped(&stepper, t + dt),
            m.wave_elevation(t + dt)
        );
        for (i, (x, y)) in [(a.heave, b.heave), (a.pitch, b.pitch), (a.roll, b.roll)]
            .into_iter()
            .enumerate()
        {
            range[i] = range[i].max(y[0].abs());
            for j in 0..3 {
                worst = worst.max((x[j] - y[j]).abs());
            }
        }
    }
    eprintln!("phasor-stepped motion: largest difference {worst:.2e}; amplitudes {range:?}");
    let smallest = range.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(smallest > 0.01, "a channel does not move: {range:?}");
    assert!(worst < 1e-9 * smallest, "drift {worst:e}");
}
