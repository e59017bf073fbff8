//! Hybrid elements: the mode logic of a spec's `stick_slip` friction ([`StickSlip`]) and
//! impact end stops ([`EndStops`]), as model adapters that are also the runtime's
//! [`Events`](gimbalgen_runtime::Events), so that any model with their internal inputs runs them
//! with `simulate_events` and every integrator.
//!
//! Both hold coordinates at rest (a stuck bearing, a coordinate resting against a stop) by an
//! internal torque input that the generated right-hand side is affine in: one extra evaluation
//! per held coordinate gives how the held accelerations depend on the torques, and a small
//! linear solve the torques that keep them at zero.

/// The [`Model`] methods an adapter passes through to its model `self.model`: the states, the
/// outer inputs `self.outer`, the model's outputs and then one per element of `self.$elements`
/// (named by its `$name`, valued by its mode's `$value()`), and `rhs`, `outputs` and `energy` at
/// the solved holding torques of `self.solved`.
macro_rules! adapter_model_methods {
    ($elements:ident, $name:ident, $value:ident) => {
        fn name(&self) -> &str {
            self.model.name()
        }
        fn n_states(&self) -> usize {
            self.model.n_states()
        }
        fn n_inputs(&self) -> usize {
            self.outer.len()
        }
        fn n_outputs(&self) -> usize {
            self.model.n_outputs() + self.$elements.len()
        }
        fn state_name(&self, i: usize) -> &str {
            self.model.state_name(i)
        }
        fn input_name(&self, i: usize) -> &str {
            self.model.input_name(self.outer[i])
        }
        fn output_name(&self, i: usize) -> &str {
            let p = self.model.n_outputs();
            if i < p {
                self.model.output_name(i)
            } else {
                &self.$elements[i - p].$name
            }
        }
        fn state_unit(&self, i: usize) -> &str {
            self.model.state_unit(i)
        }
        fn input_unit(&self, i: usize) -> &str {
            self.model.input_unit(self.outer[i])
        }
        fn output_unit(&self, i: usize) -> &str {
            let p = self.model.n_outputs();
            if i < p { self.model.output_unit(i) } else { "" }
        }
        fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
            self.solved(t, x, u, |s| xdot.copy_from_slice(&s.f0));
        }
        fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
            let p = self.model.n_outputs();
            self.solved(t, x, u, |s| self.model.outputs(t, x, &s.u, &mut y[..p]));
            for (yj, mode) in y[p..].iter_mut().zip(&self.modes) {
                *yj = mode.get().$value();
            }
        }
        fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
            self.solved(t, x, u, |s| self.model.energy(t, x, &s.u))
        }
    };
}

mod closed_loop;
pub mod end_stops;
mod held;
pub mod stick_slip;

pub use closed_loop::ClosedLoopEvents;
pub use end_stops::{EndStops, Impact, Stop, StopTime, end_stop_coordinates};
pub(crate) use held::Held;
pub use stick_slip::{Mode, StickSlip, stick_slip_coordinates};

use gimbalgen_runtime::{
    EventOptions, EventTrajectory, InputFn, Model, SimError, SimOptions, simulate_events,
};

/// Simulates `model` with its hybrid elements run exactly, if it has any: its stick–slip
/// friction by [`StickSlip`] or its impact end stops by [`EndStops`] (rest rate 1e-9 rad/s),
/// with the events located. `input` writes one value per input of `model` (the elements'
/// internal ones are ignored). `None` for a model without hybrid elements (run it with
/// `simulate`).
///
/// Fails as [`simulate_events`] does, and for a model with both kinds of element, which no
/// adapter runs together yet.
pub fn simulate_hybrid(
    model: &dyn Model,
    x0: &[f64],
    input: &InputFn<'_>,
    opts: &SimOptions,
) -> Result<Option<EventTrajectory>, SimError> {
    let (friction, stops) = (stick_slip_coordinates(model), end_stop_coordinates(model));
    let run = |hybrid: &dyn Model, events: &dyn gimbalgen_runtime::Events| {
        // the wrapper's inputs are the model's but the internal ones, found by name
        let map: Vec<usize> = (0..hybrid.n_inputs())
            .map(|i| {
                (0..model.n_inputs()).position(|j| model.input_name(j) == hybrid.input_name(i))
            })
            .collect::<Option<_>>()
            .unwrap_or_default();
        let full = std::cell::RefCell::new(vec![0.0; model.n_inputs()]);
        let outer = |t: f64, x: &[f64], u: &mut [f64]| {
            let mut full = full.borrow_mut();
            input(t, x, &mut full);
            for (ui, &j) in u.iter_mut().zip(&map) {
                *ui = full[j];
            }
        };
        simulate_events(hybrid, x0, &outer, opts, events, &EventOptions::default())
    };
    match (friction.is_empty(), stops.is_empty()) {
        (true, true) => Ok(None),
        (false, true) => {
            let h = StickSlip::new(model)?;
            run(&h, &h).map(Some)
        }
        (true, false) => {
            let h = EndStops::new(model, 1e-9)?;
            run(&h, &h).map(Some)
        }
        (false, false) => Err(SimError::InvalidOption {
            option: "model",
            value: model.name().to_string(),
            reason: "has both stick–slip friction and impact end stops, which are not run \
                     together yet; give the end stops a stiffness (the contact model) instead"
                .into(),
        }),
    }
}
