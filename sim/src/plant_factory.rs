//! [`PlantFactory`]: how a scenario gets its plant — the nonlinear model or its linearization —
//! for any parameter values, and [`generated_plant_factory!`](crate::generated_plant_factory),
//! which implements it for a generated model module.
//!
//! This crate does not depend on the generated models; a crate that has
//! both (the CLI, tests, benches) names a module and gets its factory:
//!
//! ```ignore
//! let factory = gimbalgen_sim::generated_plant_factory!(gimbalgen_models::balloon_pointing);
//! ```

use gimbalgen_runtime::Model;
use gimbalgen_runtime::{LinearPlant, LinearPlantError};

/// Builds a model's plants for given parameter values (in the model's parameter order).
pub trait PlantFactory: Sync {
    /// The model's name.
    fn model_name(&self) -> &str;
    /// The parameter names, in order.
    fn param_names(&self) -> &[&str];
    /// The default parameter values.
    fn default_params(&self) -> Vec<f64>;
    /// The nonlinear model with `params` bound.
    fn nonlinear(&self, params: &[f64]) -> Result<Box<dyn Model + Send + Sync>, LinearPlantError>;
    /// Its linearization at `(x0, u0)` with the inputs `scheduled` entering `A`
    /// (see [`LinearPlant`]).
    fn linear(
        &self,
        params: &[f64],
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<LinearPlant, LinearPlantError>;
}

/// Fails with [`LinearPlantError::Size`] unless there is one value per parameter.
pub fn check_param_count(params: &[f64], expected: usize) -> Result<(), LinearPlantError> {
    if params.len() == expected {
        Ok(())
    } else {
        Err(LinearPlantError::Size {
            what: "parameters",
            expected,
            got: params.len(),
        })
    }
}

/// Copies a row-major `R × C` array of arrays into `out` (`R·C` entries).
pub fn flatten_into<const R: usize, const C: usize>(m: &[[f64; C]; R], out: &mut [f64]) {
    for (chunk, row) in out.chunks_mut(C.max(1)).zip(m) {
        chunk.copy_from_slice(&row[..chunk.len()]);
    }
}

/// A [`PlantFactory`] for a generated model module: `generated_plant_factory!(path::to::module)`
/// uses its `NAME`, `PARAM_NAMES`, `Params`, `System`, `jacobians` and `output_jacobians`.
#[macro_export]
macro_rules! generated_plant_factory {
    ($($module:ident)::+) => {{
        use $($module)::+ as generated;
        use $crate::runtime::{LinearPlant, LinearPlantError};
        use $crate::plant_factory::{PlantFactory, check_param_count, flatten_into};

        /// The factory of one generated model.
        struct GeneratedPlant;

        fn params_of(values: &[f64]) -> Result<generated::Params, LinearPlantError> {
            check_param_count(values, generated::N_PARAMS)?;
            let mut array = [0.0; generated::N_PARAMS];
            array.copy_from_slice(values);
            Ok(generated::Params::from_array(&array))
        }

        /// `x` and `u` as the generated functions' arrays, if they have the model's sizes.
        fn arrays(
            x: &[f64],
            u: &[f64],
        ) -> Option<([f64; generated::N_STATES], [f64; generated::N_INPUTS])> {
            Some((x.try_into().ok()?, u.try_into().ok()?))
        }

        impl PlantFactory for GeneratedPlant {
            fn model_name(&self) -> &str {
                generated::NAME
            }
            fn param_names(&self) -> &[&str] {
                &generated::PARAM_NAMES
            }
            fn default_params(&self) -> Vec<f64> {
                generated::Params::default().to_array().to_vec()
            }
            fn nonlinear(
                &self,
                params: &[f64],
            ) -> Result<Box<dyn $crate::runtime::Model + Send + Sync>, LinearPlantError> {
                Ok(Box::new(generated::System {
                    params: params_of(params)?,
                }))
            }
            fn linear(
                &self,
                params: &[f64],
                x0: &[f64],
                u0: &[f64],
                scheduled: &[usize],
            ) -> Result<LinearPlant, LinearPlantError> {
                let p = params_of(params)?;
                let model = generated::System { params: p };
                let jacobians = |t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]| {
                    let Some((x, u)) = arrays(x, u) else {
                        a.fill(f64::NAN);
                        return;
                    };
                    let mut am = [[0.0; generated::N_STATES]; generated::N_STATES];
                    let mut bm = [[0.0; generated::N_INPUTS]; generated::N_STATES];
                    generated::jacobians(t, &x, &u, &p, &mut am, &mut bm);
                    flatten_into(&am, a);
                    flatten_into(&bm, b);
                };
                let output_jacobians =
                    |t: f64, x: &[f64], u: &[f64], c: &mut [f64], d: &mut [f64]| {
                        let Some((x, u)) = arrays(x, u) else {
                            c.fill(f64::NAN);
                            return;
                        };
                        let mut cm = [[0.0; generated::N_STATES]; generated::N_OUTPUTS];
                        let mut dm = [[0.0; generated::N_INPUTS]; generated::N_OUTPUTS];
                        generated::output_jacobians(t, &x, &u, &p, &mut cm, &mut dm);
                        flatten_into(&cm, c);
                        flatten_into(&dm, d);
                    };
                LinearPlant::linearize(&model, &jacobians, &output_jacobians, x0, u0, scheduled)
            }
        }

        GeneratedPlant
    }};
}
