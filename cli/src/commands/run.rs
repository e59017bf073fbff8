//! `gimbalgen run SCENARIO`: runs a scenario file (`scenarios/*.json`) on a compiled model —
//! its nonlinear equations or their linearization, closed by the scenario's sampled
//! controller — and writes the trajectory as CSV and the scenario's plots (PNG/SVG), prints the
//! summary (peak, overshoot, settling time, final value, time at the torque limits), and with
//! `--compare` runs the other plant too, writes its CSV beside the first (`<name>_<plant>.csv`),
//! overlays both runs in every plot (solid and dashed) and prints how far the two are apart. A progress bar
//! appears on a terminal when a run takes longer than a second.
//!
//! Also home of what `sweep` shares with it: the compiled models' plant factories and the
//! progress bar.

use crate::error::CliError;
use clap::{Args, ValueEnum};
use gimbalgen_runtime::Trajectory;
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::scenario::{PlantKind, Prepared, Scenario, ScenarioError, ScenarioRun};
use gimbalgen_sim::summary::compare;
use gimbalgen_sim::{PlotOptions, save_csv, save_overlay};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file (JSON), e.g. `scenarios/balloon_step.json`.
    pub scenario: PathBuf,
    /// Run this plant instead of the scenario's.
    #[arg(long, value_enum)]
    pub plant: Option<PlantArg>,
    /// Also run the other plant: write its CSV beside the first (`<name>_<plant>.csv`), draw
    /// both runs in every plot, and print the largest differences of the summarized signals
    /// and of the controller's commands.
    #[arg(long)]
    pub compare: bool,
    /// Run with this sample time (s) instead of the scenario's.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub sample_time: Option<f64>,
    /// The folder for the CSV file and plots [default: out/<scenario name>].
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write no plots.
    #[arg(long)]
    pub no_plots: bool,
    /// The run's budgets, over the scenario's.
    #[command(flatten)]
    pub budgets: Budgets,
}

/// Per-run budgets on the command line of `run` and `sweep`.
#[derive(Debug, Args)]
pub struct Budgets {
    /// Stop a run after this many integrator step attempts [default: the scenario's
    /// `max_steps`, else 10000 plus 100 per sample].
    #[arg(long, value_name = "N")]
    pub max_steps: Option<usize>,
    /// Stop a run after this many seconds of wall-clock time [default: the scenario's
    /// `max_wall_s`, else no limit].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub max_wall_s: Option<f64>,
}

/// The plant kinds on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlantArg {
    /// The generated nonlinear model.
    Nonlinear,
    /// Its linearization at the scenario's operating point.
    Linear,
}

impl From<PlantArg> for PlantKind {
    fn from(p: PlantArg) -> Self {
        match p {
            PlantArg::Nonlinear => PlantKind::Nonlinear,
            PlantArg::Linear => PlantKind::Linear,
        }
    }
}

/// A scenario error as the CLI reports it.
pub(super) fn scenario_error(e: ScenarioError) -> CliError {
    CliError::usage(e.to_string())
}

/// A scenario error in preparing the scenario file `path`, naming the file.
pub(super) fn in_scenario(path: &Path) -> impl Fn(ScenarioError) -> CliError {
    move |e| CliError::usage(format!("{}: {e}", path.display()))
}

/// The plant factory of the compiled model `name`, from the registry of `gimbalgen-models`.
pub(super) fn factory(name: &str) -> Result<Box<dyn PlantFactory>, CliError> {
    Ok(Box::new(GeneratedPlants(crate::compiled::family(name)?)))
}

/// Loads the scenario at `path` with the factory of its model.
pub(super) fn load(path: &Path) -> Result<(Scenario, Box<dyn PlantFactory>), CliError> {
    let scenario = Scenario::load(path).map_err(scenario_error)?;
    let factory = factory(&scenario.model)?;
    Ok((scenario, factory))
}

/// The folder a scenario file's relative paths start from.
pub(super) fn base_dir(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Runs `gimbalgen run`.
pub fn run(args: &RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (mut scenario, factory) = load(&args.scenario)?;
    if let Some(t) = args.sample_time {
        scenario.sample_time = t;
    }
    scenario.max_steps = args.budgets.max_steps.or(scenario.max_steps);
    scenario.max_wall_s = args.budgets.max_wall_s.or(scenario.max_wall_s);
    let base = base_dir(&args.scenario);
    let kind = args.plant.map(PlantKind::from);
    let prepared = Prepared::new(&scenario, &base, factory.as_ref(), kind)
        .map_err(in_scenario(&args.scenario))?;
    let result = run_with_progress(&prepared, "run")?;
    let traj = &result.run.trajectory;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    let csv = dir.join(format!("{}.csv", scenario.name));
    save_csv(traj, &csv)?;
    writeln!(
        out,
        "scenario {} on the {} plant of {}: {} samples of {} s, {} right-hand-side evaluations",
        scenario.name,
        plant_name(prepared.kind()),
        scenario.model,
        traj.len(),
        scenario.sample_time,
        result.run.rhs_evaluations
    )?;
    writeln!(out, "wrote {}", csv.display())?;
    // With --compare the other plant runs too, its CSV goes beside the first (named for its
    // plant), and every plot shows both runs.
    let reference = if args.compare {
        let other = match prepared.kind() {
            PlantKind::Nonlinear => PlantKind::Linear,
            PlantKind::Linear => PlantKind::Nonlinear,
        };
        let prepared_other = Prepared::new(&scenario, &base, factory.as_ref(), Some(other))
            .map_err(in_scenario(&args.scenario))?;
        let reference = run_with_progress(&prepared_other, "comparison run")?;
        let csv = dir.join(format!("{}_{}.csv", scenario.name, plant_name(other)));
        save_csv(&reference.run.trajectory, &csv)?;
        writeln!(
            out,
            "wrote {} (the {} plant)",
            csv.display(),
            plant_name(other)
        )?;
        Some((reference, other))
    } else {
        None
    };
    if !args.no_plots {
        let mut runs = vec![(traj, format!("{} plant", plant_name(prepared.kind())))];
        if let Some((reference, other)) = &reference {
            runs.push((
                &reference.run.trajectory,
                format!("{} plant", plant_name(*other)),
            ));
        }
        for path in write_plots(&scenario, &runs, &dir)? {
            writeln!(out, "wrote {}", path.display())?;
        }
    }
    writeln!(out)?;
    write!(out, "{}", result.summary)?;
    if let Some((reference, _)) = &reference {
        print_comparison(&result, reference, out)?;
    }
    Ok(())
}

/// How the output names a plant kind.
fn plant_name(kind: PlantKind) -> &'static str {
    match kind {
        PlantKind::Nonlinear => "nonlinear",
        PlantKind::Linear => "linear",
    }
}

/// Runs `prepared` once, with a progress bar on a terminal after a second.
fn run_with_progress(
    prepared: &Prepared<'_>,
    label: &'static str,
) -> Result<ScenarioRun, CliError> {
    let opts = prepared.options();
    let mut bar = Progress::new(label, opts.t_end - opts.t0, "s", 2);
    let t0 = opts.t0;
    let mut tick = |t: f64| bar.update(t - t0);
    let result = prepared.run(None, Some(&mut tick)).map_err(scenario_error);
    bar.finish();
    result
}

/// Writes the scenario's plots, or by default one of the outputs and one of the inputs the
/// controller drives, each with every run of `runs` (trajectory, label) overlaid; returns the
/// files written.
fn write_plots(
    scenario: &Scenario,
    runs: &[(&Trajectory, String)],
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    let runs: Vec<(&Trajectory, &str)> = runs.iter().map(|(t, l)| (*t, l.as_str())).collect();
    let plot = |file: &str, title: &Option<String>, panels: &[Vec<String>]| {
        let path = dir.join(file);
        let opts = PlotOptions {
            title: Some(title.clone().unwrap_or_else(|| scenario.name.clone())),
            ..PlotOptions::default()
        };
        save_overlay(&runs, panels, &path, &opts).map(|()| path)
    };
    if scenario.plots.is_empty() {
        let traj = runs[0].0;
        let outputs: Vec<String> = traj.output_names.clone();
        let inputs: Vec<String> = traj.input_names.clone();
        let panels = vec![outputs, inputs];
        let file = format!("{}.png", scenario.name);
        written.push(plot(&file, &None, &panels)?);
    } else {
        for p in &scenario.plots {
            written.push(plot(&p.file, &p.title, &p.panels)?);
        }
    }
    Ok(written)
}

/// Prints the largest differences between `a` and the reference run `b`.
fn print_comparison(a: &ScenarioRun, b: &ScenarioRun, out: &mut dyn Write) -> Result<(), CliError> {
    let traj = &a.run.trajectory;
    let mut names: Vec<&str> = a.summary.signals.iter().map(|s| s.name.as_str()).collect();
    names.extend(
        a.run
            .channel_limits
            .iter()
            .map(|(c, _)| traj.input_names[*c].as_str()),
    );
    let diffs =
        compare(traj, &b.run.trajectory, &names).map_err(|e| CliError::usage(e.to_string()))?;
    writeln!(out)?;
    writeln!(
        out,
        "difference from the {} plant (largest, over the samples):",
        b.run.trajectory.model
    )?;
    for d in diffs {
        writeln!(
            out,
            "{:<16} {:>13.6e}  ({:.3}% of its peak)",
            d.name,
            d.max_abs,
            100.0 * d.relative
        )?;
    }
    Ok(())
}

/// A one-line progress bar on standard error, drawn only on a terminal and only once the work
/// has taken a second.
pub(super) struct Progress {
    label: &'static str,
    unit: &'static str,
    decimals: usize,
    total: f64,
    start: Instant,
    last_draw: Option<Instant>,
    enabled: bool,
}

impl Progress {
    /// A bar for `total` units of work, counted with `decimals` decimals.
    pub(super) fn new(
        label: &'static str,
        total: f64,
        unit: &'static str,
        decimals: usize,
    ) -> Self {
        Self {
            label,
            unit,
            decimals,
            total,
            start: Instant::now(),
            last_draw: None,
            enabled: std::io::stderr().is_terminal(),
        }
    }

    /// `done` units are done.
    pub(super) fn update(&mut self, done: f64) {
        let elapsed = self.start.elapsed();
        let due = self
            .last_draw
            .is_none_or(|last| last.elapsed() >= Duration::from_millis(100));
        if !self.enabled || elapsed < Duration::from_secs(1) || !due {
            return;
        }
        self.last_draw = Some(Instant::now());
        let fraction = if self.total > 0.0 {
            (done / self.total).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let width = 30;
        let filled = (fraction * width as f64).round() as usize;
        let left = if fraction > 0.0 {
            elapsed.as_secs_f64() * (1.0 - fraction) / fraction
        } else {
            f64::NAN
        };
        eprint!(
            "\r{} [{}{}] {:>3.0}% {:.d$}/{:.d$} {}, {:.0} s left ",
            self.label,
            "#".repeat(filled),
            "-".repeat(width - filled),
            100.0 * fraction,
            done,
            self.total,
            self.unit,
            left,
            d = self.decimals
        );
    }

    /// Clears the bar.
    pub(super) fn finish(&mut self) {
        if self.last_draw.is_some() {
            eprint!("\r\x1b[K");
        }
    }
}
