//! The realistic AHC controller (`src/control.rs`) against its closed-loop
//! transfer function, derived here by hand from the controller's structure.
//!
//! The controller, step n at t_n = n·Δt, with B's heave z_n and its rate ż_n:
//!
//! - sensor: m_n = z_{n−D} + b (+ noise, off here), ṁ_n = ż_{n−D}, D = τ/Δt steps;
//! - error on the payout of the last step: e_n = m_n − p_{n−1};
//! - PID, rectangular integral and backward difference:
//!   u_n = k_p·e_n + k_i·Δt·Σ_{j≤n} e_j + k_d·(e_n − e_{n−1})/Δt;
//! - line speed v_n = k_ff·ṁ_n + u_n (limits out of reach: linear), payout
//!   p_n = p_{n−1} + v_n·Δt.
//!
//! With q⁻¹ the one-step delay, I(q) = Δt/(1 − q⁻¹) the payout integrator and
//! C(q) = k_p + k_i·I(q) + k_d·(1 − q⁻¹)/Δt the PID, the z-transform of the loop is
//! P = I·(k_ff·q^{−D}·Ż + C·(q^{−D}·Z + b − q⁻¹·P)), so
//!
//!   P/Z = q^{−D}·I·(k_ff·jω + C) / (1 + q⁻¹·I·C),  P/b = I·C / (1 + q⁻¹·I·C),
//!
//! for a sinusoid z = A·sin ωt sampled at q = e^{jωΔt} (its rate is exactly jω·Z).
//! The residual at the top of the wire (what the load sees through a rigid wire)
//! is r = z − p: R/Z = 1 − P/Z. For Δt → 0 this is the continuous loop
//! R/Z = 1 − e^{−jωτ}·(k_ff·jω + C(jω))/(jω + C(jω)), C(s) = k_p + k_i/s + k_d·s.
//! Note the delay sits outside the loop (it delays the reference, not the
//! feedback), so it shifts the residual's phase without touching stability.

use std::f64::consts::PI;

use ahcsim::control::{Ahc, AhcMode, Controller};
use nalgebra::Complex;

type C64 = Complex<f64>;

const DT: f64 = 0.01;

/// A realistic controller with noise off and limits far out of reach (linear).
fn linear(delay_s: f64, kp: f64, ki: f64, kd: f64, ff: f64) -> Ahc {
    Ahc {
        mode: AhcMode::Realistic,
        sensor_delay_s: delay_s,
        sensor_noise_m: 0.0,
        sensor_bias_m: 0.0,
        kp_per_s: kp,
        ki_per_s2: ki,
        kd,
        feedforward_gain: ff,
        max_speed_m_s: 1e3,
        max_accel_m_s2: 1e6,
        max_torque_n_m: 1e12,
        sample_period_s: 0.0,
    }
}

/// The controller of `cfg` (drum r = 1 m, J = 1000 kg·m²: torque limit ±1e9 m/s²).
fn controller(cfg: &Ahc) -> Controller {
    Controller::new(cfg, DT, 1.0, 1000.0, 7)
}

/// The sensor delay in steps, which the test chooses as a whole number of steps.
fn delay_steps(cfg: &Ahc) -> i32 {
    let d = cfg.sensor_delay_s / DT;
    assert!((d - d.round()).abs() < 1e-9, "choose τ a multiple of Δt");
    d.round() as i32
}

/// Hand-derived residual R/Z of the sampled loop (module doc).
fn residual_z(cfg: &Ahc, omega: f64) -> C64 {
    let j = C64::i();
    let q1 = C64::from_polar(1.0, -omega * DT);
    let one = C64::new(1.0, 0.0);
    let integ = DT / (one - q1);
    let pid = cfg.kp_per_s + integ * cfg.ki_per_s2 + (one - q1) * (cfg.kd / DT);
    let delay = q1.powi(delay_steps(cfg));
    let p = delay * integ * (j * omega * cfg.feedforward_gain + pid) / (one + q1 * integ * pid);
    one - p
}

/// The same loop in continuous time (Δt → 0).
fn residual_s(cfg: &Ahc, omega: f64) -> C64 {
    let s = C64::new(0.0, omega);
    let pid = cfg.kp_per_s + cfg.ki_per_s2 / s + s * cfg.kd;
    let delay = C64::from_polar(1.0, -omega * cfg.sensor_delay_s);
    1.0 - delay * (s * cfg.feedforward_gain + pid) / (s + pid)
}

/// Drives the controller with z = A·sin ωt (exact rate), ω = 2π/(steps·Δt), for
/// `settle` s, then fits the residual z − p over whole periods: returns its
/// complex amplitude R in metres (r = Im(R·e^{jωt}), so R/A is R/Z) and its mean.
fn measured_residual(cfg: &Ahc, steps_per_period: usize, settle_s: f64, amp: f64) -> (C64, f64) {
    let omega = 2.0 * PI / (steps_per_period as f64 * DT);
    let mut c = controller(cfg);
    let start = (settle_s / DT).round() as usize;
    let periods = (4000 / steps_per_period).max(4);
    let n = periods * steps_per_period;
    let (mut s_sin, mut s_cos, mut s_mean) = (0.0, 0.0, 0.0);
    for i in 0..start + n {
        let t = i as f64 * DT;
        let (s, co) = (omega * t).sin_cos();
        let (z, zd) = (amp * s, amp * omega * co);
        let st = c.update(DT, z, zd, 0.0);
        if i >= start {
            let r = z - st.payout_m;
            s_sin += r * s;
            s_cos += r * co;
            s_mean += r;
        }
    }
    let k = 2.0 / n as f64;
    (C64::new(s_sin * k, s_cos * k), s_mean / n as f64)
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// Catches: a PID whose dynamics differ from its settings (a gain dropped or
/// mis-scaled, the integral without Δt, the derivative's sign), a sensor delay
/// applied to the heave but not its rate (or not at all), feed-forward lost.
///
/// Reference: the hand-derived closed-loop transfer function of the sampled
/// controller (module doc), at heave periods of 16, 8 and 4 s, with partial
/// feed-forward (k_ff = 0.5) so that the PID shapes the residual, τ = 0.1 s.
///
/// Tolerance: 1e-6 of the heave amplitude on the complex residual. The loop is
/// linear and the reference is its exact sampled form, so only the start-up
/// transient remains: the closed-loop poles (1 + k_d)s² + k_p·s + k_i = 0 are
/// at −0.29 and −1.61 /s, and after 100 s the slowest is down to e^{−29} ≈ 3e-13;
/// the whole-period fit of a sampled sinusoid is exact. A second check against
/// the continuous loop (e^{−jωτ}, PID in s) holds to 2·ωΔt: the sampled loop
/// leads by about one step (next test), a phase error of ωΔt on a transfer
/// P/Z of magnitude at most 1.05 here, plus terms in (ωΔt)² (measured: 1.09 ωΔt
/// at most).
#[test]
fn controller_residual_matches_delayed_pid_transfer_function() {
    let cfg = linear(0.1, 2.0, 0.5, 0.05, 0.5);
    for steps in [1600, 800, 400] {
        let omega = 2.0 * PI / (steps as f64 * DT);
        let (got, _) = measured_residual(&cfg, steps, 100.0, 1.0);
        let want = residual_z(&cfg, omega);
        let cont = residual_s(&cfg, omega);
        eprintln!(
            "T {:.0} s: residual {:.5} m/m at {:.2}°; z-domain {:.5} at {:.2}°; \
             continuous {:.5} at {:.2}° (off by {:.2} ωΔt)",
            steps as f64 * DT,
            got.norm(),
            deg(got.arg()),
            want.norm(),
            deg(want.arg()),
            cont.norm(),
            deg(cont.arg()),
            (got - cont).norm() / (omega * DT)
        );
        assert!(
            (got - want).norm() < 1e-6,
            "T {} s: residual {got} vs transfer function {want}",
            steps as f64 * DT
        );
        assert!(
            (got - cont).norm() < 2.0 * omega * DT,
            "T {} s: residual {got} vs continuous {cont}",
            steps as f64 * DT
        );
    }
}

/// Catches: the sensor delay ignored, rounded to the wrong number of steps, or
/// applied to only one of heave and heave rate.
///
/// Reference: with full feed-forward (k_ff = 1) the continuous loop gives
/// R/Z = 1 − e^{−jωτ} whatever the PID: the payout tracks the delayed heave, so
/// |R| = 2·sin(ωτ/2) at a phase of 90° − ωτ/2. The sampled loop leads by one
/// step (expanding the transfer function to first order in ωΔt: half a step from
/// integrating the speed of the step's end, half from the feedback on p_{n−1}
/// when k_p ≫ ω), so its delay is τ − Δt. Checked at τ = 0, 0.1 and 0.3 s (8 s
/// heave): against the sampled transfer function (1e-6, as in the test above);
/// against 1 − e^{−jω(τ−Δt)} within ωΔt/2 (the second half-step of lead is
/// exact only for k_p ≫ ω: the PID at ω = 0.79 rad/s turns it by 22°, an error
/// of about 0.4·ωΔt/2, and (ωΔt)² is 4e-5); and the growth of |R| from τ = 0.1
/// to 0.3 s against sin(ω(τ−Δt)/2) within 1 % (that error over |R| ≥ 0.07).
#[test]
fn sensor_delay_sets_the_residual_as_the_transfer_function_says() {
    let steps = 800;
    let omega = 2.0 * PI / (steps as f64 * DT);
    let mut amps = vec![];
    for tau in [0.0, 0.1, 0.3] {
        let cfg = linear(tau, 2.0, 0.5, 0.0, 1.0);
        let (got, _) = measured_residual(&cfg, steps, 100.0, 1.0);
        let want = residual_z(&cfg, omega);
        let cont = 1.0 - C64::from_polar(1.0, -omega * (tau - DT));
        eprintln!(
            "τ {tau} s: residual {:.5} m/m at {:.2}°; z-domain {:.5} at {:.2}°; \
             1 − e^(−jω(τ−Δt)) {:.5} at {:.2}° (off by {:.2} ωΔt)",
            got.norm(),
            deg(got.arg()),
            want.norm(),
            deg(want.arg()),
            cont.norm(),
            deg(cont.arg()),
            (got - cont).norm() / (omega * DT)
        );
        assert!((got - want).norm() < 1e-6, "τ {tau}: {got} vs {want}");
        assert!(
            (got - cont).norm() < 0.5 * omega * DT,
            "τ {tau}: {got} vs continuous {cont}"
        );
        amps.push(got.norm());
    }
    let ratio = amps[2] / amps[1];
    let ideal = (omega * (0.3 - DT) / 2.0).sin() / (omega * (0.1 - DT) / 2.0).sin();
    eprintln!("residual τ 0.3 / τ 0.1: {ratio:.4}; continuous {ideal:.4}");
    assert!((ratio / ideal - 1.0).abs() < 0.01, "{ratio} vs {ideal}");
}

/// Catches: the sensor bias dropped or its sign flipped, and an offset that the
/// loop's structure does not predict.
///
/// Reference: the payout is the integral of the line speed, so the loop has an
/// integrator whatever the PID: at a constant input the speed is zero only at
/// zero error, and the DC gain from the bias to the payout is P/b at q = 1,
/// I·C/(1 + q⁻¹·I·C) → 1 (I → ∞). So the winch settles paying out the bias b,
/// and the top of the wire sits at −b, with k_i = 0 and with k_i > 0 alike,
/// with or without heave (linearity). Tolerance 1e-9 m: the slowest transient
/// (−0.29 /s) is down to e^{−29} after 100 s. With P alone (k_d = k_i = 0) the
/// approach is the sampled first-order lag p_n = b·(1 − (1 − k_p·Δt)^{n+1}), the
/// continuous 1 − e^{−k_p·t} to 1 % at t = 1/k_p (Δt·k_p/2 of the exponent):
/// checked at 1e-12 against the sampled form (rounding) and 2 % against e^{−1}.
#[test]
fn sensor_bias_offsets_the_payout_by_the_bias() {
    let b = 0.05;
    for (kp, ki, kd, heave) in [
        (2.0, 0.0, 0.0, 0.0),
        (2.0, 0.5, 0.05, 0.0),
        (2.0, 0.5, 0.05, 1.0),
    ] {
        let mut cfg = linear(0.1, kp, ki, kd, 0.5);
        cfg.sensor_bias_m = b;
        let (_, mean) = measured_residual(&cfg, 800, 100.0, heave);
        eprintln!(
            "bias {b} m, kp {kp} ki {ki} kd {kd} heave {heave} m: mean residual {mean:.3e} m"
        );
        assert!(
            (mean + b).abs() < 1e-9,
            "mean residual {mean} m, bias {b} m"
        );
    }
    // The approach under P alone.
    let mut cfg = linear(0.0, 2.0, 0.0, 0.0, 1.0);
    cfg.sensor_bias_m = b;
    let mut c = controller(&cfg);
    let n_tau = (1.0 / (cfg.kp_per_s * DT)).round() as usize;
    for n in 0..=n_tau {
        let p = c.update(DT, 0.0, 0.0, 0.0).payout_m;
        let sampled = b * (1.0 - (1.0 - cfg.kp_per_s * DT).powi(n as i32 + 1));
        assert!((p - sampled).abs() < 1e-12, "step {n}: {p} vs {sampled}");
        if n + 1 == n_tau {
            let cont = b * (1.0 - (-1f64).exp());
            eprintln!("payout at t = 1/kp: {p:.6} m; continuous b(1 − 1/e) = {cont:.6} m");
            assert!((p / cont - 1.0).abs() < 0.02, "{p} vs {cont}");
        }
    }
}

/// The payout of `cfg` at every `period`-th step of `dt` over `secs` of a
/// two-component heave (exact rates), tension 50 kN.
fn payouts(cfg: &Ahc, dt: f64, secs: f64, period: f64) -> Vec<f64> {
    let mut c = Controller::new(cfg, dt, 1.0, 1000.0, 7);
    let n = (secs / dt).round() as usize;
    let every = (period / dt).round() as usize;
    let (w1, w2) = (2.0 * PI / 8.0, 2.0 * PI / 5.3);
    let mut out = vec![];
    for i in 0..=n {
        let t = i as f64 * dt;
        let z = 0.8 * (w1 * t).sin() + 0.3 * (w2 * t + 1.0).sin();
        let zd = 0.8 * w1 * (w1 * t).cos() + 0.3 * w2 * (w2 * t + 1.0).cos();
        let st = c.update(dt, z, zd, 5.0e4);
        if i % every == 0 {
            out.push(st.payout_m);
        }
    }
    out
}

/// A controller run at its own sample period (`ahc.sample_period_s` = 4 ms)
/// does the same whatever the simulation's step that divides it: at dt 4, 2
/// and 1 ms the payout at every sample instant agrees to round-off (1e-9 m over
/// 60 s), with a sensor delay that is not a whole number of samples (50 ms =
/// 12.5 samples, read between them), the PID, feed-forward and the acceleration
/// limit active (2 m/s² against a heave acceleration up to 0.9 m/s²: the ramps
/// between samples stay within it). The legacy per-step controller
/// (sample_period_s = 0) differs by O(dt) between the same steps (measured
/// here too: it must, or the test would not tell them apart).
///
/// Catches: a sample instant tied to the step count rather than the time, a
/// ramp or payout integral that depends on dt, a delay rounded to whole steps.
#[test]
fn sampled_controller_does_the_same_at_every_step_that_divides_its_period() {
    let mut cfg = linear(0.05, 2.0, 0.5, 0.05, 1.0);
    cfg.max_accel_m_s2 = 2.0;
    cfg.sample_period_s = 0.004;
    let runs: Vec<Vec<f64>> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&dt| payouts(&cfg, dt, 60.0, 0.004))
        .collect();
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (d42, d21) = (diff(&runs[0], &runs[1]), diff(&runs[1], &runs[2]));
    let range = runs[2].iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - runs[2].iter().cloned().fold(f64::INFINITY, f64::min);
    cfg.sample_period_s = 0.0;
    let legacy: Vec<Vec<f64>> = [0.004, 0.002]
        .iter()
        .map(|&dt| payouts(&cfg, dt, 60.0, 0.004))
        .collect();
    let dl = diff(&legacy[0], &legacy[1]);
    eprintln!(
        "sampled controller, payout range {range:.3} m: 4 vs 2 ms {d42:.1e} m, 2 vs 1 ms \
         {d21:.1e} m; per-step controller 4 vs 2 ms {dl:.1e} m"
    );
    assert!(runs.iter().all(|r| r.len() == runs[0].len()));
    assert!(d42 < 1e-9 && d21 < 1e-9, "{d42} {d21}");
    assert!(
        dl > 1e-4,
        "the per-step controller should depend on dt: {dl}"
    );
}
