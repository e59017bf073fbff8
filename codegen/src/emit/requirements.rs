//! The parameter check of a generated module: `CONDITIONS` (the spec's physical requirements
//! on parameter values as scalar conditions, [`crate::requirements`]), `parameter_margins`
//! (their margins at given values) and `check_parameters`, which `Family::instantiate` calls.

use proc_macro2::TokenStream;
use quote::quote;

use super::bindings::Bindings;
use super::body::int;
use super::emission::Emission;
use super::function::{FnSpec, function};
use crate::expr::Id;
use crate::model::DerivedModel;

/// The margins of every condition of every requirement, in `CONDITIONS` order.
pub fn margins(m: &DerivedModel) -> Vec<Id> {
    m.requirements
        .iter()
        .flat_map(|r| r.conditions.iter().map(|c| c.margin))
        .collect()
}

/// `N_CONDITIONS`, `CONDITIONS`, `parameter_margins` and `check_parameters`.
pub fn check_parameters(m: &DerivedModel, bindings: &Bindings, emission: Emission) -> TokenStream {
    let roots = margins(m);
    let n = roots.len();
    let rows = m.requirements.iter().flat_map(|r| {
        let params: Vec<&str> = r
            .params
            .iter()
            .map(|&i| m.layout.params[i].name.as_str())
            .collect();
        r.conditions.iter().map(move |c| {
            let (path, statement, strict) = (&c.path, &c.statement, c.strict);
            quote! { (#path, #statement, #strict, &[#(#params),*]) }
        })
    });
    let margins_fn = function(
        &m.graph,
        bindings,
        FnSpec {
            name: "parameter_margins",
            doc: " The margins of [`CONDITIONS`] at the parameter values `p` (the conditions\n \
                  depend on nothing else): condition `k` holds when `margins[k]` is finite and\n \
                  positive, or zero where it need not be strict."
                .to_string(),
            out: Some(quote! { margins: &mut [f64; N_CONDITIONS] }),
            prelude: quote! {},
            roots: &roots,
            dest: &|k| {
                let k = int(k);
                quote! { margins[#k] }
            },
            emission,
            fma: None,
        },
    );
    quote! {
        /// Number of [`CONDITIONS`].
        pub const N_CONDITIONS: usize = #n;
        /// The physical requirements of the spec on parameter values (its validator checks
        /// them at the defaults) as scalar conditions, in [`parameter_margins`] order: the
        /// field path in the spec, what must hold, whether the margin must be positive (else
        /// not negative), and the parameters the quantity depends on.
        pub const CONDITIONS: [(&str, &str, bool, &[&str]); N_CONDITIONS] = [#(#rows),*];
        #margins_fn
        /// Checks the parameter values `p` against [`CONDITIONS`]: the first one broken is
        /// the error. [`Family`]'s `instantiate` calls it, so a model is never built from
        /// values the spec would reject as defaults.
        pub fn check_parameters(p: &Params) -> Result<(), gimbalgen_runtime::InvalidParams> {
            let mut margins = [0.0; N_CONDITIONS];
            parameter_margins(0.0, &INITIAL_STATE, &[0.0; N_INPUTS], p, &mut margins);
            for (&margin, &(path, requirement, strict, params)) in margins.iter().zip(&CONDITIONS) {
                let holds = margin.is_finite() && (margin > 0.0 || (!strict && margin == 0.0));
                if !holds {
                    return Err(gimbalgen_runtime::InvalidParams {
                        model: NAME,
                        path,
                        requirement,
                        params,
                    });
                }
            }
            Ok(())
        }
    }
}
