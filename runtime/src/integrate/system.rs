//! The closed-loop right-hand side the integrators step: the input function `u(t, x)`, then the
//! model's `f(t, x, u)`, with every input and derivative checked for finiteness and every call
//! counted.

use crate::error::{SimError, invalid_option};
use crate::model::Model;

/// An input function: writes `u(t, x)` into its last argument, whose length is the model's
/// number of inputs. It may depend on the state (a feedback law).
pub type InputFn<'a> = dyn Fn(f64, &[f64], &mut [f64]) + 'a;

/// The input function for a model that needs no input, or whose inputs are all zero.
pub fn zero_input(_t: f64, _x: &[f64], u: &mut [f64]) {
    u.fill(0.0);
}

/// A model with its input function bound, and a preallocated input buffer.
pub(crate) struct ClosedLoop<'a, M: Model + ?Sized> {
    model: &'a M,
    input: &'a InputFn<'a>,
    u: Vec<f64>,
    evaluations: usize,
}

impl<'a, M: Model + ?Sized> ClosedLoop<'a, M> {
    pub(crate) fn new(model: &'a M, input: &'a InputFn<'a>) -> Self {
        Self {
            model,
            input,
            u: vec![0.0; model.n_inputs()],
            evaluations: 0,
        }
    }

    pub(crate) fn model(&self) -> &'a M {
        self.model
    }

    /// Number of right-hand-side evaluations so far.
    pub(crate) fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// Writes the model's exact `∂f/∂x` at `(t, x, u(t, x))` into `a` (row-major), holding the
    /// input at its value there; returns `false` when the model has no exact Jacobian. Fails on
    /// a non-finite input.
    pub(crate) fn exact_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        a: &mut [f64],
    ) -> Result<bool, SimError> {
        (self.input)(t, x, &mut self.u);
        check_inputs(self.model, t, &self.u)?;
        Ok(self.model.jacobian(t, x, &self.u, a))
    }

    /// Writes `xdot = f(t, x, u(t, x))`; fails on a non-finite state, input or derivative.
    pub(crate) fn eval(&mut self, t: f64, x: &[f64], xdot: &mut [f64]) -> Result<(), SimError> {
        check_state(self.model, t, x)?;
        self.evaluations += 1;
        (self.input)(t, x, &mut self.u);
        check_inputs(self.model, t, &self.u)?;
        self.model.rhs(t, x, &self.u, xdot);
        if let Some(i) = xdot.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                time: t,
                name: format!("d/dt {}", self.model.state_name(i)),
                value: xdot[i],
            });
        }
        Ok(())
    }
}

/// Fails with [`SimError::NonFinite`] naming the first state of `x` that is not finite.
pub(crate) fn check_state<M: Model + ?Sized>(model: &M, t: f64, x: &[f64]) -> Result<(), SimError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(SimError::NonFinite {
            time: t,
            name: model.state_name(i).to_string(),
            value: x[i],
        }),
        None => Ok(()),
    }
}

/// Fails with [`SimError::NonFinite`] naming the first input of `u` that is not finite.
pub fn check_inputs<M: Model + ?Sized>(model: &M, t: f64, u: &[f64]) -> Result<(), SimError> {
    match u.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(SimError::NonFinite {
            time: t,
            name: format!("input {}", model.input_name(i)),
            value: u[i],
        }),
        None => Ok(()),
    }
}

/// Fails with [`SimError::NonFinite`] naming the first output of `y` that is not finite.
pub fn check_outputs<M: Model + ?Sized>(model: &M, t: f64, y: &[f64]) -> Result<(), SimError> {
    match y.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(SimError::NonFinite {
            time: t,
            name: format!("output {}", model.output_name(i)),
            value: y[i],
        }),
        None => Ok(()),
    }
}

/// Fails with [`SimError::StateLength`] unless `x0` has one entry per state.
pub fn check_state_length<M: Model + ?Sized>(model: &M, x0: &[f64]) -> Result<(), SimError> {
    let n = model.n_states();
    if x0.len() == n {
        return Ok(());
    }
    Err(SimError::StateLength {
        model: model.name().to_string(),
        expected: n,
        got: x0.len(),
        names: (0..n)
            .map(|i| model.state_name(i))
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// Fails with [`SimError::InvalidOption`] if the start time `t0` is not finite.
pub fn check_start_time(t0: f64) -> Result<(), SimError> {
    if !t0.is_finite() {
        return invalid_option("t0", t0, "the start time must be a finite number");
    }
    Ok(())
}
