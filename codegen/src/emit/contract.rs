//! The generated module's contract with the runtime: `impl gimbalgen_runtime::Model for System`
//! (names, units, `rhs`, outputs, energy and, with the linearization, the exact Jacobians),
//! `Family` implementing `gimbalgen_runtime::ModelFamily` (parameters in, a `System` out), and
//! the constants that tie the module to its spec and generator (`GENERATOR_VERSION`,
//! `SPEC_FILE`, `SPEC_DIGEST`). Also the registry lines of `models.rs` that list the families.

use proc_macro2::TokenStream;
use quote::quote;

use super::rust::EmitOptions;
use crate::model::DerivedModel;

/// The generator's name and version, recorded in every module it writes.
pub const GENERATOR_VERSION: &str = concat!("gimbalgen-codegen ", env!("CARGO_PKG_VERSION"));

/// The constants naming the module's generator and spec (always emitted).
pub(super) fn provenance(opts: &EmitOptions) -> TokenStream {
    let (version, file, digest) = (GENERATOR_VERSION, &opts.spec_file, &opts.spec_digest);
    quote! {
        /// The generator that wrote this module, and its version.
        pub const GENERATOR_VERSION: &str = #version;
        /// The spec file this module was generated from, as the generator was given it.
        pub const SPEC_FILE: &str = #file;
        /// `gimbalgen_spec::digest` of that file's text when this module was generated: a spec
        /// whose digest differs has changed since, and this module is stale.
        pub const SPEC_DIGEST: &str = #digest;
    }
}

/// `impl Model for System`, the slice-to-array helpers it uses, and `Family` — empty unless
/// the runtime implementation is asked for.
pub(super) fn runtime_impl(m: &DerivedModel, opts: &EmitOptions) -> TokenStream {
    if !opts.runtime_impl {
        return quote! {};
    }
    let jacobian_impl = if opts.linearization {
        jacobian_methods(m.layout.inputs.len())
    } else {
        quote! {}
    };
    let (lanes_system, instantiate_lanes) = if opts.lanes {
        (
            super::lanes::lanes_system(),
            super::lanes::instantiate_lanes(),
        )
    } else {
        (quote! {}, quote! {})
    };
    quote! {
        impl gimbalgen_runtime::Model for System {
            fn name(&self) -> &str { NAME }
            fn n_states(&self) -> usize { N_STATES }
            fn n_inputs(&self) -> usize { N_INPUTS }
            fn n_outputs(&self) -> usize { N_OUTPUTS }
            fn state_name(&self, i: usize) -> &str { STATE_NAMES[i] }
            fn input_name(&self, i: usize) -> &str { INPUT_NAMES[i] }
            fn output_name(&self, i: usize) -> &str { OUTPUT_NAMES[i] }
            fn state_unit(&self, i: usize) -> &str { STATE_UNITS[i] }
            fn input_unit(&self, i: usize) -> &str { INPUT_UNITS[i] }
            fn output_unit(&self, i: usize) -> &str { OUTPUT_UNITS[i] }
            fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
                rhs(t, sized(x), sized(u), &self.params, sized_mut(xdot));
            }
            fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
                outputs(t, sized(x), sized(u), &self.params, sized_mut(y));
            }
            fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
                energy(t, sized(x), sized(u), &self.params)
            }
            fn initial_state(&self) -> Vec<f64> { INITIAL_STATE.to_vec() }
            #jacobian_impl
        }

        /// A slice of the length the model declares, as an array (the runtime guarantees it).
        fn sized<const N: usize>(s: &[f64]) -> &[f64; N] {
            s.try_into().expect("the runtime passes slices of the model's sizes")
        }

        /// A mutable slice of the length the model declares, as an array.
        fn sized_mut<const N: usize>(s: &mut [f64]) -> &mut [f64; N] {
            s.try_into().expect("the runtime passes slices of the model's sizes")
        }

        /// This model before its parameters are bound, as the crate's registry (`MODELS`)
        /// lists it: parameter values in, checked by [`check_parameters`], a [`System`] out.
        #[derive(Debug, Clone, Copy, Default)]
        pub struct Family;

        impl gimbalgen_runtime::ModelFamily for Family {
            fn name(&self) -> &'static str { NAME }
            fn spec_file(&self) -> &'static str { SPEC_FILE }
            fn spec_digest(&self) -> &'static str { SPEC_DIGEST }
            fn param_names(&self) -> &'static [&'static str] { &PARAM_NAMES }
            fn param_units(&self) -> &'static [&'static str] { &PARAM_UNITS }
            fn default_params(&self) -> Vec<f64> { Params::DEFAULT.to_array().to_vec() }
            fn instantiate(
                &self,
                params: &[f64],
            ) -> Result<Box<dyn gimbalgen_runtime::Model + Send + Sync>, gimbalgen_runtime::ParamError> {
                let values: &[f64; N_PARAMS] =
                    params.try_into().map_err(|_| gimbalgen_runtime::ParamCount {
                        model: NAME,
                        expected: N_PARAMS,
                        got: params.len(),
                    })?;
                let params = Params::from_array(values);
                check_parameters(&params)?;
                Ok(Box::new(System { params }))
            }
            #instantiate_lanes
        }
        #lanes_system
    }
}

/// The `Model` methods over the generated `jacobians` and `output_jacobians`.
fn jacobian_methods(n_inputs: usize) -> TokenStream {
    // With no inputs `∂f/∂u` is empty: nothing to compute (and no empty arrays to copy).
    let input_jacobian_body = if n_inputs == 0 {
        quote! {
            let _ = (t, x, u, b);
            true
        }
    } else {
        quote! {
            let mut a = [[0.0; N_STATES]; N_STATES];
            let mut dense = [[0.0; N_INPUTS]; N_STATES];
            jacobians(t, sized(x), sized(u), &self.params, &mut a, &mut dense);
            b.copy_from_slice(dense.as_flattened());
            true
        }
    };
    // One pass of the generated `jacobians` for both (a stiff integrator closing a loop
    // needs both at every step).
    let jacobians_body = if n_inputs == 0 {
        quote! {
            let _ = b;
            self.jacobian(t, x, u, a)
        }
    } else {
        quote! {
            let mut dense_a = [[0.0; N_STATES]; N_STATES];
            let mut dense_b = [[0.0; N_INPUTS]; N_STATES];
            jacobians(t, sized(x), sized(u), &self.params, &mut dense_a, &mut dense_b);
            a.copy_from_slice(dense_a.as_flattened());
            b.copy_from_slice(dense_b.as_flattened());
            true
        }
    };
    quote! {
        fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
            let mut dense = [[0.0; N_STATES]; N_STATES];
            let mut b = [[0.0; N_INPUTS]; N_STATES];
            jacobians(t, sized(x), sized(u), &self.params, &mut dense, &mut b);
            a.copy_from_slice(dense.as_flattened());
            true
        }
        fn input_jacobian(&self, t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
            #input_jacobian_body
        }
        fn jacobians(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
            #jacobians_body
        }
        fn output_jacobians(
            &self,
            t: f64,
            x: &[f64],
            u: &[f64],
            c: &mut [f64],
            d: &mut [f64],
        ) -> bool {
            let mut dense_c = [[0.0; N_STATES]; N_OUTPUTS];
            let mut dense_d = [[0.0; N_INPUTS]; N_OUTPUTS];
            output_jacobians(t, sized(x), sized(u), &self.params, &mut dense_c, &mut dense_d);
            c.copy_from_slice(dense_c.as_flattened());
            d.copy_from_slice(dense_d.as_flattened());
            true
        }
    }
}

/// The registry that closes `models.rs`: `MODELS`, every family in build order, `find_model`
/// (by module name, so two modules of one spec are both found),
/// and the `for_each_model!` macro that hands each module's path to a macro of the caller's
/// (static dispatch over every model, for tests and benches). `modules` are the module
/// identifiers as `models.rs` declares them.
pub fn registry(modules: &[String], runtime_impl: bool) -> String {
    let calls: String = modules
        .iter()
        .map(|m| format!("        $callback!({m});\n"))
        .collect();
    let mut text = format!(
        "\n/// Calls `$callback!(module)` once for every module above, in build order: a loop over\n\
         /// every generated model that keeps each one's own array types.\n\
         #[macro_export]\n\
         macro_rules! for_each_model {{\n    ($callback:ident) => {{\n{calls}    }};\n}}\n"
    );
    if runtime_impl {
        let families: String = modules
            .iter()
            .map(|m| format!("    &{m}::Family,\n"))
            .collect();
        let arms: String = modules
            .iter()
            .map(|m| {
                format!(
                    "        {:?} => Some(&{m}::Family),\n",
                    m.trim_start_matches("r#")
                )
            })
            .collect();
        text.push_str(&format!(
            "\n/// Every model generated here, in build order, before its parameters are bound.\n\
             pub static MODELS: &[&dyn gimbalgen_runtime::ModelFamily] = &[\n{families}];\n\n\
             /// The generated model whose module is `name` (the model's `NAME` unless the build\n\
             /// named the module itself), if there is one.\n\
             pub fn find_model(name: &str) -> Option<&'static dyn gimbalgen_runtime::ModelFamily> {{\n\
             \x20   match name {{\n{arms}        _ => None,\n    }}\n}}\n",
        ));
    }
    text
}
