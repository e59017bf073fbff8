//! The plants a scenario's `model` names, for `run` and `sweep`: a compiled model's name, or
//! a spec file's path (relative to the scenario file's folder). A spec runs on the compiled
//! model when one has its name and its digest (the spec is the one it was generated from),
//! else through the evaluator ([`SpecPlants`]), which a one-line note on standard error says,
//! with the slowdown to expect.

use crate::error::CliError;
use crate::spec_plants::SpecPlants;
use gimbalgen_codegen::{DerivedModel, Evaluator};
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::scenario::{Scenario, ScenarioError};
use std::path::{Path, PathBuf};

/// How much slower a scenario runs through the evaluator than on the compiled model, as
/// measured (release build) on the shipped models: the right-hand side evaluates 16–20× fewer
/// times per second (balloon 6.9e5/s compiled against 3.7e4/s, MICOM mirror 9.2e5/s against
/// 5.8e4/s), and whole runs take 7.5–9× the CPU time (MICOM base motion 0.23 s against 1.73 s,
/// with stick–slip 0.27 s against 2.41 s), the integrator's and controller's own work being
/// the same.
pub const EVALUATOR_SLOWDOWN: &str =
    "expect runs about 8× slower than compiled (each right-hand side about 18× slower)";

/// The folder a scenario file's relative paths start from.
pub fn base_dir(file: &Path) -> PathBuf {
    file.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Whether a scenario's `model` is a spec path rather than a compiled model's name: it ends
/// in `.json` or has a path separator.
pub fn is_spec_path(model: &str) -> bool {
    model.ends_with(".json") || model.contains('/') || model.contains(std::path::MAIN_SEPARATOR)
}

/// The plant factory of `scenario`'s model (the scenario file is `file`); with `evaluator`
/// the spec runs through the evaluator even when a compiled model matches it. A spec path's
/// `scenario.model` becomes the spec's model name, the name the plants have.
pub fn resolve(
    scenario: &mut Scenario,
    file: &Path,
    evaluator: bool,
) -> Result<Box<dyn PlantFactory>, CliError> {
    let model = scenario.model.clone();
    if !is_spec_path(&model) {
        if evaluator {
            let spec = gimbalgen_models::find_model(&model)
                .map(|f| format!(" (the spec of `{model}` was {})", f.spec_file()))
                .unwrap_or_default();
            return Err(invalid(
                file,
                format!(
                    "--evaluator runs a spec file, but `{model}` is a model name; give the \
                     spec's path instead{spec}"
                ),
            ));
        }
        return compiled_by_name(&model, file);
    }
    let path = base_dir(file).join(&model);
    let unreadable = |e: &dyn std::fmt::Display| {
        invalid(
            file,
            format!(
                "`{model}` is read as a spec path (relative to the scenario file's folder): {e}"
            ),
        )
    };
    let text = gimbalgen_spec::read_text(&path, gimbalgen_spec::MAX_SPEC_BYTES, "a spec file")
        .map_err(|e| {
            unreadable(&format!(
                "{}: cannot read the spec file: {e}",
                path.display()
            ))
        })?;
    let spec =
        gimbalgen_spec::from_str(&text, &path.display().to_string()).map_err(|e| unreadable(&e))?;
    scenario.model = spec.name.clone();
    let digest = gimbalgen_spec::digest(&text);
    let family = gimbalgen_models::find_model(&spec.name);
    let why = match family {
        Some(f) if f.spec_digest() == digest && !evaluator => {
            return Ok(Box::new(GeneratedPlants(f)));
        }
        Some(_) if evaluator => format!(
            "--evaluator: running `{}` ({}) through the evaluator",
            path.display(),
            spec.name
        ),
        Some(f) => format!(
            "`{}` differs from the spec compiled as `{}` (digest {digest}, compiled from {}); \
             running it through the evaluator",
            path.display(),
            spec.name,
            f.spec_digest()
        ),
        None => format!(
            "no compiled model is `{}` (from `{}`); running it through the evaluator",
            spec.name,
            path.display()
        ),
    };
    let derived = DerivedModel::derive(&spec).map_err(|e| unreadable(&e))?;
    let plants = SpecPlants::new(Evaluator::new(derived));
    eprintln!("note: {why}, {EVALUATOR_SLOWDOWN}");
    Ok(Box::new(plants))
}

/// The compiled model `name`'s factory; an unknown name is an error on the scenario field
/// listing the compiled models and saying that a spec path works too.
fn compiled_by_name(name: &str, file: &Path) -> Result<Box<dyn PlantFactory>, CliError> {
    if let Some(family) = gimbalgen_models::find_model(name) {
        return Ok(Box::new(GeneratedPlants(family)));
    }
    let names: Vec<&str> = gimbalgen_models::MODELS.iter().map(|m| m.name()).collect();
    let hint = gimbalgen_spec::did_you_mean(name, names.iter().copied());
    Err(invalid(
        file,
        format!(
            "no compiled model `{name}`{hint}; the compiled models are: {}. A spec file works \
             too: give its path (ending in .json, relative to the scenario file's folder) and it \
             runs through the evaluator, no rebuild needed",
            names.join(", ")
        ),
    ))
}

/// An error in the `model` field of the scenario file `file`.
fn invalid(file: &Path, reason: String) -> CliError {
    let e = ScenarioError::Invalid {
        field: "model".into(),
        reason,
    };
    CliError::usage(format!("{}: {e}", file.display()))
}
