//! `gimbalgen trim SPEC`: an equilibrium `f(x, u) = 0` through the evaluator (any spec, no
//! rebuild), with named free and fixed states and inputs, by Newton on the exact Jacobians
//! (`gimbalgen_sim::analysis::trim`); prints the trimmed state and inputs with units and the
//! residual, or fails with "no equilibrium" and the best point. `linearize --trim` and
//! `analyze --trim` use [`solve`] with the defaults first.

use super::lookup::flags;
use super::{check_time, evaluator};
use crate::assign::PointArgs;
use crate::error::CliError;
use clap::Args;
use gimbalgen_codegen::EvalModel;
use gimbalgen_codegen::Evaluator;
use gimbalgen_sim::analysis::trim::{TrimFailure, TrimPoint, TrimProblem, trim};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `trim`.
#[derive(Debug, Args)]
pub struct TrimArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// The start (and the fixed values): states, inputs and parameters by name.
    #[command(flatten)]
    pub point: PointArgs,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub t: f64,
    /// What is free and when to stop.
    #[command(flatten)]
    pub choice: TrimChoice,
}

/// Which states and inputs trim solves for.
#[derive(Debug, Clone, Args)]
pub struct TrimChoice {
    /// The states to solve for, comma separated; the others are held at their --at values
    /// [default: every state not in --fix].
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "NAMES",
        conflicts_with = "fix"
    )]
    pub free: Vec<String>,
    /// States held at their --at values, comma separated; the others are solved for.
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    pub fix: Vec<String>,
    /// Inputs to solve for, comma separated; the others are held at their --input values
    /// [default: none].
    #[arg(long = "free-input", value_delimiter = ',', value_name = "NAMES")]
    pub free_inputs: Vec<String>,
    /// The equilibrium test: every state derivative |f_i| at most this.
    #[arg(long, default_value_t = 1e-10, value_name = "TOL")]
    pub tolerance: f64,
}

impl TrimChoice {
    /// The defaults: every state free, every input held, tolerance 1e-10.
    pub fn default_choice() -> Self {
        TrimChoice {
            free: Vec::new(),
            fix: Vec::new(),
            free_inputs: Vec::new(),
            tolerance: 1e-10,
        }
    }
}

/// The evaluator of the spec at `path` with the `--param` settings, and the point of
/// `--at`/`--input` (unset states at the spec's initial values, unset inputs 0).
pub fn operating_point(
    path: &Path,
    point: &PointArgs,
) -> Result<(Evaluator, Vec<f64>, Vec<f64>), CliError> {
    let (_, eval) = evaluator(path, &point.params)?;
    let layout = &eval.model.layout;
    let state_names: Vec<&str> = layout.states.iter().map(|s| s.name.as_str()).collect();
    let input_names: Vec<&str> = layout.inputs.iter().map(|s| s.name.as_str()).collect();
    let mut x = layout.initial.clone();
    let mut u = vec![0.0; input_names.len()];
    point
        .point(&eval.model.name)
        .apply(&state_names, &mut x, &input_names, &mut u)?;
    Ok((eval, x, u))
}

/// Trims `eval` from `(x, u)` at time `t` with `choice`; `option` names what asked for it in
/// the error (`trim`, `--trim`).
pub fn solve(
    eval: &Evaluator,
    t: f64,
    x: &[f64],
    u: &[f64],
    choice: &TrimChoice,
    option: &str,
) -> Result<TrimPoint, CliError> {
    let model_name = eval.model.name.as_str();
    let layout = &eval.model.layout;
    let states: Vec<&str> = layout.states.iter().map(|s| s.name.as_str()).collect();
    let inputs: Vec<&str> = layout.inputs.iter().map(|s| s.name.as_str()).collect();
    if !(choice.tolerance > 0.0 && choice.tolerance.is_finite()) {
        return Err(CliError::usage(format!(
            "--tolerance {} is not a positive finite number",
            choice.tolerance
        )));
    }
    let free_states = if !choice.free.is_empty() {
        flags(&choice.free, &states, "state", "--free", model_name)?
    } else {
        let fixed = flags(&choice.fix, &states, "state", "--fix", model_name)?;
        fixed.iter().map(|f| !f).collect()
    };
    let free_inputs = flags(
        &choice.free_inputs,
        &inputs,
        "input",
        "--free-input",
        model_name,
    )?;
    if !free_states.iter().chain(&free_inputs).any(|f| *f) {
        return Err(CliError::usage(format!(
            "{option}: nothing is free to solve for; free a state (--free) or an input \
             (--free-input)"
        )));
    }
    let problem = TrimProblem {
        free_states: free_states.clone(),
        free_inputs: free_inputs.clone(),
        tolerance: choice.tolerance,
        ..TrimProblem::new(t, x.to_vec(), u.to_vec())
    };
    let model = EvalModel::new(eval.clone());
    trim(&model, &problem).map_err(|failure| match failure {
        TrimFailure::NoEquilibrium { best, nonzero } => {
            let listed = |names: &[&str], flags: &[bool]| {
                let v: Vec<&str> = names
                    .iter()
                    .zip(flags)
                    .filter(|(_, f)| **f)
                    .map(|(n, _)| *n)
                    .collect();
                if v.is_empty() {
                    "none".to_string()
                } else {
                    v.join(", ")
                }
            };
            let rates: Vec<String> = nonzero
                .iter()
                .take(4)
                .map(|&i| {
                    let unit = rate_unit(&layout.states[i].unit);
                    format!("d/dt {} = {}{unit}", states[i], sig(best.residual[i]))
                })
                .collect();
            let at: Vec<String> = states
                .iter()
                .zip(&best.x)
                .map(|(n, v)| format!("{n} = {}", sig(*v)))
                .chain(
                    inputs
                        .iter()
                        .zip(&best.u)
                        .zip(&free_inputs)
                        .filter(|(_, f)| **f)
                        .map(|((n, v), _)| format!("{n} = {}", sig(*v))),
                )
                .collect();
            CliError::usage(format!(
                "{option}: no equilibrium of `{model_name}` found with the free states {} and \
                 the free inputs {}: the residual norm |f(x, u)| stays {} (tolerance {:e} on each \
                 derivative) at the best point {} after {} iterations, where these derivatives do \
                 not vanish: {}; free other states or inputs (--free, --fix, --free-input), start elsewhere \
                 (--at) or change the held inputs (--input)",
                listed(&states, &free_states),
                listed(&inputs, &free_inputs),
                sig(best.residual_norm()),
                choice.tolerance,
                at.join(", "),
                best.iterations,
                rates.join(", ")
            ))
        }
        TrimFailure::Unusable(message) => CliError::usage(format!("{option}: {message}")),
    })
}

/// Runs `trim`.
pub fn run(args: &TrimArgs, out: &mut dyn Write) -> Result<(), CliError> {
    check_time(args.t)?;
    let (eval, x, u) = operating_point(&args.spec, &args.point)?;
    let point = solve(&eval, args.t, &x, &u, &args.choice, "trim")?;
    let layout = &eval.model.layout;
    let max = point.residual.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    writeln!(
        out,
        "equilibrium of `{}` at t = {} after {} Newton step{}: max |f(x, u)| = {}",
        eval.model.name,
        args.t,
        point.iterations,
        if point.iterations == 1 { "" } else { "s" },
        sig(max)
    )?;
    let lead = layout
        .states
        .iter()
        .chain(&layout.inputs)
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let line = |name: &str, v: f64, unit: &str, held: bool| {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        let note = if held { "  (held)" } else { "" };
        format!("  {name:<lead$}  {}{unit}{note}\n", sig(v))
    };
    let mut text = String::from("states:\n");
    let fixed_state = |i: usize| {
        let name = &layout.states[i].name;
        if args.choice.free.is_empty() {
            args.choice.fix.contains(name)
        } else {
            !args.choice.free.contains(name)
        }
    };
    for (i, s) in layout.states.iter().enumerate() {
        text += &line(&s.name, point.x[i], &s.unit, fixed_state(i));
    }
    if !layout.inputs.is_empty() {
        text += "inputs:\n";
        for (i, s) in layout.inputs.iter().enumerate() {
            let held = !args.choice.free_inputs.contains(&s.name);
            text += &line(&s.name, point.u[i], &s.unit, held);
        }
    }
    text += "residual f(x, u), each state's derivative:\n";
    for (i, s) in layout.states.iter().enumerate() {
        let unit = rate_unit(&s.unit);
        text += &format!(
            "  d/dt {:<lead$}  {}{unit}\n",
            s.name,
            sig(point.residual[i])
        );
    }
    out.write_all(text.as_bytes())?;
    Ok(())
}

/// The unit of a state's derivative, with a leading space: ` rad/s` for a state in `rad`.
/// A unit outside the vocabulary (which validation has refused) gives ` (…)/s`.
fn rate_unit(state_unit: &str) -> String {
    let rate =
        gimbalgen_spec::quotient(state_unit, "s").unwrap_or_else(|_| format!("({state_unit})/s"));
    format!(" {rate}")
}

/// A number to 12 significant digits (see [`digits`]).
pub fn sig(v: f64) -> String {
    digits(v, 12)
}

/// `v` to `n` (≥ 1) significant digits, trailing zeros dropped, exponent form outside
/// `[1e-4, 1e6)`; `-0` as `0`.
pub fn digits(v: f64, n: usize) -> String {
    let n = n.max(1);
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (n as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.prec$e}", prec = n - 1);
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::digits;

    #[test]
    fn numbers_keep_the_asked_significant_digits() {
        assert_eq!(digits(std::f64::consts::PI, 6), "3.14159");
        assert_eq!(digits(-0.000123456789, 3), "-0.000123");
        assert_eq!(digits(1.5e-17, 6), "1.5e-17");
        assert_eq!(digits(2.0, 12), "2");
        assert_eq!(digits(0.0, 6), "0");
    }
}
