//! `gimbalgen simulate`: runs a spec through the tape evaluator (no rebuild needed), or with
//! `--model NAME` the model compiled into `gimbalgen-models`, from a chosen initial state with
//! constant inputs; writes the trajectory as CSV sample by sample as it is computed (so a run
//! of any length needs no memory for it, and a failed run leaves what it computed) and a plot
//! of a bounded copy (each signal's extremes per pixel column), and prints a summary (final
//! state, energy change when the inputs are zero, samples and right-hand-side evaluations).

use super::evaluator;
use crate::assign::PointArgs;
use crate::compiled;
use crate::error::CliError;
use clap::{Args, ValueEnum};
use gimbalgen_codegen::EvalModel;
use gimbalgen_runtime::{Method, Model, SimError, SimOptions, StiffFailure, Trajectory};
use gimbalgen_sim::display_units::DisplayUnits;
use gimbalgen_sim::{CsvWriter, Decimator, PlotOptions, save_plot};
use std::cell::Cell;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The spec file (JSON). Without `--model` it runs through the evaluator. With `--model`
    /// it is optional; when given, the compiled model must have been generated from it as it
    /// is now (same model name and spec digest), else the run stops and asks for a rebuild.
    #[arg(required_unless_present = "model")]
    pub spec: Option<PathBuf>,
    /// Run the model compiled into the binary (a module of gimbalgen-models) instead of
    /// evaluating the spec.
    #[arg(long, value_name = "NAME")]
    pub model: Option<String>,
    /// Simulated time (s), from t = 0.
    #[arg(
        long,
        value_name = "T",
        default_value_t = 10.0,
        allow_negative_numbers = true
    )]
    pub duration: f64,
    /// The integrator.
    #[arg(long, value_enum, default_value_t = MethodName::Dopri5)]
    pub method: MethodName,
    /// rk4: the fixed step (s), default 0.001. dopri5, rosenbrock: the largest step (s),
    /// default none.
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Relative tolerance of dopri5 and rosenbrock [default: 1e-8].
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of dopri5 and rosenbrock [default: 1e-10].
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub atol: Option<f64>,
    /// Sample the trajectory every DT seconds.
    #[arg(
        long,
        value_name = "DT",
        default_value_t = 0.01,
        allow_negative_numbers = true
    )]
    pub output_interval: f64,
    /// Stop the run after this many integrator step attempts [default: dopri5 1000000,
    /// rosenbrock 100000, rk4 no limit].
    #[arg(long, value_name = "N")]
    pub max_steps: Option<usize>,
    /// Stop the run after this many seconds of wall-clock time [default: no limit].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub max_wall_s: Option<f64>,
    /// The point: states, inputs and parameters by name.
    #[command(flatten)]
    pub point: PointArgs,
    /// The CSV file of the trajectory (time, states, inputs, outputs) [default: out/<model>.csv].
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The plot, PNG or SVG by extension [default: out/<model>.png].
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Signals to plot in one panel, comma separated; repeat for more panels [default: one
    /// panel per unit of the states, then per unit of the outputs].
    #[arg(long, value_name = "A,B,C")]
    pub signals: Vec<String>,
    /// Show a signal in another unit on the plot, e.g. `theta=deg` (repeat for more; only
    /// between compatible units: rad, deg, arcsec; m, ft, ...). The CSV stays in the model's
    /// units.
    #[arg(long, value_name = "NAME=UNIT")]
    pub display_unit: Vec<String>,
}

/// The integrators offered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodName {
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
    /// Classical fixed-step Runge–Kutta 4.
    Rk4,
    /// Linearly implicit Rosenbrock (RODAS 4(3)) for stiff models, with the model's exact
    /// Jacobian.
    Rosenbrock,
}

/// Default RK4 step (s).
const RK4_STEP: f64 = 1e-3;
/// Default tolerances of the adaptive methods.
const RTOL: f64 = 1e-8;
const ATOL: f64 = 1e-10;

/// The model to run, and where it came from.
struct Runnable {
    model: Box<dyn Model>,
    /// `evaluator` or `compiled`.
    kind: &'static str,
}

/// Runs `simulate`.
pub fn run(args: &SimulateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(CliError::usage(format!(
            "--duration {}: give a positive number of seconds",
            args.duration
        )));
    }
    let method = method(args)?;
    let runnable = match &args.model {
        None => from_spec(args)?,
        Some(name) => from_compiled(name, args)?,
    };
    let model = runnable.model.as_ref();
    let name = model.name().to_string();

    let state_names: Vec<&str> = (0..model.n_states()).map(|i| model.state_name(i)).collect();
    let input_names: Vec<&str> = (0..model.n_inputs()).map(|i| model.input_name(i)).collect();
    let mut x0 = model.initial_state();
    let mut u = vec![0.0; input_names.len()];
    args.point
        .point(&name)
        .apply(&state_names, &mut x0, &input_names, &mut u)?;

    let csv = args
        .csv
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{name}.csv")));
    let plot = args
        .plot
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{name}.png")));
    check_plot_format(&plot)?;
    let display = display_units(args, model)?;
    let panels = panels(args, &runnable, &display.apply(&Trajectory::new(model)))?;

    let opts = SimOptions {
        max_steps: args.max_steps,
        ..SimOptions::new(0.0, args.duration, method).with_output_interval(args.output_interval)
    };
    opts.validate()?;
    if let Some(w) = args.max_wall_s.filter(|w| w.is_nan() || *w <= 0.0) {
        return Err(CliError::usage(format!(
            "--max-wall-s {w}: give a positive number of seconds"
        )));
    }
    let counted = Counted {
        inner: model,
        calls: Cell::new(0),
    };
    let input = |_t: f64, _x: &[f64], out: &mut [f64]| out.copy_from_slice(&u);
    // The CSV is created before the run, so an unwritable path is reported at once.
    let mut writer = CsvWriter::create(&csv, &Trajectory::new(model))?;
    let mut plotted = Decimator::new(model, 0.0, args.duration, PLOT_COLUMNS);
    // The last sample's time and state, and the energy at the first.
    let mut last: Option<(f64, Vec<f64>, Option<f64>)> = None;
    let started = Instant::now();
    // Hybrid elements (stick–slip friction, impact end stops) run with their events; such a
    // run is kept in memory (its inputs are the adapter's, not the model's), then written.
    let hybrid = gimbalgen_sim::hybrid::simulate_hybrid(&counted, &x0, &input, &opts)?;
    let result = match &hybrid {
        Some(run) => {
            let traj = &run.trajectory;
            writer = CsvWriter::create(&csv, traj)?;
            (0..traj.len()).try_for_each(|j| {
                let (t, x) = (traj.t[j], &traj.x[j]);
                last = Some((t, x.clone(), None));
                writer
                    .push(t, x, &traj.u[j], &traj.y[j])
                    .map_err(Failure::Output)
            })
        }
        None => gimbalgen_runtime::simulate_into(&counted, &x0, &input, &opts, |t, x, u, y| {
            if let Some(max_wall_s) = args.max_wall_s
                && started.elapsed().as_secs_f64() > max_wall_s
            {
                return Err(Failure::Sim(SimError::OverTime {
                    max_wall_s,
                    time: t,
                }));
            }
            writer.push(t, x, u, y).map_err(Failure::Output)?;
            plotted.push(t, x, u, y);
            match &mut last {
                Some(l) => {
                    l.0 = t;
                    l.1.copy_from_slice(x);
                }
                None => last = Some((t, x.to_vec(), Some(model.energy(t, x, u)))),
            }
            Ok(())
        }),
    };
    let elapsed = started.elapsed().as_secs_f64();
    writer.flush()?;
    match result {
        Ok(()) => {}
        Err(Failure::Output(e)) => return Err(e.into()),
        Err(Failure::Sim(e)) => return Err(failed(e, &writer, last.as_ref().map(|l| l.0))),
    }
    let traj = match hybrid {
        Some(run) => run.trajectory,
        None => plotted.finish(),
    };
    save_plot(
        &display.apply(&traj),
        &panels,
        &plot,
        &PlotOptions::default(),
    )?;

    writeln!(
        out,
        "simulated `{name}` ({}) for {} s with {}: {} samples, {} right-hand-side evaluations, {:.3} ms",
        runnable.kind,
        args.duration,
        describe(method),
        writer.rows(),
        counted.calls.get(),
        elapsed * 1e3,
    )?;
    if let Some((t_end, x_end, e0)) = &last {
        summary(model, (*t_end, x_end), *e0, &u, out)?;
    }
    writeln!(out, "wrote {}", csv.display())?;
    writeln!(out, "wrote {}", plot.display())?;
    Ok(())
}

/// Time columns of the plot's copy of the run: two per pixel of its default width.
const PLOT_COLUMNS: usize = 2000;

/// Why the run stopped: the simulation, or writing its CSV.
enum Failure {
    Sim(SimError),
    Output(gimbalgen_sim::OutputError),
}

impl From<SimError> for Failure {
    fn from(e: SimError) -> Self {
        Failure::Sim(e)
    }
}

/// The error of a failed run: what stopped it, the option that raises a used-up budget, and
/// what of the run the CSV holds.
fn failed(e: SimError, writer: &CsvWriter, last: Option<f64>) -> CliError {
    let option = match &e {
        SimError::TooManySteps { .. }
        | SimError::StiffStepFailed {
            reason: StiffFailure::TooManySteps { .. },
            ..
        } => "; --max-steps N raises the budget",
        SimError::OverTime { .. } => "; --max-wall-s S raises the budget",
        _ => "",
    };
    let kept = match last {
        Some(t) => format!(
            "the {} samples up to t = {t} s are in {}",
            writer.rows(),
            writer.path().display()
        ),
        None => format!("{} holds no samples", writer.path().display()),
    };
    CliError::usage(format!("simulation failed: {e}{option}; {kept}"))
}

/// The integration method from `--method`, `--step`, `--rtol`, `--atol`.
fn method(args: &SimulateArgs) -> Result<Method, CliError> {
    match args.method {
        MethodName::Rk4 => {
            if args.rtol.is_some() || args.atol.is_some() {
                return Err(CliError::usage(
                    "--rtol and --atol set the error control of dopri5 and rosenbrock; rk4 takes \
                     a fixed --step",
                ));
            }
            Ok(Method::rk4(args.step.unwrap_or(RK4_STEP)))
        }
        MethodName::Dopri5 => Ok(Method::Dopri5 {
            rtol: args.rtol.unwrap_or(RTOL),
            atol: args.atol.unwrap_or(ATOL),
            max_step: args.step.unwrap_or(f64::INFINITY),
        }),
        MethodName::Rosenbrock => Ok(Method::Rosenbrock {
            rtol: args.rtol.unwrap_or(RTOL),
            atol: args.atol.unwrap_or(ATOL),
            max_step: args.step.unwrap_or(f64::INFINITY),
        }),
    }
}

fn describe(method: Method) -> String {
    let adaptive = |name: &str, rtol: f64, atol: f64, max_step: f64| {
        let bound = if max_step.is_finite() {
            format!(", max step {max_step} s")
        } else {
            String::new()
        };
        format!("{name} (rtol {rtol:e}, atol {atol:e}{bound})")
    };
    match method {
        Method::Rk4 { step } => format!("rk4 (step {step} s)"),
        Method::Dopri5 {
            rtol,
            atol,
            max_step,
        } => adaptive("dopri5", rtol, atol, max_step),
        Method::Rosenbrock {
            rtol,
            atol,
            max_step,
        } => adaptive("rosenbrock", rtol, atol, max_step),
    }
}

/// The spec through the evaluator.
fn from_spec(args: &SimulateArgs) -> Result<Runnable, CliError> {
    let path = args
        .spec
        .as_ref()
        .ok_or_else(|| CliError::usage("give a spec file or --model NAME"))?;
    let (_, eval) = evaluator(path, &args.point.params)?;
    let model = EvalModel::new(eval);
    Ok(Runnable {
        model: Box::new(model),
        kind: "evaluator",
    })
}

/// The compiled model `name`, checked against the spec when one is given.
fn from_compiled(name: &str, args: &SimulateArgs) -> Result<Runnable, CliError> {
    let compiled = compiled::load(name, &args.point.params)?;
    if let Some(path) = &args.spec {
        compiled::check_current(compiled.family, path)?;
    }
    Ok(Runnable {
        model: compiled.model,
        kind: "compiled",
    })
}

/// Fails early, before the run, on a plot file name that is not `.png` or `.svg`.
fn check_plot_format(path: &Path) -> Result<(), CliError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png" | "svg") => Ok(()),
        _ => Err(CliError::usage(format!(
            "--plot {}: name a .png or .svg file",
            path.display()
        ))),
    }
}

/// The `--display-unit NAME=UNIT` conversions, checked against `model`'s signals and units.
fn display_units(args: &SimulateArgs, model: &dyn Model) -> Result<DisplayUnits, CliError> {
    let mut wanted = BTreeMap::new();
    for pair in &args.display_unit {
        let Some((name, unit)) = pair.split_once('=') else {
            return Err(CliError::usage(format!(
                "--display-unit `{pair}`: give NAME=UNIT, e.g. theta=deg"
            )));
        };
        wanted.insert(name.trim().to_string(), unit.trim().to_string());
    }
    DisplayUnits::new(&wanted, &Trajectory::new(model), "--display-unit")
        .map_err(|e| CliError::usage(e.to_string()))
}

/// The plot panels: from `--signals`, checked against the model's names before the run, or
/// by default one panel per state unit (angles, rates, a friction torque, ...) and one per
/// output unit (the units shown: `shown` has the signals in their display units), so each
/// panel's axis has one unit.
fn panels(
    args: &SimulateArgs,
    runnable: &Runnable,
    shown: &Trajectory,
) -> Result<Vec<Vec<String>>, CliError> {
    let model = runnable.model.as_ref();
    let states: Vec<String> = (0..model.n_states())
        .map(|i| model.state_name(i).to_string())
        .collect();
    let inputs = (0..model.n_inputs()).map(|i| model.input_name(i).to_string());
    let outputs: Vec<String> = (0..model.n_outputs())
        .map(|i| model.output_name(i).to_string())
        .collect();
    if args.signals.is_empty() {
        let mut panels = by_unit(&states, shown.state_units.iter().map(String::as_str));
        panels.extend(by_unit(
            &outputs,
            shown.output_units.iter().map(String::as_str),
        ));
        return Ok(panels);
    }
    let available: Vec<String> = std::iter::once("t".to_string())
        .chain(states)
        .chain(inputs)
        .chain(outputs)
        .collect();
    let mut panels = Vec::new();
    for group in &args.signals {
        let panel: Vec<String> = group
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        if panel.is_empty() {
            return Err(CliError::usage(format!(
                "--signals `{group}` names no signal; give comma-separated names"
            )));
        }
        if let Some(bad) = panel.iter().find(|s| !available.contains(s)) {
            return Err(CliError::usage(format!(
                "unknown signal `{bad}` in --signals; the signals of model `{}` are: {}",
                model.name(),
                available.join(", ")
            )));
        }
        panels.push(panel);
    }
    Ok(panels)
}

/// `names` grouped by their `units`, groups in the order their unit first appears.
fn by_unit<'a>(names: &[String], units: impl Iterator<Item = &'a str>) -> Vec<Vec<String>> {
    let mut groups: Vec<(&str, Vec<String>)> = Vec::new();
    for (name, unit) in names.iter().zip(units) {
        match groups.iter_mut().find(|(u, _)| *u == unit) {
            Some((_, group)) => group.push(name.clone()),
            None => groups.push((unit, vec![name.clone()])),
        }
    }
    groups.into_iter().map(|(_, group)| group).collect()
}

/// Prints the final state and, when every input is zero and the energy `e0` at t = 0 is
/// known (not for a hybrid run, whose inputs are its adapter's), the change of the total energy.
fn summary(
    model: &dyn Model,
    (t_end, x_end): (f64, &[f64]),
    e0: Option<f64>,
    u: &[f64],
    out: &mut dyn Write,
) -> Result<(), CliError> {
    writeln!(out, "final state at t = {t_end} s:")?;
    let names: Vec<&str> = (0..model.n_states()).map(|i| model.state_name(i)).collect();
    let width = names.iter().map(|n| n.len()).max().unwrap_or(0);
    for (name, value) in names.iter().zip(x_end) {
        writeln!(out, "  {name:<width$} = {}", number(*value))?;
    }
    if let Some(e0) = e0.filter(|_| u.iter().all(|&v| v == 0.0)) {
        let e1 = model.energy(t_end, x_end, u);
        let relative = if e0 != 0.0 {
            format!(", relative {:.3e}", (e1 - e0) / e0.abs())
        } else {
            String::new()
        };
        writeln!(
            out,
            "energy (inputs zero): {} at t = 0, {} at t = {t_end} s; change {:.3e}{relative}",
            number(e0),
            number(e1),
            e1 - e0
        )?;
    }
    Ok(())
}

/// `v` in full precision, in exponent form when it is very small or very large.
fn number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e6).contains(&a) || !a.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A model that counts its right-hand-side evaluations.
struct Counted<'a> {
    inner: &'a dyn Model,
    calls: Cell<usize>,
}

impl Model for Counted<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn n_states(&self) -> usize {
        self.inner.n_states()
    }
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.inner.n_outputs()
    }
    fn state_name(&self, i: usize) -> &str {
        self.inner.state_name(i)
    }
    fn input_name(&self, i: usize) -> &str {
        self.inner.input_name(i)
    }
    fn output_name(&self, i: usize) -> &str {
        self.inner.output_name(i)
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        self.calls.set(self.calls.get() + 1);
        self.inner.rhs(t, x, u, xdot);
    }
    fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        self.inner.outputs(t, x, u, y);
    }
    fn energy(&self, t: f64, x: &[f64], u: &[f64]) -> f64 {
        self.inner.energy(t, x, u)
    }
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        self.inner.jacobian(t, x, u, a)
    }
    fn initial_state(&self) -> Vec<f64> {
        self.inner.initial_state()
    }
}
