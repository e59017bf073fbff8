//! One sampled closed loop's work at its samples, whatever carries its plant between them: the
//! controller run on the measurement, its commands held, the record of each sample — shared by
//! [`simulate_sampled`](crate::simulate_sampled) (one loop, its own propagator) and the
//! lockstep runs of [`crate::lockstep`] (several loops whose plants are stepped together).

use crate::control::{Controller, Measurement};
use crate::sampled::{SampledOptions, SampledRun};
use gimbalgen_runtime::integrate::{InputFn, check_inputs, check_outputs};
use gimbalgen_runtime::{Events, Model, SimError, Trajectory};

/// A closed loop between its samples: the held commands, the records so far, scratch.
pub(crate) struct SampleLoop<'c, 'e> {
    controller: &'c mut dyn Controller,
    exogenous: &'e InputFn<'e>,
    channels: Vec<usize>,
    limits: Vec<Option<(f64, f64)>>,
    sample_time: f64,
    /// The instants: the samples, then `t_end` when it is not one.
    pub(crate) times: Vec<f64>,
    last_is_sample: bool,
    trajectory: Trajectory,
    u: Vec<f64>,
    held: Vec<f64>,
    signals: Vec<f64>,
    y: Vec<f64>,
    record: Vec<f64>,
}

impl<'c, 'e> SampleLoop<'c, 'e> {
    /// The loop of `plant` closed by `controller` (reset here) with the exogenous inputs
    /// `exogenous`, over `opts`' instants; the inputs before the first sample are set and
    /// `events` started on `x` at `t0`. Fails on a channel that is not an input of the plant.
    pub(crate) fn new<M: Model + ?Sized>(
        plant: &M,
        controller: &'c mut dyn Controller,
        exogenous: &'e InputFn<'e>,
        opts: &SampledOptions,
        x: &mut [f64],
        events: &dyn Events,
    ) -> Result<Self, SimError> {
        let channels = controller.channels().to_vec();
        if let Some(&bad) = channels.iter().find(|&&c| c >= plant.n_inputs()) {
            return Err(SimError::InvalidOption {
                option: "controller channel",
                value: bad.to_string(),
                reason: format!(
                    "model `{}` has {} inputs; a controller may drive only those",
                    plant.name(),
                    plant.n_inputs()
                ),
            });
        }
        let limits = controller.channel_limits();
        controller.reset();
        let (times, last_is_sample) = opts.instants();
        let mut trajectory = Trajectory::new(plant);
        trajectory.t.reserve(times.len());
        trajectory.x.reserve(times.len());
        trajectory.u.reserve(times.len());
        trajectory.y.reserve(times.len());
        trajectory.output_names.extend(controller.signal_names());
        let signal_units = controller.signal_units(&trajectory);
        trajectory.output_units.extend(signal_units);
        let n_signals = trajectory.output_names.len() - plant.n_outputs();
        let mut u = vec![0.0; plant.n_inputs()];
        exogenous(opts.t0, x, &mut u);
        events.start(opts.t0, x, &u);
        Ok(Self {
            held: vec![0.0; channels.len()],
            controller,
            exogenous,
            channels,
            limits,
            sample_time: opts.sample_time,
            times,
            last_is_sample,
            trajectory,
            u,
            signals: vec![0.0; n_signals],
            y: vec![0.0; plant.n_outputs()],
            record: vec![0.0; plant.n_outputs() + n_signals],
        })
    }

    /// Every input at `(t, x)`: the exogenous ones, the controller's channels overwritten by
    /// its held commands.
    pub(crate) fn inputs(&self, t: f64, x: &[f64], u: &mut [f64]) {
        (self.exogenous)(t, x, u);
        for (&c, &h) in self.channels.iter().zip(&self.held) {
            u[c] = h;
        }
    }

    /// The work at instant `k` with the plant at `x`: at a sample the controller runs on the
    /// outputs with the commands held from the last one and `events` start again with its new
    /// commands; then the instant's record. Fails on an input or output that is not finite.
    pub(crate) fn at<M: Model + ?Sized>(
        &mut self,
        plant: &M,
        k: usize,
        x: &mut [f64],
        events: &dyn Events,
    ) -> Result<(), SimError> {
        let t = self.times[k];
        let is_sample = k + 1 < self.times.len() || self.last_is_sample;
        let mut u = std::mem::take(&mut self.u);
        if is_sample {
            self.inputs(t, x, &mut u);
            plant.outputs(t, x, &u, &mut self.y);
            let m = Measurement { t, x, y: &self.y };
            (self.controller).sample(&m, self.sample_time, &mut self.held, &mut self.signals);
        }
        self.inputs(t, x, &mut u);
        if is_sample {
            // the held commands jump here: a hybrid plant's modes are set again for them (a
            // stuck bearing whose new holding torque is past breakaway slides)
            events.start(t, x, &u);
        }
        self.u = u;
        check_inputs(plant, t, &self.u)?;
        plant.outputs(t, x, &self.u, &mut self.y);
        check_outputs(plant, t, &self.y)?;
        self.push(t, x);
        Ok(())
    }

    /// Records an event that stopped the run at `t_stop` with the plant at `x`, the commands
    /// held.
    pub(crate) fn stop<M: Model + ?Sized>(&mut self, plant: &M, t_stop: f64, x: &[f64]) {
        let mut u = std::mem::take(&mut self.u);
        self.inputs(t_stop, x, &mut u);
        self.u = u;
        plant.outputs(t_stop, x, &self.u, &mut self.y);
        self.push(t_stop, x);
    }

    /// The record at `t`: the state `x`, the inputs, the outputs and then the signals.
    fn push(&mut self, t: f64, x: &[f64]) {
        let n = self.y.len();
        self.record[..n].copy_from_slice(&self.y);
        self.record[n..].copy_from_slice(&self.signals);
        self.trajectory.push(t, x, &self.u, &self.record);
    }

    /// The run, with its propagator's work.
    pub(crate) fn finish(
        self,
        rhs_evaluations: usize,
        step_attempts: usize,
        stopped_at: Option<f64>,
    ) -> SampledRun {
        SampledRun {
            trajectory: self.trajectory,
            sample_time: self.sample_time,
            channel_limits: self.channels.into_iter().zip(self.limits).collect(),
            rhs_evaluations,
            step_attempts,
            stopped_at,
        }
    }
}
