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
/// The wrapper has the model's states, outputs, names, units and initial state, and no inputs (the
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
/// use gimbalgen_runtime::{StateFeedback, no_feedforward};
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
        traj.input_units = (0..m)
            .map(|i| self.model.input_unit(i).to_string())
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
    fn state_unit(&self, i: usize) -> &str {
        self.model.state_unit(i)
    }
    fn output_unit(&self, i: usize) -> &str {
        self.model.output_unit(i)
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
