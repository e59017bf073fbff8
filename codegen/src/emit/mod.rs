//! Printers from a derived model to target code: function bodies ([`body`]) and the Rust
//! module ([`rust`]).

pub mod body;
pub mod latex;
pub mod markdown;
pub mod rust;

pub use rust::{EmitOptions, emit_module};
