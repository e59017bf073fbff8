//! Runs gimbalgen models.
//!
//! * [`Model`] ([`model`]): what a generated (or evaluated) model offers — sizes, names, the
//!   right-hand side `xdot = f(t, x, u)`, outputs and energy.
//! * Integrators ([`integrate`]): fixed-step classical [`Rk4`], adaptive Dormand–Prince 5(4)
//!   [`Dopri5`] with Hairer's error control and order-4 dense output, and for stiff models the
//!   Rosenbrock method RODAS ([`Rosenbrock`], order 4(3), L-stable) with the model's exact
//!   Jacobian and order-3 dense output. All are [`Stepper`]s a caller can drive one step at
//!   a time.
//! * [`simulate()`] ([`simulate`](mod@simulate)): a whole run from an initial state and an input
//!   function `u(t, x)` (which may be a feedback law) into a [`Trajectory`] ([`trajectory`]),
//!   sampled every step or on a uniform time grid, or sample by sample into a sink
//!   ([`simulate_into`]). A state, derivative, input or output that stops being finite stops
//!   the run with [`SimError::NonFinite`], naming it and the time.
//! * Events ([`events`], [`event_run`]): event functions `g(t, x, u) = 0` crossed in a
//!   [`Direction`], located in every integrator's continuous extension to a time tolerance
//!   ([`EventOptions`]), the integration restarted at each after its handler
//!   ([`integrate_events`], [`simulate_events`]: which events fired, and when); a hybrid
//!   model's mode switches and a run's stop condition are [`Events`].
//! * Model adapters ([`adapters`]): a model's linearization as a [`LinearPlant`] (with inputs
//!   that enter `A`, as the balloon report's vertical balloon acceleration) and a continuous
//!   loop `u = u₀(t) + K x` closed around a model as a [`StateFeedback`], whose Jacobian is the
//!   exact closed-loop one.
//! * [`ModelFamily`]: a generated model before its parameters are bound, as a generated
//!   crate's registry (`MODELS`) lists it, and [`ModelLanes`]: [`LANES`] of its models
//!   evaluated together (a generated `rhs_lanes`).
//! * Errors ([`error`]): [`SimError`] and the stiff integrator's [`StiffFailure`].
//!
//! This crate is what every model user compiles: its only dependency is `thiserror`, and it has
//! no features. Sampled control, controllers, input profiles, scenario files, sweeps,
//! summaries, CSV files and plots are in the crate `gimbalgen-sim`.
//!
//! # Example
//!
//! A harmonic oscillator `x'' = -ω²x`, released from rest at `x = 1`, has `x(t) = cos ωt`:
//!
//! ```
//! use gimbalgen_runtime::{Method, Model, SimOptions, simulate, zero_input};
//!
//! struct Oscillator {
//!     omega: f64,
//! }
//!
//! impl Model for Oscillator {
//!     fn name(&self) -> &str { "oscillator" }
//!     fn n_states(&self) -> usize { 2 }
//!     fn n_inputs(&self) -> usize { 0 }
//!     fn n_outputs(&self) -> usize { 0 }
//!     fn state_name(&self, i: usize) -> &str { ["x", "v"][i] }
//!     fn input_name(&self, _: usize) -> &str { "" }
//!     fn output_name(&self, _: usize) -> &str { "" }
//!     fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
//!         xdot[0] = x[1];
//!         xdot[1] = -self.omega * self.omega * x[0];
//!     }
//!     fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
//!     fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
//!         0.5 * x[1] * x[1] + 0.5 * self.omega * self.omega * x[0] * x[0]
//!     }
//! }
//!
//! let model = Oscillator { omega: 2.0 };
//! let opts = SimOptions::new(0.0, 3.0, Method::dopri5(1e-10, 1e-12)).with_output_interval(0.1);
//! let traj = simulate(&model, &[1.0, 0.0], &zero_input, &opts)?;
//!
//! assert_eq!(traj.len(), 31);
//! for (t, x) in traj.t.iter().zip(traj.column("x").unwrap()) {
//!     assert!((x - (2.0 * t).cos()).abs() < 1e-8);
//! }
//! let energy = traj.energy(&model)?;
//! assert!((energy[30] - energy[0]).abs() < 1e-8);
//! # Ok::<(), gimbalgen_runtime::SimError>(())
//! ```
#![warn(missing_docs)]

pub mod adapters;
pub mod error;
pub mod event_run;
pub mod events;
pub mod integrate;
pub mod model;
mod sample_grid;
pub mod simulate;
pub mod trajectory;

pub use adapters::{Feedforward, LinearPlant, LinearPlantError, StateFeedback, no_feedforward};
pub use error::{SimError, StiffFailure, invalid_option};
pub use event_run::{EventRun, EventTrajectory, Progress, Span, integrate_events, simulate_events};
pub use events::{Chain, Direction, EventOptions, Events, Fired, NoEvents, Response};
pub use integrate::{
    AdaptiveOptions, Dopri5, Dopri5Options, Dopri5Settings, InputFn, JacobianSource,
    MethodSettings, Rk4, Rosenbrock, RosenbrockOptions, RosenbrockSettings, StepStats, Stepper,
    zero_input,
};
pub use model::{InvalidParams, LANES, Model, ModelFamily, ModelLanes, ParamCount, ParamError};
pub use simulate::{Method, SimOptions, simulate, simulate_into};
pub use trajectory::Trajectory;
