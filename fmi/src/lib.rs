//! # gimbalgen-fmi
//!
//! A gimbalgen model as an FMI 2.0 FMU, for Model Exchange and Co-Simulation in one binary:
//!
//! * [`export_fmi2!`] exports the `fmi2*` C functions for one model (a generated module's
//!   `Family`, a runtime [`ModelFamily`]) from the `cdylib` that `gimbalgen fmu` writes and
//!   builds; [`entry`] holds those functions over raw C arguments, each under
//!   `catch_unwind`, checking null pointers, value references, sizes and the call order, and
//!   answering bad input with `fmi2Error` and a message through the importer's logger
//!   ([`log`]); [`instance`] is an instance's state machine and variables, with
//!   [`model_exchange`] (the importer integrates: states, derivatives and the exact
//!   Jacobian as `fmi2GetDirectionalDerivative`) and [`co_simulation`] (`fmi2DoStep` runs the
//!   runtime's Dopri5 or Rosenbrock);
//! * [`description`] writes the `modelDescription.xml` that matches ([`refs`]: the value
//!   references both follow).
//!
//! What is not supported, and answered with `fmi2Error` and a message saying so: saving and
//! restoring FMU states, input derivatives and asynchronous steps, Integer, Boolean and String
//! variables (there are none), event indicators (the models are event-free: hybrid elements
//! such as exact stick–slip friction are refused by `gimbalgen fmu`), and tunable parameters
//! (they are fixed: set before `fmi2ExitInitializationMode`, checked there against the spec's
//! requirements).
//!
//! This crate depends on the runtime only, as every FMU's binary compiles it.
#![warn(missing_docs)]

pub mod co_simulation;
pub mod description;
pub mod entry;
mod export;
pub mod ffi;
pub mod instance;
pub mod log;
pub mod model_exchange;
pub mod refs;

pub use co_simulation::{CoSimulation, CosimMethod};
pub use gimbalgen_runtime::ModelFamily;

/// What an FMU binary is built from: the model, the GUID its `modelDescription.xml` names,
/// and the integrator of `fmi2DoStep`.
pub struct Definition {
    /// The model before its parameters are bound (a generated module's `Family`).
    pub family: &'static dyn ModelFamily,
    /// The GUID: `fmi2Instantiate` refuses any other.
    pub guid: &'static str,
    /// The Co-Simulation integrator.
    pub cosim: CoSimulation,
}
