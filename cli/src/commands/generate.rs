//! `gimbalgen generate SPEC -o FILE.rs`: writes the Rust module a spec generates — what
//! `gimbalgen-models` compiles, with the linearization unless `--no-linearization` — for use in
//! another crate. A module of more than `--max-ops` operations is an error before any code is
//! built.

use super::derive_model;
use crate::error::CliError;
use clap::Args;
use gimbalgen_codegen::{CodegenError, EmitOptions, emit_module};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// The Rust file to write (its folder is created if needed).
    #[arg(short = 'o', long = "output", value_name = "FILE.rs")]
    pub output: PathBuf,
    /// Leave out the `gimbalgen_runtime::Model` implementation, so the module depends on
    /// nothing.
    #[arg(long)]
    pub no_runtime: bool,
    /// Leave out the linearization (`jacobians`, `output_jacobians`, `descriptor` and the
    /// sparsity patterns): of a long chain it is most of the code.
    #[arg(long)]
    pub no_linearization: bool,
    /// The most operations the module may have; a larger model is an error before any code
    /// is built (generating takes about 2 KB of memory per operation).
    #[arg(long, value_name = "N", default_value_t = gimbalgen_codegen::MAX_EMIT_OPS)]
    pub max_ops: usize,
}

/// Runs `generate`.
pub fn run(args: &GenerateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (_, model) = derive_model(&args.spec, !args.no_linearization)?;
    // `derive` has read it already: a read error here is a file changed underneath
    let limit = gimbalgen_spec::MAX_SPEC_BYTES;
    let text = gimbalgen_spec::read_text(&args.spec, limit, "a spec file").map_err(|e| {
        CliError::usage(format!(
            "{}: cannot read the spec: {e}",
            args.spec.display()
        ))
    })?;
    let opts = EmitOptions {
        source: args.spec.display().to_string(),
        spec_file: args.spec.display().to_string(),
        spec_digest: gimbalgen_spec::digest(&text),
        runtime_impl: !args.no_runtime,
        linearization: !args.no_linearization,
        max_ops: args.max_ops,
        ..EmitOptions::default()
    };
    let code = emit_module(&model, &opts).map_err(|e| CodegenError::InFile {
        file: args.spec.clone(),
        source: Box::new(e),
    })?;
    let write_error = |source| CliError::Write {
        path: args.output.clone(),
        source,
    };
    if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(write_error)?;
    }
    std::fs::write(&args.output, &code).map_err(write_error)?;
    writeln!(
        out,
        "wrote {}: module `{}`, {} lines, rhs {}",
        args.output.display(),
        model.name,
        code.lines().count(),
        model.rhs_ops()
    )?;
    Ok(())
}
