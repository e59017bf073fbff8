//! [`PlantFactory`]: how a scenario gets its plant — the nonlinear model or its linearization —
//! for any parameter values, and [`GeneratedPlants`], which implements it for any generated
//! model from its registry entry (its [`ModelFamily`]).
//!
//! This crate does not depend on the generated models; a crate that has both (the CLI, tests,
//! benches) names a family and gets its factory:
//!
//! ```ignore
//! let factory = GeneratedPlants(&gimbalgen_models::balloon_pointing::Family);
//! ```

use gimbalgen_runtime::{LANES, LinearPlant, LinearPlantError, Model, ModelFamily, ModelLanes};

/// Builds a model's plants for given parameter values (in the model's parameter order).
pub trait PlantFactory: Sync {
    /// The model's name.
    fn model_name(&self) -> &str;
    /// The parameter names, in order.
    fn param_names(&self) -> &[&str];
    /// The default parameter values.
    fn default_params(&self) -> Vec<f64>;
    /// The nonlinear model with `params` bound. Each run builds its own and runs it on one
    /// thread, so it need only be [`Send`] (a model with scratch memory behind a `RefCell`,
    /// as an evaluated spec has, qualifies).
    fn nonlinear(&self, params: &[f64]) -> Result<Box<dyn Model + Send>, LinearPlantError>;
    /// Its linearization at `(x0, u0)` with the inputs `scheduled` entering `A`
    /// (see [`LinearPlant`]).
    fn linear(
        &self,
        params: &[f64],
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<LinearPlant, LinearPlantError>;
    /// The right-hand sides of [`LANES`] nonlinear models, lane `l` with `params[l]`, evaluated
    /// together, each lane exactly as its model's (a generated module's `rhs_lanes`); `None`
    /// (the default) when the model has none or a lane's values do not bind.
    fn nonlinear_lanes(&self, params: [&[f64]; LANES]) -> Option<Box<dyn ModelLanes>> {
        let _ = params;
        None
    }
}

/// The plants of a generated model: its registry [`ModelFamily`] (`gimbalgen_models::MODELS`,
/// or a module's `Family`) as a [`PlantFactory`], its linearization built from the model's own
/// exact Jacobians ([`Model::jacobians`], [`Model::output_jacobians`]).
#[derive(Clone, Copy)]
pub struct GeneratedPlants(pub &'static dyn ModelFamily);

impl GeneratedPlants {
    fn model(&self, params: &[f64]) -> Result<Box<dyn Model + Send>, LinearPlantError> {
        Ok(self.0.instantiate(params)?)
    }
}

impl PlantFactory for GeneratedPlants {
    fn model_name(&self) -> &str {
        self.0.name()
    }
    fn param_names(&self) -> &[&str] {
        self.0.param_names()
    }
    fn default_params(&self) -> Vec<f64> {
        self.0.default_params()
    }
    fn nonlinear(&self, params: &[f64]) -> Result<Box<dyn Model + Send>, LinearPlantError> {
        self.model(params)
    }
    fn linear(
        &self,
        params: &[f64],
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<LinearPlant, LinearPlantError> {
        LinearPlant::linearize(&*self.model(params)?, x0, u0, scheduled)
    }
    fn nonlinear_lanes(&self, params: [&[f64]; LANES]) -> Option<Box<dyn ModelLanes>> {
        self.0.instantiate_lanes(params).ok().flatten()
    }
}
