//! Printers from a derived model to target code, one per target over one schedule
//! ([`crate::expr::schedule`]): the Rust module ([`rust`], written as [`emission`] says; its
//! functions in [`function`], their named inputs in [`bindings`], the order of their `let`s in
//! [`order`], a long one's parts in [`parts`], the batched `rhs_lanes` in [`lanes`], Rust syntax
//! in [`body`], its contract with the runtime and the registry in [`contract`], its parameter
//! check in [`requirements`], the Jacobians' loop stage in [`solve_stage`]), and the
//! equations report as Markdown ([`markdown`]) or LaTeX ([`latex`]). [`mod@print`] is the walk they share, [`section`] a report section's printing,
//! [`number`] the report's numbers.

pub mod bindings;
pub mod body;
pub mod contract;
pub mod emission;
#[cfg(test)]
mod fma_trig;
pub mod function;
pub mod lanes;
pub mod latex;
pub mod markdown;
pub mod number;
pub mod order;
pub mod parts;
pub mod print;
pub mod requirements;
pub mod rust;
pub mod section;
pub mod solve_stage;

pub use emission::Emission;
pub use rust::{EmitOptions, MAX_EMIT_OPS, emit_module};
