//! [`EvalModel`]: a spec's [`Evaluator`] as a runtime [`Model`], so any spec runs through the
//! runtime's integrators without a rebuild — the CLI's `simulate`, `trim`, scenario runs and
//! sweeps of a spec, and the Python package's `load(spec)`. Threads can share one (its scratch
//! memory sits behind a mutex, uncontended when each thread or run has its own instance).
//!
//! Behind the `runtime-model` feature: it is the one place codegen depends on
//! gimbalgen-runtime (the runtime itself stays free of codegen).

use crate::{Evaluator, Workspace};
use gimbalgen_runtime::Model;
use std::sync::{Mutex, MutexGuard};

/// An evaluator with its parameters bound, and the scratch its calls need.
pub struct EvalModel {
    evaluator: Evaluator,
    scratch: Mutex<Scratch>,
}

/// Scratch memory of the evaluator calls.
struct Scratch {
    workspace: Workspace,
    /// `∂f/∂x` or `∂f/∂u`, whichever a call does not want.
    other: Vec<f64>,
}

impl EvalModel {
    /// Wraps an evaluator (with its parameters already set and checked).
    pub fn new(evaluator: Evaluator) -> Self {
        let layout = &evaluator.model.layout;
        let n = layout.states.len();
        let other = vec![0.0; n * n.max(layout.inputs.len())];
        let scratch = Mutex::new(Scratch {
            workspace: evaluator.workspace(),
            other,
        });
        EvalModel { evaluator, scratch }
    }

    /// The evaluator.
    pub fn evaluator(&self) -> &Evaluator {
        &self.evaluator
    }

    fn scratch(&self) -> MutexGuard<'_, Scratch> {
        // A panic cannot leave the scratch inconsistent: every call overwrites what it reads.
        self.scratch.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The mass matrix `M` of `M q̈ = f`, row-major (`n_speeds²` values).
    pub fn mass_matrix(&self, t: f64, x: &[f64], u: &[f64]) -> Vec<f64> {
        let n = self.evaluator.model.layout.n_speeds;
        let mut m = vec![0.0; n * n];
        let s = &mut *self.scratch();
        self.evaluator
            .mass_matrix(t, x, u, &mut m, &mut s.workspace);
        m
    }
}

impl Model for EvalModel {
    fn name(&self) -> &str {
        &self.evaluator.model.name
    }
    fn n_states(&self) -> usize {
        self.evaluator.model.layout.states.len()
    }
    fn n_inputs(&self) -> usize {
        self.evaluator.model.layout.inputs.len()
    }
    fn n_outputs(&self) -> usize {
        self.evaluator.model.outputs.len()
    }
    fn state_name(&self, i: usize) -> &str {
        &self.evaluator.model.layout.states[i].name
    }
    fn input_name(&self, i: usize) -> &str {
        &self.evaluator.model.layout.inputs[i].name
    }
    fn output_name(&self, i: usize) -> &str {
        &self.evaluator.model.outputs[i].name
    }
    fn state_unit(&self, i: usize) -> &str {
        &self.evaluator.model.layout.states[i].unit
    }
    fn input_unit(&self, i: usize) -> &str {
        &self.evaluator.model.layout.inputs[i].unit
    }
    fn output_unit(&self, i: usize) -> &str {
        &self.evaluator.model.outputs[i].unit
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        let s = &mut *self.scratch();
        self.evaluator.rhs(t, x, u, xdot, &mut s.workspace);
    }
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        let s = &mut *self.scratch();
        self.evaluator.outputs(t, x, u, y, &mut s.workspace);
    }
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
        let s = &mut *self.scratch();
        self.evaluator.energy(t, x, u, &mut s.workspace)
    }
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        let s = &mut *self.scratch();
        let b = &mut s.other[..x.len() * u.len()];
        self.evaluator.jacobians(t, x, u, a, b, &mut s.workspace);
        true
    }
    fn input_jacobian(&self, t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
        let s = &mut *self.scratch();
        let a = &mut s.other[..x.len() * x.len()];
        self.evaluator.jacobians(t, x, u, a, b, &mut s.workspace);
        true
    }
    fn jacobians(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        let s = &mut *self.scratch();
        self.evaluator.jacobians(t, x, u, a, b, &mut s.workspace);
        true
    }
    fn output_jacobians(&self, t: f64, x: &[f64], u: &[f64], c: &mut [f64], d: &mut [f64]) -> bool {
        let s = &mut *self.scratch();
        self.evaluator
            .output_jacobians(t, x, u, c, d, &mut s.workspace);
        true
    }
    fn initial_state(&self) -> Vec<f64> {
        self.evaluator.model.layout.initial.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DerivedModel;

    fn pendulum() -> EvalModel {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../model-spec/models/simple_pendulum.json");
        let spec = gimbalgen_spec::load(&path).unwrap();
        EvalModel::new(Evaluator::new(DerivedModel::derive(&spec).unwrap()))
    }

    #[test]
    fn pendulum_rhs_and_jacobians_are_the_closed_form() {
        // m l² θ̈ = -m g l sin θ + τ, with m = 1 kg, l = 1 m (the spec's defaults)
        let model = pendulum();
        let (theta, omega, tau, g) = (0.3f64, 0.7, 0.2, 9.80665);
        let mut f = [f64::NAN; 2];
        model.rhs(0.0, &[theta, omega], &[tau], &mut f);
        assert!((f[0] - omega).abs() < 1e-15 && (f[1] - (-g * theta.sin() + tau)).abs() < 1e-13);
        let (mut a, mut b) = ([f64::NAN; 4], [f64::NAN; 2]);
        assert!(model.jacobian(0.0, &[theta, omega], &[tau], &mut a));
        assert!(model.input_jacobian(0.0, &[theta, omega], &[tau], &mut b));
        let expected = [0.0, 1.0, -g * theta.cos(), 0.0];
        for (got, want) in a.iter().zip(expected) {
            assert!((got - want).abs() < 1e-13, "{a:?} vs {expected:?}");
        }
        assert_eq!(b, [0.0, 1.0]);
        assert_eq!(model.mass_matrix(0.0, &[theta, omega], &[tau]), [1.0]);
        assert_eq!((model.state_name(0), model.state_unit(0)), ("theta", "rad"));
    }

    #[test]
    fn threads_share_one_model() {
        let model = pendulum();
        let mut serial = [0.0; 2];
        model.rhs(0.0, &[1.0, 0.0], &[0.0], &mut serial);
        std::thread::scope(|s| {
            for _ in 0..2 {
                s.spawn(|| {
                    for _ in 0..1000 {
                        let mut f = [0.0; 2];
                        model.rhs(0.0, &[1.0, 0.0], &[0.0], &mut f);
                        assert_eq!(f, serial);
                    }
                });
            }
        });
    }
}
