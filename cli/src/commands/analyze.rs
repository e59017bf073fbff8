//! `gimbalgen analyze SPEC`: linear analysis at an operating point (the options of
//! `linearize`, and `--trim`), through the evaluator: poles with damping, natural frequency
//! and dominant states; controllability and observability ranks and the hidden modes; and with
//! `--from INPUT --to OUTPUT` (an output or a state) that channel's transmission zeros, gain and
//! phase margins (the channel as the open loop under negative unit feedback), its frequency
//! response as CSV and a Bode plot, and its step and impulse responses as CSV.

use super::check_time;
use super::linearize::linearize_there;
use super::lookup::find;
use super::trim::{digits, operating_point};
use crate::assign::PointArgs;
use crate::error::CliError;
use clap::Args;
use gimbalgen_codegen::{Evaluator, Linearization};
use gimbalgen_sim::analysis::controllability::{Reachability, controllability, observability};
use gimbalgen_sim::analysis::frequency::{self, frequency_response, log_grid};
use gimbalgen_sim::analysis::margins::margins;
use gimbalgen_sim::analysis::poles::poles;
use gimbalgen_sim::analysis::time_response::{self, Excitation, time_response};
use gimbalgen_sim::analysis::zeros::zeros;
use gimbalgen_sim::analysis::{AnalysisError, Channel, LinearSystem, Signal};
use nalgebra::Complex;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// The point: states, inputs and parameters by name.
    #[command(flatten)]
    pub point: PointArgs,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub t: f64,
    /// Trim first (every state free from the point, inputs held), then analyze there.
    #[arg(long)]
    pub trim: bool,
    /// The input of the channel to analyze (with --to).
    #[arg(long, value_name = "INPUT", requires = "to")]
    pub from: Option<String>,
    /// The output of the channel: an output or a state (with --from).
    #[arg(long, value_name = "OUTPUT", requires = "from")]
    pub to: Option<String>,
    /// The lowest frequency of the response (rad/s) [default: a hundredth of the smallest
    /// nonzero pole magnitude, poles below 1e-9 of the largest counting as zero, or a tenth of
    /// the lowest crossover].
    #[arg(long, value_name = "RAD_S")]
    pub w_min: Option<f64>,
    /// The highest frequency (rad/s) [default: a hundred times the largest pole magnitude, or
    /// ten times the highest crossover].
    #[arg(long, value_name = "RAD_S")]
    pub w_max: Option<f64>,
    /// Frequencies of the response, log spaced.
    #[arg(long, default_value_t = 400, value_name = "N")]
    pub points: usize,
    /// Length of the step and impulse responses (s) [default: ten periods of the slowest
    /// nonzero pole, at most 1e4 s].
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Samples of the step and impulse responses.
    #[arg(long, default_value_t = 2000, value_name = "N")]
    pub steps: usize,
    /// The folder of the CSV files and the Bode plot.
    #[arg(long, default_value = "out", value_name = "DIR")]
    pub output_dir: PathBuf,
}

/// Runs `analyze`.
pub fn run(args: &AnalyzeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    check_time(args.t)?;
    let (eval, x, u) = operating_point(&args.spec, &args.point)?;
    let picked = pick_channel(args, &eval)?;
    let lin = linearize_there(&args.spec, &eval, args.t, (x, u), args.trim)?;
    let layout = &eval.model.layout;
    let signals = |names: &[String], units: Vec<&str>| -> Vec<Signal> {
        names
            .iter()
            .zip(units)
            .map(|(n, u)| Signal {
                name: n.clone(),
                unit: u.to_string(),
            })
            .collect()
    };
    let sys = LinearSystem::from_rows(
        &lin.a,
        &lin.b,
        &lin.c,
        &lin.d,
        signals(
            &lin.states,
            layout.states.iter().map(|s| s.unit.as_str()).collect(),
        ),
        signals(
            &lin.inputs,
            layout.inputs.iter().map(|s| s.unit.as_str()).collect(),
        ),
        signals(
            &lin.outputs,
            eval.model.outputs.iter().map(|s| s.unit.as_str()).collect(),
        ),
    )
    .map_err(analysis_error)?;
    let mut text = format!(
        "analysis of `{}` at t = {}: {} states, {} inputs, {} outputs\n",
        lin.model,
        args.t,
        lin.states.len(),
        lin.inputs.len(),
        lin.outputs.len()
    );
    text += &poles_table(&sys)?;
    text += &reach_line(
        "controllability",
        "inputs",
        &controllability(&sys.a, &sys.b),
    );
    text += &reach_line("observability", "outputs", &observability(&sys.a, &sys.c));
    if let (Some((input, target)), Some(from), Some(to)) = (picked, &args.from, &args.to) {
        text += &channel(args, &lin, &sys, (input, target), (from, to))?;
    }
    out.write_all(text.as_bytes())?;
    Ok(())
}

fn analysis_error(e: AnalysisError) -> CliError {
    CliError::usage(format!("analyze: {e}"))
}

/// The poles as a table, one line per real pole or conjugate pair.
fn poles_table(sys: &LinearSystem) -> Result<String, CliError> {
    let list = poles(sys).map_err(analysis_error)?;
    let mut text = format!(
        "\npoles ({} eigenvalues of A; a pair is one line, ±imag):\n",
        sys.n_states()
    );
    let rows: Vec<[String; 6]> = list
        .iter()
        .map(|p| {
            let imag = if p.value.im > 0.0 {
                format!("±{}", sig6(p.value.im))
            } else {
                "0".into()
            };
            let dominant: Vec<String> = p
                .dominant
                .iter()
                .map(|&(i, r)| format!("{} {}", sys.states[i].name, sig3(r)))
                .collect();
            [
                sig6(p.value.re),
                imag,
                sig6(p.zeta),
                sig6(p.omega_n),
                sig6(p.hz()),
                dominant.join(", "),
            ]
        })
        .collect();
    let header = [
        "real [1/s]",
        "imag [rad/s]",
        "damping ζ",
        "ω_n [rad/s]",
        "f_n [Hz]",
        "dominant states (|eigenvector| / largest)",
    ];
    let widths: Vec<usize> = (0..5)
        .map(|j| {
            rows.iter()
                .map(|r| r[j].chars().count())
                .chain([header[j].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: [&str; 6]| {
        let mut s = String::from(" ");
        for (c, w) in cells.iter().zip(&widths) {
            s += &format!(" {c:>w$}");
        }
        format!("{s}  {}\n", cells[5])
    };
    text += &line(header);
    for r in &rows {
        text += &line([&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]]);
    }
    Ok(text)
}

/// A line on the rank and the hidden modes.
fn reach_line(what: &str, by: &str, r: &Reachability) -> String {
    let modes: Vec<String> = r.hidden_modes.iter().map(|&l| complex(l)).collect();
    let hidden = if modes.is_empty() {
        String::new()
    } else {
        let kind = if what == "controllability" {
            "uncontrollable"
        } else {
            "unobservable"
        };
        format!("; {kind} modes (PBH): {}", modes.join(", "))
    };
    format!(
        "{what} (all {by}, staircase rank, tolerance 1e-9 relative): rank {} of {}{hidden}\n",
        r.rank, r.n
    )
}

/// An eigenvalue as `a`, or `a ± bj` for a pair.
fn complex(l: Complex<f64>) -> String {
    if l.im > 0.0 {
        format!("{} ± {}j", sig6(l.re), sig6(l.im))
    } else {
        sig6(l.re)
    }
}

/// The input index and the output (or state) of `--from` and `--to`, when given.
fn pick_channel(
    args: &AnalyzeArgs,
    eval: &Evaluator,
) -> Result<Option<(usize, Channel)>, CliError> {
    let (Some(from), Some(to)) = (&args.from, &args.to) else {
        return Ok(None);
    };
    let model = &eval.model;
    let inputs: Vec<&str> = model
        .layout
        .inputs
        .iter()
        .map(|s| s.name.as_str())
        .collect();
    let input = find(from, &inputs, ("input", "inputs"), "--from", &model.name)?;
    let outputs = model.outputs.iter().map(|s| s.name.as_str());
    let targets: Vec<&str> = outputs
        .chain(model.layout.states.iter().map(|s| s.name.as_str()))
        .collect();
    let what = ("output or state", "outputs and states");
    let k = find(to, &targets, what, "--to", &model.name)?;
    let n_outputs = model.outputs.len();
    let target = if k < n_outputs {
        Channel::Output(k)
    } else {
        Channel::State(k - n_outputs)
    };
    Ok(Some((input, target)))
}

/// The channel's zeros, margins and files.
fn channel(
    args: &AnalyzeArgs,
    lin: &Linearization,
    sys: &LinearSystem,
    picked: (usize, Channel),
    (from, to): (&str, &str),
) -> Result<String, CliError> {
    let (input, target) = picked;
    let unit = match target {
        Channel::Output(k) => &sys.outputs[k].unit,
        Channel::State(i) => &sys.states[i].unit,
    };
    let siso = sys.siso(input, target);
    let in_unit = &sys.inputs[input].unit;
    let mut text = format!("\nchannel {from} [{in_unit}] -> {to} [{unit}]:\n");
    match zeros(&siso) {
        Ok(z) if z.is_empty() => text += "  transmission zeros: none\n",
        Ok(z) => {
            let shown: Vec<String> = z
                .iter()
                .filter(|l| l.im >= 0.0)
                .map(|&l| complex(l))
                .collect();
            text += &format!(
                "  transmission zeros ({}, a pair once): {}\n",
                z.len(),
                shown.join(", ")
            );
        }
        Err(e) => text += &format!("  transmission zeros: {e}\n"),
    }
    let m = margins(&siso).map_err(analysis_error)?;
    text += "  margins of the loop L(s) = this channel, closed by u = r - y (negative feedback):\n";
    match m.gain_margin() {
        Some(c) => {
            text += &format!(
                "    gain margin {} dB (×{}) at the phase crossover {} rad/s ({} Hz)\n",
                sig6(20.0 * c.margin.log10()),
                sig6(c.margin),
                sig6(c.omega),
                sig6(c.omega / std::f64::consts::TAU)
            )
        }
        None => text += "    gain margin: none (the phase never crosses -180°)\n",
    }
    match m.phase_margin() {
        Some(c) => {
            text += &format!(
                "    phase margin {}° at the gain crossover {} rad/s ({} Hz)\n",
                sig6(c.margin),
                sig6(c.omega),
                sig6(c.omega / std::f64::consts::TAU)
            )
        }
        None => text += "    phase margin: none (|L| never crosses 1)\n",
    }
    // Poles below 1e-9 of the fastest are taken as zero (rounding), not as the band's start.
    let magnitudes: Vec<f64> = poles(sys)
        .map_err(analysis_error)?
        .iter()
        .map(|p| p.omega_n)
        .collect();
    let fastest = magnitudes.iter().copied().fold(0.0, f64::max);
    let slowest = magnitudes
        .iter()
        .copied()
        .filter(|w| *w > 1e-9 * fastest)
        .fold(f64::INFINITY, f64::min);
    let (w0, w1) = if slowest.is_finite() {
        (slowest / 100.0, fastest * 100.0)
    } else {
        (1e-2, 1e2)
    };
    // The band holds every crossover, with a decade to spare.
    let crossovers = m.gain_crossovers.iter().chain(&m.phase_crossovers);
    let (w0, w1) = crossovers.fold((w0, w1), |(lo, hi), c| {
        (lo.min(c.omega / 10.0), hi.max(c.omega * 10.0))
    });
    let grid = log_grid(
        args.w_min.unwrap_or(w0),
        args.w_max.unwrap_or(w1),
        args.points,
    )
    .map_err(|e| CliError::usage(format!("--w-min/--w-max/--points: {e}")))?;
    let response = frequency_response(&siso, &grid).map_err(analysis_error)?;
    let stem = args.output_dir.join(format!("{}_{from}_{to}", lin.model));
    let bode_csv = stem.with_file_name(format!("{}_{from}_{to}_bode.csv", lin.model));
    // The gain's unit, output over input; unknown units (not in the vocabulary) as written.
    let gain_unit = gimbalgen_spec::quotient(unit, in_unit).unwrap_or_else(|_| {
        if in_unit.is_empty() {
            unit.to_string()
        } else {
            format!("({unit})/({in_unit})")
        }
    });
    super::linearize::write_file(&bode_csv, &frequency::to_csv(&response, &gain_unit))?;
    let bode_png = stem.with_file_name(format!("{}_{from}_{to}_bode.png", lin.model));
    gimbalgen_sim::analysis::bode_plot::save_bode(
        &response,
        Some(&m),
        &format!("{}: {from} [{in_unit}] → {to} [{unit}]", lin.model),
        &bode_png,
    )?;
    let duration = match args.duration {
        Some(d) => d,
        None if slowest.is_finite() => (10.0 * std::f64::consts::TAU / slowest).min(1e4),
        None => 10.0,
    };
    let h = duration / args.steps.max(1) as f64;
    let bad_time = |e: AnalysisError| CliError::usage(format!("--duration/--steps: {e}"));
    let step = time_response(&siso, Excitation::Step, h, args.steps).map_err(bad_time)?;
    let impulse = time_response(&siso, Excitation::Impulse, h, args.steps).map_err(bad_time)?;
    let response_csv = stem.with_file_name(format!("{}_{from}_{to}_response.csv", lin.model));
    super::linearize::write_file(&response_csv, &time_response::to_csv(&step, &impulse, unit))?;
    text += &format!(
        "  wrote {} ({} frequencies, {} to {} rad/s) and {}\n",
        bode_csv.display(),
        grid.len(),
        sig6(grid[0]),
        sig6(grid[grid.len() - 1]),
        bode_png.display()
    );
    text += &format!(
        "  wrote {} (step and impulse responses, 0 to {} s, step {} s)\n",
        response_csv.display(),
        sig6(duration),
        sig6(h)
    );
    Ok(text)
}

/// A number to 6 significant digits.
fn sig6(v: f64) -> String {
    digits(v, 6)
}

/// A number to 3 significant digits.
fn sig3(v: f64) -> String {
    digits(v, 3)
}
