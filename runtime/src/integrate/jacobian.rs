//! The derivatives a linearly implicit integrator needs at the start of a step: `J = ∂f/∂x` of
//! the closed loop — the model's exact Jacobian, or forward differences — and `∂f/∂t` by a
//! forward difference in time.
//!
//! Difference increments are Hairer's (RODAS, RADAU5): `δ = √(ε·max(10⁻⁵, |v|))` for a
//! variable `v`, `ε` the machine epsilon, which balances truncation and rounding error.

use super::system::ClosedLoop;
use crate::error::SimError;
use crate::model::Model;

/// Where the Jacobian `∂f/∂x` of the stiff integrator comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JacobianSource {
    /// The model's exact Jacobian ([`Model::jacobian`](crate::Model::jacobian)), with the
    /// input held at its value `u(t, x)` at the start of the step; forward differences of the
    /// closed loop when the model has none.
    ///
    /// Held inputs are what sampled control gives, so the exact Jacobian is the right one
    /// there. A continuous state-feedback input `u(t, x)` adds `∂f/∂u·∂u/∂x`, which the model
    /// cannot know: close a linear loop with
    /// [`StateFeedback`](crate::StateFeedback) instead (its Jacobian is the exact
    /// `A + B K`), or use [`FiniteDifference`](Self::FiniteDifference) for any other law.
    #[default]
    Model,
    /// Forward differences of the closed loop `f(t, x, u(t, x))`, one right-hand side per
    /// state; they include a feedback input's `∂u/∂x`.
    FiniteDifference,
}

/// A non-finite entry of `∂f/∂x` or `∂f/∂t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NonFiniteEntry {
    /// The row: the state whose derivative it is.
    pub(crate) row: usize,
    /// The column: a state, or `None` for time.
    pub(crate) column: Option<usize>,
    /// The entry.
    pub(crate) value: f64,
}

/// `∂f/∂x` and `∂f/∂t` at one point, with the buffers to compute them.
pub(crate) struct Derivatives {
    source: JacobianSource,
    /// `∂f/∂x`, row-major.
    jac: Vec<f64>,
    /// `∂f/∂t`.
    f_t: Vec<f64>,
    x_pert: Vec<f64>,
    f_pert: Vec<f64>,
    exact: bool,
    evaluations: usize,
}

impl Derivatives {
    /// Buffers for `n` states.
    pub(crate) fn new(n: usize, source: JacobianSource) -> Self {
        Self {
            source,
            jac: vec![0.0; n * n],
            f_t: vec![0.0; n],
            x_pert: vec![0.0; n],
            f_pert: vec![0.0; n],
            exact: false,
            evaluations: 0,
        }
    }

    /// Evaluates both at `(t, x)`, where `f0 = f(t, x)`. Fails when a perturbed evaluation is
    /// not finite.
    pub(crate) fn evaluate<M: Model + ?Sized>(
        &mut self,
        system: &mut ClosedLoop<'_, M>,
        t: f64,
        x: &[f64],
        f0: &[f64],
    ) -> Result<(), SimError> {
        let n = x.len();
        self.evaluations += 1;
        self.exact =
            self.source == JacobianSource::Model && system.exact_jacobian(t, x, &mut self.jac)?;
        if !self.exact {
            self.x_pert.copy_from_slice(x);
            for (j, &xj) in x.iter().enumerate() {
                self.x_pert[j] = xj + increment(xj);
                // The increment as represented, so that rounding does not bias the quotient.
                let dx = self.x_pert[j] - xj;
                system.eval(t, &self.x_pert, &mut self.f_pert)?;
                let column = self.jac.iter_mut().skip(j).step_by(n);
                for ((entry, fp), f) in column.zip(&self.f_pert).zip(f0) {
                    *entry = (fp - f) / dx;
                }
                self.x_pert[j] = xj;
            }
        }
        let t_pert = t + increment(t);
        let dt = t_pert - t;
        system.eval(t_pert, x, &mut self.f_pert)?;
        for ((ft, fp), f) in self.f_t.iter_mut().zip(&self.f_pert).zip(f0) {
            *ft = (fp - f) / dt;
        }
        Ok(())
    }

    /// `∂f/∂x`, row-major.
    pub(crate) fn jacobian(&self) -> &[f64] {
        &self.jac
    }

    /// `∂f/∂t`.
    pub(crate) fn time_derivative(&self) -> &[f64] {
        &self.f_t
    }

    /// Whether the last `∂f/∂x` was the model's exact one (else forward differences).
    pub(crate) fn is_exact(&self) -> bool {
        self.exact
    }

    /// How many times both were evaluated.
    pub(crate) fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The first entry of `∂f/∂x` (row by row), then of `∂f/∂t`, that is not finite.
    pub(crate) fn non_finite_entry(&self) -> Option<NonFiniteEntry> {
        let n = self.f_t.len();
        if let Some(k) = self.jac.iter().position(|v| !v.is_finite()) {
            return Some(NonFiniteEntry {
                row: k / n,
                column: Some(k % n),
                value: self.jac[k],
            });
        }
        let i = self.f_t.iter().position(|v| !v.is_finite())?;
        Some(NonFiniteEntry {
            row: i,
            column: None,
            value: self.f_t[i],
        })
    }
}

/// Hairer's forward-difference increment for a variable of value `v`.
fn increment(v: f64) -> f64 {
    (f64::EPSILON * v.abs().max(1e-5)).sqrt()
}
