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
    /// The module would be larger than [`crate::EmitOptions::max_ops`] allows: stopped
    /// before emitting, since emission takes about 2 KB of memory per operation.
    #[error(
        "model `{model}`: the generated code would have {ops} operations ({linearization} of \
         them the linearization), more than the limit of {limit} (about 2 KB of memory each \
         while generating, so about {memory_mb} MB); leave the linearization out \
         (`gimbalgen generate --no-linearization`, `Builder::linearization(false)`), or raise \
         the limit (`--max-ops`, `Builder::max_ops`) if the memory is there"
    )]
    TooLarge {
        /// The model.
        model: String,
        /// The operations the module would have.
        ops: usize,
        /// How many of them are the linearization's.
        linearization: usize,
        /// The limit.
        limit: usize,
        /// The memory emission would take, in megabytes (estimated).
        memory_mb: usize,
    },
    /// The emitted code did not parse (a bug in the emitter).
    #[error("internal error: emitted code for `{model}` does not parse: {message}")]
    Emit {
        /// The model.
        model: String,
        /// The parser's message.
        message: String,
    },
    /// The linearization was asked of a model derived without it.
    #[error(
        "model `{model}` was derived without its linearization: derive it with \
         `DerivedModel::derive` (or call `DerivedModel::linearize`) before emitting it"
    )]
    NotLinearized {
        /// The model.
        model: String,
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
