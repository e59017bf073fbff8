//! What gimbalgen's tests and benches share (a dev-dependency only, never published):
//!
//! * [`models`]: hand-written models with closed-form solutions (an oscillator, a decay, a
//!   forced first-order system, a double integrator with its exact Jacobians, a model that
//!   turns NaN, the Riccati equation);
//! * [`rng`]: [`Rng`], a small deterministic generator (xorshift64*) for random operating
//!   points that are the same on every machine;
//! * [`fuzz`]: an in-process mutation fuzzer for JSON inputs ([`fuzz::campaign`]).
#![warn(missing_docs)]

pub mod fuzz;
pub mod models;
pub mod rng;

pub use rng::Rng;
