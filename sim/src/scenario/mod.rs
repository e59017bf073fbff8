//! Scenarios: the JSON files that say what to run — model, plant (nonlinear, or linearized),
//! span, sample time, integrator, parameters, initial state, input profiles, controller,
//! summary and plots — and [`Prepared`], a scenario checked against its model and ready to run
//! any number of times (with other plant parameters, for sweeps).
//!
//! * [`format`](mod@format): the serde types of the file ([`Scenario`] and its parts) and reading it;
//! * [`preparation`]: name resolution against the model and building the plant's inputs,
//!   operating point and run options ([`Prepared`], [`ScenarioRun`]);
//! * `controllers` (private): building the controller a [`ControllerSpec`] describes;
//! * `hybrid_plant` (private): the adapter that runs a plant's stick–slip friction or impact
//!   end stops exactly;
//! * [`stop_when`]: the condition that ends a run early, located as an event;
//! * [`error`]: why a scenario could not be read, prepared or run ([`ScenarioError`]).
//!
//! The format is described, with examples, in `scenarios/README.md` at the repository's top.
//! Every name (state, input, output, parameter) is checked against the model when the scenario
//! is prepared, and an error names the field (`controller.pointing_law.torques[1]`) and lists
//! what the model has.

mod controllers;
pub mod error;
pub mod format;
mod hybrid_plant;
pub mod preparation;
pub mod stop_when;

pub use error::ScenarioError;
pub use format::{
    ControllerSpec, IntegratorSpec, IntervalSpec, MAX_SCENARIO_BYTES, PidLoopSpec, PlantKind,
    PlantSpec, PlotSpec, PointingLawSpec, ProfileSpec, Scenario, SummarySignalSpec, SummarySpec,
    ValueSpec,
};
pub use preparation::{Prepared, ScenarioRun};
