//! What the stick–slip and end-stop tests share: a spec run through the tape evaluator as a
//! runtime `Model` ([`evaluated`], codegen's `EvalModel`).

use gimbalgen_codegen::{EvalModel, Evaluator};

/// A spec (JSON text) run through the evaluator, with exact Jacobians; panics with the error
/// if the spec is invalid.
pub fn evaluated(json: &str) -> EvalModel {
    let spec = gimbalgen_spec::from_str(json, "test.json").expect("spec parses");
    EvalModel::new(Evaluator::from_spec(&spec).expect("spec derives"))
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
