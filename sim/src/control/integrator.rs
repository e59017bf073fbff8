//! [`Integrator`]: the discrete integrator of a sampled control law, with an optional limit
//! and the choice of anti-windup.
//!
//! The update is the report's (`I1=IM1+DELT*TERR1`): at every sample the state gains
//! `dt · input`, and the output used at that sample already includes it. With a limit and
//! [`AntiWindup::Clamp`] (the report's `IF(AI1.GT.I1MAX) I1=I1MAX*SIGN(1.,I1)`) the *state* is
//! clamped, so the integrator stops integrating while at its limit and leaves it as soon as the
//! input changes sign. With [`AntiWindup::None`] only the output is limited: the state keeps
//! integrating past the limit (winds up) and must integrate back before the output moves.

use super::{ControlError, Saturation, check_finite};

/// What the limit of an [`Integrator`] acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AntiWindup {
    /// The state is clamped to the limit: integration stops while at the limit.
    Clamp,
    /// Only the output is clamped; the state integrates freely (no anti-windup).
    None,
}

/// A sampled integrator `s ← s + dt·input`, limited as its [`AntiWindup`] says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrator {
    limit: Option<Saturation>,
    anti_windup: AntiWindup,
    initial: f64,
    state: f64,
}

impl Integrator {
    /// An unlimited integrator starting at `initial` (finite).
    pub fn new(initial: f64) -> Result<Self, ControlError> {
        check_finite("integrator", "initial", initial, false)?;
        Ok(Self {
            limit: None,
            anti_windup: AntiWindup::Clamp,
            initial,
            state: initial,
        })
    }

    /// With the limit `limit`, acting as `anti_windup` says.
    pub fn with_limit(self, limit: Saturation, anti_windup: AntiWindup) -> Self {
        Self {
            limit: Some(limit),
            anti_windup,
            ..self
        }
    }

    /// Adds `dt · input` (then clamps the state, with [`AntiWindup::Clamp`]) and returns the
    /// output.
    pub fn update(&mut self, input: f64, dt: f64) -> f64 {
        self.state += dt * input;
        if let (Some(limit), AntiWindup::Clamp) = (self.limit, self.anti_windup) {
            self.state = limit.apply(self.state);
        }
        self.output()
    }

    /// The output: the state, limited.
    pub fn output(&self) -> f64 {
        match self.limit {
            Some(limit) => limit.apply(self.state),
            None => self.state,
        }
    }

    /// The state (beyond the limit when it has wound up).
    pub fn state(&self) -> f64 {
        self.state
    }

    /// Back to the initial state.
    pub fn reset(&mut self) {
        self.state = self.initial;
    }
}
