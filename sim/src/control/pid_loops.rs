//! [`PidLoops`]: a controller of independent single-input loops, each a [`Pid`] from one
//! measured signal (and optionally its measured rate) and a command profile to one plant input.

use super::{Controller, Measurement, Pid, SignalRef};
use crate::profile::Profile;
use gimbalgen_runtime::Trajectory;

/// One loop of [`PidLoops`].
#[derive(Debug, Clone, PartialEq)]
pub struct PidLoop {
    /// The loop's PID and its limits.
    pub pid: Pid,
    /// The controlled signal.
    pub measured: SignalRef,
    /// Its measured rate (derivative on measurement), or `None` to difference the error.
    pub rate: Option<SignalRef>,
    /// The command the signal should follow.
    pub command: Profile,
    /// The plant input driven.
    pub input: usize,
    /// The input's name, for the signal names.
    pub input_name: String,
}

/// Independent PID loops as one sampled [`Controller`].
#[derive(Debug, Clone, PartialEq)]
pub struct PidLoops {
    loops: Vec<PidLoop>,
    channels: Vec<usize>,
}

impl PidLoops {
    /// The controller of `loops` (one plant input each).
    pub fn new(loops: Vec<PidLoop>) -> Self {
        let channels = loops.iter().map(|l| l.input).collect();
        Self { loops, channels }
    }
}

impl Controller for PidLoops {
    fn channels(&self) -> &[usize] {
        &self.channels
    }

    /// Per loop `<input>_command` (the profile's value) and `<input>_unlimited` (the command
    /// before the output and slew limits).
    fn signal_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(2 * self.loops.len());
        for l in &self.loops {
            names.push(format!("{}_command", l.input_name));
            names.push(format!("{}_unlimited", l.input_name));
        }
        names
    }

    /// `_command` in the measured signal's unit, `_unlimited` in the input's.
    fn signal_units(&self, plant: &Trajectory) -> Vec<String> {
        let mut units = Vec::with_capacity(2 * self.loops.len());
        for l in &self.loops {
            units.push(l.measured.unit(plant));
            units.push(plant.input_units.get(l.input).cloned().unwrap_or_default());
        }
        units
    }

    fn channel_limits(&self) -> Vec<Option<(f64, f64)>> {
        self.loops
            .iter()
            .map(|l| l.pid.output_limit().map(|s| (s.lower(), s.upper())))
            .collect()
    }

    fn reset(&mut self) {
        for l in &mut self.loops {
            l.pid.reset();
        }
    }

    fn sample(&mut self, m: &Measurement<'_>, dt: f64, commands: &mut [f64], signals: &mut [f64]) {
        for (k, (l, c)) in self.loops.iter_mut().zip(commands.iter_mut()).enumerate() {
            let reference = l.command.value(m.t);
            let error = reference - l.measured.read(m);
            let rate = l.rate.map(|r| r.read(m));
            let step = l.pid.update(error, rate, dt);
            *c = step.output;
            if let Some(s) = signals.get_mut(2 * k) {
                *s = reference;
            }
            if let Some(s) = signals.get_mut(2 * k + 1) {
                *s = step.unlimited;
            }
        }
    }
}
