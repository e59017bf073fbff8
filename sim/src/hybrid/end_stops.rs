//! [`EndStops`]: a spec's impact end stops as a hybrid model.
//!
//! An `end_stop` element with a `restitution` gives its coordinate `c` the internal input
//! `c_stop_torque` and the constant outputs `c_stop_lower`, `c_stop_upper` and `c_restitution`.
//! Each coordinate is free, or at rest against its lower or upper stop. Free, the events are the
//! gaps `q − lower` and `upper − q` falling through zero: an impact turns the rate `q̇` into
//! `−e q̇`; a rebound slower than the rest rate (every one, for `e = 0`) leaves the coordinate at
//! rest against the stop instead, held there by the torque `c_stop_torque` that keeps its
//! acceleration zero. At rest, the event is that holding torque reaching zero (the load pulls
//! away from the stop), which frees the coordinate. The adapter counts the time each
//! coordinate spends at rest against a stop ([`StopTime`]).

use std::cell::{Cell, RefCell};

use super::Held;
use super::held::Hold;
use gimbalgen_runtime::{Direction, Events, Model, Response, SimError};

/// Where a coordinate with end stops is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// Between its stops.
    Free,
    /// At rest against its lower stop.
    Lower,
    /// At rest against its upper stop.
    Upper,
}

impl Stop {
    /// The `c_at_stop` output: −1 at the lower stop, +1 at the upper, 0 free.
    fn value(self) -> f64 {
        match self {
            Self::Free => 0.0,
            Self::Lower => -1.0,
            Self::Upper => 1.0,
        }
    }
}

/// One impact: when, on which coordinate (index), and its rate before and after.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Time (s).
    pub t: f64,
    /// The coordinate, in [`end_stop_coordinates`] order.
    pub coordinate: usize,
    /// The rate before the impact.
    pub before: f64,
    /// The rate after it (0 when it came to rest).
    pub after: f64,
}

/// The time one coordinate spent at rest against each of its stops.
#[derive(Debug, Clone, PartialEq)]
pub struct StopTime {
    /// The coordinate.
    pub coordinate: String,
    /// Time at the lower stop (s).
    pub lower: f64,
    /// Time at the upper stop (s).
    pub upper: f64,
}

/// One coordinate's stops: its states, holding input and numbers.
#[derive(Debug, Clone)]
struct Limited {
    coordinate: String,
    at_stop_name: String,
    position: usize,
    hold: Hold,
    limits: [f64; 2],
    restitution: f64,
}

/// A model with its impact end stops run as a hybrid model.
///
/// A [`Model`] with the wrapped model's states, its inputs but the stops' holding torques, and
/// its outputs followed by `c_at_stop` per coordinate (−1 lower, +1 upper, 0 free); and the
/// [`Events`] of the impacts and releases. Build one per thread (modes in [`Cell`]s).
pub struct EndStops<'a, M: Model + ?Sized> {
    model: &'a M,
    limited: Vec<Limited>,
    outer: Vec<usize>,
    modes: Vec<Cell<Stop>>,
    rest_rate: f64,
    /// When each coordinate came to rest at its stop, and the time at each stop before.
    since: Vec<Cell<f64>>,
    times: RefCell<Vec<[f64; 2]>>,
    impacts: RefCell<Vec<Impact>>,
    scratch: RefCell<Scratch>,
}

struct Scratch {
    u: Vec<f64>,
    f0: Vec<f64>,
    holds: Vec<Hold>,
    which: Vec<usize>,
    held: Held,
}

/// The coordinates of a model's impact end stops: those `c` with the input `c_stop_torque`.
pub fn end_stop_coordinates<M: Model + ?Sized>(model: &M) -> Vec<String> {
    (0..model.n_inputs())
        .filter_map(|i| model.input_name(i).strip_suffix("_stop_torque"))
        .map(str::to_string)
        .collect()
}

impl<'a, M: Model + ?Sized> EndStops<'a, M> {
    /// The impact end stops of `model` (see [`end_stop_coordinates`]), every coordinate free
    /// until [`Events::start`]; a rebound slower than `rest_rate` (rad/s, ≥ 0) comes to rest.
    ///
    /// Fails with [`SimError::InvalidOption`] if the model has none, a coordinate `c` lacks the
    /// state `c` or `c_dot` or the outputs of its stops, or the rest rate is negative.
    pub fn new(model: &'a M, rest_rate: f64) -> Result<Self, SimError> {
        let coordinates = end_stop_coordinates(model);
        if coordinates.is_empty() || !(rest_rate >= 0.0 && rest_rate.is_finite()) {
            return Err(SimError::InvalidOption {
                option: if coordinates.is_empty() {
                    "model"
                } else {
                    "rest_rate"
                },
                value: if coordinates.is_empty() {
                    model.name().to_string()
                } else {
                    rest_rate.to_string()
                },
                reason: if coordinates.is_empty() {
                    "has no impact end stops (an input `<coordinate>_stop_torque`): give a \
                     coordinate an `end_stop` force with a `restitution`"
                        .into()
                } else {
                    "the rest rate must be a finite rate >= 0 rad/s".into()
                },
            });
        }
        let names = |n: usize, f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>();
        let states = names(model.n_states(), &|i| model.state_name(i).to_string());
        let inputs = names(model.n_inputs(), &|i| model.input_name(i).to_string());
        let outputs = names(model.n_outputs(), &|i| model.output_name(i).to_string());
        let find = |what: &str, names: &[String], wanted: String| {
            names
                .iter()
                .position(|n| *n == wanted)
                .ok_or_else(|| SimError::InvalidOption {
                    option: "model",
                    value: model.name().to_string(),
                    reason: format!("an end stop needs the {what} `{wanted}`"),
                })
        };
        // The stops' numbers are constant outputs: read them once.
        let x0 = model.initial_state();
        let (u, mut y) = (vec![0.0; model.n_inputs()], vec![0.0; model.n_outputs()]);
        model.outputs(0.0, &x0, &u, &mut y);
        let mut limited = Vec::new();
        for c in coordinates {
            let output = |name: &str| find("output", &outputs, format!("{c}_{name}")).map(|i| y[i]);
            limited.push(Limited {
                position: find("state", &states, c.clone())?,
                hold: Hold {
                    speed: find("state", &states, format!("{c}_dot"))?,
                    input: find("input", &inputs, format!("{c}_stop_torque"))?,
                },
                limits: [output("stop_lower")?, output("stop_upper")?],
                restitution: output("restitution")?,
                at_stop_name: format!("{c}_at_stop"),
                coordinate: c,
            });
        }
        let outer = (0..model.n_inputs())
            .filter(|i| limited.iter().all(|l| l.hold.input != *i))
            .collect();
        let k = limited.len();
        Ok(Self {
            model,
            outer,
            modes: vec![Cell::new(Stop::Free); k],
            rest_rate,
            since: vec![Cell::new(0.0); k],
            times: RefCell::new(vec![[0.0; 2]; k]),
            impacts: RefCell::new(Vec::new()),
            scratch: RefCell::new(Scratch {
                u,
                f0: vec![0.0; model.n_states()],
                holds: Vec::with_capacity(k),
                which: Vec::with_capacity(k),
                held: Held::new(model.n_states()),
            }),
            limited,
        })
    }

    /// Where each coordinate is, in [`end_stop_coordinates`] order.
    pub fn modes(&self) -> Vec<Stop> {
        self.modes.iter().map(Cell::get).collect()
    }

    /// Every impact so far, in time order.
    pub fn impacts(&self) -> Vec<Impact> {
        self.impacts.borrow().clone()
    }

    /// The time each coordinate has spent at rest against its stops up to `t` (a coordinate
    /// at a stop now counts until `t`).
    pub fn time_at_stops(&self, t: f64) -> Vec<StopTime> {
        let times = self.times.borrow();
        self.limited
            .iter()
            .enumerate()
            .map(|(j, l)| {
                let [mut lower, mut upper] = times[j];
                let now = t - self.since[j].get();
                match self.modes[j].get() {
                    Stop::Lower => lower += now,
                    Stop::Upper => upper += now,
                    Stop::Free => {}
                }
                StopTime {
                    coordinate: l.coordinate.clone(),
                    lower,
                    upper,
                }
            })
            .collect()
    }

    /// Fills `s.u` from `u`, and solves the holding torques of the coordinates at a stop into
    /// it, leaving `f(t, x, u)` in `s.f0`.
    fn solve(&self, t: f64, x: &[f64], u: &[f64], s: &mut Scratch) {
        for (&i, &v) in self.outer.iter().zip(u) {
            s.u[i] = v;
        }
        s.holds.clear();
        s.which.clear();
        for (j, l) in self.limited.iter().enumerate() {
            s.u[l.hold.input] = 0.0;
            if self.modes[j].get() != Stop::Free {
                s.holds.push(l.hold);
                s.which.push(j);
            }
        }
        self.model.rhs(t, x, &s.u, &mut s.f0);
        s.held
            .solve(self.model, (t, x), &mut s.u, &mut s.f0, &s.holds);
    }

    fn solved<R>(&self, t: f64, x: &[f64], u: &[f64], f: impl FnOnce(&mut Scratch) -> R) -> R {
        let mut s = self.scratch.borrow_mut();
        self.solve(t, x, u, &mut s);
        f(&mut s)
    }

    /// Sets coordinate `j`'s mode at `t`, keeping its time at the stops.
    fn set(&self, j: usize, mode: Stop, t: f64) {
        let side = match self.modes[j].get() {
            Stop::Lower => Some(0),
            Stop::Upper => Some(1),
            Stop::Free => None,
        };
        if let Some(side) = side {
            self.times.borrow_mut()[j][side] += t - self.since[j].get();
        }
        self.since[j].set(t);
        self.modes[j].set(mode);
    }

    /// Frees each coordinate at a stop whose holding torque pulls it off (the load pulls away).
    fn release(&self, t: f64, x: &[f64], u: &[f64]) {
        let pulls: Vec<usize> = self.solved(t, x, u, |s| {
            s.which
                .iter()
                .zip(&s.held.torques)
                .filter(|&(&j, &h)| match self.modes[j].get() {
                    Stop::Lower => h < 0.0,
                    _ => h > 0.0,
                })
                .map(|(&j, _)| j)
                .collect()
        });
        for j in pulls {
            self.set(j, Stop::Free, t);
        }
    }
}

impl<M: Model + ?Sized> Model for EndStops<'_, M> {
    adapter_model_methods!(limited, at_stop_name, value);
    fn initial_state(&self) -> Vec<f64> {
        self.model.initial_state()
    }
}

impl<M: Model + ?Sized> Events for EndStops<'_, M> {
    /// Two per coordinate: its lower stop, then its upper.
    fn n_events(&self) -> usize {
        2 * self.limited.len()
    }
    fn direction(&self, _: usize) -> Direction {
        Direction::Falling
    }
    fn event_name(&self, i: usize) -> String {
        let side = ["lower", "upper"][i % 2];
        format!("`{}` at its {side} stop", self.limited[i / 2].coordinate)
    }
    /// Free: the gaps to the stops; at a stop: its holding torque, signed to fall as the load
    /// pulls away (and 1 for the other stop).
    fn values(&self, t: f64, x: &[f64], u: &[f64], g: &mut [f64]) {
        let held = self.modes.iter().any(|m| m.get() != Stop::Free);
        let s = &mut *self.scratch.borrow_mut();
        if held {
            self.solve(t, x, u, s);
        }
        for (j, l) in self.limited.iter().enumerate() {
            let q = x[l.position];
            let hold = s.u[l.hold.input];
            let [lower, upper] = match self.modes[j].get() {
                Stop::Free => [q - l.limits[0], l.limits[1] - q],
                Stop::Lower => [hold, 1.0],
                Stop::Upper => [1.0, -hold],
            };
            (g[2 * j], g[2 * j + 1]) = (lower, upper);
        }
    }
    /// A coordinate that starts at or beyond a stop, moving into it, rests there.
    fn start(&self, t: f64, x: &mut [f64], u: &[f64]) {
        for (j, l) in self.limited.iter().enumerate() {
            let (q, v) = (x[l.position], x[l.hold.speed]);
            let [lo, hi] = l.limits;
            let mode = if q <= lo && v <= 0.0 {
                Stop::Lower
            } else if q >= hi && v >= 0.0 {
                Stop::Upper
            } else {
                Stop::Free
            };
            if mode != Stop::Free {
                x[l.position] = if mode == Stop::Lower { lo } else { hi };
                x[l.hold.speed] = 0.0;
            }
            // counts the time at a stop so far when a run re-sets the modes (at a sample)
            self.set(j, mode, t);
        }
        self.release(t, x, u);
    }
    /// An impact reverses the rate times the restitution, or comes to rest; a release frees.
    fn handle(&self, fired: &[usize], t: f64, x: &mut [f64], u: &[f64]) -> Response {
        for &i in fired {
            let (j, side) = (i / 2, i % 2);
            let l = &self.limited[j];
            if self.modes[j].get() != Stop::Free {
                self.set(j, Stop::Free, t);
                continue;
            }
            let before = x[l.hold.speed];
            let mut after = -l.restitution * before;
            x[l.position] = l.limits[side];
            if after.abs() <= self.rest_rate {
                after = 0.0;
                self.set(j, [Stop::Lower, Stop::Upper][side], t);
            }
            x[l.hold.speed] = after;
            self.impacts.borrow_mut().push(Impact {
                t,
                coordinate: j,
                before,
                after,
            });
        }
        self.release(t, x, u);
        Response::Continue
    }
}
