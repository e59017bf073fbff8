//! The plants a scenario's `model` names, for `run` and `sweep`: a compiled model's name, or
//! a spec file's path (relative to the scenario file's folder; `--model` replaces it, a path
//! then relative to the current folder). A spec runs on the compiled
//! model when one has its name and its digest (the spec is the one it was generated from),
//! else through the evaluator ([`SpecPlants`]), which a one-line note on standard error says,
//! with the slowdown to expect.

use crate::error::CliError;
use crate::spec_plants::SpecPlants;
use gimbalgen_codegen::{DerivedModel, Evaluator};
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::scenario::Scenario;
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

/// Where a model was named: the place errors name, and the folder a relative spec path
/// starts from.
struct Source {
    /// `scenarios/x.json: scenario field ``model```, or `--model`.
    place: String,
    /// The folder relative spec paths start from.
    base: PathBuf,
    /// That folder, for messages.
    base_name: &'static str,
}

impl Source {
    fn error(&self, reason: impl std::fmt::Display) -> CliError {
        CliError::usage(format!("{}: {reason}", self.place))
    }
}

/// The plant factory of `scenario`'s model (the scenario file is `file`), or of `model` (the
/// `--model` option, a spec path relative to the current folder) instead; with `evaluator` a
/// spec runs through the evaluator even when a compiled model matches it. `scenario.model`
/// becomes the model's name, the name its plants have.
pub fn for_scenario(
    scenario: &mut Scenario,
    file: &Path,
    model: Option<&str>,
    evaluator: bool,
) -> Result<Box<dyn PlantFactory>, CliError> {
    let (model, source) = match model {
        Some(m) => {
            let source = Source {
                place: "--model".into(),
                base: PathBuf::new(),
                base_name: "the current folder",
            };
            (m.to_string(), source)
        }
        None => {
            // As a `ScenarioError::Invalid` of the field says it.
            let source = Source {
                place: format!("{}: scenario field `model`", file.display()),
                base: base_dir(file),
                base_name: "the scenario file's folder",
            };
            (scenario.model.clone(), source)
        }
    };
    let (factory, name) = resolve(&model, &source, evaluator)?;
    scenario.model = name;
    Ok(factory)
}

/// The plant factory of `model` and the model's name.
fn resolve(
    model: &str,
    source: &Source,
    evaluator: bool,
) -> Result<(Box<dyn PlantFactory>, String), CliError> {
    if !is_spec_path(model) {
        if evaluator {
            let spec = gimbalgen_models::find_model(model)
                .map(|f| format!(" (the spec of `{model}` was {})", f.spec_file()))
                .unwrap_or_default();
            return Err(source.error(format!(
                "--evaluator runs a spec file, but `{model}` is a model name; give the spec's \
                 path instead{spec}"
            )));
        }
        return Ok((compiled_by_name(model, source)?, model.to_string()));
    }
    let path = source.base.join(model);
    let unreadable = |e: &dyn std::fmt::Display| {
        source.error(format!(
            "`{model}` is read as a spec path (relative to {}): {e}",
            source.base_name
        ))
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
    let digest = gimbalgen_spec::digest(&text);
    let family = gimbalgen_models::find_model(&spec.name);
    let why = match family {
        Some(f) if f.spec_digest() == digest && !evaluator => {
            return Ok((Box::new(GeneratedPlants(f)), spec.name));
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
    Ok((Box::new(plants), spec.name))
}

/// The compiled model `name`'s factory; an unknown name is an error listing the compiled
/// models and saying that a spec path works too.
fn compiled_by_name(name: &str, source: &Source) -> Result<Box<dyn PlantFactory>, CliError> {
    if let Some(family) = gimbalgen_models::find_model(name) {
        return Ok(Box::new(GeneratedPlants(family)));
    }
    let names: Vec<&str> = gimbalgen_models::MODELS.iter().map(|m| m.name()).collect();
    let hint = gimbalgen_spec::did_you_mean(name, names.iter().copied());
    Err(source.error(format!(
        "no compiled model `{name}`{hint}; the compiled models are: {}. A spec file works too: \
         give its path (ending in .json, relative to {}) and it runs through the evaluator, no \
         rebuild needed",
        names.join(", "),
        source.base_name
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_end_in_json_or_have_a_separator() {
        for path in [
            "azel.json",
            "specs/azel",
            "../models/x.json",
            "/abs/spec.json",
        ] {
            assert!(is_spec_path(path), "{path}");
        }
        for name in ["balloon_pointing", "azel_gimbal", "json"] {
            assert!(!is_spec_path(name), "{name}");
        }
    }
}
