//! What the adaptive integrators, [`Dopri5`](super::Dopri5) and
//! [`Rosenbrock`](super::Rosenbrock), share in their options: the ranges of the tolerances,
//! step bounds and step-size controller settings, and the check of a start time against the
//! end time.

use super::system::check_start_time;
use crate::error::{SimError, invalid_option};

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
