//! What gimbalgen's tests and benches share (a dev-dependency only, never published):
//!
//! * [`models`]: hand-written models with closed-form solutions (an oscillator, a decay, a
//!   forced first-order system, a double integrator with its exact Jacobians, a model that
//!   turns NaN, the Riccati equation);
//! * [`rng`]: [`Rng`], a small deterministic generator (xorshift64*) for random operating
//!   points that are the same on every machine;
//! * [`fuzz`]: an in-process mutation fuzzer for JSON inputs ([`fuzz::campaign`]);
//! * [`alloc`]: [`alloc::CountingAllocator`], a global allocator counting per thread, for
//!   allocation-free checks.
#![warn(missing_docs)]

/// The naming methods of a test [`Model`](gimbalgen_runtime::Model) implementation — `name`,
/// the numbers of states, inputs and outputs, and their names — from string lists:
/// `model_signals!("decay", states: ["x"], inputs: [], outputs: []);` inside the `impl`.
#[macro_export]
macro_rules! model_signals {
    ($name:literal, states: [$($s:literal),*], inputs: [$($i:literal),*], outputs: [$($o:literal),*]) => {
        fn name(&self) -> &str {
            $name
        }
        fn n_states(&self) -> usize {
            <[&str]>::len(&[$($s),*])
        }
        fn n_inputs(&self) -> usize {
            <[&str]>::len(&[$($i),*])
        }
        fn n_outputs(&self) -> usize {
            <[&str]>::len(&[$($o),*])
        }
        fn state_name(&self, i: usize) -> &str {
            let names: &[&'static str] = &[$($s),*];
            names[i]
        }
        fn input_name(&self, i: usize) -> &str {
            let names: &[&'static str] = &[$($i),*];
            names[i]
        }
        fn output_name(&self, i: usize) -> &str {
            let names: &[&'static str] = &[$($o),*];
            names[i]
        }
    };
}

pub mod alloc;
pub mod fuzz;
pub mod models;
pub mod rng;

pub use rng::Rng;
