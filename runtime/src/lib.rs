//! Runs gimbalgen models.
//!
//! * [`Model`]: what a generated (or evaluated) model offers — sizes, names, the right-hand
//!   side `xdot = f(t, x, u)`, outputs and energy.
//! * Integrators ([`integrate`]): fixed-step classical [`Rk4`], adaptive Dormand–Prince 5(4)
//!   [`Dopri5`] with Hairer's error control and order-4 dense output, and for stiff models the
//!   Rosenbrock method RODAS ([`Rosenbrock`], order 4(3), L-stable) with the model's exact
//!   Jacobian and order-3 dense output. All are [`Stepper`]s a caller can drive one step at a
//!   time.
//! * [`simulate()`]: a whole run from an initial state and an input function `u(t, x)` (which may
//!   be a feedback law) into a [`Trajectory`], sampled every step or on a uniform time grid. A
//!   state, derivative or input that stops being finite stops the run with
//!   [`SimError::NonFinite`], naming it and the time.
//! * Output ([`output`]): CSV ([`save_csv`]) and, with the default feature `plot`, PNG/SVG plots
//!   (`save_plot`). Crates that only implement [`Model`] depend on
//!   this crate with `default-features = false`, which leaves out plotters.
//! * Closed loops: sampled controllers ([`control`]: saturation, slew limits, anti-windup
//!   integrators, PID loops, matrix gains, the balloon report's pointing law) run by
//!   [`simulate_sampled`] with a zero-order hold; prescribed inputs as [`Profile`]s; a model's
//!   linearization as a [`LinearPlant`] (with inputs that enter `A`, as the report's vertical
//!   balloon acceleration); step-response numbers ([`summary`]).
//! * With the default feature `scenario`: scenario files ([`scenario`](mod@scenario)) and
//!   sweeps / Monte Carlo runs in parallel with shards and merging ([`sweep`](mod@sweep)), for
//!   any generated model through [`generated_plant_factory!`].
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

pub mod control;
pub mod error;
pub mod integrate;
pub mod linear_plant;
pub mod model;
pub mod output;
pub mod plant_factory;
pub mod profile;
pub mod random;
mod sample_grid;
pub mod sampled;
#[cfg(feature = "scenario")]
pub mod scenario;
pub mod simulate;
pub mod summary;
#[cfg(feature = "scenario")]
pub mod sweep;
pub mod trajectory;

pub use control::{Controller, Measurement};
pub use error::{OutputError, SimError, StiffFailure};
pub use integrate::{
    Dopri5, Dopri5Options, InputFn, JacobianSource, Rk4, Rosenbrock, RosenbrockOptions, StepStats,
    Stepper, zero_input,
};
pub use linear_plant::LinearPlant;
pub use model::Model;
pub use output::csv::{save_csv, write_csv};
#[cfg(feature = "plot")]
pub use output::plot::{PlotOptions, save_plot};
pub use profile::Profile;
pub use sampled::{SampledOptions, SampledRun, simulate_sampled};
pub use simulate::{Method, SimOptions, simulate};
pub use trajectory::Trajectory;
