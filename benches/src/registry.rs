//! The list of benchmarked models — every shipped model (from `gimbalgen-models`' registry) and
//! the chains this crate generates — with their spec files, sizes and op counts, and a visitor
//! that receives each one's emitted `rhs` with its exact array types, so the benches and tests
//! call the generated code directly (no dynamic dispatch, no slice conversion in the timed
//! call). Both lists come from the generators' `for_each_model!` macros: a spec added to
//! `model-spec/models/` is benchmarked with no edit here.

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

/// The [`ModelInfo`] of generated module `$m`: shipped (a module of `gimbalgen-models`) or a
/// chain of this crate (one joint per link, so its links are its speeds).
macro_rules! info {
    (shipped $m:path) => {{
        use $m as m;
        ModelInfo {
            name: m::NAME,
            spec: m::SPEC_FILE,
            family: Family::Shipped,
            n_states: m::N_STATES,
            n_inputs: m::N_INPUTS,
            rhs_ops: m::RHS_OPS,
        }
    }};
    (chain $m:path) => {{
        use $m as m;
        ModelInfo {
            family: Family::Chain { links: m::N_SPEEDS },
            ..info!(shipped $m)
        }
    }};
}

/// Every benchmarked model: the shipped ones in their registry's order, then the chains.
pub fn models() -> Vec<ModelInfo> {
    let mut all = Vec::new();
    macro_rules! shipped {
        ($m:ident) => {
            all.push(info!(shipped gimbalgen_models::$m))
        };
    }
    macro_rules! chain {
        ($m:ident) => {
            all.push(info!(chain crate::$m))
        };
    }
    gimbalgen_models::for_each_model!(shipped);
    for_each_model!(chain);
    all
}

/// Hands the emitted `rhs` of every model of [`models`], in that order, to `visitor`, with
/// the spec's default parameters bound.
pub fn visit_models<V: ModelVisitor>(visitor: &mut V) {
    macro_rules! visit {
        ($kind:ident $m:path) => {{
            use $m as m;
            let p = m::Params::default();
            visitor.visit(
                &info!($kind $m),
                move |t: f64,
                      x: &[f64; m::N_STATES],
                      u: &[f64; m::N_INPUTS],
                      xdot: &mut [f64; m::N_STATES]| m::rhs(t, x, u, &p, xdot),
            );
        }};
    }
    macro_rules! shipped {
        ($m:ident) => {
            visit!(shipped gimbalgen_models::$m)
        };
    }
    macro_rules! chain {
        ($m:ident) => {
            visit!(chain crate::$m)
        };
    }
    gimbalgen_models::for_each_model!(shipped);
    for_each_model!(chain);
}
