//! [`ScenarioError`]: why a scenario could not be read, prepared or run.

use crate::control::ControlError;
use crate::output::OutputError;
use crate::profile::ProfileError;
use crate::summary::SummaryError;
use gimbalgen_runtime::{LinearPlantError, SimError};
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
    /// The plant could not be built.
    #[error("plant: {0}")]
    Plant(#[from] LinearPlantError),
    /// The simulation failed.
    #[error("simulation failed: {0}")]
    Sim(#[from] SimError),
    /// The summary could not be made.
    #[error("{0}")]
    Summary(#[from] SummaryError),
    /// Writing a file failed.
    #[error("{0}")]
    Output(#[from] OutputError),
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
