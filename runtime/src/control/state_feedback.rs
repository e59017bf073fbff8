//! [`StateFeedback`]: a continuous (analog) linear feedback loop `u = u₀(t) + K x` closed around
//! a model, itself a [`Model`] without inputs whose Jacobian is the exact closed-loop
//! `∂f/∂x + ∂f/∂u · K` — what the stiff integrator ([`Rosenbrock`](crate::Rosenbrock)) needs to
//! run an analog loop around a stiff plant (an analog rate loop around a stiff wire drive)
//! without falling back to finite differences.
//!
//! A feedback law passed to [`simulate`](crate::simulate()) as the input function `u(t, x)` works
//! too, but the integrator then holds `u` fixed when it takes the model's exact Jacobian (right
//! for sampled control, wrong by `B K` for a continuous loop: see
//! [`JacobianSource`](crate::JacobianSource)). Wrapping the loop here puts `K` inside the model,
//! so the model's Jacobian is the loop's.

use std::cell::RefCell;

use crate::error::SimError;
use crate::model::Model;
use crate::trajectory::Trajectory;

/// A feedforward `u₀(t)`: writes one value per input of the wrapped model into its last argument.
pub type Feedforward<'a> = dyn Fn(f64, &mut [f64]) + 'a;

/// The feedforward of a pure regulator: `u₀(t) = 0`.
pub fn no_feedforward(_t: f64, u0: &mut [f64]) {
    u0.fill(0.0);
}

/// A model with the linear state feedback `u = u₀(t) + K x` closed around it.
///
/// The wrapper has the model's states, outputs, names and initial state, and no inputs (the
/// loop is closed; the input slice the runtime passes it is empty and ignored). Its right-hand
/// side, outputs and energy are the model's at the computed `u`; [`inputs`](Self::inputs)
/// writes that `u`, so a caller can record it along a trajectory. Its
/// [`jacobian`](Model::jacobian) is `A + B K` with `A` the model's
/// [`jacobian`](Model::jacobian) and `B` its [`input_jacobian`](Model::input_jacobian) at
/// `(t, x, u)`, when the model has both (generated models with their linearization do);
/// otherwise it reports none, and the stiff integrator differentiates the closed loop by
/// finite differences.
///
/// No evaluation allocates: `u` and `B` live in buffers allocated by [`new`](Self::new) (behind a
/// [`RefCell`], so the wrapper is not `Sync`: build one per thread). A non-finite `u` (from the
/// feedforward or a diverging state) shows up as a non-finite derivative, which the integrators
/// report with its time; [`inputs`](Self::inputs) tells which input it was.
///
/// # Example
///
/// A double integrator `ẍ = u` with `u = −k₁x − k₂v`, `k₁ = ω²`, `k₂ = 2ω`, is critically
/// damped: released at `x₀` from rest, `x(t) = x₀(1 + ωt)e^{−ωt}`. RODAS integrates it with the
/// exact closed-loop Jacobian `[[0, 1], [−k₁, −k₂]]`:
///
/// ```
/// use gimbalgen_runtime::control::{StateFeedback, no_feedforward};
/// use gimbalgen_runtime::{Method, Model, Rosenbrock, RosenbrockOptions, SimOptions, Stepper,
///                         simulate, zero_input};
///
/// /// `ẋ = v`, `v̇ = u`.
/// struct DoubleIntegrator;
///
/// impl Model for DoubleIntegrator {
///     fn name(&self) -> &str { "double integrator" }
///     fn n_states(&self) -> usize { 2 }
///     fn n_inputs(&self) -> usize { 1 }
///     fn n_outputs(&self) -> usize { 0 }
///     fn state_name(&self, i: usize) -> &str { ["x", "v"][i] }
///     fn input_name(&self, _: usize) -> &str { "u" }
///     fn output_name(&self, _: usize) -> &str { "" }
///     fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
///         xdot[0] = x[1];
///         xdot[1] = u[0];
///     }
///     fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
///     fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 { 0.5 * x[1] * x[1] }
///     fn jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
///         a.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
///         true
///     }
///     fn input_jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], b: &mut [f64]) -> bool {
///         b.copy_from_slice(&[0.0, 1.0]);
///         true
///     }
/// }
///
/// let omega = 3.0;
/// // K is n_inputs × n_states, row-major: one row [−k₁, −k₂]
/// let gain = vec![-omega * omega, -2.0 * omega];
/// let closed = StateFeedback::new(&DoubleIntegrator, &no_feedforward, gain)?;
/// assert_eq!(closed.n_inputs(), 0);
///
/// let mut a = [0.0; 4];
/// assert!(closed.jacobian(0.0, &[1.0, 0.0], &[], &mut a));
/// assert_eq!(a, [0.0, 1.0, -9.0, -6.0]);
///
/// let opts = SimOptions::new(0.0, 4.0, Method::rosenbrock(1e-10, 1e-12))
///     .with_output_interval(0.5);
/// let traj = simulate(&closed, &[1.0, 0.0], &zero_input, &opts)?;
/// for (t, x) in traj.t.iter().zip(traj.column("x").unwrap()) {
///     let exact = (1.0 + omega * t) * (-omega * t).exp();
///     assert!((x - exact).abs() < 1e-8, "x({t}) = {x}, closed form {exact}");
/// }
///
/// // the input the loop applied at the last sample
/// let mut u = [0.0];
/// closed.inputs(4.0, traj.final_state().unwrap(), &mut u);
/// assert!(u[0].abs() < 1e-3);
///
/// // the stiff integrator used the exact closed-loop Jacobian
/// let ropts = RosenbrockOptions::new(1e-10, 1e-12).with_t_end(1.0);
/// let mut rb = Rosenbrock::new(&closed, 0.0, &[1.0, 0.0], &zero_input, &ropts)?;
/// rb.step()?;
/// assert!(rb.jacobian_is_exact());
/// # Ok::<(), gimbalgen_runtime::SimError>(())
/// ```
pub struct StateFeedback<'a, M: Model + ?Sized> {
    model: &'a M,
    feedforward: &'a Feedforward<'a>,
    /// `K`, `n_inputs × n_states`, row-major.
    gain: Vec<f64>,
    scratch: RefCell<Scratch>,
}

/// The buffers of one evaluation: `u`, and `B = ∂f/∂u` (row-major).
struct Scratch {
    u: Vec<f64>,
    b: Vec<f64>,
}

impl Scratch {
    fn new(n_states: usize, n_inputs: usize) -> Self {
        Self {
            u: vec![0.0; n_inputs],
            b: vec![0.0; n_states * n_inputs],
        }
    }
}

impl<'a, M: Model + ?Sized> StateFeedback<'a, M> {
    /// Closes `u = feedforward(t) + gain · x` around `model`.
    ///
    /// `gain` is `K`, `n_inputs × n_states` row-major: entry `r·n_states + c` is the gain from
    /// state `c` to input `r`. Fails with [`SimError::InvalidOption`] (option `gain`) unless it
    /// has exactly that many entries, naming the shape and the model's inputs and states, or if
    /// an entry is not finite, naming its input and state.
    pub fn new(
        model: &'a M,
        feedforward: &'a Feedforward<'a>,
        gain: Vec<f64>,
    ) -> Result<Self, SimError> {
        let (n, m) = (model.n_states(), model.n_inputs());
        if gain.len() != m * n {
            let inputs: Vec<&str> = (0..m).map(|i| model.input_name(i)).collect();
            let states: Vec<&str> = (0..n).map(|i| model.state_name(i)).collect();
            return Err(SimError::InvalidOption {
                option: "gain",
                value: format!("{} entries", gain.len()),
                reason: format!(
                    "K must be n_inputs × n_states = {m} × {n} = {} entries, row-major: one row \
                     per input of model `{}` ({}), one column per state ({})",
                    m * n,
                    model.name(),
                    inputs.join(", "),
                    states.join(", "),
                ),
            });
        }
        if let Some(k) = gain.iter().position(|g| !g.is_finite()) {
            return Err(SimError::InvalidOption {
                option: "gain",
                value: gain[k].to_string(),
                reason: format!(
                    "entry K[{}][{}] (from state `{}` to input `{}`) must be a finite number",
                    k / n,
                    k % n,
                    model.state_name(k % n),
                    model.input_name(k / n),
                ),
            });
        }
        Ok(Self {
            model,
            feedforward,
            gain,
            scratch: RefCell::new(Scratch::new(n, m)),
        })
    }

    /// The wrapped model.
    pub fn model(&self) -> &'a M {
        self.model
    }

    /// `K`, `n_inputs × n_states`, row-major.
    pub fn gain(&self) -> &[f64] {
        &self.gain
    }

    /// Writes the loop's input `u = u₀(t) + K x` into `u` (one entry per input of the wrapped
    /// model; `x` has one per state).
    pub fn inputs(&self, t: f64, x: &[f64], u: &mut [f64]) {
        (self.feedforward)(t, u);
        let n = self.model.n_states();
        for (ui, row) in u.iter_mut().zip(self.gain.chunks_exact(n.max(1))) {
            *ui += row.iter().zip(x).map(|(k, xj)| k * xj).sum::<f64>();
        }
    }

    /// Puts the loop's inputs back into a trajectory of this wrapper: the wrapped model's input
    /// names, and at each sample the `u = u₀(t) + K x` it ran with (the wrapper itself has no
    /// inputs, so [`simulate`](crate::simulate()) records none).
    pub fn restore_inputs(&self, traj: &mut Trajectory) {
        let m = self.model.n_inputs();
        traj.input_names = (0..m)
            .map(|i| self.model.input_name(i).to_string())
            .collect();
        for ((&t, x), u) in traj.t.iter().zip(&traj.x).zip(&mut traj.u) {
            u.resize(m, 0.0);
            self.inputs(t, x, u);
        }
    }

    /// Runs `f` on the buffers, computing `u` at `(t, x)` first. A re-entrant call (the
    /// feedforward evaluating this wrapper) gets buffers of its own instead of a panic.
    fn with_inputs<R>(&self, t: f64, x: &[f64], f: impl FnOnce(&mut Scratch) -> R) -> R {
        let run = |s: &mut Scratch| {
            self.inputs(t, x, &mut s.u);
            f(s)
        };
        match self.scratch.try_borrow_mut() {
            Ok(mut s) => run(&mut s),
            Err(_) => run(&mut Scratch::new(
                self.model.n_states(),
                self.model.n_inputs(),
            )),
        }
    }
}

impl<M: Model + ?Sized> Model for StateFeedback<'_, M> {
    fn name(&self) -> &str {
        self.model.name()
    }
    fn n_states(&self) -> usize {
        self.model.n_states()
    }
    /// None: the loop is closed.
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        self.model.n_outputs()
    }
    fn state_name(&self, i: usize) -> &str {
        self.model.state_name(i)
    }
    /// Never asked for (no inputs); empty.
    fn input_name(&self, _i: usize) -> &str {
        ""
    }
    fn output_name(&self, i: usize) -> &str {
        self.model.output_name(i)
    }
    fn rhs(&self, t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        self.with_inputs(t, x, |s| self.model.rhs(t, x, &s.u, xdot));
    }
    fn outputs(&self, t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        self.with_inputs(t, x, |s| self.model.outputs(t, x, &s.u, y));
    }
    fn energy(&self, t: f64, x: &[f64], _u: &[f64]) -> f64 {
        self.with_inputs(t, x, |s| self.model.energy(t, x, &s.u))
    }
    /// `A + B K` at `(t, x, u₀(t) + K x)`; `false` unless the wrapped model has both `A`
    /// ([`jacobian`](Model::jacobian)) and `B` ([`input_jacobian`](Model::input_jacobian); not
    /// needed without inputs).
    fn jacobian(&self, t: f64, x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        let (n, m) = (self.model.n_states(), self.model.n_inputs());
        self.with_inputs(t, x, |s| {
            if m == 0 || n == 0 {
                return self.model.jacobian(t, x, &s.u, a);
            }
            if !self.model.jacobians(t, x, &s.u, a, &mut s.b) {
                return false;
            }
            // a += B K, row by row: a[i][·] += Σₖ B[i][k] K[k][·]
            for (a_row, b_row) in a.chunks_exact_mut(n).zip(s.b.chunks_exact(m)) {
                for (&b_ik, k_row) in b_row.iter().zip(self.gain.chunks_exact(n)) {
                    if b_ik != 0.0 {
                        for (a_ij, k_kj) in a_row.iter_mut().zip(k_row) {
                            *a_ij += b_ik * k_kj;
                        }
                    }
                }
            }
            true
        })
    }
    /// Exact and empty: the wrapper has no inputs.
    fn input_jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], _b: &mut [f64]) -> bool {
        true
    }
    fn initial_state(&self) -> Vec<f64> {
        self.model.initial_state()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        JacobianSource, Method, Rosenbrock, RosenbrockOptions, SimOptions, Stepper, simulate,
        zero_input,
    };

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

    /// `ẋ = v`, `v̇ = u / mass`, with its exact Jacobians.
    struct DoubleIntegrator {
        mass: f64,
    }

    impl Model for DoubleIntegrator {
        fn name(&self) -> &str {
            "double integrator"
        }
        fn n_states(&self) -> usize {
            2
        }
        fn n_inputs(&self) -> usize {
            1
        }
        fn n_outputs(&self) -> usize {
            0
        }
        fn state_name(&self, i: usize) -> &str {
            ["x", "v"][i]
        }
        fn input_name(&self, _: usize) -> &str {
            "force"
        }
        fn output_name(&self, _: usize) -> &str {
            ""
        }
        fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
            xdot[0] = x[1];
            xdot[1] = u[0] / self.mass;
        }
        fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
        fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
            0.5 * self.mass * x[1] * x[1]
        }
        fn jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
            a.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
            true
        }
        fn input_jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], b: &mut [f64]) -> bool {
            b.copy_from_slice(&[0.0, 1.0 / self.mass]);
            true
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
            let e = (-z * w * t).exp()
                * (e0 * (wd * t).cos() + (v0 + z * w * e0) / wd * (wd * t).sin());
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
}
