//! `gimbalgen linearize SPEC`: the linearized model at an operating point — `A = ∂f/∂x`,
//! `B = ∂f/∂u`, `C = ∂h/∂x`, `D = ∂h/∂u` and the descriptor form, with the state, input and
//! output names — through the evaluator, so any spec and point work without a rebuild. It
//! prints a table by default and writes JSON, CSV, a MATLAB/Octave script or a python-control
//! snippet on request, each with `f0 = f(x0, u0)`; it warns when the point is not an
//! equilibrium, and `--trim` finds one first. A singular mass matrix or a non-finite entry at the point is an error
//! that says so.

use super::check_time;
use super::trim::{self, TrimChoice, operating_point};
use crate::assign::PointArgs;
use crate::error::CliError;
use clap::{Args, ValueEnum};
use gimbalgen_codegen::{Evaluator, Linearization, linearize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// The point: states, inputs and parameters by name.
    #[command(flatten)]
    pub point: PointArgs,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub t: f64,
    /// Trim first (every state free from the point, inputs held; see `gimbalgen trim`), then
    /// linearize at the equilibrium found.
    #[arg(long)]
    pub trim: bool,
    /// The format [default: by the extension of --output (.json, .csv, .m, .py), else table].
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write to this file instead of standard output (its folder is created if needed).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// The formats of `linearize`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A, B (C, D with outputs) as aligned tables with names.
    Table,
    /// Names, operating point, A, B, C, D and the descriptor form M, K, C.
    Json,
    /// One block per matrix, a header row of names each.
    Csv,
    /// A MATLAB/Octave script defining A, B, C, D and cell arrays of names.
    M,
    /// A Python snippet building `control.ss(A, B, C, D)` with numpy arrays and names.
    Py,
}

impl Format {
    /// The format a file name asks for by its extension.
    fn of_path(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Format::Json,
            Some("csv") => Format::Csv,
            Some("m") => Format::M,
            Some("py") => Format::Py,
            _ => Format::Table,
        }
    }

    fn write(self, lin: &Linearization) -> String {
        match self {
            Format::Table => lin.to_table(),
            Format::Json => lin.to_json(),
            Format::Csv => lin.to_csv(),
            Format::M => lin.to_matlab(),
            Format::Py => lin.to_python(),
        }
    }
}

/// The linearization of `eval` (of the spec at `spec`) at time `t` and the point `(x, u)`, or
/// at the equilibrium trimmed from there with the default choice when `trim`; warns on stderr
/// when the point is not an equilibrium.
pub fn linearize_there(
    spec: &Path,
    eval: &Evaluator,
    t: f64,
    (mut x, mut u): (Vec<f64>, Vec<f64>),
    trim: bool,
) -> Result<Linearization, CliError> {
    if trim {
        let point = trim::solve(eval, t, &x, &u, &TrimChoice::default_choice(), "--trim")?;
        (x, u) = (point.x, point.u);
    }
    let lin = linearize(eval, t, &x, &u).map_err(|e| gimbalgen_codegen::CodegenError::InFile {
        file: spec.to_path_buf(),
        source: Box::new(e),
    })?;
    warn_if_not_equilibrium(&lin);
    Ok(lin)
}

/// Runs `linearize`.
pub fn run(args: &LinearizeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    check_time(args.t)?;
    let (eval, x, u) = operating_point(&args.spec, &args.point)?;
    let lin = linearize_there(&args.spec, &eval, args.t, (x, u), args.trim)?;
    let format = args
        .format
        .or_else(|| args.output.as_deref().map(Format::of_path))
        .unwrap_or(Format::Table);
    let text = format.write(&lin);
    match &args.output {
        None => out.write_all(text.as_bytes())?,
        Some(path) => {
            write_file(path, &text)?;
            writeln!(
                out,
                "wrote {}: linearization of `{}` ({} states, {} inputs, {} outputs) as {}",
                path.display(),
                lin.model,
                lin.states.len(),
                lin.inputs.len(),
                lin.outputs.len(),
                format
                    .to_possible_value()
                    .map_or("text".into(), |v| v.get_name().to_string())
            )?;
        }
    }
    Ok(())
}

/// Warns on standard error, in one line, when the point is not an equilibrium: the largest
/// `|f0|` and its state.
pub fn warn_if_not_equilibrium(lin: &Linearization) {
    let largest = lin
        .f0
        .iter()
        .enumerate()
        .max_by(|p, q| p.1.abs().total_cmp(&q.1.abs()));
    if let Some((i, v)) = largest.filter(|(_, v)| v.abs() > TrimChoice::default_choice().tolerance)
    {
        eprintln!(
            "warning: the point is not an equilibrium: f(x0, u0) is largest at d/dt {} = {} \
             (--trim linearizes at an equilibrium instead)",
            lin.states[i],
            trim::sig(*v)
        );
    }
}

/// Writes `text` to `path`, creating its folder.
pub fn write_file(path: &Path, text: &str) -> Result<(), CliError> {
    let write_error = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(write_error)?;
    }
    std::fs::write(path, text).map_err(write_error)
}
