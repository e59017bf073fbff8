//! [`ScenarioError`]: why a scenario could not be read, prepared or run.

use crate::control::ControlError;
use crate::output::OutputError;
use crate::profile::ProfileError;
use crate::summary::SummaryError;
use gimbalgen_runtime::{InvalidParams, LinearPlantError, ParamError, SimError, StiffFailure};
use std::path::PathBuf;

/// Why a scenario could not be read, prepared or run.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a valid scenario (JSON syntax, a missing or unknown field, a wrong type).
    #[error("{}:{line}:{column}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// serde_json's message, without the position.
        message: String,
    },
    /// A field is inconsistent with the model or out of range.
    #[error("scenario field `{field}`: {reason}")]
    Invalid {
        /// The field's path.
        field: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A profile is invalid or its table unreadable.
    #[error("{0}")]
    Profile(#[from] ProfileError),
    /// A controller block rejected its settings.
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// The parameter values break a physical requirement of the model's spec; `settings`
    /// names the values to blame and where they came from (`parameters.LC = -350`).
    #[error("{settings}: {source}")]
    Params {
        /// The values to blame.
        settings: String,
        /// The requirement they break.
        source: InvalidParams,
    },
    /// The plant could not be built.
    #[error("plant: {0}")]
    Plant(#[from] LinearPlantError),
    /// The simulation failed.
    #[error("simulation failed: {0}{hint}", hint = budget_hint(.0))]
    Sim(#[from] SimError),
    /// The summary could not be made.
    #[error("{0}")]
    Summary(#[from] SummaryError),
    /// Writing a file failed.
    #[error("{0}")]
    Output(#[from] OutputError),
}

/// Where a used-up budget is raised.
fn budget_hint(e: &SimError) -> &'static str {
    match e {
        SimError::TooManySteps { .. }
        | SimError::StiffStepFailed {
            reason: StiffFailure::TooManySteps { .. },
            ..
        } => "; max_steps in the scenario or sweep file, or --max-steps, raises the budget",
        SimError::OverTime { .. } => {
            "; max_wall_s in the scenario or sweep file, or --max-wall-s, raises the budget"
        }
        _ => "",
    }
}

/// `e`, and when it is a requirement broken by the parameter values `params` (of the model
/// whose parameters are `names`, with defaults `defaults`), [`ScenarioError::Params`] blaming
/// the values that differ from the defaults, each named `<prefix><name>`.
pub(super) fn plant_error(
    e: LinearPlantError,
    (names, defaults, params): (&[String], &[f64], &[f64]),
    prefix: &str,
) -> ScenarioError {
    let LinearPlantError::Params(ParamError::Invalid(source)) = e else {
        return ScenarioError::Plant(e);
    };
    let blamed: Vec<String> = (0..names.len())
        .filter(|&i| source.params.contains(&names[i].as_str()) && params[i] != defaults[i])
        .map(|i| format!("{prefix}{} = {}", names[i], params[i]))
        .collect();
    let settings = if blamed.is_empty() {
        "the parameter values".to_string()
    } else {
        blamed.join(", ")
    };
    ScenarioError::Params { settings, source }
}

impl ScenarioError {
    /// A JSON error in the file `path`, with serde_json's " at line L column C" moved into
    /// the place.
    pub(crate) fn json(path: &std::path::Path, e: &serde_json::Error) -> Self {
        let full = e.to_string();
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        ScenarioError::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: full.strip_suffix(&suffix).unwrap_or(&full).to_string(),
        }
    }
}

pub(super) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}
