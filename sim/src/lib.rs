//! Studies of gimbalgen models, on top of the runtime (`gimbalgen-runtime`, re-exported as
//! [`runtime`]), which has the `Model` trait, the integrators and `simulate`.
//!
//! * Sampled control: [`simulate_sampled`] ([`sampled`]) runs a plant closed by a
//!   [`Controller`] with a zero-order hold; the controllers and their blocks are in
//!   [`control`] (saturation, slew limits, anti-windup integrators, PID loops, matrix gains,
//!   open-loop commands). Between samples the plant is integrated, stepped by a fixed number
//!   of sample-aligned RK4 steps ([`aligned`]) or, when linear, stepped exactly ([`zoh`]).
//! * Ensembles ([`ensemble`]): many parameter sets and initial states of one model family run
//!   by RK4 in lockstep, four at a time through the batched right-hand side
//!   ([`simulate_ensemble`]).
//! * Prescribed inputs as [`Profile`]s ([`profile`]), step-response numbers ([`summary`]) and
//!   display units for summaries and plots ([`display_units`]).
//! * Scenario files ([`scenario`](mod@scenario): format, preparation, controllers) run on any
//!   generated model through a [`PlantFactory`] ([`plant_factory`]; any registered family is
//!   one as [`GeneratedPlants`](plant_factory::GeneratedPlants)); sweeps and Monte Carlo runs with shards and merging
//!   ([`sweep`](mod@sweep)), in parallel with the default feature `parallel`, drawing from
//!   [`Rng`] ([`random`]); the JSON Schemas of both files ([`schema`]).
//! * Trim and linear analysis ([`analysis`]): equilibria by Newton on the exact Jacobians,
//!   poles and modes, controllability, transmission zeros, frequency responses, margins, step
//!   and impulse responses of a linearization.
//! * Hybrid elements ([`hybrid`]): exact stick–slip friction ([`StickSlip`](hybrid::StickSlip))
//!   and impact end stops ([`EndStops`](hybrid::EndStops)) run with the runtime's events.
//! * Output ([`output`]): CSV ([`save_csv`]) and, with the default feature `plot`, PNG/SVG plots
//!   (`save_plot`, `save_overlay` for several runs in one figure; a sweep's histograms and
//!   envelope in `output::histogram` and `output::envelope`).
//! * The reports' studies ([`reports`]): the balloon report's pointing law and the MICOM
//!   mirror's base-motion study, the only seed-specific code of the crate.
#![warn(missing_docs)]

pub use gimbalgen_runtime as runtime;

pub mod aligned;
pub mod analysis;
pub mod control;
pub mod display_units;
pub mod ensemble;
pub mod hybrid;
mod lockstep;
pub mod output;
pub mod plant_factory;
pub mod profile;
pub mod random;
pub mod reports;
mod sample_loop;
pub mod sampled;
pub mod scenario;
pub mod schema;
pub mod summary;
pub mod sweep;
pub mod zoh;

pub use control::{Controller, Measurement};
pub use ensemble::{EnsembleMember, EnsembleOptions, EnsembleRun, simulate_ensemble};
pub use output::OutputError;
pub use output::csv::{CsvWriter, save_csv, write_csv};
pub use output::decimate::Decimator;
#[cfg(feature = "plot")]
pub use output::plot::{PlotOptions, save_overlay, save_plot};
pub use plant_factory::PlantFactory;
pub use profile::Profile;
pub use random::Rng;
pub use sampled::{
    Budget, IntervalMethod, SampledOptions, SampledRun, simulate_sampled, simulate_sampled_events,
    simulate_sampled_linear,
};

/// The Rust blocks of the workspace's README.md, run as doctests (the README's shell blocks are
/// run by the CLI's `tests/readme.rs`).
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;
