//! Errors of derivation and generation. Their `Display` is what a failing `build.rs` prints.

use std::path::PathBuf;

use gimbalgen_spec::SpecError;

/// Why a model could not be derived or emitted.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// The spec failed to load or validate; the message names file, line/column or field.
    #[error("{0}")]
    Spec(#[from] SpecError),
    /// A field could not be lowered (the validator should have caught it).
    #[error("{path}: {message}")]
    Field {
        /// Field path in the spec.
        path: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A spec file was named in a file context.
    #[error("{file}: {source}")]
    InFile {
        /// The spec file.
        file: PathBuf,
        /// The error.
        source: Box<CodegenError>,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The emitted code did not parse (a bug in the emitter).
    #[error("internal error: emitted code for `{model}` does not parse: {message}")]
    Emit {
        /// The model.
        model: String,
        /// The parser's message.
        message: String,
    },
}

impl CodegenError {
    /// An error at a field path.
    pub fn field(path: String, message: impl Into<String>) -> CodegenError {
        CodegenError::Field {
            path,
            message: message.into(),
        }
    }
}
