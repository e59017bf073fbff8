//! Runs with events: [`integrate_events`] integrates with any [`Method`] and restarts the
//! integration at every located event after the [`Events`]' handler has run (a new stepper at
//! the event, whose first step is the one the last stepper would have tried next), and
//! [`simulate_events`] makes a [`Trajectory`] of it, reporting which events fired and when.

use crate::error::SimError;
use crate::events::{EventOptions, Events, Fired, Hit, Locator, Response};
use crate::integrate::{InputFn, StepStats, Stepper, check_inputs, check_state_length};
use crate::model::Model;
use crate::sample_grid::SampleGrid;
use crate::simulate::{Method, Recorder, SimOptions};
use crate::trajectory::Trajectory;

/// The stretch [`integrate_events`] integrates: from `(t0, x0)` to `t_end` with `method`,
/// trying `initial_step` first when given.
#[derive(Debug, Clone, Copy)]
pub struct Span<'a> {
    /// Start time (s).
    pub t0: f64,
    /// Start state.
    pub x0: &'a [f64],
    /// End time (s), ≥ `t0`.
    pub t_end: f64,
    /// The integrator.
    pub method: Method,
    /// First step of the adaptive methods; `None` chooses it.
    pub initial_step: Option<f64>,
}

/// What [`integrate_events`] shows its observer as it goes.
pub enum Progress<'s> {
    /// An accepted step, valid up to `upto`: its end, or the event time that cuts it.
    Step(&'s dyn Stepper, f64),
    /// An event instant, with the state after the handler ran.
    Event(f64, &'s [f64]),
}

/// Where [`integrate_events`] ended.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRun {
    /// The time reached: `t_end`, or the event that stopped the run.
    pub t: f64,
    /// The state there.
    pub x: Vec<f64>,
    /// The event instants, in time order.
    pub fired: Vec<Fired>,
    /// Whether an event stopped the run ([`Response::Stop`]).
    pub stopped: bool,
    /// The steppers' counters, summed over the restarts.
    pub stats: StepStats,
    /// The step the last stepper would have tried next.
    pub next_step: f64,
}

/// Integrates `model` over `span` driven by `input`, locating `events` in every step and
/// restarting at each after [`Events::handle`]; `observe` sees every step and event.
///
/// The caller runs [`Events::start`] first (a run split into several spans starts once).
/// Fails as the steppers do, when `observe` fails, on invalid `opts`, or when more than
/// `opts.max_events` events fire.
pub fn integrate_events<'a, M: Model + ?Sized>(
    model: &'a M,
    input: &'a InputFn<'a>,
    events: &'a dyn Events,
    span: Span<'_>,
    opts: &EventOptions,
    observe: &mut dyn FnMut(Progress<'_>) -> Result<(), SimError>,
) -> Result<EventRun, SimError> {
    opts.validate()?;
    let mut locator = Locator::new(model, input, events, *opts);
    let (mut t, mut x) = (span.t0, span.x0.to_vec());
    let (mut h0, mut stats, mut fired) = (span.initial_step, StepStats::default(), Vec::new());
    loop {
        let mut stepper = span.method.stepper(model, t, &x, input, span.t_end, h0)?;
        let mut g = std::mem::take(&mut locator.g_start);
        locator.values_at(t, &x, &mut g);
        locator.g_start = g;
        let hit = loop {
            if stepper.is_finished() {
                break None;
            }
            stepper.step()?;
            if let Some(hit) = locator.search(&*stepper)? {
                break Some(hit);
            }
            observe(Progress::Step(&*stepper, stepper.t()))?;
        };
        add(&mut stats, stepper.stats());
        let next_step = stepper.next_step_size();
        h0 = Some(next_step).filter(|h| *h > 0.0);
        let Some(Hit {
            t: t_event,
            x: x_event,
            events: which,
        }) = hit
        else {
            let (t, x) = (stepper.t(), stepper.x().to_vec());
            return Ok(EventRun {
                t,
                x,
                fired,
                stopped: false,
                stats,
                next_step,
            });
        };
        observe(Progress::Step(&*stepper, t_event))?;
        (t, x) = (t_event, x_event);
        let u = locator.input_at(t, &x).to_vec();
        let response = events.handle(&which, t, &mut x, &u);
        observe(Progress::Event(t, &x))?;
        fired.push(Fired { t, events: which });
        if fired.len() > opts.max_events {
            let names: Vec<String> = fired[fired.len() - 1]
                .events
                .iter()
                .map(|&i| events.event_name(i))
                .collect();
            return Err(SimError::InvalidOption {
                option: "max_events",
                value: opts.max_events.to_string(),
                reason: format!(
                    "more events fired by t = {t} s (the last: {}); a mode that switches \
                     without end (chattering, a bouncing ball coming to rest) needs a coarser \
                     model or a higher limit",
                    names.join(", ")
                ),
            });
        }
        if response == Response::Stop || t >= span.t_end {
            return Ok(EventRun {
                t,
                x,
                fired,
                stopped: response == Response::Stop,
                stats,
                next_step,
            });
        }
    }
}

/// Adds one stepper's counters to a run's.
fn add(total: &mut StepStats, s: StepStats) {
    total.accepted += s.accepted;
    total.rejected += s.rejected;
    total.rhs_evaluations += s.rhs_evaluations;
    total.jacobian_evaluations += s.jacobian_evaluations;
    total.factorizations += s.factorizations;
}

/// A simulated trajectory with its events.
#[derive(Debug, Clone, PartialEq)]
pub struct EventTrajectory {
    /// The samples. Without an output interval: the start, every step's end and every event
    /// instant (the state after its handler); with one, the grid up to the end or the stop
    /// (and the stop itself).
    pub trajectory: Trajectory,
    /// The event instants, in time order.
    pub fired: Vec<Fired>,
    /// Whether an event stopped the run before `t_end`.
    pub stopped: bool,
    /// The steppers' counters, summed over the restarts.
    pub stats: StepStats,
}

/// [`simulate`](crate::simulate()) with events: runs [`Events::start`] at `(t0, x0)`, then
/// [`integrate_events`] to `opts.t_end` (or an event that stops the run).
///
/// Samples come from each step's continuous extension (RK4 too, which here does not shorten
/// its step to land on the grid). Fails as [`simulate`](crate::simulate()) and
/// [`integrate_events`] do.
pub fn simulate_events<M: Model + ?Sized>(
    model: &M,
    x0: &[f64],
    input: &InputFn<'_>,
    opts: &SimOptions,
    events: &dyn Events,
    event_opts: &EventOptions,
) -> Result<EventTrajectory, SimError> {
    opts.validate()?;
    check_state_length(model, x0)?;
    let mut x = x0.to_vec();
    let mut u = vec![0.0; model.n_inputs()];
    input(opts.t0, &x, &mut u);
    check_inputs(model, opts.t0, &u)?;
    events.start(opts.t0, &mut x, &u);
    let mut rec = Recorder::new(model, input);
    rec.record(opts.t0, &x)?;
    let grid = opts
        .output_interval
        .map(|dt| SampleGrid::new(opts.t0, dt, opts.t_end));
    let mut j = 1;
    let mut buf = vec![0.0; x.len()];
    let mut observe = |p: Progress<'_>| -> Result<(), SimError> {
        match (p, grid) {
            (Progress::Step(s, upto), None) if upto == s.t() => rec.record(upto, s.x()),
            (Progress::Step(..), None) => Ok(()),
            (Progress::Event(t, x), None) => rec.record(t, x),
            (Progress::Step(s, upto), Some(grid)) => {
                while j < grid.len() && grid.time(j) <= upto {
                    s.interpolate(grid.time(j), &mut buf)?;
                    rec.record(grid.time(j), &buf)?;
                    j += 1;
                }
                Ok(())
            }
            (Progress::Event(..), Some(_)) => Ok(()),
        }
    };
    let span = Span {
        t0: opts.t0,
        x0: &x,
        t_end: opts.t_end,
        method: opts.method,
        initial_step: None,
    };
    let run = integrate_events(model, input, events, span, event_opts, &mut observe)?;
    if run.stopped && rec.trajectory.final_time() < Some(run.t) {
        rec.record(run.t, &run.x)?;
    }
    Ok(EventTrajectory {
        trajectory: rec.trajectory,
        fired: run.fired,
        stopped: run.stopped,
        stats: run.stats,
    })
}
