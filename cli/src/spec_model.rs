//! A spec run through the tape evaluator: [`SpecModel`] makes an [`Evaluator`] a runtime
//! [`Model`], and [`set_params`] sets its parameters by name.

use crate::assign::{self, Assignment, Target};
use crate::error::CliError;
use gimbalgen_codegen::{Evaluator, Workspace};
use gimbalgen_runtime::Model;
use gimbalgen_spec::{Scalar, Spec};
use std::cell::RefCell;

/// An evaluated model with the scratch memory its calls need.
///
/// The runtime calls [`Model`] methods through `&self`; the scratch sits in a [`RefCell`],
/// borrowed for the duration of each call (calls never nest).
pub struct SpecModel {
    evaluator: Evaluator,
    scratch: RefCell<Scratch>,
}

/// Scratch memory of the evaluator calls.
struct Scratch {
    workspace: Workspace,
    /// `∂f/∂u`, which [`Evaluator::jacobians`] writes beside `∂f/∂x`.
    jacobian_b: Vec<f64>,
    /// `∂f/∂x`, for [`Model::input_jacobian`].
    jacobian_a: Vec<f64>,
}

impl SpecModel {
    /// Wraps an evaluator (with its parameters already set).
    pub fn new(evaluator: Evaluator) -> Self {
        let layout = &evaluator.model.layout;
        let scratch = Scratch {
            workspace: evaluator.workspace(),
            jacobian_b: vec![0.0; layout.states.len() * layout.inputs.len()],
            jacobian_a: vec![0.0; layout.states.len() * layout.states.len()],
        };
        SpecModel {
            evaluator,
            scratch: RefCell::new(scratch),
        }
    }
}

impl Model for SpecModel {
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
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator.rhs(t, x, u, xdot, &mut s.workspace);
    }
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator.outputs(t, x, u, y, &mut s.workspace);
    }
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator.energy(t, x, u, &mut s.workspace)
    }
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator
            .jacobians(t, x, u, a, &mut s.jacobian_b, &mut s.workspace);
        true
    }
    fn input_jacobian(&self, t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator
            .jacobians(t, x, u, &mut s.jacobian_a, b, &mut s.workspace);
        true
    }
    fn jacobians(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator.jacobians(t, x, u, a, b, &mut s.workspace);
        true
    }
    fn output_jacobians(&self, t: f64, x: &[f64], u: &[f64], c: &mut [f64], d: &mut [f64]) -> bool {
        let s = &mut *self.scratch.borrow_mut();
        self.evaluator
            .output_jacobians(t, x, u, c, d, &mut s.workspace);
        true
    }
    fn initial_state(&self) -> Vec<f64> {
        self.evaluator.model.layout.initial.clone()
    }
}

/// Sets the evaluator's numeric parameters from `--param` settings, and checks them against
/// the spec's physical requirements (the error names the setting and the spec field).
///
/// A formula parameter of the spec is recomputed from the parameters it uses, so setting it
/// is an error that says which formula to change instead.
pub fn set_params(
    evaluator: &mut Evaluator,
    spec: &Spec,
    settings: &[Assignment],
) -> Result<(), CliError> {
    for s in settings {
        let formula = spec.parameters.iter().find_map(|p| match &p.value {
            Scalar::Formula(f) if p.name == s.name => Some(f),
            _ => None,
        });
        if let Some(formula) = formula {
            return Err(CliError::usage(format!(
                "parameter `{}` is the formula `{formula}` in the spec; set the parameters it \
                 uses instead, or edit the spec",
                s.name
            )));
        }
    }
    let names: Vec<String> = evaluator
        .model
        .layout
        .params
        .iter()
        .map(|p| p.name.clone())
        .collect();
    let target = Target {
        what: "parameter",
        option: "--param",
        model: &evaluator.model.name,
    };
    let mut values = evaluator.params.clone();
    assign::apply(settings, &names, &mut values, target)?;
    evaluator.params = values;
    evaluator
        .check_params()
        .map_err(|v| CliError::usage(format!("{}: {v}", assign::blamed(settings, &v.params))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use gimbalgen_codegen::DerivedModel;

    fn shipped(model: &str) -> (Spec, SpecModel) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../model-spec/models/{model}.json"));
        let spec = gimbalgen_spec::load(&path).unwrap();
        let evaluator = Evaluator::new(DerivedModel::derive(&spec).unwrap());
        (spec, SpecModel::new(evaluator))
    }

    #[test]
    fn pendulum_jacobian_is_the_closed_form() {
        let (_, model) = shipped("simple_pendulum");
        let (theta, g, l) = (0.3f64, 9.80665, 1.0);
        let mut a = [f64::NAN; 4];
        assert!(model.jacobian(0.0, &[theta, 0.7], &[0.2], &mut a));
        let expected = [0.0, 1.0, -(g / l) * theta.cos(), 0.0];
        for (got, want) in a.iter().zip(expected) {
            assert!((got - want).abs() < 1e-13, "{a:?} vs {expected:?}");
        }
    }

    #[test]
    fn evaluated_model_matches_the_compiled_one() {
        use gimbalgen_models::double_pendulum as dp;
        let (_, model) = shipped("double_pendulum");
        let compiled = dp::System::default();
        let (x, u) = ([0.4, -1.1, 0.3, 2.0], [0.5, -0.25]);
        let (mut f1, mut f2) = ([0.0; 4], [0.0; 4]);
        model.rhs(0.0, &x, &u, &mut f1);
        compiled.rhs(0.0, &x, &u, &mut f2);
        let (mut a1, mut a2) = ([0.0; 16], [0.0; 16]);
        assert!(model.jacobian(0.0, &x, &u, &mut a1));
        assert!(compiled.jacobian(0.0, &x, &u, &mut a2));
        for (p, q) in f1.iter().chain(&a1).zip(f2.iter().chain(&a2)) {
            assert!((p - q).abs() <= 1e-12 * p.abs().max(1.0), "{p} vs {q}");
        }
        let (e1, e2) = (model.energy(0.0, &x, &u), compiled.energy(0.0, &x, &u));
        assert!((e1 - e2).abs() <= 1e-12 * e1.abs().max(1.0));
        assert_eq!(model.initial_state(), compiled.initial_state());
    }
}
