//! What the adaptive integrators, [`Dopri5`](super::Dopri5) and
//! [`Rosenbrock`](super::Rosenbrock), share: their options ([`AdaptiveOptions`]: tolerances,
//! step bounds and step-size controller settings, with each method's own settings and defaults
//! through [`MethodSettings`]) and the ranges those must be in, the check of a start time
//! against the end time, the choice of a first step and the test of a step too small to advance
//! time.

use super::system::{ClosedLoop, check_start_time};
use crate::error::{SimError, invalid_option};
use crate::model::Model;

/// Tolerances, step-size bounds and controller settings of an adaptive integrator, with the
/// method's own settings `S` ([`Dopri5Options`](super::Dopri5Options),
/// [`RosenbrockOptions`](super::RosenbrockOptions)); the defaults are the method's.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveOptions<S> {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0).
    pub atol: f64,
    /// Largest step (> 0; `f64::INFINITY` for no bound).
    pub max_step: f64,
    /// First step to try; `None` chooses it from the sizes of `x0`, `f(t0, x0)` and an
    /// estimate of the second derivative (Hairer's `hinit`).
    pub initial_step: Option<f64>,
    /// The integration never steps past this time (`f64::INFINITY` for no end).
    pub t_end: f64,
    /// Most step attempts, accepted and rejected, before [`SimError::TooManySteps`] (for
    /// Rosenbrock, [`StiffFailure::TooManySteps`](crate::StiffFailure::TooManySteps)).
    pub max_steps: usize,
    /// Safety factor on the optimal step, in (0, 1].
    pub safety: f64,
    /// Smallest ratio of a new step to the last one, in (0, 1].
    pub min_factor: f64,
    /// Largest ratio of a new step to the last one, ≥ 1.
    pub max_factor: f64,
    /// The method's own settings.
    pub method: S,
}

/// The settings of one adaptive method beyond those all share, with the method's defaults.
pub trait MethodSettings: Sized {
    /// The method's defaults for all its options.
    fn defaults() -> AdaptiveOptions<Self>;
    /// Fails with [`SimError::InvalidOption`] naming the first setting out of range (the
    /// default: none can be).
    fn validate(&self) -> Result<(), SimError> {
        Ok(())
    }
}

impl<S: MethodSettings> Default for AdaptiveOptions<S> {
    fn default() -> Self {
        S::defaults()
    }
}

impl<S: MethodSettings> AdaptiveOptions<S> {
    /// The defaults with these tolerances.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    /// With a largest step.
    pub fn with_max_step(self, max_step: f64) -> Self {
        Self { max_step, ..self }
    }

    /// With an end time the integration never steps past.
    pub fn with_t_end(self, t_end: f64) -> Self {
        Self { t_end, ..self }
    }

    /// With a step budget.
    pub fn with_max_steps(self, max_steps: usize) -> Self {
        Self { max_steps, ..self }
    }

    /// With a given first step instead of an automatic one.
    pub fn with_initial_step(self, h: f64) -> Self {
        Self {
            initial_step: Some(h),
            ..self
        }
    }

    /// Fails with [`SimError::InvalidOption`] naming the first option out of range; its
    /// message suggests the method's default.
    pub fn validate(&self) -> Result<(), SimError> {
        let defaults = S::defaults();
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return invalid_option(
                "rtol",
                self.rtol,
                format!(
                    "the relative tolerance must be positive, e.g. {:e}",
                    defaults.rtol
                ),
            );
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return invalid_option(
                "atol",
                self.atol,
                format!(
                    "the absolute tolerance must be positive, e.g. {:e}",
                    defaults.atol
                ),
            );
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return invalid_option(
                "max_step",
                self.max_step,
                "must be positive (inf for no bound)",
            );
        }
        let bad_initial_step = self.initial_step.filter(|h| !(h.is_finite() && *h > 0.0));
        if let Some(h) = bad_initial_step {
            return invalid_option("initial_step", h, "must be a positive finite step");
        }
        if self.t_end.is_nan() {
            return invalid_option("t_end", self.t_end, "must be a time (inf for no end)");
        }
        if self.max_steps == 0 {
            return invalid_option("max_steps", 0.0, "must allow at least one step");
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return invalid_option("safety", self.safety, "must be in (0, 1], typically 0.9");
        }
        if !(self.min_factor > 0.0 && self.min_factor <= 1.0) {
            return invalid_option(
                "min_factor",
                self.min_factor,
                "must be in (0, 1], typically 0.2",
            );
        }
        if !(self.max_factor.is_finite() && self.max_factor >= 1.0) {
            return invalid_option(
                "max_factor",
                self.max_factor,
                format!("must be at least 1, typically {}", defaults.max_factor),
            );
        }
        self.method.validate()
    }
}

/// Fails with [`SimError::InvalidOption`] if `t0` is not finite or the end time `t_end` is
/// before it.
pub(super) fn check_span(t0: f64, t_end: f64) -> Result<(), SimError> {
    check_start_time(t0)?;
    if t_end < t0 {
        return invalid_option(
            "t_end",
            t_end,
            format!("the end time must not be before the start time t0 = {t0} s"),
        );
    }
    Ok(())
}

/// Whether a step of length `h` is too small to advance time at `t` (Hairer's test).
pub(super) fn cannot_advance(t: f64, h: f64) -> bool {
    0.1 * h <= t.abs() * f64::EPSILON || h < f64::MIN_POSITIVE
}

/// Hairer's `hinit` for a method of order `order` with options `opts`: a first step from
/// `(t, x)` with `f0 = f(t, x)`, from the sizes of `x`, `f0` and an estimate of the second
/// derivative along an explicit Euler step (whose state and derivative go into the scratch
/// buffers `x1`, `f1`), at most `max_step` and never past `t_end`.
pub(super) fn initial_step<M: Model + ?Sized, S>(
    system: &mut ClosedLoop<'_, M>,
    (t, x, f0): (f64, &[f64], &[f64]),
    (x1, f1): (&mut [f64], &mut [f64]),
    opts: &AdaptiveOptions<S>,
    order: f64,
) -> Result<f64, SimError> {
    let h_max = opts.max_step.min(opts.t_end - t);
    let scale = |x: f64| opts.atol + opts.rtol * x.abs();
    let dnf: f64 = f0.iter().zip(x).map(|(f, x)| (f / scale(*x)).powi(2)).sum();
    let dny: f64 = x.iter().map(|x| (x / scale(*x)).powi(2)).sum();
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    for ((x1, x), f) in x1.iter_mut().zip(x).zip(f0) {
        *x1 = x + h * f;
    }
    system.eval(t + h, x1, f1)?;
    let der2: f64 = f1
        .iter()
        .zip(f0)
        .zip(x)
        .map(|((f1, f0), x)| ((f1 - f0) / scale(*x)).powi(2))
        .sum::<f64>()
        .sqrt()
        / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    Ok((100.0 * h).min(h1).min(h_max))
}
