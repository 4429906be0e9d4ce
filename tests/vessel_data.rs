//! Standard vessel data (issue 20, part 3): one known table written by hand in
//! three formats (tests/fixtures/vessel-data) gives one ship motion; heading
//! interpolation and the six-DOF kinematics of B against hand computations.
//!
//! The known table, in ahcsim's axes (x aft, y starboard, z up), phase a lead on
//! the crest at O, amplitudes m/m and deg/m, at headings h = 90, 135, 180° (index
//! i_h = 0, 1, 2) and ω = 0.25, 1, 2 rad/s (i_w = 0, 1, 2), for the motions j =
//! surge, sway, heave, roll, pitch, yaw with base amplitudes 0.4, 0.3, 0.9, 2.0,
//! 1.5, 0.5: amplitude = base_j·(1 + 0.1·i_w + 0.05·i_h), phase = 10·(j+1) +
//! 20·i_w − 15·i_h degrees. `native-135.csv` is its 135° column. The other files
//! hold it converted by hand (x forward, y port: surge, sway, roll, pitch change
//! sign, i.e. 180° more phase; heave and yaw keep theirs):
//! - `ship.4` (WAMIT, ULEN = 10 m, phase lead): translations as they are,
//!   rotations MOD = amp·π/180·10, PHA = phase (+180° for roll, pitch; surge, sway
//!   likewise), RE/IM = MOD·cos/sin(PHA), T = 2π/ω.
//! - `orcaflex.csv` (phase lag, deg/m): amplitude as it is, lag = −phase (+180°
//!   for surge, sway, roll, pitch).

use ahcsim::env::rao::RaoTable;
use ahcsim::env::rao_import::RaoSet;
use ahcsim::env::sea::{IrregularSea, WaveComponent};
use ahcsim::env::vessel::{ShipMotion, ShipState};
use ahcsim::input::{AFrame, a_frame_points};
use nalgebra::{Complex, Vector3};

use crate::common::root;

fn fixture(name: &str) -> std::path::PathBuf {
    root().join("tests/fixtures/vessel-data").join(name)
}

fn polar_deg(amp: f64, phase_deg: f64) -> Complex<f64> {
    Complex::from_polar(amp, phase_deg.to_radians())
}

/// A sea of three components inside the table's 0.25–2 rad/s.
fn sea() -> IrregularSea {
    let c = |omega, amplitude, phase| WaveComponent {
        omega,
        amplitude,
        phase,
    };
    IrregularSea {
        components: vec![c(0.4, 0.8, 0.3), c(0.93, 0.5, 2.1), c(1.7, 0.2, -1.0)],
        d_omega: 0.1,
    }
}

fn paper_b() -> Vector3<f64> {
    a_frame_points(&AFrame {
        l_oa_m: 35.0,
        l_ab_m: 6.0,
        alpha_deg: 45.0,
    })
    .1
}

/// Largest difference of the six motions (value, rate, acceleration) and of B's
/// position between two states.
fn state_gap(a: &ShipState, b: &ShipState) -> f64 {
    let ch = |s: &ShipState| [s.surge, s.sway, s.heave, s.roll, s.pitch, s.yaw];
    let mut gap = (a.point(&paper_b()).p - b.point(&paper_b()).p).norm();
    for (x, y) in ch(a).iter().zip(&ch(b)) {
        for k in 0..3 {
            gap = gap.max((x[k] - y[k]).abs());
        }
    }
    gap
}

/// The must-show: the WAMIT `.4` and the OrcaFlex-style table, read
/// and converted, move the ship (all six motions at O, B's position) as the
/// same table written in the native CSV, over 60 s, to round-off.
#[test]
fn wamit_and_orcaflex_tables_give_the_native_ship_motion() {
    let native = RaoTable::from_csv(&fixture("native-135.csv")).unwrap();
    let wamit = RaoSet::from_wamit(&fixture("ship.4"), 10.0).unwrap();
    let orca = RaoSet::from_orcaflex(&fixture("orcaflex.csv")).unwrap();
    assert_eq!(wamit.headings_deg, [90.0, 135.0, 180.0]);
    let reference = ShipMotion::from_sea(sea(), Some(&native)).unwrap();
    // −225° is 135° once round the circle.
    for (name, set, heading) in [("wamit", &wamit, 135.0), ("orcaflex", &orca, -225.0)] {
        let table = set.at_heading(heading).unwrap();
        let motion = ShipMotion::from_sea(sea(), Some(&table)).unwrap();
        let (mut worst, mut yaw_max) = (0.0f64, 0.0f64);
        for i in 0..=1200 {
            let t = i as f64 * 0.05;
            let (a, b) = (reference.state(t), motion.state(t));
            worst = worst.max(state_gap(&a, &b));
            yaw_max = yaw_max.max(a.yaw[0].abs());
        }
        assert!(worst < 1e-12, "{name}: {worst:e} off the native motion");
        // The motion compared is not nothing: yaw of about a degree.
        assert!(yaw_max > 0.2f64.to_radians(), "{name}: yaw {yaw_max}");
    }
}

/// Each motion at 135°, 1 rad/s read from the WAMIT file against the known
/// table by hand. Pitch: the file's line `6.283… 135 5 MOD PHA RE IM` has MOD =
/// 1.725·π/180·10 = 0.30106929597, PHA = 55 + 180 − 360 = −125°, RE =
/// −0.17268625388, IM = −0.24662152927; converted −(RE + i·IM)/10 = 0.030106929597
/// rad/m ∠55°, the known 1.725 deg/m ∠55°.
#[test]
fn wamit_and_orcaflex_rows_convert_as_by_hand() {
    // (amplitude in m/m or deg/m, lead in deg) at 135°, ω = 1: surge, sway,
    // heave, roll, pitch, yaw.
    let known: [(f64, f64); 6] = [
        (0.46, 15.0),
        (0.345, 25.0),
        (1.035, 35.0),
        (2.3, 45.0),
        (1.725, 55.0),
        (0.575, 65.0),
    ];
    let want: Vec<Complex<f64>> = known
        .iter()
        .enumerate()
        .map(|(j, &(a, p))| polar_deg(if j > 2 { a.to_radians() } else { a }, p))
        .collect();
    for set in [
        RaoSet::from_wamit(&fixture("ship.4"), 10.0).unwrap(),
        RaoSet::from_orcaflex(&fixture("orcaflex.csv")).unwrap(),
    ] {
        let t = set.at_heading(135.0).unwrap();
        assert!((t.omega[1] - 1.0).abs() < 1e-14);
        let [surge, sway, yaw] = t.horizontal[1];
        let got = [surge, sway, t.heave[1], t.roll[1], t.pitch[1], yaw];
        for (j, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!((g - w).norm() < 1e-14, "motion {j}: {g} against {w}");
        }
    }
    // The pitch of the comment, from the WAMIT line's RE and IM.
    let by_hand = -Complex::new(-0.17268625387662995, -0.24662152926567177) / 10.0;
    assert!((by_hand - want[4]).norm() < 1e-16);
}

/// Midway between 135° and 180° each RAO is the average of the two complex
/// values: heave at 1 rad/s (1.035∠35° + 1.08∠20°)/2 = (0.8478223658 +
/// 0.5936516116i + 1.0148680304 + 0.3693817548i)/2 = 0.9313451981 + 0.4815166832i.
#[test]
fn heading_interpolation_midway_is_the_complex_average() {
    let set = RaoSet::from_wamit(&fixture("ship.4"), 10.0).unwrap();
    let mid = set.at_heading(157.5).unwrap();
    let want = Complex::new(0.9313451981439438, 0.4815166832075274);
    assert!((mid.heave[1] - want).norm() < 1e-14, "{}", mid.heave[1]);
    let (a, b) = (
        set.at_heading(135.0).unwrap(),
        set.at_heading(180.0).unwrap(),
    );
    for i in 0..3 {
        for (m, (x, y)) in [
            (mid.pitch[i], (a.pitch[i], b.pitch[i])),
            (mid.roll[i], (a.roll[i], b.roll[i])),
            (
                mid.horizontal[i][2],
                (a.horizontal[i][2], b.horizontal[i][2]),
            ),
        ] {
            assert!((m - (x + y) / 2.0).norm() < 1e-15);
        }
    }
    // 90–180° does not go round the circle: 270° is refused, naming the range.
    let e = set.at_heading(270.0).unwrap_err();
    assert!(e.contains("270") && e.contains("90–180"), "{e}");
}

/// A table going round the circle (0, 90, 180, 270°) interpolates from 270° to
/// 360° = 0°: at 315° the average of the two, at −45° the same.
#[test]
fn heading_interpolation_wraps_round_360() {
    let z = |x: f64| [Complex::new(x, -x); 6];
    let set = RaoSet {
        headings_deg: vec![0.0, 90.0, 180.0, 270.0],
        omega: vec![0.5, 1.0],
        rao: [1.0, 2.0, 3.0, 4.0].map(|x| vec![z(x), z(x)]).to_vec(),
    };
    for h in [315.0, -45.0] {
        let t = set.at_heading(h).unwrap();
        assert_eq!(t.heave[0], Complex::new(2.5, -2.5), "{h}");
    }
    // At 300°: a third of the way from 270° (4) to 360° (1): 3.
    let t = set.at_heading(300.0).unwrap();
    assert!((t.roll[1] - Complex::new(3.0, -3.0)).norm() < 1e-14);
}

/// Pure yaw ψ (and a surge s, sway w) moves B at (x_B, 0, z_B) to (s + x_B cos ψ,
/// w + x_B sin ψ, z_B), at speed ṡ − x_B ψ̇ sin ψ, ẇ + x_B ψ̇ cos ψ; through a
/// one-component sea ψ = A·|H|·cos(ωt + φ + arg H).
#[test]
fn surge_sway_and_yaw_move_b_as_by_hand() {
    let b = paper_b();
    let (psi, psid) = (0.1f64, 0.02f64);
    let st = ShipState {
        surge: [0.3, 0.05, 0.0],
        sway: [-0.2, 0.01, 0.0],
        yaw: [psi, psid, 0.0],
        ..ShipState::default()
    };
    let k = st.point(&b);
    let want_p = Vector3::new(0.3 + b.x * psi.cos(), -0.2 + b.x * psi.sin(), b.z);
    let want_v = Vector3::new(
        0.05 - b.x * psid * psi.sin(),
        0.01 + b.x * psid * psi.cos(),
        0.0,
    );
    assert!((k.p - want_p).norm() < 1e-12 && (k.v - want_v).norm() < 1e-12);
    // Through the sea: a table of yaw only, 2 deg/m ∠30°.
    let h = polar_deg(2f64.to_radians(), 30.0);
    let zero = Complex::new(0.0, 0.0);
    let table = RaoTable {
        omega: vec![0.5, 1.5],
        heave: vec![zero; 2],
        pitch: vec![zero; 2],
        roll: vec![zero; 2],
        horizontal: vec![[zero, zero, h]; 2],
    };
    let one = IrregularSea {
        components: vec![WaveComponent {
            omega: 0.8,
            amplitude: 1.5,
            phase: 0.4,
        }],
        d_omega: 0.1,
    };
    let motion = ShipMotion::from_sea(one, Some(&table)).unwrap();
    for t in [0.0, 3.3, 17.0] {
        let yaw = 1.5 * 2f64.to_radians() * (0.8 * t + 0.4 + 30f64.to_radians()).cos();
        let p = motion.state(t).point(&b).p;
        let want = Vector3::new(b.x * yaw.cos(), b.x * yaw.sin(), b.z);
        assert!((p - want).norm() < 1e-12, "t {t}: {p:?} against {want:?}");
    }
}

/// The table `ahcsim rao` prints from an imported file (the native CSV with the
/// surge, sway and yaw columns) reads back as the same table to its printed
/// precision; an OrcaFlex table by frequency (`WFR`, rad/s; `WFH`, Hz) as by
/// period (`WP`).
#[test]
fn imported_tables_print_as_native_csv_and_orcaflex_takes_frequencies() {
    let dir = tempfile::tempdir().unwrap();
    let by_period = RaoSet::from_orcaflex(&fixture("orcaflex.csv")).unwrap();
    let t = by_period.at_heading(135.0).unwrap();
    let p = dir.path().join("native.csv");
    std::fs::write(&p, t.to_csv()).unwrap();
    let back = RaoTable::from_csv(&p).unwrap();
    for i in 0..3 {
        let (a, b) = (t.horizontal[i], back.horizontal[i]);
        for k in 0..3 {
            assert!((a[k] - b[k]).norm() < 1e-5, "ω_{i} motion {k}");
        }
        assert!((t.pitch[i] - back.pitch[i]).norm() < 1e-5);
    }
    let text = std::fs::read_to_string(fixture("orcaflex.csv")).unwrap();
    for (col, f) in [("WFR", 1.0), ("WFH", 1.0 / (2.0 * std::f64::consts::PI))] {
        let mut out = String::new();
        for line in text.lines() {
            let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
            if line.starts_with('#') {
            } else if cells[1] == "WP" {
                cells[1] = col.into();
            } else {
                let period: f64 = cells[1].parse().unwrap();
                cells[1] = format!("{:.17}", f * 2.0 * std::f64::consts::PI / period);
            }
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        let q = dir.path().join(format!("{col}.csv"));
        std::fs::write(&q, out).unwrap();
        let by_freq = RaoSet::from_orcaflex(&q).unwrap();
        for (w, v) in by_freq.omega.iter().zip(&by_period.omega) {
            assert!((w - v).abs() < 1e-14, "{col}: {w} against {v}");
        }
        assert_eq!(by_freq.headings_deg, by_period.headings_deg);
    }
}

/// Long waves checked against the physics, not against a hand conversion: in
/// waves long against the ship a free-floating hull follows the surface. The
/// files `long-wave.4` and `long-wave-orcaflex.csv` hold that limit written in
/// each program's own convention (T = 100, 200, 400 s, β = 0–315° every 45°,
/// k = ω²/g, g = 9.80665), from WAMIT's incident wave Re(A·e^{i(ωt − k(x cos β +
/// y sin β))}), x forward, y port (WAMIT User Manual ch. 3): surge −i·cos β, sway
/// −i·sin β (the particles' orbit, A·sin θ along the travel), heave 1, roll
/// ∂η/∂y = −i·k·sin β (port up positive), pitch −∂η/∂x = +i·k·cos β (bow down
/// positive); WAMIT ×ULEN = 10 m on the rotations, OrcaFlex in deg/m with the lag
/// −arg. Beam sea from starboard (β = 90°, waves travelling to port): a quarter
/// period after the crest passes O the crest is to port, so the starboard side is
/// low in every convention. Read back, ahcsim's ship (x aft, y starboard) must put
/// a deck point P = (x, y, 0) at the surface η(P) = A·cos(ωt + ε + k(x cos β +
/// y sin β)) of its own sea (d = (−cos β, −sin β), vessel.rs), and O where the
/// surface particle goes, A·sin(ωt + ε)·d; a sign wrong in the axes, the phase or
/// ULEN puts P off by the wave slope times 40 m, 1e-2 m or more.
#[test]
fn long_waves_from_wamit_and_orcaflex_move_the_ship_with_the_surface() {
    let g = 9.80665;
    let wamit = RaoSet::from_wamit(&fixture("long-wave.4"), 10.0).unwrap();
    let orca = RaoSet::from_orcaflex(&fixture("long-wave-orcaflex.csv")).unwrap();
    let omega = 2.0 * std::f64::consts::PI / 200.0;
    let k = omega * omega / g;
    let (amp, eps) = (1.3, 0.4);
    let one = IrregularSea {
        components: vec![WaveComponent {
            omega,
            amplitude: amp,
            phase: eps,
        }],
        d_omega: 0.01,
    };
    for (name, set) in [("wamit", &wamit), ("orcaflex", &orca)] {
        for heading in [0.0f64, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0] {
            let table = set.at_heading(heading).unwrap();
            let motion = ShipMotion::from_sea(one.clone(), Some(&table)).unwrap();
            let (cb, sb) = (heading.to_radians().cos(), heading.to_radians().sin());
            let mut worst = 0.0f64;
            for i in 0..40 {
                let t = i as f64 * 5.0;
                let st = motion.state(t);
                let th = omega * t + eps;
                for (x, y) in [(40.0, 0.0), (-40.0, 0.0), (0.0, 40.0), (0.0, -40.0)] {
                    let z = st.point(&Vector3::new(x, y, 0.0)).p.z;
                    let eta = amp * (th + k * (x * cb + y * sb)).cos();
                    worst = worst.max((z - eta).abs());
                }
                let o = st.point(&Vector3::zeros()).p;
                let orbit = amp * th.sin();
                worst = worst.max((o.x + orbit * cb).abs());
                worst = worst.max((o.y + orbit * sb).abs());
            }
            // The slope term is A·k·40 m ≈ 5e-3 m; what is left is of order (k·40)².
            assert!(
                worst < 1e-4,
                "{name} at {heading}°: {worst:e} m off the surface"
            );
        }
        // Beam sea from starboard, a quarter period after the crest: starboard low.
        let table = set.at_heading(90.0).unwrap();
        let motion = ShipMotion::from_sea(one.clone(), Some(&table)).unwrap();
        let t = (std::f64::consts::FRAC_PI_2 - eps) / omega;
        let st = motion.state(t);
        assert!(
            st.roll[0] < 0.0,
            "{name}: roll {} (positive: starboard up)",
            st.roll[0]
        );
        assert!(
            st.point(&Vector3::new(0.0, 10.0, 0.0)).p.z < -1e-4,
            "{name}"
        );
    }
}

/// B's velocity and acceleration with all six motions (R = R_z·R_y·R_x and its
/// exact derivatives) against central differences of its position and velocity
/// over time, through the known table at 135°: the differences are O(h²).
#[test]
fn six_dof_velocity_and_acceleration_of_b_are_the_derivatives_of_its_position() {
    let native = RaoTable::from_csv(&fixture("native-135.csv")).unwrap();
    let motion = ShipMotion::from_sea(sea(), Some(&native)).unwrap();
    let b = paper_b();
    let h = 1e-4;
    let at = |t: f64| motion.state(t).point(&b);
    let mut worst = 0.0f64;
    for i in 0..60 {
        let t = 0.37 + i as f64;
        let (lo, mid, hi) = (at(t - h), at(t), at(t + h));
        worst = worst.max(((hi.p - lo.p) / (2.0 * h) - mid.v).norm());
        worst = worst.max(((hi.v - lo.v) / (2.0 * h) - mid.a).norm());
        assert!(motion.state(t).yaw[0] != 0.0);
    }
    assert!(worst < 1e-6, "{worst:e}");
}
