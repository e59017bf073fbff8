//! The [`Model`] trait: what a generated (or evaluated) model offers the runtime, and
//! [`ModelFamily`]: a generated model before its parameters are bound, as the registry of a
//! generated crate lists it, and [`ParamError`]: why it cannot bind given values;
//! [`ModelLanes`]: [`LANES`] models of a family evaluated together.

/// A dynamical model `xdot = f(t, x, u)` with outputs `y = h(t, x, u)`, its parameters bound.
///
/// Generated modules implement it on their `System` type; the CLI implements it for specs run
/// through the evaluator. Slices passed in have exactly the sizes the model reports.
pub trait Model {
    /// Model name.
    fn name(&self) -> &str;
    /// Number of states.
    fn n_states(&self) -> usize;
    /// Number of inputs.
    fn n_inputs(&self) -> usize;
    /// Number of outputs.
    fn n_outputs(&self) -> usize;
    /// Name of state `i`.
    fn state_name(&self, i: usize) -> &str;
    /// Name of input `i`.
    fn input_name(&self, i: usize) -> &str;
    /// Name of output `i`.
    fn output_name(&self, i: usize) -> &str;
    /// Unit of state `i` as the spec declares it (`rad`, `ft/s`); empty when it has none.
    fn state_unit(&self, i: usize) -> &str {
        let _ = i;
        ""
    }
    /// Unit of input `i`; empty when it has none.
    fn input_unit(&self, i: usize) -> &str {
        let _ = i;
        ""
    }
    /// Unit of output `i`; empty when it has none.
    fn output_unit(&self, i: usize) -> &str {
        let _ = i;
        ""
    }
    /// The right-hand side: writes `xdot = f(t, x, u)`.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]);
    /// The outputs: writes `y = h(t, x, u)`.
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]);
    /// Total energy (kinetic + gravity + springs) at `(t, x, u)`.
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64;
    /// The exact Jacobian `∂f/∂x` at `(t, x, u)`, written row-major into `a` (`n_states²`
    /// values). Returns `false` when the model has none (then implicit integrators fall back to
    /// finite differences); generated models with their linearization return `true`.
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        let _ = (t, x, u, a);
        false
    }
    /// The exact input Jacobian `∂f/∂u` at `(t, x, u)`, written row-major into `b`
    /// (`n_states × n_inputs` values: row `i` holds `∂ẋᵢ/∂u₀ … ∂ẋᵢ/∂u_{m−1}`). Returns `false`
    /// when the model has none, like [`jacobian`](Self::jacobian); generated models with their
    /// linearization return `true`.
    ///
    /// With [`jacobian`](Self::jacobian) it gives the exact Jacobian `A + B K` of a continuous
    /// state feedback `u = u₀(t) + K x` closed around the model
    /// ([`StateFeedback`](crate::StateFeedback)), which stiff integrators need.
    fn input_jacobian(&self, t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
        let _ = (t, x, u, b);
        false
    }
    /// Both Jacobians at once, `∂f/∂x` into `a` and `∂f/∂u` into `b` (row-major); returns
    /// `false` unless the model has both. The default calls [`jacobian`](Self::jacobian) and
    /// [`input_jacobian`](Self::input_jacobian); generated models compute the two in one pass.
    fn jacobians(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        self.jacobian(t, x, u, a) && self.input_jacobian(t, x, u, b)
    }
    /// The exact output Jacobians `C = ∂h/∂x` into `c` (`n_outputs × n_states`) and
    /// `D = ∂h/∂u` into `d` (`n_outputs × n_inputs`), row-major; returns `false` when the model
    /// has none (generated models with their linearization return `true`).
    fn output_jacobians(&self, t: f64, x: &[f64], u: &[f64], c: &mut [f64], d: &mut [f64]) -> bool {
        let _ = (t, x, u, c, d);
        false
    }
    /// The default initial state (from the spec's `initial` values).
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.n_states()]
    }
}

/// A model before its parameters are bound: what a generated module's `Family` offers, and
/// what the registry of a generated crate (`MODELS` in its `models.rs`) lists, so a tool can
/// enumerate the compiled models and build any of them for any parameter values.
pub trait ModelFamily: Sync {
    /// The model's name (its module's name when the spec did not ask for another).
    fn name(&self) -> &'static str;
    /// The spec file the module was generated from, as the generator was given it.
    fn spec_file(&self) -> &'static str;
    /// The digest of that spec file's text when it was generated (`gimbalgen_spec::digest`):
    /// a spec whose digest differs has changed since, and the compiled model is stale.
    fn spec_digest(&self) -> &'static str;
    /// The parameter names, in the order [`instantiate`](Self::instantiate) takes values.
    fn param_names(&self) -> &'static [&'static str];
    /// The parameter units, in the same order.
    fn param_units(&self) -> &'static [&'static str];
    /// The spec's default parameter values, in the same order.
    fn default_params(&self) -> Vec<f64>;
    /// The model with `params` bound (one value per parameter, in order), once they meet the
    /// spec's physical requirements (generated modules check them with `check_parameters`).
    fn instantiate(&self, params: &[f64]) -> Result<Box<dyn Model + Send + Sync>, ParamError>;
    /// The model at [`LANES`] parameter sets evaluated together ([`ModelLanes`]), checked as
    /// [`instantiate`](Self::instantiate) checks them; `Ok(None)` (the default) when its module
    /// has no batched right-hand side, and callers evaluate lane by lane.
    fn instantiate_lanes(
        &self,
        params: [&[f64]; LANES],
    ) -> Result<Option<Box<dyn ModelLanes>>, ParamError> {
        let _ = params;
        Ok(None)
    }
}

/// The lanes of a batched evaluation ([`ModelLanes`]): four states at once.
pub const LANES: usize = 4;

/// [`LANES`] models of one family, each with its parameters, whose right-hand sides are
/// evaluated together: a generated module's `SystemLanes` (its `rhs_lanes`).
pub trait ModelLanes: Send + Sync {
    /// Writes `xdot = f(t, x, u)` for every lane, structure of arrays: `x[i][l]` is state `i`
    /// of lane `l` (`n_states` rows of `x` and `xdot`, `n_inputs` of `u`). Each lane gets
    /// exactly what [`Model::rhs`] of its model gives.
    fn rhs_lanes(&self, t: f64, x: &[[f64; LANES]], u: &[[f64; LANES]], xdot: &mut [[f64; LANES]]);
}

/// Why a family cannot bind parameter values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The wrong number of values.
    #[error(transparent)]
    Count(#[from] ParamCount),
    /// A value breaks a physical requirement of the spec.
    #[error(transparent)]
    Invalid(#[from] InvalidParams),
}

/// Parameter values breaking a physical requirement the spec validator checks at the defaults
/// (a negative mass, an inertia tensor no rigid body has, a smoothing rate that is not > 0).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {requirement} (model `{model}`)")]
pub struct InvalidParams {
    /// The model's name.
    pub model: &'static str,
    /// The field path in the spec of the quantity that breaks it (`bodies[1].inertia`).
    pub path: &'static str,
    /// What must hold.
    pub requirement: &'static str,
    /// The parameters the quantity depends on: one of them has a wrong value.
    pub params: &'static [&'static str],
}

/// A family was given the wrong number of parameter values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("model `{model}` has {expected} parameters but {got} values were given")]
pub struct ParamCount {
    /// The model's name.
    pub model: &'static str,
    /// How many parameters it has.
    pub expected: usize,
    /// How many values were given.
    pub got: usize,
}
