//! The [`Model`] trait: what a generated (or evaluated) model offers the runtime.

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
    /// ([`StateFeedback`](crate::control::StateFeedback)), which stiff integrators need.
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
    /// The default initial state (from the spec's `initial` values).
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.n_states()]
    }
}
