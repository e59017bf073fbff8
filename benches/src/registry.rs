//! The list of generated models — the shipped specs and the chains — with their spec files,
//! sizes and op counts, and a visitor that receives each one's emitted `rhs` with its exact
//! array types, so the benches and tests call the generated code directly (no dynamic
//! dispatch, no slice conversion in the timed call). `build.rs` writes the list.

use gimbalgen_codegen::{CodegenError, Evaluator};

/// Where a generated model comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// A spec shipped in `model-spec/models/`.
    Shipped,
    /// The chain of [`crate::chain`] with this many links.
    Chain {
        /// Number of links (and joints).
        links: usize,
    },
}

/// One generated model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// Model (module) name.
    pub name: &'static str,
    /// The spec file it was generated from.
    pub spec: &'static str,
    /// Shipped or chain.
    pub family: Family,
    /// Number of states.
    pub n_states: usize,
    /// Number of inputs.
    pub n_inputs: usize,
    /// Arithmetic operations of one emitted `rhs` call.
    pub rhs_ops: usize,
}

impl ModelInfo {
    /// The evaluator of the same spec (loaded, validated and derived again at run time).
    pub fn evaluator(&self) -> Result<Evaluator, CodegenError> {
        let spec = gimbalgen_spec::load(std::path::Path::new(self.spec))?;
        Evaluator::from_spec(&spec)
    }
}

/// Receives the models of [`visit_models`].
pub trait ModelVisitor {
    /// Called once per model with its emitted `rhs(t, x, u, xdot)` (default parameters bound).
    fn visit<const NS: usize, const NI: usize>(
        &mut self,
        model: &ModelInfo,
        rhs: impl Fn(f64, &[f64; NS], &[f64; NI], &mut [f64; NS]),
    );
}

include!(concat!(env!("OUT_DIR"), "/registry.rs"));
