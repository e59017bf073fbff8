//! The models compiled into this binary (the `gimbalgen-models` crate), looked up by name for
//! `simulate --model NAME`.
//!
//! The list below names every module of `gimbalgen-models`; a spec added to
//! `model-spec/models/` is added here as well to be runnable with `--model` (any spec runs
//! through the evaluator without it).

use crate::assign::{self, Assignment, Target};
use crate::error::CliError;
use gimbalgen_runtime::Model;

/// A compiled model with its parameters bound, and what the runtime trait does not tell.
pub struct Compiled {
    /// The model.
    pub model: Box<dyn Model>,
    /// Number of generalized speeds: the first `n` states are coordinates, the next `n` rates.
    pub n_speeds: usize,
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
                        n_speeds: m::N_SPEEDS,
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

compiled_models!(
    simple_pendulum,
    pivot_accel_pendulum,
    double_pendulum,
    rate_gyro,
    gimbal_chain,
);
