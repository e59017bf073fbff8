//! [`EvalModel`]: a spec's [`Evaluator`] as a runtime [`Model`] that threads can share (its
//! scratch memory behind a mutex, so one instance serves a Python caller and the ensemble
//! runs each have their own), with the mass matrix the evaluator also computes.

use gimbalgen_codegen::{Evaluator, Workspace};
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
