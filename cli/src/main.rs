//! # gimbalgen
//!
//! The command-line tool of gimbalgen: it checks a model spec and reports its size and cost
//! (`check`), evaluates its equations at a point (`eval`), simulates it — through the tape
//! evaluator without a rebuild, or as the model compiled into `gimbalgen-models` (`simulate`) —
//! and writes its generated Rust module (`generate`); `linearize`, `equations`, `run` and
//! `sweep` give the linearization, the equations for review, closed-loop scenarios and
//! parameter sweeps; `fmu` builds an FMI 2.0 FMU. Run `gimbalgen --help` for the options.
//!
//! It is the one crate that depends on everything: the spec, the code generator and its
//! evaluator, the compiled models, the runtime and the study crate (gimbalgen-sim).
#![warn(missing_docs)]
// The options' doc comments are clap's `--help` text, where `out/<model>.csv` reads as meant.
#![allow(rustdoc::invalid_html_tags)]

mod assign;
mod commands;
mod compiled;
mod error;
mod fmu_build;
mod progress;
mod scenario_plants;
mod spec_params;
mod spec_plants;

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match commands::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // `--help` and `--version` land here too, on stdout and with success.
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = commands::run(cli.command, &mut out).and_then(|()| Ok(out.flush()?));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`gimbalgen check x | head`): nothing left to tell it.
        Err(error::CliError::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
