//! [`Pid`]: a sampled PID loop with the limits of a rate-command loop.
//!
//! ```text
//! e_l = error_limit(e)                     limited error (a rate command once multiplied by kp)
//! I   = integrator(e_l)                    clamped or winding up, see Integrator
//! d   = -rate          (a measured rate of the controlled signal, derivative on measurement)
//!     | (e - e_prev)/dt (a backward difference of the error, without a rate measurement)
//! u   = slew(output_limit(kp·e_l + ki·I + kd·d))
//! ```
//!
//! The report's per-axis law (eq. 50), `T = K_R [K_P e_l − ω_P + K_I I]`, is
//! [`Pid::rate_loop`]: `kp = K_R K_P`, `ki = K_R K_I`, `kd = K_R`, with the body rate `ω_P` as
//! the measured rate.

use super::{ControlError, Integrator, RateLimit, Saturation, check_finite};

/// A sampled PID loop; see the module docs for its equations.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    kp: f64,
    ki: f64,
    kd: f64,
    error_limit: Option<Saturation>,
    integrator: Integrator,
    output_limit: Option<Saturation>,
    slew: Option<RateLimit>,
    prev_error: Option<f64>,
}

/// What one [`Pid::update`] computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidStep {
    /// The command, after the output and slew limits.
    pub output: f64,
    /// The command before the output and slew limits.
    pub unlimited: f64,
    /// The error after its limit.
    pub limited_error: f64,
    /// The integrator's output.
    pub integral: f64,
    /// The integrator's state (beyond its limit when it winds up).
    pub integrator_state: f64,
}

impl Pid {
    /// Gains `kp`, `ki`, `kd` (finite) with an unlimited integrator from 0.
    pub fn new(kp: f64, ki: f64, kd: f64) -> Result<Self, ControlError> {
        check_finite("pid", "kp", kp, false)?;
        check_finite("pid", "ki", ki, false)?;
        check_finite("pid", "kd", kd, false)?;
        Ok(Self {
            kp,
            ki,
            kd,
            error_limit: None,
            integrator: Integrator::new(0.0)?,
            output_limit: None,
            slew: None,
            prev_error: None,
        })
    }

    /// The rate loop `k_r [k_p e_l + k_i I − ω]` of the balloon report (eq. 50).
    pub fn rate_loop(kr: f64, kp: f64, ki: f64) -> Result<Self, ControlError> {
        Self::new(kr * kp, kr * ki, kr)
    }

    /// With a limit on the error feeding the proportional and integral paths.
    pub fn with_error_limit(self, limit: Saturation) -> Self {
        Self {
            error_limit: Some(limit),
            ..self
        }
    }

    /// With this integrator (its limit and anti-windup) in the integral path.
    pub fn with_integrator(self, integrator: Integrator) -> Self {
        Self { integrator, ..self }
    }

    /// With a limit on the command.
    pub fn with_output_limit(self, limit: Saturation) -> Self {
        Self {
            output_limit: Some(limit),
            ..self
        }
    }

    /// With a slew limit on the command.
    pub fn with_slew_limit(self, slew: RateLimit) -> Self {
        Self {
            slew: Some(slew),
            ..self
        }
    }

    /// The proportional, integral and derivative gains.
    pub fn gains(&self) -> (f64, f64, f64) {
        (self.kp, self.ki, self.kd)
    }

    /// The output limit, if any.
    pub fn output_limit(&self) -> Option<Saturation> {
        self.output_limit
    }

    /// One sample with the error `error`, the measured rate of the controlled signal `rate`
    /// (or `None` to differentiate the error) and the sample time `dt`.
    pub fn update(&mut self, error: f64, rate: Option<f64>, dt: f64) -> PidStep {
        let limited_error = match self.error_limit {
            Some(limit) => limit.apply(error),
            None => error,
        };
        let integral = self.integrator.update(limited_error, dt);
        let derivative = match rate {
            Some(rate) => -rate,
            None => self.prev_error.map_or(0.0, |prev| (error - prev) / dt),
        };
        self.prev_error = Some(error);
        let unlimited = self.kp * limited_error + self.ki * integral + self.kd * derivative;
        let mut output = match self.output_limit {
            Some(limit) => limit.apply(unlimited),
            None => unlimited,
        };
        if let Some(slew) = &mut self.slew {
            output = slew.apply(output, dt);
        }
        PidStep {
            output,
            unlimited,
            limited_error,
            integral,
            integrator_state: self.integrator.state(),
        }
    }

    /// Back to the state before the first sample.
    pub fn reset(&mut self) {
        self.integrator.reset();
        if let Some(slew) = &mut self.slew {
            slew.reset();
        }
        self.prev_error = None;
    }
}
