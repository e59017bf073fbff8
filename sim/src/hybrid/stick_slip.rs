//! [`StickSlip`]: exact stick–slip Coulomb friction on a model's bearings, as a hybrid model.
//!
//! A spec's `stick_slip` friction element gives its coordinate `c` two internal inputs and an
//! output: the sliding direction `c_slip` (+1, −1, or 0 while stuck), the holding torque
//! `c_stick_torque`, and the breakaway (static) torque `c_breakaway`. The generated friction
//! torque is `c_stick_torque − c_slip·(kinetic + Stribeck drop) − viscous·ċ`, so the model's
//! right-hand side is affine in the holding torques. This adapter drives those inputs from a
//! mode per bearing — stuck, sliding forward, sliding backward — and hides them.
//!
//! While bearings are stuck their rates are exactly zero, and their holding torques are what
//! keeps their accelerations at zero: with `a(h) = a₀ + B h` over the stuck speeds (`B` from
//! one extra right-hand side per stuck bearing, exact since `a` is affine in `h`), `h` solves
//! `B h = −a₀`. Mode changes are events ([`Events`]): a sliding bearing's rate reaching zero
//! (it sticks if its holding torque is within breakaway, else it reverses), a stuck bearing's
//! holding torque reaching its breakaway torque (it slides the way the load pushes).
//!
//! The Jacobian while stuck is the model's with the holding torques' response projected out,
//! `(I − B_h (S B_h)⁻¹ S)·∂f/∂x` (`S` picks the stuck speeds), exact but for the change of
//! `B_h` with the state; the input Jacobian is projected the same way, exactly.

use std::cell::{Cell, RefCell};

use super::Held;
use super::held::{Hold, solve_in_place};
use gimbalgen_runtime::{Direction, Events, Model, Response, SimError};

/// A bearing's mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Rate held at zero by a holding torque within the breakaway torque.
    Stuck,
    /// Sliding at a positive rate.
    Forward,
    /// Sliding at a negative rate.
    Backward,
}

impl Mode {
    /// The `c_slip` input: the sliding direction, 0 while stuck.
    pub fn slip(self) -> f64 {
        match self {
            Self::Stuck => 0.0,
            Self::Forward => 1.0,
            Self::Backward => -1.0,
        }
    }
}

/// One friction element: its coordinate, speed state, inputs and breakaway output.
#[derive(Debug, Clone)]
struct Bearing {
    coordinate: String,
    mode_name: String,
    speed: usize,
    slip: usize,
    hold: usize,
    breakaway: usize,
}

/// A model with its stick–slip friction elements run as exact hybrid friction.
///
/// A [`Model`] with the wrapped model's states, its inputs but the friction's, and its outputs
/// followed by each bearing's mode (`c_mode`: 0 stuck, ±1 sliding); and the [`Events`] that
/// switch the modes, for [`simulate_events`](gimbalgen_runtime::simulate_events) or
/// [`integrate_events`](gimbalgen_runtime::integrate_events). Buffers sit behind a [`RefCell`] and modes
/// in [`Cell`]s: build one per thread.
pub struct StickSlip<'a, M: Model + ?Sized> {
    model: &'a M,
    bearings: Vec<Bearing>,
    /// The wrapped model's input of each of this one's.
    outer: Vec<usize>,
    modes: Vec<Cell<Mode>>,
    scratch: RefCell<Scratch>,
}

/// The buffers of one evaluation.
struct Scratch {
    /// The wrapped model's input.
    u: Vec<f64>,
    f0: Vec<f64>,
    y: Vec<f64>,
    /// The stuck bearings, and what holds them.
    stuck: Vec<usize>,
    holds: Vec<Hold>,
    held: Held,
    /// The wrapped model's `∂f/∂u`.
    b: Vec<f64>,
}

/// The coordinates of a model's stick–slip friction elements: those `c` with inputs `c_slip`
/// and `c_stick_torque`.
pub fn stick_slip_coordinates<M: Model + ?Sized>(model: &M) -> Vec<String> {
    let inputs: Vec<&str> = (0..model.n_inputs()).map(|i| model.input_name(i)).collect();
    inputs
        .iter()
        .filter_map(|n| n.strip_suffix("_slip"))
        .filter(|c| inputs.contains(&format!("{c}_stick_torque").as_str()))
        .map(str::to_string)
        .collect()
}

impl<'a, M: Model + ?Sized> StickSlip<'a, M> {
    /// The hybrid friction of every stick–slip element of `model` (see
    /// [`stick_slip_coordinates`]), all modes from [`Events::start`] on.
    ///
    /// Fails with [`SimError::InvalidOption`] if the model has none, or a coordinate `c` lacks
    /// the output `c_breakaway` or the state `c_dot`.
    pub fn new(model: &'a M) -> Result<Self, SimError> {
        let coordinates = stick_slip_coordinates(model);
        let (n, m, p) = (model.n_states(), model.n_inputs(), model.n_outputs());
        let states: Vec<&str> = (0..n).map(|i| model.state_name(i)).collect();
        let inputs: Vec<&str> = (0..m).map(|i| model.input_name(i)).collect();
        let outputs: Vec<&str> = (0..p).map(|i| model.output_name(i)).collect();
        let find = |what: &str, names: &[&str], wanted: String| {
            names
                .iter()
                .position(|name| *name == wanted)
                .ok_or_else(|| SimError::InvalidOption {
                    option: "model",
                    value: model.name().to_string(),
                    reason: format!("a stick–slip friction needs the {what} `{wanted}`"),
                })
        };
        if coordinates.is_empty() {
            return Err(SimError::InvalidOption {
                option: "model",
                value: model.name().to_string(),
                reason: "has no stick–slip friction (inputs `<coordinate>_slip` and \
                         `<coordinate>_stick_torque`): give a coordinate a `stick_slip` force"
                    .into(),
            });
        }
        let mut bearings = Vec::new();
        for c in coordinates {
            bearings.push(Bearing {
                speed: find("state", &states, format!("{c}_dot"))?,
                slip: find("input", &inputs, format!("{c}_slip"))?,
                hold: find("input", &inputs, format!("{c}_stick_torque"))?,
                breakaway: find("output", &outputs, format!("{c}_breakaway"))?,
                mode_name: format!("{c}_mode"),
                coordinate: c,
            });
        }
        let internal: Vec<usize> = bearings.iter().flat_map(|b| [b.slip, b.hold]).collect();
        let outer = (0..m).filter(|i| !internal.contains(i)).collect();
        let k = bearings.len();
        Ok(Self {
            model,
            outer,
            modes: vec![Cell::new(Mode::Stuck); k],
            bearings,
            scratch: RefCell::new(Scratch {
                u: vec![0.0; m],
                f0: vec![0.0; n],
                y: vec![0.0; p],
                stuck: Vec::with_capacity(k),
                holds: Vec::with_capacity(k),
                held: Held::new(n),
                b: vec![0.0; n * m],
            }),
        })
    }

    /// The current mode of each bearing, in [`stick_slip_coordinates`] order.
    pub fn modes(&self) -> Vec<Mode> {
        self.modes.iter().map(Cell::get).collect()
    }

    /// The bearings' coordinates.
    pub fn coordinates(&self) -> impl Iterator<Item = &str> {
        self.bearings.iter().map(|b| b.coordinate.as_str())
    }

    /// The wrapped model.
    pub fn model(&self) -> &'a M {
        self.model
    }

    /// Fills `s.u` from `u` and the modes, solves the stuck bearings' holding torques into it,
    /// and leaves `f(t, x, u)` in `s.f0` with the stuck speeds' rates exactly zero.
    fn solve(&self, t: f64, x: &[f64], u: &[f64], s: &mut Scratch) {
        for (&i, &v) in self.outer.iter().zip(u) {
            s.u[i] = v;
        }
        s.stuck.clear();
        for (j, b) in self.bearings.iter().enumerate() {
            let mode = self.modes[j].get();
            s.u[b.slip] = mode.slip();
            s.u[b.hold] = 0.0;
            if mode == Mode::Stuck {
                s.stuck.push(j);
            }
        }
        self.model.rhs(t, x, &s.u, &mut s.f0);
        s.holds.clear();
        s.holds.extend(s.stuck.iter().map(|&j| Hold {
            speed: self.bearings[j].speed,
            input: self.bearings[j].hold,
        }));
        s.held
            .solve(self.model, (t, x), &mut s.u, &mut s.f0, &s.holds);
    }

    /// Runs `f` on the buffers after [`solve`](Self::solve) at `(t, x, u)`.
    fn solved<R>(&self, t: f64, x: &[f64], u: &[f64], f: impl FnOnce(&mut Scratch) -> R) -> R {
        let mut s = self.scratch.borrow_mut();
        self.solve(t, x, u, &mut s);
        f(&mut s)
    }

    /// Each stuck bearing's holding torque against its breakaway: releases, one at a time,
    /// the stuck bearing that exceeds it by the most, sliding the way its load pushes, until
    /// every stuck bearing holds.
    fn settle(&self, t: f64, x: &[f64], u: &[f64]) {
        for _ in 0..self.bearings.len() {
            let worst = self.solved(t, x, u, |s| {
                self.model.outputs(t, x, &s.u, &mut s.y);
                let mut worst: Option<(usize, f64)> = None;
                for &j in &s.stuck {
                    let b = &self.bearings[j];
                    let excess = s.u[b.hold].abs() - s.y[b.breakaway];
                    if excess > 0.0 && worst.is_none_or(|(_, e)| excess > e) {
                        worst = Some((j, excess));
                    }
                }
                worst.map(|(j, _)| (j, s.u[self.bearings[j].hold]))
            });
            let Some((j, hold)) = worst else { return };
            // a positive holding torque holds against a load that pushes backward
            let mode = if hold > 0.0 {
                Mode::Backward
            } else {
                Mode::Forward
            };
            self.modes[j].set(mode);
        }
    }

    /// Projects the stuck bearings' holding-torque response out of the columns of `m`
    /// (`n × cols`, row-major), with `B_h` the columns of the wrapped model's `∂f/∂u` in `s.b`.
    fn project(&self, s: &Scratch, m: &mut [f64], cols: usize) {
        let (n, n_in) = (self.model.n_states(), self.model.n_inputs());
        let bh = |i: usize, c: usize| s.b[i * n_in + self.bearings[s.stuck[c]].hold];
        let k = s.stuck.len();
        let mut e = vec![0.0; k * k];
        for (r, &j) in s.stuck.iter().enumerate() {
            for c in 0..k {
                e[r * k + c] = bh(self.bearings[j].speed, c);
            }
        }
        let mut w = vec![0.0; k];
        for col in 0..cols {
            for (r, &j) in s.stuck.iter().enumerate() {
                w[r] = m[self.bearings[j].speed * cols + col];
            }
            if !solve_in_place(&mut e.clone(), &mut w) {
                return;
            }
            for i in 0..n {
                let delta: f64 = (0..k).map(|c| bh(i, c) * w[c]).sum();
                m[i * cols + col] -= delta;
            }
            for &j in &s.stuck {
                m[self.bearings[j].speed * cols + col] = 0.0;
            }
        }
    }
}

impl<M: Model + ?Sized> Model for StickSlip<'_, M> {
    adapter_model_methods!(bearings, mode_name, slip);
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        let mut b = vec![0.0; self.model.n_states() * self.outer.len()];
        self.jacobians(t, x, u, a, &mut b)
    }
    fn input_jacobian(&self, t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
        let mut a = vec![0.0; self.model.n_states().pow(2)];
        self.jacobians(t, x, u, &mut a, b)
    }
    fn jacobians(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        let (n, m) = (self.model.n_states(), self.outer.len());
        self.solved(t, x, u, |s| {
            let mut full_b = std::mem::take(&mut s.b);
            let exact = self.model.jacobians(t, x, &s.u, a, &mut full_b);
            s.b = full_b;
            if !exact {
                return false;
            }
            let n_in = self.model.n_inputs();
            for i in 0..n {
                for (c, &k) in self.outer.iter().enumerate() {
                    b[i * m + c] = s.b[i * n_in + k];
                }
            }
            if !s.stuck.is_empty() {
                self.project(s, a, n);
                self.project(s, b, m);
            }
            true
        })
    }
    fn initial_state(&self) -> Vec<f64> {
        self.model.initial_state()
    }
}

impl<M: Model + ?Sized> Events for StickSlip<'_, M> {
    fn n_events(&self) -> usize {
        self.bearings.len()
    }
    /// Every event falls: a sliding rate to zero, a holding torque's margin to breakaway.
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn event_name(&self, i: usize) -> String {
        let c = &self.bearings[i].coordinate;
        match self.modes[i].get() {
            Mode::Stuck => format!("`{c}` breaks away"),
            _ => format!("`{c}` comes to rest"),
        }
    }
    /// Sliding forward: the rate; backward: minus the rate; stuck: breakaway minus the holding
    /// torque's size.
    fn values(&self, t: f64, x: &[f64], u: &[f64], g: &mut [f64]) {
        let any_stuck = self.modes.iter().any(|m| m.get() == Mode::Stuck);
        let mut s = self.scratch.borrow_mut();
        if any_stuck {
            self.solve(t, x, u, &mut s);
            let s = &mut *s;
            self.model.outputs(t, x, &s.u, &mut s.y);
        }
        for (j, b) in self.bearings.iter().enumerate() {
            g[j] = match self.modes[j].get() {
                Mode::Forward => x[b.speed],
                Mode::Backward => -x[b.speed],
                Mode::Stuck => s.y[b.breakaway] - s.u[b.hold].abs(),
            };
        }
    }
    /// Bearings at rest start stuck, the others sliding their way; then any stuck one that
    /// cannot hold slides.
    fn start(&self, t: f64, x: &mut [f64], u: &[f64]) {
        for (b, mode) in self.bearings.iter().zip(&self.modes) {
            let v = x[b.speed];
            mode.set(if v > 0.0 {
                Mode::Forward
            } else if v < 0.0 {
                Mode::Backward
            } else {
                Mode::Stuck
            });
        }
        self.settle(t, x, u);
    }
    /// A bearing that came to rest sticks (its rate set to exactly zero); one that broke away
    /// slides; then any stuck one that cannot hold slides (a rest that is a reversal).
    fn handle(&self, fired: &[usize], t: f64, x: &mut [f64], u: &[f64]) -> Response {
        let holds: Vec<f64> = self.solved(t, x, u, |s| {
            self.bearings.iter().map(|b| s.u[b.hold]).collect()
        });
        for &j in fired {
            let mode = &self.modes[j];
            match mode.get() {
                Mode::Stuck if holds[j] > 0.0 => mode.set(Mode::Backward),
                Mode::Stuck => mode.set(Mode::Forward),
                _ => {
                    x[self.bearings[j].speed] = 0.0;
                    mode.set(Mode::Stuck);
                }
            }
        }
        self.settle(t, x, u);
        Response::Continue
    }
}
