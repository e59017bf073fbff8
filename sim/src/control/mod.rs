//! Sampled control: the [`Controller`] trait a flight computer's program implements, and the
//! blocks such programs are built from.
//!
//! A controller runs at sample instants only (see [`crate::sampled`]): it reads the plant's
//! states and outputs there ([`Measurement`]) and writes commands to some of the plant's inputs
//! (its *channels*), which are held until the next sample (zero-order hold).
//!
//! Blocks, one per file:
//! * [`Saturation`]: clamps a value to `[lower, upper]` (rate-command limits, torque limits);
//! * [`RateLimit`]: bounds how fast a command may change from one sample to the next (slew);
//! * [`Integrator`]: a discrete integrator with a limit, either clamped (it stops integrating
//!   while at its limit: anti-windup) or only limited at its output (it winds up);
//! * [`Pid`]: proportional, integral and derivative (or measured-rate) paths with a limit on the
//!   error feeding them, an integrator limit, an output limit and a slew limit;
//! * [`Gain`]: a matrix gain, optionally affine in plant states (`G(x) = G₀ + Σ xⱼ Gⱼ`);
//! * [`PidLoops`]: independent PID loops as one controller;
//! * [`OpenLoop`]: commands that follow profiles of time.
//!
//! The balloon report's pointing law, built from these blocks, is one of the reports' studies
//! ([`crate::reports::balloon_pointing_law`]); a continuous (analog) loop closed around a model
//! is the runtime's `StateFeedback`.

pub mod gain;
pub mod integrator;
pub mod pid;
pub mod pid_loops;
pub mod rate_limit;
pub mod saturation;

pub use gain::Gain;
pub use integrator::{AntiWindup, Integrator};
pub use pid::{Pid, PidStep};
pub use pid_loops::{PidLoop, PidLoops};
pub use rate_limit::RateLimit;
pub use saturation::Saturation;

use crate::profile::Profile;
use gimbalgen_runtime::Trajectory;

/// What a controller reads at a sample instant.
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// The sample time (s).
    pub t: f64,
    /// The plant's state at `t`.
    pub x: &'a [f64],
    /// The plant's outputs at `t` (with the inputs held from the previous sample).
    pub y: &'a [f64],
}

/// Where a controller reads a measured signal: a plant state or a plant output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignalRef {
    /// State `i`.
    State(usize),
    /// Output `i`.
    Output(usize),
}

impl SignalRef {
    /// The signal's unit in `plant` (a trajectory with the plant's names and units); empty
    /// when it has none.
    pub fn unit(self, plant: &Trajectory) -> String {
        let unit = match self {
            Self::State(i) => plant.state_units.get(i),
            Self::Output(i) => plant.output_units.get(i),
        };
        unit.cloned().unwrap_or_default()
    }

    /// The signal's value in `m`; NaN if the index is out of range (the sampled simulation
    /// then stops on the non-finite command it causes, naming the input).
    pub fn read(self, m: &Measurement<'_>) -> f64 {
        let value = match self {
            Self::State(i) => m.x.get(i),
            Self::Output(i) => m.y.get(i),
        };
        value.copied().unwrap_or(f64::NAN)
    }
}

/// A program run every sample time `dt`, from measurements to held commands.
pub trait Controller {
    /// The plant inputs the controller drives, in the order of the `commands` it writes.
    fn channels(&self) -> &[usize];
    /// Names of the internal signals it reports at every sample (commands before limits,
    /// integrator states, ...), in the order of the `signals` it writes.
    fn signal_names(&self) -> Vec<String>;
    /// The units of those signals, in the same order, from `plant`: a trajectory with the
    /// plant's names and units (what the signals are commands or integrals of); by default
    /// none.
    fn signal_units(&self, plant: &Trajectory) -> Vec<String> {
        let _ = plant;
        vec![String::new(); self.signal_names().len()]
    }
    /// The limits `(lower, upper)` each channel's command is held within, if any, in channel
    /// order (for the time-at-limit summary).
    fn channel_limits(&self) -> Vec<Option<(f64, f64)>>;
    /// Back to the state before the first sample.
    fn reset(&mut self);
    /// One sample: reads `m`, writes one command per channel and one value per signal.
    fn sample(&mut self, m: &Measurement<'_>, dt: f64, commands: &mut [f64], signals: &mut [f64]);
}

/// A command per channel that follows a profile of time (open loop): `commands = profile(t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    channels: Vec<usize>,
    profiles: Vec<Profile>,
}

impl OpenLoop {
    /// Drives input `channels[i]` with `profiles[i]`; fails if the lengths differ.
    pub fn new(channels: Vec<usize>, profiles: Vec<Profile>) -> Result<Self, ControlError> {
        if channels.len() != profiles.len() {
            return Err(ControlError::Length {
                what: "open-loop profiles",
                expected: channels.len(),
                got: profiles.len(),
            });
        }
        Ok(Self { channels, profiles })
    }
}

impl Controller for OpenLoop {
    fn channels(&self) -> &[usize] {
        &self.channels
    }
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }
    fn channel_limits(&self) -> Vec<Option<(f64, f64)>> {
        vec![None; self.channels.len()]
    }
    fn reset(&mut self) {}
    fn sample(&mut self, m: &Measurement<'_>, _dt: f64, commands: &mut [f64], _: &mut [f64]) {
        for (c, p) in commands.iter_mut().zip(&self.profiles) {
            *c = p.value(m.t);
        }
    }
}

/// Why a control block or controller could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A parameter is out of its range.
    #[error("{block}: `{parameter}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The block, e.g. `saturation`.
        block: &'static str,
        /// The parameter, e.g. `lower`.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        reason: String,
    },
    /// A list or matrix has the wrong length.
    #[error("{what} has {got} entries but needs {expected}")]
    Length {
        /// What the list is.
        what: &'static str,
        /// Entries needed.
        expected: usize,
        /// Entries given.
        got: usize,
    },
}

/// Fails with [`ControlError::InvalidParameter`] unless `value` is finite (and, with
/// `positive`, > 0).
pub(crate) fn check_finite(
    block: &'static str,
    parameter: &'static str,
    value: f64,
    positive: bool,
) -> Result<(), ControlError> {
    let ok = value.is_finite() && (!positive || value > 0.0);
    if ok {
        return Ok(());
    }
    Err(ControlError::InvalidParameter {
        block,
        parameter,
        value,
        reason: if positive {
            "must be a positive finite number".into()
        } else {
            "must be a finite number".into()
        },
    })
}
