//! What the adaptive integrators, [`Dopri5`](super::Dopri5) and
//! [`Rosenbrock`](super::Rosenbrock), share: the ranges of their options' tolerances, step
//! bounds and step-size controller settings, the check of a start time against the end time,
//! the choice of a first step and the test of a step too small to advance time.

use super::system::{ClosedLoop, check_start_time};
use crate::error::{SimError, invalid_option};
use crate::model::Model;

/// The settings every adaptive integrator's options have (see
/// [`Dopri5Options`](super::Dopri5Options) for their meaning).
pub(super) struct StepControl {
    pub(super) rtol: f64,
    pub(super) atol: f64,
    pub(super) max_step: f64,
    pub(super) initial_step: Option<f64>,
    pub(super) t_end: f64,
    pub(super) max_steps: usize,
    pub(super) safety: f64,
    pub(super) min_factor: f64,
    pub(super) max_factor: f64,
}

/// The values an integrator's messages suggest for the settings whose defaults differ between
/// the integrators, as they are printed (`1e-8`, `10`).
pub(super) struct Suggested {
    pub(super) rtol: &'static str,
    pub(super) atol: &'static str,
    pub(super) max_factor: &'static str,
}

impl StepControl {
    /// Fails with [`SimError::InvalidOption`] naming the first setting out of range; its
    /// message suggests the values in `suggested`.
    pub(super) fn validate(&self, suggested: &Suggested) -> Result<(), SimError> {
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return invalid_option(
                "rtol",
                self.rtol,
                format!(
                    "the relative tolerance must be positive, e.g. {}",
                    suggested.rtol
                ),
            );
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return invalid_option(
                "atol",
                self.atol,
                format!(
                    "the absolute tolerance must be positive, e.g. {}",
                    suggested.atol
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
                format!("must be at least 1, typically {}", suggested.max_factor),
            );
        }
        Ok(())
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

/// The tolerances and the largest step a first step is chosen for.
pub(super) struct FirstStep {
    pub(super) rtol: f64,
    pub(super) atol: f64,
    pub(super) h_max: f64,
    /// The method's order.
    pub(super) order: f64,
}

/// Hairer's `hinit`: a first step from `(t, x)` with `f0 = f(t, x)`, from the sizes of `x`,
/// `f0` and an estimate of the second derivative along an explicit Euler step (whose state
/// and derivative go into the scratch buffers `x1`, `f1`).
pub(super) fn initial_step<M: Model + ?Sized>(
    system: &mut ClosedLoop<'_, M>,
    (t, x, f0): (f64, &[f64], &[f64]),
    (x1, f1): (&mut [f64], &mut [f64]),
    first: FirstStep,
) -> Result<f64, SimError> {
    let scale = |x: f64| first.atol + first.rtol * x.abs();
    let dnf: f64 = f0.iter().zip(x).map(|(f, x)| (f / scale(*x)).powi(2)).sum();
    let dny: f64 = x.iter().map(|x| (x / scale(*x)).powi(2)).sum();
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(first.h_max);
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
        (0.01 / der12).powf(1.0 / first.order)
    };
    Ok((100.0 * h).min(h1).min(first.h_max))
}
