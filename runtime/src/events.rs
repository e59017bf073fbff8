//! Event location: event functions `gᵢ(t, x, u) = 0` crossed in a [`Direction`] ([`Events`]),
//! found within any integrator's last step by its continuous extension — Dormand–Prince's
//! order-4 dense output, Rosenbrock's order-3 interpolant, RK4's cubic Hermite interpolant —
//! and located to a time tolerance ([`EventOptions`]) by the Illinois variant of regula falsi.
//!
//! After each accepted step the event functions are evaluated at `checks_per_step` points of
//! the step's continuous extension, so a function that the extension shows crossing zero and
//! back within one step is still caught. The first crossing's time `t*` is the end of the
//! last bracket, within the tolerance after the root: the event functions there are on the far
//! side of zero (`g ≥ 0` after a rising crossing), so a restart at `t*` does not fire again.
//! [`integrate_events`](crate::integrate_events) restarts the integration there after
//! [`Events::handle`] has had its say.

use crate::error::{SimError, invalid_option};
use crate::integrate::{InputFn, Stepper};
use crate::model::Model;

/// Which zero crossings of an event function fire.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// Whether going from `a` to `b` crosses zero this way (a start exactly at zero does not).
    pub fn crossed(self, a: f64, b: f64) -> bool {
        let rising = a < 0.0 && b >= 0.0;
        let falling = a > 0.0 && b <= 0.0;
        match self {
            Self::Rising => rising,
            Self::Falling => falling,
            Self::Either => rising || falling,
        }
    }
}

/// What a run does after an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    /// Restart the integration at the event (with the state as the handler left it).
    Continue,
    /// End the run at the event.
    Stop,
}

/// Event functions and what happens when they fire: a hybrid model's mode switches (a friction
/// that sticks, an end stop that is hit), or a condition that ends a run.
///
/// Methods take `&self`: a hybrid model keeps its mode in interior mutability, so that it can be
/// both the [`Model`] an integrator steps and the events its driver handles.
pub trait Events {
    /// Number of event functions.
    fn n_events(&self) -> usize;
    /// The crossings of event `i` that fire.
    fn direction(&self, i: usize) -> Direction;
    /// What event `i` is, for reports (`theta_P sticks`).
    fn event_name(&self, i: usize) -> String;
    /// Writes `gᵢ(t, x, u)` for every event into `g`; `u` is the input the model sees at
    /// `(t, x)`.
    fn values(&self, t: f64, x: &[f64], u: &[f64], g: &mut [f64]);
    /// Sets the modes at the start of a run at `(t, x)` (and may adjust `x` to them, as a
    /// stuck rate to exactly zero). The default does nothing.
    fn start(&self, t: f64, x: &mut [f64], u: &[f64]) {
        let _ = (t, x, u);
    }
    /// The events `fired` (indices, at least one) crossed at `(t, x)`: switches modes, may
    /// change `x` (an impact's velocity jump), and says whether the run goes on.
    fn handle(&self, fired: &[usize], t: f64, x: &mut [f64], u: &[f64]) -> Response;
}

/// No events: a run with them is a plain run.
pub struct NoEvents;

impl Events for NoEvents {
    fn n_events(&self) -> usize {
        0
    }
    fn direction(&self, _: usize) -> Direction {
        Direction::Either
    }
    fn event_name(&self, _: usize) -> String {
        String::new()
    }
    fn values(&self, _: f64, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn handle(&self, _: &[usize], _: f64, _: &mut [f64], _: &[f64]) -> Response {
        Response::Continue
    }
}

/// Two sets of events as one: `first`'s, then `second`'s.
pub struct Chain<'a>(pub &'a dyn Events, pub &'a dyn Events);

impl Chain<'_> {
    /// Which set event `i` is in, and its index there.
    fn split(&self, i: usize) -> (&dyn Events, usize) {
        let n = self.0.n_events();
        if i < n { (self.0, i) } else { (self.1, i - n) }
    }
}

impl Events for Chain<'_> {
    fn n_events(&self) -> usize {
        self.0.n_events() + self.1.n_events()
    }
    fn direction(&self, i: usize) -> Direction {
        let (e, i) = self.split(i);
        e.direction(i)
    }
    fn event_name(&self, i: usize) -> String {
        let (e, i) = self.split(i);
        e.event_name(i)
    }
    fn values(&self, t: f64, x: &[f64], u: &[f64], g: &mut [f64]) {
        let (a, b) = g.split_at_mut(self.0.n_events());
        self.0.values(t, x, u, a);
        self.1.values(t, x, u, b);
    }
    fn start(&self, t: f64, x: &mut [f64], u: &[f64]) {
        self.0.start(t, x, u);
        self.1.start(t, x, u);
    }
    fn handle(&self, fired: &[usize], t: f64, x: &mut [f64], u: &[f64]) -> Response {
        let n = self.0.n_events();
        let (a, b): (Vec<usize>, Vec<usize>) = fired.iter().partition(|&&i| i < n);
        let b: Vec<usize> = b.iter().map(|i| i - n).collect();
        let mut response = Response::Continue;
        for (e, f) in [(self.0, a), (self.1, b)] {
            if !f.is_empty() && e.handle(&f, t, x, u) == Response::Stop {
                response = Response::Stop;
            }
        }
        response
    }
}

/// How events are looked for and located.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventOptions {
    /// An event's time is located within this many seconds (or four rounding units of the
    /// time, when that is more), > 0.
    pub time_tolerance: f64,
    /// Points of each step's continuous extension (its end included) at which the event
    /// functions are evaluated, ≥ 1: more catch narrower double crossings within one step.
    pub checks_per_step: usize,
    /// Most events a run may fire, ≥ 1: a mode that switches without end is an error, not a
    /// hang.
    pub max_events: usize,
}

impl Default for EventOptions {
    /// Times to 1e-12 s, 4 checks per step, at most 100,000 events.
    fn default() -> Self {
        Self {
            time_tolerance: 1e-12,
            checks_per_step: 4,
            max_events: 100_000,
        }
    }
}

impl EventOptions {
    /// Fails with [`SimError::InvalidOption`] naming the first option out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.time_tolerance.is_finite() && self.time_tolerance > 0.0) {
            return invalid_option("time_tolerance", self.time_tolerance, "must be > 0 s");
        }
        if self.checks_per_step == 0 {
            return invalid_option("checks_per_step", 0.0, "must be at least 1");
        }
        if self.max_events == 0 {
            return invalid_option("max_events", 0.0, "must allow at least one event");
        }
        Ok(())
    }
}

/// An event instant of a run: when, and which events fired there.
#[derive(Debug, Clone, PartialEq)]
pub struct Fired {
    /// The event time (s).
    pub t: f64,
    /// The events that fired, by index.
    pub events: Vec<usize>,
}

/// A located event instant: its time, the state there, and the events crossed by then.
pub(crate) struct Hit {
    pub(crate) t: f64,
    pub(crate) x: Vec<f64>,
    pub(crate) events: Vec<usize>,
}

/// Evaluates the event functions along a stepper's last step.
pub(crate) struct Locator<'a> {
    input: &'a InputFn<'a>,
    events: &'a dyn Events,
    opts: EventOptions,
    x: Vec<f64>,
    u: Vec<f64>,
    /// The event functions at the start of the step to search, and scratch for two more.
    pub(crate) g_start: Vec<f64>,
    g_lo: Vec<f64>,
    g_hi: Vec<f64>,
}

impl<'a> Locator<'a> {
    /// A locator for a model with `model`'s numbers of states and inputs.
    pub(crate) fn new<M: Model + ?Sized>(
        model: &M,
        input: &'a InputFn<'a>,
        events: &'a dyn Events,
        opts: EventOptions,
    ) -> Self {
        let n = events.n_events();
        Self {
            input,
            events,
            opts,
            x: vec![0.0; model.n_states()],
            u: vec![0.0; model.n_inputs()],
            g_start: vec![0.0; n],
            g_lo: vec![0.0; n],
            g_hi: vec![0.0; n],
        }
    }

    /// The events' values at `(t, x)` into `g`.
    pub(crate) fn values_at(&mut self, t: f64, x: &[f64], g: &mut [f64]) {
        (self.input)(t, x, &mut self.u);
        self.events.values(t, x, &self.u, g);
    }

    /// The input at `(t, x)`, for a handler.
    pub(crate) fn input_at(&mut self, t: f64, x: &[f64]) -> &[f64] {
        (self.input)(t, x, &mut self.u);
        &self.u
    }

    /// Events at `t` in the stepper's last step, into `g` (the state goes to `self.x`).
    fn eval(&mut self, stepper: &dyn Stepper, t: f64, g: &mut [f64]) -> Result<(), SimError> {
        let mut x = std::mem::take(&mut self.x);
        stepper.interpolate(t, &mut x)?;
        self.values_at(t, &x, g);
        self.x = x;
        Ok(())
    }

    /// Searches the stepper's last step, whose start's event values are `g_start`: the first
    /// event instant in it with the state there, or `None` (then `g_start` holds the values at
    /// the step's end, for the next step).
    pub(crate) fn search(&mut self, stepper: &dyn Stepper) -> Result<Option<Hit>, SimError> {
        if self.g_start.is_empty() {
            return Ok(None);
        }
        let (a, b) = stepper.last_step();
        let m = self.opts.checks_per_step;
        let mut g_lo = std::mem::take(&mut self.g_lo);
        let mut g_hi = std::mem::take(&mut self.g_hi);
        g_lo.copy_from_slice(&self.g_start);
        let mut t_lo = a;
        let mut found = None;
        for j in 1..=m {
            let t_hi = if j == m {
                b
            } else {
                a + (b - a) * (j as f64 / m as f64)
            };
            self.eval(stepper, t_hi, &mut g_hi)?;
            let crossed = |i: usize| self.events.direction(i).crossed(g_lo[i], g_hi[i]);
            if (0..g_lo.len()).any(crossed) {
                found = Some(self.locate(stepper, (t_lo, &g_lo), (t_hi, &g_hi))?);
                break;
            }
            std::mem::swap(&mut g_lo, &mut g_hi);
            t_lo = t_hi;
        }
        if found.is_none() {
            self.g_start.copy_from_slice(&g_lo);
        }
        (self.g_lo, self.g_hi) = (g_lo, g_hi);
        Ok(found)
    }

    /// The earliest root among the events crossed from `lo` to `hi`, and every event crossed by
    /// then.
    fn locate(
        &mut self,
        stepper: &dyn Stepper,
        (t_lo, g_lo): (f64, &[f64]),
        (t_hi, g_hi): (f64, &[f64]),
    ) -> Result<Hit, SimError> {
        let mut t_event = t_hi;
        let mut g = vec![0.0; g_lo.len()];
        for i in 0..g_lo.len() {
            let direction = self.events.direction(i);
            if !direction.crossed(g_lo[i], g_hi[i]) {
                continue;
            }
            let mut gb = g_hi[i];
            if t_event < t_hi {
                // an earlier event's root: is this one crossed by then too?
                self.eval(stepper, t_event, &mut g)?;
                if !direction.crossed(g_lo[i], g[i]) {
                    continue;
                }
                gb = g[i];
            }
            t_event = self.root(stepper, i, (t_lo, g_lo[i]), (t_event, gb), &mut g)?;
        }
        self.eval(stepper, t_event, &mut g)?;
        let events = (0..g.len())
            .filter(|&i| self.events.direction(i).crossed(g_lo[i], g[i]))
            .collect();
        Ok(Hit {
            t: t_event,
            x: self.x.clone(),
            events,
        })
    }

    /// The end of a bracket of event `i`'s root no longer than the tolerance, by Illinois,
    /// from the bracket `(a, b)` whose ends are on either side.
    fn root(
        &mut self,
        stepper: &dyn Stepper,
        i: usize,
        (mut a, mut ga): (f64, f64),
        (mut b, mut gb): (f64, f64),
        g: &mut [f64],
    ) -> Result<f64, SimError> {
        let before = ga;
        let after = |v: f64| if before < 0.0 { v >= 0.0 } else { v <= 0.0 };
        let mut side = 0i8;
        for _ in 0..200 {
            let tol = self.opts.time_tolerance.max(4.0 * f64::EPSILON * b.abs());
            if b - a <= tol {
                break;
            }
            let mut t = b - gb * (b - a) / (gb - ga);
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            // Keep the bracket shrinking past the tolerance near a flat root.
            t = t.clamp(a + 0.5 * tol, b - 0.5 * tol);
            self.eval(stepper, t, g)?;
            if after(g[i]) {
                (b, gb) = (t, g[i]);
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                (a, ga) = (t, g[i]);
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
        }
        Ok(b)
    }
}
