//! [`StateFeedback`] against closed forms and finite differences: the closed-loop Jacobian
//! `A + B K`, outputs and energy at the computed inputs, a PD loop under RODAS, the restored
//! inputs, the stiff loop's step counts, the fallback without Jacobians, and its errors.

use gimbalgen_runtime::{
    JacobianSource, Method, Model, Rosenbrock, RosenbrockOptions, SimError, SimOptions,
    StateFeedback, Stepper, no_feedforward, simulate, zero_input,
};
use gimbalgen_test_support::models::DoubleIntegrator;

/// A nonlinear model with 3 states and 2 inputs that enter through state-dependent
/// coefficients (and one quadratically), so `B` depends on `(x, u)` and `K` is not square:
/// `ẋ₀ = x₁`, `ẋ₁ = −sin x₀ + cos x₀·u₀ − 0.3 x₁`, `ẋ₂ = −2 x₂ + x₁ u₁ + u₀²`.
/// `exact` chooses whether it offers its Jacobians.
struct Nonlinear {
    exact: bool,
}

impl Model for Nonlinear {
    fn name(&self) -> &str {
        "nonlinear"
    }
    fn n_states(&self) -> usize {
        3
    }
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> &str {
        ["q", "w", "z"][i]
    }
    fn input_name(&self, i: usize) -> &str {
        ["tau", "g"][i]
    }
    fn output_name(&self, _: usize) -> &str {
        "tau_out"
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = -x[0].sin() + x[0].cos() * u[0] - 0.3 * x[1];
        xdot[2] = -2.0 * x[2] + x[1] * u[1] + u[0] * u[0];
    }
    fn outputs(&self, _t: f64, _x: &[f64], u: &[f64], y: &mut [f64]) {
        y[0] = u[0];
    }
    fn energy(&self, _t: f64, x: &[f64], u: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + u[1]
    }
    fn jacobian(&self, _t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        let row1 = [-x[0].cos() - x[0].sin() * u[0], -0.3, 0.0];
        a[..3].copy_from_slice(&[0.0, 1.0, 0.0]);
        a[3..6].copy_from_slice(&row1);
        a[6..].copy_from_slice(&[0.0, u[1], -2.0]);
        self.exact
    }
    fn input_jacobian(&self, _t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
        b.copy_from_slice(&[0.0, 0.0, x[0].cos(), 0.0, 2.0 * u[0], x[1]]);
        self.exact
    }
}

/// The PD-stabilized double integrator `m ẍ = k₁ (r − x) − k₂ v` (feedforward `k₁ r`),
/// with `k₁ = m ω²`, `k₂ = 2 ζ ω m`, underdamped.
struct Pd {
    plant: DoubleIntegrator,
    omega: f64,
    zeta: f64,
    setpoint: f64,
}

impl Pd {
    fn new() -> Self {
        Self {
            plant: DoubleIntegrator { mass: 2.5 },
            omega: 4.0,
            zeta: 0.3,
            setpoint: 0.7,
        }
    }
    fn gains(&self) -> (f64, f64) {
        let m = self.plant.mass;
        (
            m * self.omega * self.omega,
            2.0 * self.zeta * self.omega * m,
        )
    }
    /// The closed form from `(x₀, v₀)` at `t = 0`: `e = x − r` is
    /// `e^{−ζωt}(e₀ cos ω_d t + (v₀ + ζω e₀)/ω_d · sin ω_d t)`.
    fn exact(&self, x0: f64, v0: f64, t: f64) -> f64 {
        let (w, z) = (self.omega, self.zeta);
        let wd = w * (1.0 - z * z).sqrt();
        let e0 = x0 - self.setpoint;
        let e =
            (-z * w * t).exp() * (e0 * (wd * t).cos() + (v0 + z * w * e0) / wd * (wd * t).sin());
        self.setpoint + e
    }
}

fn central_jacobian(model: &dyn Model, t: f64, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut jac = vec![0.0; n * n];
    let f = |y: &[f64]| {
        let mut out = vec![0.0; n];
        model.rhs(t, y, &[], &mut out);
        out
    };
    for j in 0..n {
        let h = 1e-4;
        let shifted = |s: f64| {
            let mut y = x.to_vec();
            y[j] += s * h;
            f(&y)
        };
        let (p1, m1, p2, m2) = (shifted(1.0), shifted(-1.0), shifted(2.0), shifted(-2.0));
        for i in 0..n {
            jac[i * n + j] = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h);
        }
    }
    jac
}

#[test]
fn closed_loop_jacobian_equals_central_differences_of_the_closed_loop_rhs() {
    let model = Nonlinear { exact: true };
    let feedforward = |t: f64, u: &mut [f64]| {
        u[0] = 0.4 * t.sin();
        u[1] = -0.2;
    };
    let gain = vec![-1.5, -0.7, 0.2, 0.3, 0.9, -1.1];
    let closed = StateFeedback::new(&model, &feedforward, gain).unwrap();
    for (t, x) in [(0.0, [0.3, -0.5, 1.2]), (1.3, [-1.1, 0.8, -0.4])] {
        let mut a = vec![f64::NAN; 9];
        assert!(closed.jacobian(t, &x, &[], &mut a));
        let fd = central_jacobian(&closed, t, &x);
        for (k, (e, d)) in a.iter().zip(&fd).enumerate() {
            assert!(
                (e - d).abs() < 1e-9 * 1f64.max(e.abs()),
                "J[{}][{}] = {e}, central differences {d}",
                k / 3,
                k % 3
            );
        }
        // the open-loop A alone differs (by B K): the feedback is in the Jacobian
        let mut open = vec![0.0; 9];
        let mut u = [0.0; 2];
        closed.inputs(t, &x, &mut u);
        model.jacobian(t, &x, &u, &mut open);
        assert!(open.iter().zip(&a).any(|(o, c)| (o - c).abs() > 0.1));
    }
}

#[test]
fn outputs_and_energy_see_the_computed_inputs() {
    let model = Nonlinear { exact: true };
    let feedforward = |_t: f64, u: &mut [f64]| u.copy_from_slice(&[0.5, 2.0]);
    let gain = vec![1.0, 0.0, 0.0, 0.0, 0.0, 3.0];
    let closed = StateFeedback::new(&model, &feedforward, gain).unwrap();
    let x = [0.25, 0.5, -1.0];
    let mut u = [0.0; 2];
    closed.inputs(0.0, &x, &mut u);
    assert_eq!(u, [0.75, -1.0]);
    let mut y = [0.0];
    closed.outputs(0.0, &x, &[], &mut y);
    assert_eq!(y, [0.75]);
    assert_eq!(closed.energy(0.0, &x, &[]), 0.5 * 0.25 - 1.0);
    let (mut direct, mut wrapped) = ([0.0; 3], [0.0; 3]);
    model.rhs(0.0, &x, &u, &mut direct);
    closed.rhs(0.0, &x, &[], &mut wrapped);
    assert_eq!(direct, wrapped);
    assert_eq!(
        (closed.n_states(), closed.n_inputs(), closed.n_outputs()),
        (3, 0, 1)
    );
    assert_eq!(closed.state_name(2), "z");
    assert_eq!(closed.output_name(0), "tau_out");
}

#[test]
fn pd_double_integrator_under_rosenbrock_matches_the_underdamped_closed_form() {
    let pd = Pd::new();
    let (k1, k2) = pd.gains();
    let feedforward = move |_t: f64, u: &mut [f64]| u[0] = k1 * 0.7;
    let closed = StateFeedback::new(&pd.plant, &feedforward, vec![-k1, -k2]).unwrap();
    let (x0, v0) = (-0.4, 1.3);
    let opts =
        SimOptions::new(0.0, 5.0, Method::rosenbrock(1e-11, 1e-13)).with_output_interval(0.05);
    let traj = simulate(&closed, &[x0, v0], &zero_input, &opts).unwrap();
    let mut worst = 0f64;
    for (t, x) in traj.t.iter().zip(traj.column("x").unwrap()) {
        worst = worst.max((x - pd.exact(x0, v0, *t)).abs());
    }
    assert!(worst < 1e-9, "largest error {worst:e}");
}

#[test]
fn rosenbrock_reports_the_exact_jacobian_through_the_wrapper() {
    let pd = Pd::new();
    let (k1, k2) = pd.gains();
    let closed = StateFeedback::new(&pd.plant, &no_feedforward, vec![-k1, -k2]).unwrap();
    let opts = RosenbrockOptions::new(1e-9, 1e-12).with_t_end(2.0);
    let mut rb = Rosenbrock::new(&closed, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    while !rb.is_finished() {
        rb.step().unwrap();
        assert!(rb.jacobian_is_exact(), "at t = {}", rb.t());
    }
    assert!(rb.stats().jacobian_evaluations > 0);
    // the same run with differences of the closed loop reports them as such
    let opts = opts.with_jacobian(JacobianSource::FiniteDifference);
    let mut rb = Rosenbrock::new(&closed, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    rb.step().unwrap();
    assert!(!rb.jacobian_is_exact());
}

#[test]
fn restored_inputs_are_the_law_at_each_sample_with_the_models_names() {
    let pd = Pd::new();
    let (k1, k2) = pd.gains();
    let closed = StateFeedback::new(&pd.plant, &no_feedforward, vec![-k1, -k2]).unwrap();
    let opts = SimOptions::new(0.0, 1.0, Method::dopri5(1e-9, 1e-12)).with_output_interval(0.1);
    let mut traj = simulate(&closed, &[1.0, 0.0], &zero_input, &opts).unwrap();
    assert!(traj.input_names.is_empty());
    closed.restore_inputs(&mut traj);
    assert_eq!(traj.input_names, [pd.plant.input_name(0)]);
    for (x, u) in traj.x.iter().zip(&traj.u) {
        assert_eq!(u[0], -k1 * x[0] - k2 * x[1]);
    }
    assert_eq!(
        traj.column(pd.plant.input_name(0)).map(|c| c.len()),
        Some(11)
    );
}

/// A stiff loop (closed-loop eigenvalues ≈ −1 and −10⁴): through the wrapper RODAS has the
/// exact `A + B K` and takes few steps; the same law as an input function `u(t, x)` leaves
/// the integrator with the open-loop `A` (the input held), which misses the fast mode, so
/// it needs many more steps for the same tolerance. Both reach the closed form.
#[test]
fn stiff_loop_through_the_wrapper_takes_far_fewer_steps_than_as_an_input_function() {
    let plant = DoubleIntegrator { mass: 1.0 };
    let (k1, k2) = (1e4, 1.0001e4); // s² + k₂ s + k₁ = (s + 1)(s + 10⁴)
    let gain = vec![-k1, -k2];
    let closed = StateFeedback::new(&plant, &no_feedforward, gain).unwrap();
    let law = move |_t: f64, x: &[f64], u: &mut [f64]| u[0] = -k1 * x[0] - k2 * x[1];
    let opts = RosenbrockOptions::new(1e-6, 1e-9).with_t_end(5.0);
    let x0 = [1.0, 0.0];
    // x(t) = (10⁴ e^{−t} − e^{−10⁴ t}) / (10⁴ − 1) from rest at 1
    let exact = (1e4 * (-5f64).exp() - (-5e4f64).exp()) / (1e4 - 1.0);

    let mut wrapped = Rosenbrock::new(&closed, 0.0, &x0, &zero_input, &opts).unwrap();
    while !wrapped.is_finished() {
        wrapped.step().unwrap();
    }
    let mut open = Rosenbrock::new(&plant, 0.0, &x0, &law, &opts).unwrap();
    while !open.is_finished() {
        open.step().unwrap();
    }
    for x in [wrapped.x()[0], open.x()[0]] {
        assert!((x - exact).abs() < 1e-7, "x(5) = {x}, closed form {exact}");
    }
    let (fast, slow) = (wrapped.stats().accepted, open.stats().accepted);
    assert!(
        10 * fast < slow,
        "{fast} steps wrapped vs {slow} as an input function"
    );
}

#[test]
fn model_without_jacobians_falls_back_to_differences_of_the_closed_loop() {
    let exact = Nonlinear { exact: true };
    let inexact = Nonlinear { exact: false };
    let gain = vec![-2.0, -1.0, 0.0, 0.0, 0.0, -0.5];
    let x0 = [0.5, 0.0, 0.1];
    let opts = RosenbrockOptions::new(1e-10, 1e-12).with_t_end(3.0);
    let mut ends = Vec::new();
    for model in [&exact, &inexact] {
        let closed = StateFeedback::new(model, &no_feedforward, gain.clone()).unwrap();
        let mut a = [0.0; 9];
        assert_eq!(closed.jacobian(0.0, &x0, &[], &mut a), model.exact);
        let mut rb = Rosenbrock::new(&closed, 0.0, &x0, &zero_input, &opts).unwrap();
        while !rb.is_finished() {
            rb.step().unwrap();
        }
        assert_eq!(rb.jacobian_is_exact(), model.exact);
        ends.push(rb.x().to_vec());
    }
    for (e, d) in ends[0].iter().zip(&ends[1]) {
        assert!((e - d).abs() < 1e-8, "exact {e} vs differences {d}");
    }
}

#[test]
fn gain_of_the_wrong_length_is_an_error_naming_the_expected_shape() {
    let model = Nonlinear { exact: true };
    let Err(err) = StateFeedback::new(&model, &no_feedforward, vec![1.0; 5]) else {
        panic!("a 5-entry gain for 2 inputs × 3 states was accepted");
    };
    let message = err.to_string();
    assert!(matches!(
        err,
        SimError::InvalidOption { option: "gain", .. }
    ));
    for part in ["5 entries", "2 × 3 = 6", "tau, g", "q, w, z"] {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
}

#[test]
fn non_finite_gain_entry_is_an_error_naming_its_input_and_state() {
    let model = Nonlinear { exact: true };
    let mut gain = vec![0.0; 6];
    gain[4] = f64::NAN;
    let Err(err) = StateFeedback::new(&model, &no_feedforward, gain) else {
        panic!("a NaN gain was accepted");
    };
    let message = err.to_string();
    assert!(
        message.contains("K[1][1]") && message.contains("`w`") && message.contains("`g`"),
        "{message}"
    );
}
