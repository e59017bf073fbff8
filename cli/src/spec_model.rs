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
/// The runtime calls [`Model`] methods through `&self`; the workspace sits in a [`RefCell`],
/// borrowed for the duration of each call (calls never nest).
pub struct SpecModel {
    evaluator: Evaluator,
    workspace: RefCell<Workspace>,
}

impl SpecModel {
    /// Wraps an evaluator (with its parameters already set).
    pub fn new(evaluator: Evaluator) -> Self {
        let workspace = RefCell::new(evaluator.workspace());
        SpecModel {
            evaluator,
            workspace,
        }
    }

    /// The units of the states, in state order.
    pub fn state_units(&self) -> Vec<String> {
        let states = &self.evaluator.model.layout.states;
        states.iter().map(|s| s.unit.clone()).collect()
    }

    /// The units of the outputs, in output order.
    pub fn output_units(&self) -> Vec<String> {
        let outputs = &self.evaluator.model.outputs;
        outputs.iter().map(|s| s.unit.clone()).collect()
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
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        let mut ws = self.workspace.borrow_mut();
        self.evaluator.rhs(t, x, u, xdot, &mut ws);
    }
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        let mut ws = self.workspace.borrow_mut();
        self.evaluator.outputs(t, x, u, y, &mut ws);
    }
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
        let mut ws = self.workspace.borrow_mut();
        self.evaluator.energy(t, x, u, &mut ws)
    }
    fn initial_state(&self) -> Vec<f64> {
        self.evaluator.model.layout.initial.clone()
    }
}

/// Sets the evaluator's numeric parameters from `--param` settings.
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
    Ok(())
}
