//! Printers from a derived model to target code, one per target: function bodies ([`body`]),
//! the module's contract with the runtime and the registry ([`contract`]),
//! the Rust module ([`rust`]), and the equations report as Markdown ([`markdown`]) or LaTeX
//! ([`latex`]).

pub mod body;
pub mod contract;
pub mod latex;
pub mod markdown;
pub mod rust;

pub use rust::{EmitOptions, emit_module};
