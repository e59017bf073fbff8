//! Hand-written models with closed-form solutions, shared by the test files.

use gimbalgen_runtime::Model;

/// `x'' = -ω²x` as states `[x, v]`; output `position = x`. From `(1, 0)`: `x = cos ωt`,
/// `v = -ω sin ωt`.
pub struct Oscillator {
    /// Angular frequency ω (rad/s).
    pub omega: f64,
}

impl Model for Oscillator {
    fn name(&self) -> &str {
        "oscillator"
    }
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> &str {
        ["x", "v"][i]
    }
    fn input_name(&self, _: usize) -> &str {
        unreachable!("the oscillator has no inputs")
    }
    fn output_name(&self, _: usize) -> &str {
        "position"
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = -self.omega * self.omega * x[0];
    }
    fn outputs(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = x[0];
    }
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + 0.5 * self.omega * self.omega * x[0] * x[0]
    }
}

/// `x' = -λx`: `x = x0·exp(-λt)`.
pub struct Decay {
    /// Decay rate λ (1/s).
    pub rate: f64,
}

impl Model for Decay {
    fn name(&self) -> &str {
        "decay"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        0
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, _: usize) -> &str {
        unreachable!("no inputs")
    }
    fn output_name(&self, _: usize) -> &str {
        unreachable!("no outputs")
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = -self.rate * x[0];
    }
    fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
}

/// `x' = -a·x + force`, output `x_plus_force = x + force`.
pub struct Forced {
    /// Decay rate `a` (1/s).
    pub a: f64,
}

impl Forced {
    /// The solution for `force = sin ωt` from `x(0) = x0`.
    pub fn exact_under_sine(&self, x0: f64, omega: f64, t: f64) -> f64 {
        let a = self.a;
        let d = a * a + omega * omega;
        let particular = |t: f64| (a * (omega * t).sin() - omega * (omega * t).cos()) / d;
        particular(t) + (x0 - particular(0.0)) * (-a * t).exp()
    }
}

impl Model for Forced {
    fn name(&self) -> &str {
        "forced"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, _: usize) -> &str {
        "force"
    }
    fn output_name(&self, _: usize) -> &str {
        "x_plus_force"
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = -self.a * x[0] + u[0];
    }
    fn outputs(&self, _t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        y[0] = x[0] + u[0];
    }
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
}

/// `ẋ = v`, `v̇ = force / mass` as states `[x, v]`, one input `force`, with its exact
/// Jacobians.
pub struct DoubleIntegrator {
    /// The mass (kg).
    pub mass: f64,
}

impl Model for DoubleIntegrator {
    fn name(&self) -> &str {
        "double integrator"
    }
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        0
    }
    fn state_name(&self, i: usize) -> &str {
        ["x", "v"][i]
    }
    fn input_name(&self, _: usize) -> &str {
        "force"
    }
    fn output_name(&self, _: usize) -> &str {
        unreachable!("no outputs")
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = u[0] / self.mass;
    }
    fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * self.mass * x[1] * x[1]
    }
    fn jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        true
    }
    fn input_jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], b: &mut [f64]) -> bool {
        b.copy_from_slice(&[0.0, 1.0 / self.mass]);
        true
    }
}

/// `theta' = rate` until `t_nan`, NaN from then on.
pub struct NanAfter {
    /// When the derivative turns NaN (s).
    pub t_nan: f64,
    /// `theta'` until then.
    pub rate: f64,
}

impl Model for NanAfter {
    fn name(&self) -> &str {
        "nan_after"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        0
    }
    fn state_name(&self, _: usize) -> &str {
        "theta"
    }
    fn input_name(&self, _: usize) -> &str {
        unreachable!("no inputs")
    }
    fn output_name(&self, _: usize) -> &str {
        unreachable!("no outputs")
    }
    fn rhs(&self, t: f64, _x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = if t >= self.t_nan { f64::NAN } else { self.rate };
    }
    fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
    fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
        0.0
    }
}

/// `x' = -x²`: from `x(0) = x0`, `x = x0 / (1 + x0·t)`.
pub struct Riccati;

impl Model for Riccati {
    fn name(&self) -> &str {
        "riccati"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        0
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, _: usize) -> &str {
        unreachable!("no inputs")
    }
    fn output_name(&self, _: usize) -> &str {
        unreachable!("no outputs")
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = -x[0] * x[0];
    }
    fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        x[0]
    }
}
