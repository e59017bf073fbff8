//! [`Stepper`]: what every integrator offers a caller that drives it one step at a time, in the
//! spirit of diffsol's `OdeSolverMethod`, with its counters ([`StepStats`]) and the checks its
//! implementations share (a stop time, a time within the last step).
//!
//! A stepper owns its current point `(t, x)` and a stop time that it never steps past and lands
//! on exactly. The caller may move the stop time between steps (to the next controller sample,
//! say), and after each step evaluate the method's continuous extension anywhere in that step.

use crate::error::{SimError, invalid_option};

/// Counters of a stepper's run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Failed step attempts: error too large, a non-finite trial stage, or (Rosenbrock) a
    /// singular iteration matrix. RK4 retries nothing: always 0.
    pub rejected: usize,
    /// Right-hand-side evaluations, including the initial step selection and (Rosenbrock)
    /// finite-difference Jacobians and `∂f/∂t`.
    pub rhs_evaluations: usize,
    /// Evaluations of `∂f/∂x`, exact or by differences, one per accepted point (Rosenbrock).
    pub jacobian_evaluations: usize,
    /// LU factorizations of the iteration matrix, one per step size tried (Rosenbrock).
    pub factorizations: usize,
}

/// An integrator driven one step at a time: [`Rk4`](super::Rk4), [`Dopri5`](super::Dopri5)
/// and [`Rosenbrock`](super::Rosenbrock), usable as `&mut dyn Stepper`.
pub trait Stepper {
    /// Takes one step, retrying shorter ones after failed attempts (the adaptive methods);
    /// never steps past the stop time, and lands on it exactly.
    ///
    /// Fails with [`SimError::Finished`] at the stop time, and otherwise as the method's docs
    /// say; the stepper then stays at its current point.
    fn step(&mut self) -> Result<(), SimError>;

    /// Current time: the end of the last step.
    fn t(&self) -> f64;

    /// Current state.
    fn x(&self) -> &[f64];

    /// Writes the state at `t` within the last step ([`last_step`](Self::last_step)) into
    /// `out`, by the method's continuous extension.
    ///
    /// Fails if `out` is not one entry per state, or `t` is outside the last step. Before the
    /// first step only the current time can be asked for.
    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), SimError>;

    /// The step the next [`step`](Self::step) tries first, before it is shortened to land on
    /// the stop time.
    fn next_step_size(&self) -> f64;

    /// The last step as `(start, end)`, whose length is the last step size; `(t0, t0)` before
    /// the first.
    fn last_step(&self) -> (f64, f64);

    /// The time the stepper never steps past (`f64::INFINITY` for none).
    fn stop_time(&self) -> f64;

    /// Moves the stop time; fails with [`SimError::InvalidOption`] if it is before the current
    /// time or not a number.
    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SimError>;

    /// Whether the current time is the stop time.
    fn is_finished(&self) -> bool {
        self.t() >= self.stop_time()
    }

    /// Step and evaluation counters.
    fn stats(&self) -> StepStats;
}

/// Fails with [`SimError::InvalidOption`] unless `t_stop` is a time not before `t`.
pub(super) fn check_stop_time(t: f64, t_stop: f64) -> Result<(), SimError> {
    if t_stop.is_nan() || t_stop < t {
        return invalid_option(
            "t_stop",
            t_stop,
            format!("the stop time must not be before the current time t = {t} s"),
        );
    }
    Ok(())
}

/// Where `t` falls in the last step `(start, end)` of a stepper with `n` states: `None` at its
/// end, else the fraction `θ` of the step (within a slack of `1e-9` steps). Fails as
/// [`Stepper::interpolate`] does.
pub(super) fn step_fraction(
    t: f64,
    (start, end): (f64, f64),
    out: &[f64],
    n: usize,
) -> Result<Option<f64>, SimError> {
    if out.len() != n {
        return Err(SimError::BufferLength {
            what: "out",
            expected: n,
            got: out.len(),
        });
    }
    if t == end {
        return Ok(None);
    }
    let h = end - start;
    let slack = 1e-9 * h;
    if h == 0.0 || !(t >= start - slack && t <= end + slack) {
        return Err(SimError::OutsideLastStep {
            time: t,
            step_start: start,
            step_end: end,
        });
    }
    Ok(Some((t - start) / h))
}
