//! Vessel: Eq 3–5 kinematics written out by hand, finite differences, RAO limits.

use ahcsim::env::rao::*;
use ahcsim::env::sea::{IrregularSea, WaveComponent};
use ahcsim::env::vessel::*;
use ahcsim::input::{AFrame, a_frame_points};
use nalgebra::Vector3;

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
/// rounding stays far below anything physical (1e-9 of each channel's range).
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
