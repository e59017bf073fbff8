//! [`RateLimit`]: a slew-rate limiter — a sampled command may change by at most
//! `max_rate · dt` from one sample to the next (a torque motor's or a drive's slew limit).

use super::{ControlError, check_finite};

/// Limits the change of a command between samples to `max_rate · dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateLimit {
    max_rate: f64,
    initial: f64,
    last: f64,
}

impl RateLimit {
    /// A limiter of `max_rate` (units per second, > 0) starting from `initial`.
    pub fn new(max_rate: f64, initial: f64) -> Result<Self, ControlError> {
        check_finite("rate limit", "max_rate", max_rate, true)?;
        check_finite("rate limit", "initial", initial, false)?;
        Ok(Self {
            max_rate,
            initial,
            last: initial,
        })
    }

    /// Moves toward `target` by at most `max_rate · dt` and returns the new command.
    pub fn apply(&mut self, target: f64, dt: f64) -> f64 {
        let step = self.max_rate * dt;
        self.last = target.clamp(self.last - step, self.last + step);
        self.last
    }

    /// The last command.
    pub fn last(&self) -> f64 {
        self.last
    }

    /// Back to the initial command.
    pub fn reset(&mut self) {
        self.last = self.initial;
    }
}
