//! [`CliError`]: every way a command can fail, each with a message that names the place and
//! says what to do. `main` prints it after `error: ` and exits with status 1.

use std::path::PathBuf;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The spec did not load or validate (the message names file, line/column or field path).
    #[error("{0}")]
    Spec(#[from] gimbalgen_spec::SpecError),
    /// Deriving or emitting the model failed.
    #[error("{0}")]
    Codegen(#[from] gimbalgen_codegen::CodegenError),
    /// The simulation could not start or stopped.
    #[error("simulation failed: {0}")]
    Sim(#[from] gimbalgen_runtime::SimError),
    /// A scenario or sweep could not be read, prepared or run.
    #[error("{0}")]
    Scenario(#[from] gimbalgen_sim::scenario::ScenarioError),
    /// Writing a CSV file or a plot failed.
    #[error("{0}")]
    Output(#[from] gimbalgen_sim::OutputError),
    /// Writing a file failed.
    #[error("cannot write `{}`: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Writing the command's report to standard output failed.
    #[error("cannot write to standard output: {0}")]
    Stdout(#[from] std::io::Error),
    /// Writing the report as JSON failed.
    #[error("cannot format the report as JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The command line names something that does not exist or asks for something impossible.
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// A usage error with this message.
    pub fn usage(message: impl Into<String>) -> Self {
        CliError::Usage(message.into())
    }
}
