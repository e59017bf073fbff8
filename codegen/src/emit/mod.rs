//! Printers from a derived model to target code, one per target: function bodies ([`body`]),
//! the Rust module ([`rust`]), and the equations report as Markdown ([`markdown`]) or LaTeX
//! ([`latex`]).

pub mod body;
pub mod latex;
pub mod markdown;
pub mod rust;

pub use rust::{EmitOptions, emit_module};
