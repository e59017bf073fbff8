//! # gimbalgen-models
//!
//! The shipped models, generated at build time from `model-spec/models/*.json` by
//! `gimbalgen-codegen` (see `build.rs`). Each spec becomes one module named after the model,
//! with its constants (`STATE_NAMES`, `N_STATES`, ...), a `Params` struct with the spec's
//! defaults, the functions `rhs`, `mass_matrix`, `forcing`, `outputs`, `energy`, and `System`,
//! which implements the runtime's `Model` trait. Edit a spec and rebuild: that is the workflow.
//!
//! ```
//! use gimbalgen_models::simple_pendulum as pendulum;
//!
//! let p = pendulum::Params::default();
//! let mut xdot = [0.0; pendulum::N_STATES];
//! pendulum::rhs(0.0, &[0.3, 0.0], &[0.0], &p, &mut xdot);
//! assert!((xdot[1] + 9.80665 * 0.3f64.sin() / p.l).abs() < 1e-12);
//! ```
//!
//! The studies run on these models (sampled control, scenarios, the MICOM base-motion study)
//! are in `gimbalgen-sim`.
#![warn(missing_docs)]

mod lanes_models;
pub use lanes_models::LANES_MODELS;

include!(concat!(env!("OUT_DIR"), "/models.rs"));
