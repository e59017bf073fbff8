//! The control blocks against closed forms: saturation, slew limits, the clamped and the
//! winding integrator, PID paths, state-dependent gains, the pointing law's gain design (the
//! loop of the report's Figure 3 crosses over at WC with the asked phase margin) and its
//! body-to-gimbal torque conversion (Appendix A's exact rotations, to second order).

use gimbalgen_sim::control::{
    AntiWindup, Controller, Gain, Integrator, Measurement, Pid, RateLimit, Saturation, SignalRef,
};
use gimbalgen_sim::profile::Profile;
use gimbalgen_sim::reports::balloon_pointing_law::{PointingGains, PointingLaw, PointingLawConfig};

/// The listing's gain crossover `WC` (rad/s): its namelist value, 1 Hz rounded, not 2π.
#[allow(clippy::approx_constant)]
const WC: f64 = 6.28;

#[test]
fn saturation_clamps_to_its_bounds_and_rejects_crossed_ones() {
    let s = Saturation::new(-1.0, 2.0).unwrap();
    assert_eq!(
        [s.apply(-5.0), s.apply(0.5), s.apply(7.0)],
        [-1.0, 0.5, 2.0]
    );
    assert!(s.is_at_limit(2.0) && s.is_at_limit(-1.0) && !s.is_at_limit(1.9));
    assert!(Saturation::new(1.0, 0.0).is_err());
    assert!(Saturation::new(f64::NAN, 1.0).is_err());
    assert!(Saturation::symmetric(-1.0).is_err());
    assert_eq!(
        Saturation::symmetric(f64::INFINITY).unwrap().apply(1e300),
        1e300
    );
}

#[test]
fn a_rate_limit_moves_by_at_most_rate_times_dt_per_sample() {
    let mut r = RateLimit::new(2.0, 0.0).unwrap();
    let out: Vec<f64> = (0..7).map(|_| r.apply(1.0, 0.1)).collect();
    for (k, v) in out.iter().enumerate() {
        let expected = (0.2 * (k + 1) as f64).min(1.0);
        assert!(
            (v - expected).abs() < 1e-15,
            "sample {k}: {v} vs {expected}"
        );
    }
    assert_eq!(r.apply(-1.0, 0.1), 0.8);
    r.reset();
    assert_eq!(r.last(), 0.0);
    assert!(RateLimit::new(0.0, 0.0).is_err());
}

/// Integrates `input` for `n` samples of 0.1 s; returns the outputs and states.
fn integrate(i: &mut Integrator, input: f64, n: usize) -> Vec<(f64, f64)> {
    (0..n).map(|_| (i.update(input, 0.1), i.state())).collect()
}

#[test]
fn the_clamped_integrator_holds_at_its_limit_and_leaves_it_as_soon_as_the_input_reverses() {
    let limit = Saturation::symmetric(1.0).unwrap();
    let mut i = Integrator::new(0.0)
        .unwrap()
        .with_limit(limit, AntiWindup::Clamp);
    let up = integrate(&mut i, 1.0, 30);
    // 0.1, 0.2, ..., 1.0 in ten samples, then held at exactly the limit.
    for (k, (out, state)) in up.iter().enumerate() {
        let expected = (0.1 * (k + 1) as f64).min(1.0);
        assert!(
            (out - expected).abs() < 1e-12 && (state - expected).abs() < 1e-12,
            "{k}"
        );
    }
    let down = integrate(&mut i, -1.0, 3);
    assert!(
        (down[0].0 - 0.9).abs() < 1e-12,
        "it leaves the limit at once: {:?}",
        down[0]
    );
    assert!((down[2].0 - 0.7).abs() < 1e-12);
}

#[test]
fn the_winding_integrator_keeps_its_output_at_the_limit_until_it_has_unwound() {
    let limit = Saturation::symmetric(1.0).unwrap();
    let mut i = Integrator::new(0.0)
        .unwrap()
        .with_limit(limit, AntiWindup::None);
    let up = integrate(&mut i, 1.0, 30);
    assert!(
        (up[29].1 - 3.0).abs() < 1e-12,
        "the state winds up to 3: {:?}",
        up[29]
    );
    assert_eq!(up[29].0, 1.0);
    // Reversed, the state needs 20 samples to come back to the limit before the output moves.
    let down = integrate(&mut i, -1.0, 25);
    for (k, (out, _)) in down.iter().enumerate().take(20) {
        assert!(
            (out - 1.0).abs() < 1e-12,
            "sample {k} after the reversal: {out}"
        );
    }
    assert!((down[20].0 - 0.9).abs() < 1e-12, "{:?}", down[20]);
    i.reset();
    assert_eq!(i.state(), 0.0);
}

#[test]
fn a_pid_adds_its_paths_with_the_error_limited_before_the_integrator() {
    let mut pid = Pid::new(2.0, 3.0, 0.5)
        .unwrap()
        .with_error_limit(Saturation::symmetric(1.0).unwrap())
        .with_output_limit(Saturation::symmetric(100.0).unwrap());
    // Error 4 is limited to 1: 2·1 + 3·(0.1·1) + 0.5·(−rate 2).
    let s = pid.update(4.0, Some(2.0), 0.1);
    assert_eq!(s.limited_error, 1.0);
    assert!((s.output - (2.0 + 0.3 - 1.0)).abs() < 1e-15);
    // Without a rate, the derivative is the error's backward difference: (0.5 − 4)/0.1.
    let s = pid.update(0.5, None, 0.1);
    assert!((s.output - (2.0 * 0.5 + 3.0 * 0.15 + 0.5 * (0.5 - 4.0) / 0.1)).abs() < 1e-12);
    // The report's rate loop: K_R [K_P e − ω + K_I I].
    let mut rl = Pid::rate_loop(10.0, 2.0, 0.5).unwrap();
    let s = rl.update(0.2, Some(0.1), 0.05);
    assert!((s.output - 10.0 * (2.0 * 0.2 - 0.1 + 0.5 * 0.05 * 0.2)).abs() < 1e-14);
    let mut slewed = Pid::new(1.0, 0.0, 0.0)
        .unwrap()
        .with_slew_limit(RateLimit::new(1.0, 0.0).unwrap());
    assert_eq!(slewed.update(5.0, None, 0.5).output, 0.5);
}

#[test]
fn a_state_dependent_gain_adds_its_terms_times_the_states() {
    let g = Gain::new(&[vec![1.0, 2.0], vec![0.0, 1.0]])
        .unwrap()
        .with_state_term(1, &[vec![0.0, 1.0], vec![3.0, 0.0]])
        .unwrap();
    let mut out = [0.0; 2];
    g.apply(&[9.0, 0.5], &[1.0, 2.0], &mut out);
    // [[1, 2 + 0.5], [1.5, 1]] · [1, 2]
    assert_eq!(out, [6.0, 3.5]);
    assert!(Gain::new(&[vec![1.0], vec![1.0, 2.0]]).is_err());
    assert!(Gain::new(&[]).is_err());
}

/// `L(jω)` of the report's Figure 3 loop with its rate loop closed: plant `1/(I s²)`, rate
/// loop `K_R`, proportional-integral path `K_P + K_I/s`:
/// `L = K_R (K_P + K_I/s) / (I s² + K_R s)`; returns (|L|, arg L in degrees).
fn figure_3_loop(g: &PointingGains, i: usize, inertia: f64, w: f64) -> (f64, f64) {
    // Complex numbers as (re, im).
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let s = (0.0, w);
    let pi_path = (g.kp[i], -g.ki[i] / w); // K_P + K_I/(jω)
    let num = mul((g.kr[i], 0.0), pi_path);
    let den = (
        inertia * mul(s, s).0 + g.kr[i] * s.0,
        inertia * mul(s, s).1 + g.kr[i] * s.1,
    );
    let l = div(num, den);
    (l.0.hypot(l.1), l.1.atan2(l.0).to_degrees())
}

#[test]
fn the_pointing_gains_cross_over_at_wc_with_the_asked_phase_margin() {
    for (wc, pm, inertia) in [
        (WC, [65.0, 65.0, 65.0], [79.0, 1830.0, 1830.0]),
        (2.0, [30.0, 45.0, 80.0], [1.0, 10.0, 500.0]),
    ] {
        let g = PointingGains::from_crossover(wc, pm, inertia).unwrap();
        for i in 0..3 {
            let (mag, phase) = figure_3_loop(&g, i, inertia[i], wc);
            assert!((mag - 1.0).abs() < 1e-12, "axis {i}: |L(jWC)| = {mag}");
            assert!(
                (phase - (-180.0 + pm[i])).abs() < 1e-10,
                "axis {i}: arg L = {phase}"
            );
            // Below crossover the loop gain is larger, above it smaller.
            assert!(figure_3_loop(&g, i, inertia[i], 0.5 * wc).0 > 1.0);
            assert!(figure_3_loop(&g, i, inertia[i], 2.0 * wc).0 < 1.0);
        }
    }
    assert!(PointingGains::from_crossover(WC, [90.0, 65.0, 65.0], [1.0; 3]).is_err());
    assert!(PointingGains::from_crossover(-1.0, [65.0; 3], [1.0; 3]).is_err());
}

type Mat3 = [[f64; 3]; 3];

fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn column(a: &Mat3, j: usize) -> [f64; 3] {
    [a[0][j], a[1][j], a[2][j]]
}

/// Appendix A's rotations about axes 1, 2, 3 (`{i_new} = R {i_old}`), exact.
fn r1(t: f64) -> Mat3 {
    [
        [1.0, 0.0, 0.0],
        [0.0, t.cos(), t.sin()],
        [0.0, -t.sin(), t.cos()],
    ]
}
fn r2(t: f64) -> Mat3 {
    [
        [t.cos(), 0.0, -t.sin()],
        [0.0, 1.0, 0.0],
        [t.sin(), 0.0, t.cos()],
    ]
}
fn r3(t: f64) -> Mat3 {
    [
        [t.cos(), t.sin(), 0.0],
        [-t.sin(), t.cos(), 0.0],
        [0.0, 0.0, 1.0],
    ]
}

/// The body-axis torque (P components) of gimbal torques `T_A i_G1 + T_E i_P2' + T_R i_P3''`
/// (eq. A-3) with the exact rotations of eq. A-2.
fn body_torque(tg: [f64; 3], th: [f64; 3], tce: f64) -> [f64; 3] {
    let ce_r3 = mat_mul(&r2(tce), &r3(th[2]));
    let ce_r3_r2 = mat_mul(&ce_r3, &r2(th[1]));
    let full = mat_mul(&ce_r3_r2, &r1(th[0]));
    let (g1, p2, p3) = (column(&full, 0), column(&ce_r3_r2, 1), column(&ce_r3, 2));
    std::array::from_fn(|i| tg[0] * g1[i] + tg[1] * p2[i] + tg[2] * p3[i])
}

/// The law's gimbal torques at its first sample (hold: only rate feedback, `T_P = −K_R ω`)
/// for body rates `w` and gimbal angles `th`.
fn first_sample_torques(w: [f64; 3], th: [f64; 3], tce: f64) -> ([f64; 3], [f64; 3]) {
    let gains = PointingGains::from_crossover(WC, [65.0; 3], [79.0, 1830.0, 1830.0]).unwrap();
    // States [ω1, ω2, ω3, θ1, θ2, θ3]; outputs θ1..3 read from the states.
    let config = PointingLawConfig {
        gains,
        commands: [0, 1, 2].map(|_| Profile::Constant(0.0)),
        rate_command_limit: [1.0; 3],
        integral_rate_limit: [1.0; 3],
        anti_windup: AntiWindup::Clamp,
        torque_limit: [f64::INFINITY; 3],
        coarse_elevation: tce,
        pointing_angles: [3, 4, 5].map(SignalRef::State),
        body_rates: [0, 1, 2].map(SignalRef::State),
        gimbal_angles: [4, 5],
        torques: [0, 1, 2],
        hold_first_sample: true,
    };
    let mut law = PointingLaw::new(config).unwrap();
    let x = [w[0], w[1], w[2], th[0], th[1], th[2]];
    let m = Measurement {
        t: 0.0,
        x: &x,
        y: &[],
    };
    let mut commands = [0.0; 3];
    let mut signals = vec![0.0; law.signal_names().len()];
    law.sample(&m, 0.05, &mut commands, &mut signals);
    let wanted = std::array::from_fn(|i| -gains.kr[i] * w[i]);
    (commands, wanted)
}

#[test]
fn the_torque_conversion_inverts_appendix_a_to_second_order_in_the_gimbal_angles() {
    let w = [1e-3, -2e-3, 0.5e-3];
    let tce = 0.5;
    let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    for (th, bound) in [
        ([0.0; 3], 1e-14f64),
        ([0.02, 1e-3, -2e-3], 2e-5),
        ([0.1, -1e-2, 1e-2], 2e-3),
    ] {
        let (gimbal, wanted) = first_sample_torques(w, th, tce);
        let got = body_torque(gimbal, th, tce);
        let err = norm(std::array::from_fn(|i| got[i] - wanted[i])) / norm(wanted);
        let small = th[1].abs().max(th[2].abs());
        // Second order in θ_P2, θ_P3 (θ_P1 does not enter: T_A acts along G1 = P1').
        assert!(
            err <= bound.max(5.0 * small * small),
            "θ = {th:?}: relative error {err:e}"
        );
        // Dropping the first-order terms would leave an error of the order of the angles.
        if small > 0.0 {
            let zeroth = first_sample_torques(w, [0.0; 3], tce).0;
            let got0 = body_torque(zeroth, th, tce);
            let err0 = norm(std::array::from_fn(|i| got0[i] - wanted[i])) / norm(wanted);
            assert!(err0 > 10.0 * err, "θ = {th:?}: {err0:e} vs {err:e}");
        }
    }
}
