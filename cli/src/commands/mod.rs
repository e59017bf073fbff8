//! The command line ([`Cli`]) and its subcommands, one module each; [`run()`] dispatches.

mod analyze;
mod check;
mod equations;
mod eval;
mod fmu;
mod generate;
mod linearize;
mod lookup;
mod run;
mod simulate;
mod sweep;
mod sweep_plots;
mod trim;

use crate::assign::Assignment;
use crate::error::CliError;
use crate::spec_params::set_params;
use clap::{Parser, Subcommand};
use gimbalgen_codegen::{DerivedModel, Evaluator};
use gimbalgen_spec::Spec;
use std::io::Write;
use std::path::Path;

/// gimbalgen: equations of motion of gimbal and pointing mechanisms from a JSON model spec.
#[derive(Debug, Parser)]
#[command(name = "gimbalgen", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a spec and summarize it: bodies, coordinates, states, inputs, outputs,
    /// parameters and the operation counts of its functions.
    Check(check::CheckArgs),
    /// Evaluate the right-hand side, mass matrix, forcing, outputs and energy at one point,
    /// printed as JSON with names.
    Eval(eval::EvalArgs),
    /// Simulate a spec (through the evaluator, no rebuild) or a compiled model (`--model`),
    /// writing a CSV file and a plot.
    Simulate(simulate::SimulateArgs),
    /// Write the generated Rust module of a spec.
    Generate(generate::GenerateArgs),
    /// Print A, B, C, D at an operating point with names, through the evaluator (no
    /// rebuild): a table, or JSON, CSV, a MATLAB/Octave script, a python-control snippet.
    Linearize(linearize::LinearizeArgs),
    /// Find an equilibrium f(x, u) = 0 with named free and fixed states and inputs (Newton on
    /// the exact Jacobians), through the evaluator; "no equilibrium" when there is none.
    Trim(trim::TrimArgs),
    /// Linear analysis at an operating point: poles with damping and dominant states,
    /// controllability and observability, and for a channel (--from, --to) its zeros, margins,
    /// Bode plot and CSV, step and impulse responses.
    Analyze(analyze::AnalyzeArgs),
    /// Write the derived equations for a reviewer (kinematics, mass matrix, forcing, rhs,
    /// outputs, linearized matrices in the parameters) as Markdown or LaTeX.
    Equations(equations::EquationsArgs),
    /// Run a scenario file (closed loop, sampled controller) on a compiled model, or on a spec
    /// through the evaluator (no rebuild); write CSV and plots, print the summary.
    Run(run::RunArgs),
    /// Run a sweep file (parameter grid or Monte Carlo) in parallel; write one summary row per
    /// run; `--shard i/N` and `--merge` split and join large sweeps.
    Sweep(sweep::SweepArgs),
    /// Build an FMI 2.0 FMU (Model Exchange and Co-Simulation) of a spec: modelDescription.xml
    /// and the generated model compiled for this platform (runs cargo).
    Fmu(fmu::FmuArgs),
}

/// Runs `command`, writing its report to `out`.
pub fn run(command: Command, out: &mut dyn Write) -> Result<(), CliError> {
    match command {
        Command::Check(args) => check::run(&args, out),
        Command::Eval(args) => eval::run(&args, out),
        Command::Simulate(args) => simulate::run(&args, out),
        Command::Generate(args) => generate::run(&args, out),
        Command::Linearize(args) => linearize::run(&args, out),
        Command::Trim(args) => trim::run(&args, out),
        Command::Analyze(args) => analyze::run(&args, out),
        Command::Equations(args) => equations::run(&args, out),
        Command::Run(args) => run::run(&args, out),
        Command::Sweep(args) => sweep::run(&args, out),
        Command::Fmu(args) => fmu::run(&args, out),
    }
}

/// Loads and validates the spec at `path` and derives its equations of motion and their
/// linearization.
fn derive(path: &Path) -> Result<(Spec, DerivedModel), CliError> {
    derive_model(path, true)
}

/// [`derive()`] with or without the linearization (of a long chain most of the work).
fn derive_model(path: &Path, linearization: bool) -> Result<(Spec, DerivedModel), CliError> {
    let spec = gimbalgen_spec::load(path)?;
    let derived = if linearization {
        DerivedModel::derive(&spec)
    } else {
        DerivedModel::derive_equations(&spec)
    };
    let model = derived.map_err(|e| {
        // Name the file: derivation errors carry only a field path.
        gimbalgen_codegen::CodegenError::InFile {
            file: path.to_path_buf(),
            source: Box::new(e),
        }
    })?;
    Ok((spec, model))
}

/// Loads the spec at `path`, derives it and returns its evaluator with the parameter
/// settings `params` applied.
fn evaluator(path: &Path, params: &[Assignment]) -> Result<(Spec, Evaluator), CliError> {
    let (spec, model) = derive(path)?;
    let mut eval = Evaluator::new(model);
    set_params(&mut eval, &spec, params)?;
    Ok((spec, eval))
}

/// Fails unless the evaluator's model can move at `(t, x, u)` ([`Evaluator::check_point`]):
/// the message names the spec file, the point (`place`) and the `--param` settings in force.
fn check_point(
    path: &Path,
    eval: &Evaluator,
    (t, x, u): (f64, &[f64], &[f64]),
    place: &str,
    params: &[Assignment],
) -> Result<(), CliError> {
    eval.check_point(t, x, u, place).map_err(|message| {
        let with = if params.is_empty() {
            String::new()
        } else {
            let set: Vec<String> = params
                .iter()
                .map(|a| format!("--param {} = {}", a.name, a.value))
                .collect();
            format!(" (with {})", set.join(", "))
        };
        CliError::usage(format!("{}: {message}{with}", path.display()))
    })
}

/// Fails with a usage error if the `--t` time `t` is not finite.
fn check_time(t: f64) -> Result<(), CliError> {
    if !t.is_finite() {
        return Err(CliError::usage(format!("--t {t} is not a finite time")));
    }
    Ok(())
}
