//! [`simulate_sampled`]: a plant closed by a sampled [`Controller`] — the controller runs at
//! `t₀ + k·T`, its commands are held between samples (zero-order hold), and the integrator is
//! restarted exactly at every sample instant, so no step straddles a jump of the held input.
//!
//! At each sample `t_k` the loop
//! 1. evaluates the exogenous inputs (disturbances, prescribed motion) at `t_k` and the
//!    outputs `y = h(t_k, x_k, u)` with the commands still held from the last sample;
//! 2. runs the controller on `(t_k, x_k, y)`, which writes the new commands;
//! 3. records `t_k`, `x_k`, the inputs with the new commands, the outputs and the controller's
//!    signals (as the report's listing writes `T, X, U, THETA` before integrating on);
//! 4. integrates to `t_{k+1}` with the new commands held and the exogenous inputs following
//!    their profiles continuously.
//!
//! With Dormand–Prince each interval is a fresh integration from `t_k` (tolerances as asked),
//! whose first step is the step the last interval ended with; with RK4 each interval is cut into
//! equal steps no longer than the one asked for. [`IntervalMethod::Rk4Aligned`] takes a fixed
//! number of RK4 steps per interval with nothing allocated or adapted per interval (see
//! [`crate::aligned`]; no events). A [`LinearPlant`] may instead be stepped exactly
//! ([`IntervalMethod::ExactZoh`], [`simulate_sampled_linear`]): one matrix exponential per
//! sample time, then a matrix–vector product per sample (see [`crate::zoh`]).

use crate::aligned::{AlignedRk4, MAX_STEPS_PER_SAMPLE};
use crate::control::Controller;
use crate::sample_loop::SampleLoop;
use crate::zoh::Zoh;
use gimbalgen_runtime::Model;
use gimbalgen_runtime::Trajectory;
use gimbalgen_runtime::integrate::{
    Dopri5Options, InputFn, RosenbrockOptions, check_start_time, check_state_length,
};
use gimbalgen_runtime::{
    EventOptions, Events, NoEvents, SimError, Span, StiffFailure, integrate_events, invalid_option,
};
use gimbalgen_runtime::{LinearPlant, Method};
use std::time::Instant;

/// Most samples a sampled run may take.
const MAX_SAMPLES: f64 = 1e8;

/// Most memory a sampled run's trajectory may take (1 GiB): unlike `simulate`, which streams,
/// a sampled run keeps its samples for its summary and plots.
const MAX_TRAJECTORY_BYTES: f64 = 1024.0 * 1024.0 * 1024.0;

/// The time span, sample time and integrator of a sampled run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledOptions {
    /// Start time (s): the first sample.
    pub t0: f64,
    /// End time (s), ≥ `t0`. A sample falls on it when the span is a whole number of samples;
    /// otherwise the last interval is shorter and ends in a record without a new sample.
    pub t_end: f64,
    /// The sample time `T` (s), > 0.
    pub sample_time: f64,
    /// How the plant is carried from one sample to the next.
    pub method: IntervalMethod,
    /// The run's limits on integrator work.
    pub budget: Budget,
}

/// How a sampled run carries the plant between samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntervalMethod {
    /// An integrator, restarted at every sample.
    Integrate(Method),
    /// The exact zero-order-hold step of a [`LinearPlant`] with every input held between
    /// samples ([`simulate_sampled_linear`] only; see [`crate::zoh`]).
    ExactZoh,
    /// `steps_per_sample` classical RK4 steps per sample interval, every step on the sample
    /// grid (see [`crate::aligned`]); locates no events.
    Rk4Aligned {
        /// The RK4 steps per interval, 1 to [`MAX_STEPS_PER_SAMPLE`].
        steps_per_sample: usize,
    },
}

impl From<Method> for IntervalMethod {
    fn from(method: Method) -> Self {
        IntervalMethod::Integrate(method)
    }
}

/// Per-run limits on a sampled run's work, over all its intervals.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Budget {
    /// Most integrator step attempts (accepted and rejected) of the run; `None`: no limit but
    /// each interval's adaptive integrator's own.
    pub max_steps: Option<usize>,
    /// Most wall-clock seconds of the run, checked at every step; `None`: no limit.
    pub max_wall_s: Option<f64>,
}

impl Budget {
    /// Fails with [`SimError::InvalidOption`] on a budget of no steps or no positive time.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.max_steps == Some(0) {
            return invalid_option("max_steps", 0.0, "must allow at least one step");
        }
        match self.max_wall_s {
            Some(w) if w.is_nan() || w <= 0.0 => {
                invalid_option("max_wall_s", w, "must be a positive number of seconds")
            }
            _ => Ok(()),
        }
    }
}

impl SampledOptions {
    /// Fails with [`SimError::InvalidOption`] naming the first option out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        check_start_time(self.t0)?;
        if !(self.t_end.is_finite() && self.t_end >= self.t0) {
            return invalid_option(
                "t_end",
                self.t_end,
                "the end time must be finite and not before t0",
            );
        }
        if !(self.sample_time.is_finite() && self.sample_time > 0.0) {
            return invalid_option(
                "sample_time",
                self.sample_time,
                "the sample time must be a positive number of seconds",
            );
        }
        if (self.t_end - self.t0) / self.sample_time > MAX_SAMPLES {
            return invalid_option(
                "sample_time",
                self.sample_time,
                "gives more than 1e8 samples; sample less often or shorten the run",
            );
        }
        self.budget.validate()?;
        let method = match self.method {
            IntervalMethod::ExactZoh => return Ok(()),
            IntervalMethod::Rk4Aligned { steps_per_sample } => {
                return if (1..=MAX_STEPS_PER_SAMPLE).contains(&steps_per_sample) {
                    Ok(())
                } else {
                    invalid_option(
                        "steps_per_sample",
                        steps_per_sample as f64,
                        "must be 1 to 1,000,000 RK4 steps per sample interval",
                    )
                };
            }
            IntervalMethod::Integrate(method) => method,
        };
        match method {
            Method::Rk4 { step } if !(step.is_finite() && step > 0.0) => invalid_option(
                "step",
                step,
                "the RK4 step must be a positive number of seconds",
            ),
            Method::Rk4 { .. } => Ok(()),
            Method::Dopri5 {
                rtol,
                atol,
                max_step,
            } => Dopri5Options::new(rtol, atol)
                .with_max_step(max_step)
                .validate(),
            Method::Rosenbrock {
                rtol,
                atol,
                max_step,
            } => RosenbrockOptions::new(rtol, atol)
                .with_max_step(max_step)
                .validate(),
        }
    }

    /// The sample instants: `t0 + k·T` for `k = 0..=K`, then `t_end` when it is not one of them
    /// (within `1e-9·T`). Returns the instants and whether the last is a sample.
    pub(crate) fn instants(&self) -> (Vec<f64>, bool) {
        let intervals = (self.t_end - self.t0) / self.sample_time;
        let whole = (intervals + 1e-9).floor() as usize;
        let mut times: Vec<f64> = (0..=whole)
            .map(|k| self.t0 + k as f64 * self.sample_time)
            .collect();
        let on_grid = intervals - whole as f64 <= 1e-9;
        if let Some(last) = times.last_mut().filter(|_| on_grid) {
            *last = self.t_end;
        } else {
            times.push(self.t_end);
        }
        (times, on_grid)
    }
}

/// The result of [`simulate_sampled`].
#[derive(Debug, Clone, PartialEq)]
pub struct SampledRun {
    /// One record per sample (and at `t_end`): its outputs are the plant's outputs followed by
    /// the controller's signals.
    pub trajectory: Trajectory,
    /// The sample time (s).
    pub sample_time: f64,
    /// The controller's channels (plant input indices) and their limits.
    pub channel_limits: Vec<(usize, Option<(f64, f64)>)>,
    /// Right-hand-side evaluations of the plant.
    pub rhs_evaluations: usize,
    /// Integrator step attempts, accepted and rejected, over all intervals.
    pub step_attempts: usize,
    /// When an event stopped the run before `t_end` (its last record), if one did.
    pub stopped_at: Option<f64>,
}

/// Simulates `plant` from `x0` closed by `controller`, sampled every `opts.sample_time`.
///
/// `exogenous` writes every input at `(t, x)`; the controller's channels are then overwritten
/// by its held commands. `progress`, when given, is called with the time reached after every
/// interval. The controller is [`reset`](Controller::reset) first. Fails on invalid options, an
/// `x0` of the wrong length, a channel that is not an input of the plant, or a state,
/// derivative, input, output or command that stops being finite, or a used-up
/// [`Budget`].
pub fn simulate_sampled<M: Model + ?Sized>(
    plant: &M,
    controller: &mut dyn Controller,
    x0: &[f64],
    exogenous: &InputFn<'_>,
    opts: &SampledOptions,
    progress: Option<&mut dyn FnMut(f64)>,
) -> Result<SampledRun, SimError> {
    simulate_sampled_events(plant, controller, x0, exogenous, opts, &NoEvents, progress)
}

/// [`simulate_sampled`] with `events` located between the samples (a stop condition, a hybrid
/// plant's mode switches): an event that stops the run ends it with a record at its time.
/// [`Events::start`] runs at `t0`, with the inputs before the first sample, and again at every
/// sample with the new held commands: a hybrid plant's modes must follow its inputs' jumps,
/// which no event function sees cross zero.
///
/// Fails with [`SimError::InvalidOption`] for [`IntervalMethod::ExactZoh`], which needs the
/// plant's matrices ([`simulate_sampled_linear`]), and for [`IntervalMethod::Rk4Aligned`] with
/// events, which its fixed steps do not locate.
pub fn simulate_sampled_events<M: Model + ?Sized>(
    plant: &M,
    controller: &mut dyn Controller,
    x0: &[f64],
    exogenous: &InputFn<'_>,
    opts: &SampledOptions,
    events: &dyn Events,
    progress: Option<&mut dyn FnMut(f64)>,
) -> Result<SampledRun, SimError> {
    let stepper = Propagator::new(plant, opts, events, None)?;
    run_sampled(plant, controller, x0, exogenous, opts, progress, stepper)
}

/// [`simulate_sampled`] of a linear plant, which [`IntervalMethod::ExactZoh`] steps exactly
/// from sample to sample (any other method integrates it as [`simulate_sampled`] does). The
/// exact step needs every input held between samples and fails naming the first that is not.
pub fn simulate_sampled_linear(
    plant: &LinearPlant,
    controller: &mut dyn Controller,
    x0: &[f64],
    exogenous: &InputFn<'_>,
    opts: &SampledOptions,
    progress: Option<&mut dyn FnMut(f64)>,
) -> Result<SampledRun, SimError> {
    let stepper = Propagator::new(plant, opts, &NoEvents, Some(plant))?;
    run_sampled(plant, controller, x0, exogenous, opts, progress, stepper)
}

/// The error of an exact zero-order-hold run asked of what cannot have one.
/// `Ok` when every state of `x` is finite at `t`, else [`SimError::NonFinite`] naming the first
/// one that is not: the check that ends each sample interval of a propagation.
pub(crate) fn finite_state<M: Model + ?Sized>(
    plant: &M,
    t: f64,
    x: &[f64],
) -> Result<(), SimError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(SimError::NonFinite {
            time: t,
            name: plant.state_name(i).to_string(),
            value: x[i],
        }),
        None => Ok(()),
    }
}

fn exact_needs(what: &str) -> SimError {
    SimError::InvalidOption {
        option: "integrator",
        value: "exact_zoh".into(),
        reason: format!("the exact zero-order-hold step needs {what}; use an integrator"),
    }
}

/// Fails on invalid options, an `x0` of the wrong length or a run whose records would take
/// too much memory: the checks before a sampled run of `plant`.
pub(crate) fn check_run<M: Model + ?Sized>(
    plant: &M,
    x0: &[f64],
    opts: &SampledOptions,
) -> Result<(), SimError> {
    opts.validate()?;
    check_state_length(plant, x0)?;
    check_trajectory_size(plant, opts)
}

/// The sampled loop of [`simulate_sampled_events`] with `stepper` (and its events) between the
/// samples.
fn run_sampled<M: Model + ?Sized>(
    plant: &M,
    controller: &mut dyn Controller,
    x0: &[f64],
    exogenous: &InputFn<'_>,
    opts: &SampledOptions,
    mut progress: Option<&mut dyn FnMut(f64)>,
    mut stepper: Propagator<'_>,
) -> Result<SampledRun, SimError> {
    check_run(plant, x0, opts)?;
    let events = stepper.events();
    let mut x = x0.to_vec();
    let mut run = SampleLoop::new(plant, controller, exogenous, opts, &mut x, events)?;
    let mut stopped_at = None;
    for k in 0..run.times.len() {
        run.at(plant, k, &mut x, events)?;
        if let Some(&t_next) = run.times.get(k + 1) {
            let t = run.times[k];
            let closed = |t: f64, x: &[f64], u: &mut [f64]| run.inputs(t, x, u);
            let stop = stepper.advance(plant, (t, t_next), &mut x, &closed)?;
            if let Some(t_stop) = stop {
                // record the stop as the interval's last record, with the commands held
                run.stop(plant, t_stop, &x);
                stopped_at = Some(t_stop);
                break;
            }
            if let Some(p) = progress.as_deref_mut() {
                p(t_next);
            }
        }
    }
    Ok(run.finish(stepper.evaluations(), stepper.attempts(), stopped_at))
}

/// What carries the plant between samples: an integrator with the events it locates, the
/// sample-aligned RK4 steps, or the exact step of a linear plant (neither locates events; they
/// charge their steps, or intervals, to the budget).
enum Propagator<'p> {
    Integrate {
        stepper: IntervalStepper,
        events: &'p dyn Events,
    },
    Aligned {
        rk4: AlignedRk4,
        charge: Charge,
    },
    Exact {
        zoh: Zoh<'p>,
        charge: Charge,
    },
}

/// The budget of a propagator without an integrator's own step control: its steps so far.
pub(crate) struct Charge {
    budget: Budget,
    started: Instant,
    pub(crate) steps: usize,
}

impl Charge {
    pub(crate) fn new(budget: Budget) -> Self {
        Self {
            budget,
            started: Instant::now(),
            steps: 0,
        }
    }

    /// Charges `steps` more at `time`; fails when the budget is used up.
    pub(crate) fn take(&mut self, steps: usize, time: f64) -> Result<(), SimError> {
        self.steps += steps;
        if let Some(max_steps) = self.budget.max_steps.filter(|&n| self.steps > n) {
            return Err(SimError::TooManySteps { max_steps, time });
        }
        match self.budget.max_wall_s {
            Some(max_wall_s) if self.started.elapsed().as_secs_f64() > max_wall_s => {
                Err(SimError::OverTime { max_wall_s, time })
            }
            _ => Ok(()),
        }
    }
}

impl<'p> Propagator<'p> {
    /// The propagator of `opts.method` for `plant` with `events`; `linear` is the plant's
    /// matrices, which only the exact step needs.
    fn new<M: Model + ?Sized>(
        plant: &M,
        opts: &SampledOptions,
        events: &'p dyn Events,
        linear: Option<&'p LinearPlant>,
    ) -> Result<Self, SimError> {
        match (opts.method, linear) {
            (IntervalMethod::Integrate(method), _) => Ok(Propagator::Integrate {
                stepper: IntervalStepper::new(method, opts.budget),
                events,
            }),
            (IntervalMethod::Rk4Aligned { .. }, _) if events.n_events() > 0 => {
                Err(SimError::InvalidOption {
                    option: "integrator",
                    value: "rk4_aligned".into(),
                    reason: "the sample-aligned RK4 steps locate no events (a stop condition, \
                             a hybrid plant's mode switches); use an integrator such as dopri5"
                        .into(),
                })
            }
            (IntervalMethod::Rk4Aligned { steps_per_sample }, _) => Ok(Propagator::Aligned {
                rk4: AlignedRk4::new(steps_per_sample, plant.n_states(), plant.n_inputs()),
                charge: Charge::new(opts.budget),
            }),
            (IntervalMethod::ExactZoh, Some(linear)) => Ok(Propagator::Exact {
                zoh: Zoh::new(linear),
                charge: Charge::new(opts.budget),
            }),
            (IntervalMethod::ExactZoh, None) => Err(exact_needs(
                "a linear plant (a LinearPlant, through simulate_sampled_linear)",
            )),
        }
    }

    /// The events located between samples.
    fn events(&self) -> &'p dyn Events {
        match self {
            Propagator::Integrate { events, .. } => *events,
            Propagator::Aligned { .. } | Propagator::Exact { .. } => &NoEvents,
        }
    }

    /// Carries `x` over `span`; returns the time of an event that stopped the run, if one did
    /// (then `x` is the state there).
    fn advance<M: Model + ?Sized>(
        &mut self,
        plant: &M,
        span: (f64, f64),
        x: &mut Vec<f64>,
        input: &InputFn<'_>,
    ) -> Result<Option<f64>, SimError> {
        match self {
            Propagator::Integrate { stepper, events } => {
                let (next, stop) = stepper.advance(plant, span, x, input, *events)?;
                *x = next;
                Ok(stop)
            }
            Propagator::Aligned { rk4, charge } => {
                charge.take(rk4.steps(), span.0)?;
                rk4.advance(plant, span, x, input)?;
                Ok(None)
            }
            Propagator::Exact { zoh, charge } => {
                charge.take(1, span.0)?;
                zoh.advance(span, x, input)?;
                Ok(None)
            }
        }
    }

    fn evaluations(&self) -> usize {
        match self {
            Propagator::Integrate { stepper, .. } => stepper.evaluations,
            Propagator::Aligned { rk4, .. } => rk4.evaluations,
            Propagator::Exact { .. } => 0,
        }
    }

    fn attempts(&self) -> usize {
        match self {
            Propagator::Integrate { stepper, .. } => stepper.attempts,
            Propagator::Aligned { charge, .. } | Propagator::Exact { charge, .. } => charge.steps,
        }
    }
}

/// Integrates one interval between samples, carrying the adaptive methods' step size across
/// (RK4 keeps its own), and charging every step to the run's budget.
struct IntervalStepper {
    method: Method,
    budget: Budget,
    started: Instant,
    next_step: Option<f64>,
    evaluations: usize,
    attempts: usize,
}

impl IntervalStepper {
    fn new(method: Method, budget: Budget) -> Self {
        Self {
            method,
            budget,
            started: Instant::now(),
            next_step: None,
            evaluations: 0,
            attempts: 0,
        }
    }

    /// The state at `b` from `x` at `a`, with the inputs `input`, or at an event of `events`
    /// that stopped the run, with its time.
    fn advance<M: Model + ?Sized>(
        &mut self,
        plant: &M,
        (a, b): (f64, f64),
        x: &[f64],
        input: &InputFn<'_>,
        events: &dyn Events,
    ) -> Result<(Vec<f64>, Option<f64>), SimError> {
        let initial_step = self.next_step.map(|h| h.min(b - a));
        if events.n_events() > 0 {
            let span = Span {
                t0: a,
                x0: x,
                t_end: b,
                method: self.method,
                initial_step,
            };
            let opts = EventOptions::default();
            let started = self.started;
            let max_wall_s = self.budget.max_wall_s;
            let mut observe = |_: gimbalgen_runtime::Progress<'_>| match max_wall_s {
                Some(max_wall_s) if started.elapsed().as_secs_f64() > max_wall_s => {
                    Err(SimError::OverTime {
                        max_wall_s,
                        time: a,
                    })
                }
                _ => Ok(()),
            };
            let run = integrate_events(plant, input, events, span, &opts, &mut observe)?;
            self.next_step = Some(run.next_step).filter(|h| *h > 0.0);
            self.evaluations += run.stats.rhs_evaluations;
            self.attempts += run.stats.accepted + run.stats.rejected;
            if let Some(max_steps) = self.budget.max_steps.filter(|&n| self.attempts > n) {
                return Err(SimError::TooManySteps {
                    max_steps,
                    time: run.t,
                });
            }
            return Ok((run.x, run.stopped.then_some(run.t)));
        }
        let left = self
            .budget
            .max_steps
            .map(|n| n.saturating_sub(self.attempts));
        let mut stepper = self.method.budgeted_stepper(
            plant,
            (a, x),
            input,
            b,
            initial_step,
            left.map(|n| n.max(1)),
        )?;
        let over = |stepper: &dyn gimbalgen_runtime::Stepper| {
            let time = stepper.t();
            let stats = stepper.stats();
            match (self.budget.max_steps, self.budget.max_wall_s) {
                (Some(max_steps), _)
                    if self.attempts + stats.accepted + stats.rejected >= max_steps =>
                {
                    Some(SimError::TooManySteps { max_steps, time })
                }
                (_, Some(max_wall_s)) if self.started.elapsed().as_secs_f64() > max_wall_s => {
                    Some(SimError::OverTime { max_wall_s, time })
                }
                _ => None,
            }
        };
        while !stepper.is_finished() {
            if let Some(e) = over(stepper.as_ref()) {
                return Err(e);
            }
            let proposed = stepper.next_step_size();
            if let Err(e) = stepper.step() {
                // The interval's integrator ran out of what was left of the run's budget.
                let budget_error = matches!(
                    e,
                    SimError::TooManySteps { .. }
                        | SimError::StiffStepFailed {
                            reason: StiffFailure::TooManySteps { .. },
                            ..
                        }
                );
                return Err(match (budget_error, self.budget.max_steps) {
                    (true, Some(max_steps)) => SimError::TooManySteps {
                        max_steps,
                        time: stepper.t(),
                    },
                    _ => e,
                });
            }
            let (start, end) = stepper.last_step();
            // A last step shortened to land on `b` says little about the next interval: carry
            // the step it was shortened from.
            let shortened = stepper.is_finished() && end - start < proposed;
            self.next_step = Some(if shortened {
                proposed
            } else {
                stepper.next_step_size()
            });
        }
        let stats = stepper.stats();
        self.evaluations += stats.rhs_evaluations;
        self.attempts += stats.accepted + stats.rejected;
        Ok((stepper.x().to_vec(), None))
    }
}

/// Fails when the run's samples of `plant` would take more than [`MAX_TRAJECTORY_BYTES`]: each
/// keeps its time, state, inputs and outputs in three vectors.
fn check_trajectory_size<M: Model + ?Sized>(
    plant: &M,
    opts: &SampledOptions,
) -> Result<(), SimError> {
    let values = 1 + plant.n_states() + plant.n_inputs() + plant.n_outputs();
    let per_sample = (8 * values + 3 * std::mem::size_of::<Vec<f64>>()) as f64;
    let samples = ((opts.t_end - opts.t0) / opts.sample_time).ceil() + 1.0;
    let bytes = samples * per_sample;
    if bytes > MAX_TRAJECTORY_BYTES {
        return invalid_option(
            "sample_time",
            opts.sample_time,
            format!(
                "gives {samples:.0} samples of `{}`, {:.1} GiB kept for the summary and plots \
                 (at most 1 GiB); sample less often or shorten the run (`gimbalgen simulate` \
                 streams a run of any length to its CSV)",
                plant.name(),
                bytes / MAX_TRAJECTORY_BYTES
            ),
        );
    }
    Ok(())
}
