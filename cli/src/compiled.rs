//! The models compiled into this binary (the `gimbalgen-models` crate), looked up by name for
//! `simulate --model NAME`.
//!
//! `build.rs` lists every spec in `model-spec/models/` (each is a module of
//! `gimbalgen-models`), so a spec added there is runnable with `--model` after a rebuild.

use crate::assign::{self, Assignment, Target};
use crate::error::CliError;
use gimbalgen_runtime::Model;

/// A compiled model with its parameters bound, and what the runtime trait does not tell.
pub struct Compiled {
    /// The model.
    pub model: Box<dyn Model>,
    /// Units of the states, in state order.
    pub state_units: &'static [&'static str],
    /// Units of the outputs, in output order.
    pub output_units: &'static [&'static str],
    /// Parameter names and the values bound, in the model's order.
    pub params: Vec<(&'static str, f64)>,
}

macro_rules! compiled_models {
    ($($module:ident),* $(,)?) => {
        /// Names of the compiled models.
        pub const NAMES: &[&str] = &[$(stringify!($module)),*];

        /// The compiled model `name` with its default parameters changed by `settings`.
        ///
        /// Fails on an unknown model (listing the compiled ones) or parameter (listing the
        /// model's).
        pub fn load(name: &str, settings: &[Assignment]) -> Result<Compiled, CliError> {
            match name {
                $(stringify!($module) => {
                    use gimbalgen_models::$module as m;
                    let mut values = m::Params::default().to_array();
                    let target = Target { what: "parameter", option: "--param", model: m::NAME };
                    assign::apply(settings, &m::PARAM_NAMES, &mut values, target)?;
                    Ok(Compiled {
                        model: Box::new(m::System { params: m::Params::from_array(&values) }),
                        state_units: &m::STATE_UNITS,
                        output_units: &m::OUTPUT_UNITS,
                        params: m::PARAM_NAMES.iter().copied().zip(values).collect(),
                    })
                })*
                _ => Err(CliError::usage(format!(
                    "no compiled model `{name}`; the compiled models are: {}",
                    NAMES.join(", ")
                ))),
            }
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/compiled_models.rs"));
