//! `gimbalgen equations SPEC`: the derived equations for a reviewer — each body's kinematics,
//! the mass matrix, the forcing, the right-hand side, the outputs, and the linearized matrices
//! at an operating point as formulas of the parameters — as Markdown (formulas in the spec's
//! formula syntax) or a LaTeX document.

use super::linearize::write_file;
use super::{check_time, derive};
use crate::assign::{Assignment, PointSettings};
use crate::error::CliError;
use clap::{Args, ValueEnum};
use gimbalgen_codegen::emit::{latex, markdown};
use gimbalgen_codegen::report::{EquationsReport, OperatingPoint};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `equations`.
#[derive(Debug, Args)]
pub struct EquationsArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// The document format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Markdown)]
    pub format: ReportFormat,
    /// Write to this file instead of standard output (its folder is created if needed).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// A state of the linearization's operating point, `name=value` (repeat for more). Unset
    /// states are 0: the small-angle form.
    #[arg(long = "at", value_name = "NAME=VALUE")]
    pub at: Vec<Assignment>,
    /// An input of the operating point, `name=value` (repeat for more). Unset inputs are 0.
    #[arg(long = "input", value_name = "NAME=VALUE")]
    pub inputs: Vec<Assignment>,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub t: f64,
}

/// The document formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    /// Markdown, formulas in text blocks in the spec's formula syntax.
    Markdown,
    /// A standalone LaTeX article (amsmath).
    Latex,
}

/// Runs `equations`.
pub fn run(args: &EquationsArgs, out: &mut dyn Write) -> Result<(), CliError> {
    check_time(args.t)?;
    let (_, model) = derive(&args.spec)?;
    let mut op = OperatingPoint::zero(&model);
    op.t = args.t;
    let layout = &model.layout;
    let state_names: Vec<&str> = layout.states.iter().map(|s| s.name.as_str()).collect();
    let input_names: Vec<&str> = layout.inputs.iter().map(|s| s.name.as_str()).collect();
    PointSettings {
        states: &args.at,
        state_option: "--at",
        inputs: &args.inputs,
        model: &model.name,
    }
    .apply(&state_names, &mut op.x, &input_names, &mut op.u)?;
    let report = EquationsReport::new(&model, &op)?;
    let text = match args.format {
        ReportFormat::Markdown => markdown::render(&report),
        ReportFormat::Latex => latex::render(&report),
    };
    match &args.output {
        None => out.write_all(text.as_bytes())?,
        Some(path) => {
            write_file(path, &text)?;
            let equations: usize = report.sections.iter().map(|s| s.equations.len()).sum();
            writeln!(
                out,
                "wrote {}: equations of `{}` ({} sections, {equations} equations)",
                path.display(),
                report.model,
                report.sections.len()
            )?;
        }
    }
    Ok(())
}
