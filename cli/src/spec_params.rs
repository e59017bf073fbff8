//! A spec's parameters set by name from `--param` settings ([`set_params`]), on the tape
//! evaluator that [`gimbalgen_codegen::EvalModel`] then runs as a runtime model.

use crate::assign::{self, Assignment, Target};
use crate::error::CliError;
use gimbalgen_codegen::Evaluator;
use gimbalgen_spec::{Scalar, Spec};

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
