//! Hand-written models with closed-form solutions, shared by the test files.

use gimbalgen_runtime::Model;

/// `x'' = -ω²x` as states `[x, v]`; output `position = x`. From `(1, 0)`: `x = cos ωt`,
/// `v = -ω sin ωt`.
pub struct Oscillator {
    /// Angular frequency ω (rad/s).
    pub omega: f64,
}

impl Model for Oscillator {
    crate::model_signals!("oscillator", states: ["x", "v"], inputs: [], outputs: ["position"]);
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
    crate::model_signals!("decay", states: ["x"], inputs: [], outputs: []);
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
    crate::model_signals!("forced", states: ["x"], inputs: ["force"], outputs: ["x_plus_force"]);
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
    crate::model_signals!("double integrator", states: ["x", "v"], inputs: ["force"], outputs: []);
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
    crate::model_signals!("nan_after", states: ["theta"], inputs: [], outputs: []);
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
    crate::model_signals!("riccati", states: ["x"], inputs: [], outputs: []);
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = -x[0] * x[0];
    }
    fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        x[0]
    }
}
