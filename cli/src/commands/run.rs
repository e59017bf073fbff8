//! `gimbalgen run SCENARIO`: runs a scenario file (`scenarios/*.json`) on its model —
//! its nonlinear equations or their linearization, closed by the scenario's sampled
//! controller — and writes the trajectory as CSV and the scenario's plots (PNG/SVG), prints the
//! summary (peak, overshoot, settling time, final value, time at the torque limits), and with
//! `--compare` runs the other plant too, writes its CSV beside the first (`<name>_<plant>.csv`),
//! overlays both runs in every plot (solid and dashed) and prints how far the two are apart;
//! `--from-sweep SWEEP --run K` runs run K of a sweep instead (see `sweep`). A progress bar
//! appears on a terminal when a run takes longer than a second.
//!
//! The scenario's `model` is a compiled model's name or a spec path: a spec without a matching
//! compiled model runs through the evaluator (see [`crate::scenario_plants`]).
//!
//! Also home of what `sweep` shares with it: loading a scenario with its plants, and the
//! progress bar.

use crate::error::CliError;
use crate::scenario_plants;
pub(super) use crate::scenario_plants::base_dir;
use clap::{Args, ValueEnum};
use gimbalgen_runtime::Trajectory;
use gimbalgen_sim::plant_factory::PlantFactory;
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
    #[arg(required_unless_present = "from_sweep")]
    pub scenario: Option<PathBuf>,
    /// Instead of a scenario file, run one run of this sweep file (its draws or grid values,
    /// by `--run`): its summary is that run's row of the sweep, which is also written to
    /// `sweep_row.csv` in the output folder.
    #[arg(long, value_name = "SWEEP", requires = "run",
          conflicts_with_all = ["scenario", "plant", "compare", "sample_time"])]
    pub from_sweep: Option<PathBuf>,
    /// The run of `--from-sweep` (its index, the sweep rows' `run` column).
    #[arg(long, value_name = "K", requires = "from_sweep")]
    pub run: Option<usize>,
    /// Run this plant instead of the scenario's.
    #[arg(long, value_enum)]
    pub plant: Option<PlantArg>,
    /// Also run the other plant and print the largest differences of the summarized signals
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
    /// The model to run it on, over the scenario's.
    #[command(flatten)]
    pub model: ModelChoice,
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

/// The model options of `run` and `sweep`.
#[derive(Debug, Args)]
pub struct ModelChoice {
    /// Run on this model instead of the scenario's: a compiled model's name, or a spec file's
    /// path (relative to the current folder).
    #[arg(long, value_name = "SPEC_OR_NAME")]
    pub model: Option<String>,
    /// Run the spec (the scenario's `model` or `--model` is a spec path) through the
    /// evaluator even when a compiled model matches it, e.g. to check a spec edit.
    #[arg(long)]
    pub evaluator: bool,
}

impl ModelChoice {
    /// The plant factory for `scenario` (read from `file`); see
    /// [`scenario_plants::for_scenario`].
    pub(super) fn factory(
        &self,
        scenario: &mut Scenario,
        file: &Path,
    ) -> Result<Box<dyn PlantFactory>, CliError> {
        scenario_plants::for_scenario(scenario, file, self.model.as_deref(), self.evaluator)
    }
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

/// Loads the scenario at `path` with the factory of its model, or of `plants` (the model
/// options, see [`crate::scenario_plants`]).
pub(super) fn load(
    path: &Path,
    plants: &ModelChoice,
) -> Result<(Scenario, Box<dyn PlantFactory>), CliError> {
    let mut scenario = Scenario::load(path).map_err(scenario_error)?;
    let factory = plants.factory(&mut scenario, path)?;
    Ok((scenario, factory))
}

/// Runs `gimbalgen run`.
pub fn run(args: &RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if let Some(sweep) = &args.from_sweep {
        return super::sweep::rerun(sweep, args, out);
    }
    let Some(path) = &args.scenario else {
        return Err(CliError::usage(
            "give a scenario file, or --from-sweep SWEEP --run K",
        ));
    };
    let (mut scenario, factory) = load(path, &args.model)?;
    if let Some(t) = args.sample_time {
        scenario.sample_time = t;
    }
    scenario.max_steps = args.budgets.max_steps.or(scenario.max_steps);
    scenario.max_wall_s = args.budgets.max_wall_s.or(scenario.max_wall_s);
    let base = base_dir(path);
    let kind = args.plant.map(PlantKind::from);
    let prepared =
        Prepared::new(&scenario, &base, factory.as_ref(), kind).map_err(in_scenario(path))?;
    let result = run_with_progress(&prepared, None, "run")?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    // With --compare the other plant runs too: its CSV goes beside the first (named for its
    // plant), and every plot shows both runs.
    let reference = if args.compare {
        let other = match prepared.kind() {
            PlantKind::Nonlinear => PlantKind::Linear,
            PlantKind::Linear => PlantKind::Nonlinear,
        };
        let prepared_other = Prepared::new(&scenario, &base, factory.as_ref(), Some(other))
            .map_err(in_scenario(path))?;
        Some((
            run_with_progress(&prepared_other, None, "comparison run")?,
            other,
        ))
    } else {
        None
    };
    let compared = reference.as_ref().map(|(run, kind)| (run, *kind));
    write_outputs(&prepared, &result, compared, &dir, args.no_plots, out)?;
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

/// Writes the trajectory of `result` (a run of `prepared`) as CSV and its plots into `dir`,
/// and prints what was run and the summary; a `reference` run (of the other plant, `--compare`)
/// gets its CSV beside, named for its plant, and is drawn in every plot too.
pub(super) fn write_outputs(
    prepared: &Prepared<'_>,
    result: &ScenarioRun,
    reference: Option<(&ScenarioRun, PlantKind)>,
    dir: &Path,
    no_plots: bool,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let scenario = prepared.scenario();
    let traj = &result.run.trajectory;
    let csv = dir.join(format!("{}.csv", scenario.name));
    save_csv(traj, &csv)?;
    let plant = plant_name(prepared.kind());
    writeln!(
        out,
        "scenario {} on the {plant} plant of {}: {} samples of {} s, {} right-hand-side evaluations",
        scenario.name,
        scenario.model,
        traj.len(),
        scenario.sample_time,
        result.run.rhs_evaluations
    )?;
    writeln!(out, "wrote {}", csv.display())?;
    if let Some((other, kind)) = reference {
        let csv = dir.join(format!("{}_{}.csv", scenario.name, plant_name(kind)));
        save_csv(&other.run.trajectory, &csv)?;
        writeln!(
            out,
            "wrote {} (the {} plant)",
            csv.display(),
            plant_name(kind)
        )?;
    }
    if !no_plots {
        // Plots in the scenario's display units; the CSVs above stay in the model's.
        let units = prepared.display_units();
        let mut runs = vec![(units.apply(traj), format!("{plant} plant"))];
        if let Some((other, kind)) = reference {
            let label = format!("{} plant", plant_name(kind));
            runs.push((units.apply(&other.run.trajectory), label));
        }
        let runs: Vec<(&Trajectory, String)> = runs.iter().map(|(t, l)| (t, l.clone())).collect();
        for path in write_plots(scenario, &runs, dir)? {
            writeln!(out, "wrote {}", path.display())?;
        }
    }
    writeln!(out)?;
    write!(out, "{}", result.summary)?;
    Ok(())
}

/// Runs `prepared` once on the plant parameters `params` (the nominal ones when `None`), with
/// a progress bar on a terminal after a second.
pub(super) fn run_with_progress(
    prepared: &Prepared<'_>,
    params: Option<&[f64]>,
    label: &'static str,
) -> Result<ScenarioRun, CliError> {
    let opts = prepared.options();
    let mut bar = Progress::new(label, opts.t_end - opts.t0, "s", 2);
    let t0 = opts.t0;
    let mut tick = |t: f64| bar.update(t - t0);
    let result = prepared
        .run(params, Some(&mut tick))
        .map_err(scenario_error);
    bar.finish();
    result
}

/// Writes the scenario's plots, or by default one of the outputs and one of the inputs the
/// controller drives; returns the files written.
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
