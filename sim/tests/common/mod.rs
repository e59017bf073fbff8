//! What the stick–slip and end-stop tests share: a spec run through the tape evaluator as a
//! runtime [`Model`] ([`Evaluated`]).

use gimbalgen_codegen::{Evaluator, Workspace};
use gimbalgen_runtime::Model;
use std::cell::RefCell;

/// A spec (JSON text) run through the evaluator, with exact Jacobians.
pub struct Evaluated {
    evaluator: Evaluator,
    workspace: RefCell<Workspace>,
}

impl Evaluated {
    /// Derives `json`; panics with the error if the spec is invalid.
    pub fn new(json: &str) -> Self {
        let spec = gimbalgen_spec::from_str(json, "test.json").expect("spec parses");
        let evaluator = Evaluator::from_spec(&spec).expect("spec derives");
        Self {
            workspace: RefCell::new(evaluator.workspace()),
            evaluator,
        }
    }
}

impl Model for Evaluated {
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
        self.evaluator
            .rhs(t, x, u, xdot, &mut self.workspace.borrow_mut());
    }
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        self.evaluator
            .outputs(t, x, u, y, &mut self.workspace.borrow_mut());
    }
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
        self.evaluator
            .energy(t, x, u, &mut self.workspace.borrow_mut())
    }
    fn jacobians(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        self.evaluator
            .jacobians(t, x, u, a, b, &mut self.workspace.borrow_mut());
        true
    }
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        let mut b = vec![0.0; self.n_states() * self.n_inputs()];
        self.jacobians(t, x, u, a, &mut b)
    }
    fn input_jacobian(&self, t: f64, x: &[f64], u: &[f64], b: &mut [f64]) -> bool {
        let mut a = vec![0.0; self.n_states() * self.n_states()];
        self.jacobians(t, x, u, &mut a, b)
    }
    fn initial_state(&self) -> Vec<f64> {
        self.evaluator.model.layout.initial.clone()
    }
}

/// A wheel of inertia `J` on a bearing about z (no gravity), turned by the input torque `tau`
/// and by a torsion spring `k` to the drive angle `drive` (an input), with `extra` force
/// elements (JSON objects, comma separated) on its coordinate `theta`.
pub fn wheel(inertia: f64, spring: f64, extra: &str) -> String {
    format!(
        r#"{{
  "name": "wheel",
  "units": {{ "system": "si" }},
  "parameters": [
    {{ "name": "J", "value": {inertia} }},
    {{ "name": "k", "value": {spring} }}
  ],
  "inputs": [ {{ "name": "tau" }}, {{ "name": "drive" }} ],
  "bodies": [
    {{
      "name": "wheel",
      "parent": "base",
      "joint": {{ "type": "revolute", "axis": "z", "coordinate": {{ "name": "theta", "initial": 0.0 }} }},
      "mass": 1.0,
      "inertia": {{ "xx": 1.0, "yy": 1.0, "zz": "J" }}
    }}
  ],
  "forces": [
    {{ "type": "actuator", "coordinate": "theta", "torque": "tau" }},
    {{ "type": "generalized_force", "coordinate": "theta", "value": "k*(drive - theta)" }},
    {extra}
  ]
}}"#
    )
}
