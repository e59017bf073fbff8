//! Simulated motion of the generated models against closed forms and conservation laws.

use gimbalgen_models::{gimbal_chain, pivot_accel_pendulum as pivot, simple_pendulum as pendulum};
use gimbalgen_runtime::{
    Dopri5, Dopri5Options, Method, Model, SimOptions, Stepper, simulate, zero_input,
};

/// The complete elliptic integral of the first kind K(k), by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        a = an;
        b = bn;
    }
    std::f64::consts::PI / (2.0 * a)
}

/// Times at which the first state changes sign, located on the dense output by bisection.
fn zero_crossings<M: Model>(model: &M, x0: &[f64], t_end: f64, count: usize) -> Vec<f64> {
    let input = zero_input;
    let opts = Dopri5Options::new(1e-13, 1e-13).with_t_end(t_end);
    let mut s = Dopri5::new(model, 0.0, x0, &input, &opts).unwrap();
    let mut out = Vec::new();
    let mut buf = vec![0.0; x0.len()];
    let mut prev = (0.0, x0[0]);
    while out.len() < count && !s.is_finished() {
        s.step().unwrap();
        let now = (s.t(), s.x()[0]);
        if prev.1 != 0.0 && prev.1.signum() != now.1.signum() {
            let (mut lo, mut hi) = (prev.0, now.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                s.interpolate(mid, &mut buf).unwrap();
                if buf[0].signum() == prev.1.signum() {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            out.push(0.5 * (lo + hi));
        }
        prev = now;
    }
    out
}

#[test]
fn pendulum_released_from_170_degrees_has_the_elliptic_integral_period() {
    let sys = pendulum::System::default();
    let p = sys.params;
    let theta0 = 170f64.to_radians();
    let expected = 4.0 * (p.l / 9.80665f64).sqrt() * elliptic_k((theta0 / 2.0).sin());
    let crossings = zero_crossings(&sys, &[theta0, 0.0], 4.0 * expected, 3);
    assert_eq!(crossings.len(), 3);
    let period = crossings[2] - crossings[0];
    let rel = (period - expected).abs() / expected;
    assert!(
        rel < 1e-8,
        "period {period} vs closed form {expected}: relative error {rel:e}"
    );
}

#[test]
fn spatial_gimbal_chain_conserves_energy_to_1e_8_over_10_s() {
    let sys = gimbal_chain::System::default();
    let x0 = gimbal_chain::INITIAL_STATE;
    let u: [f64; gimbal_chain::N_INPUTS] = [0.0; gimbal_chain::N_INPUTS];
    let opts = SimOptions::new(0.0, 10.0, Method::dopri5(1e-11, 1e-12)).with_output_interval(0.05);
    let traj = simulate(&sys, &x0, &zero_input, &opts).unwrap();
    let e0 = sys.energy(0.0, &x0, &u);
    let kinetic_scale = traj
        .x
        .iter()
        .map(|x| {
            sys.energy(0.0, x, &u) - gimbal_chain::energy(0.0, &potential_only(x), &u, &sys.params)
        })
        .fold(0.0f64, f64::max);
    assert!(
        kinetic_scale > 1e-3,
        "the chain should move (max kinetic energy {kinetic_scale})"
    );
    let scale = e0.abs().max(kinetic_scale);
    let drift = traj
        .x
        .iter()
        .map(|x| (sys.energy(0.0, x, &u) - e0).abs())
        .fold(0.0f64, f64::max)
        / scale;
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
}

/// The state with its rates zeroed: its energy is the potential energy alone.
fn potential_only(x: &[f64]) -> [f64; gimbal_chain::N_STATES] {
    let mut y = [0.0; gimbal_chain::N_STATES];
    y[..gimbal_chain::N_SPEEDS].copy_from_slice(&x[..gimbal_chain::N_SPEEDS]);
    y
}

#[test]
fn damped_pendulum_on_an_accelerating_pivot_settles_at_atan_a_over_g() {
    let sys = pivot::System::default();
    let a = 3.0;
    let input = move |_t: f64, _x: &[f64], u: &mut [f64]| u[0] = a;
    let opts = SimOptions::new(0.0, 120.0, Method::dopri5(1e-12, 1e-14));
    let traj = simulate(&sys, &[0.0, 0.0], &input, &opts).unwrap();
    let theta = traj.final_state().expect("a sample")[0];
    let expected = (a / 9.80665f64).atan();
    assert!(
        (theta - expected).abs() < 1e-9,
        "settled at {theta}, expected atan(a/g) = {expected}"
    );
}
