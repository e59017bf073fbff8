//! `gimbalgen sweep SWEEP`: runs a sweep file (a scenario over a parameter grid or Monte Carlo
//! draws) in parallel on all cores (`RAYON_NUM_THREADS` to choose), writes one summary row per
//! run to a CSV file as the runs finish and the statistics of every column to a second one, and
//! prints them; `--shard i/N` runs only every N-th run (from the i-th), and `--merge` joins the
//! shard files. Memory stays bounded for any number of runs. A sweep with a failed run exits
//! with an error (after writing both files) unless `--allow-failures` is given.

use super::run::{
    Budgets, ModelChoice, RunArgs, base_dir, in_scenario, run_with_progress, scenario_error,
    write_outputs,
};
use super::sweep_plots::{EnvelopeFeed, EnvelopeSum, write_sweep_plots};
use crate::error::CliError;
use crate::progress::SweepProgress;
use clap::Args;
use gimbalgen_sim::plant_factory::PlantFactory;
use gimbalgen_sim::scenario::{Prepared, Scenario};
use gimbalgen_sim::sweep::{
    ColumnStats, Plan, Shard, Statistics, SweepRow, SweepSpec, merge, row_of, run_sweep_observed,
    thread_count, write_header, write_row, write_statistics_csv,
};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep file (JSON), e.g. `scenarios/balloon_step_monte_carlo.json`.
    #[arg(required_unless_present = "merge")]
    pub sweep: Option<PathBuf>,
    /// Run only shard i of N (1-based): runs i−1, i−1+N, i−1+2N, ...
    #[arg(long, value_name = "i/N")]
    pub shard: Option<Shard>,
    /// Instead of running, merge these shard CSV files (written by `--shard` runs).
    #[arg(long, value_name = "CSV", num_args = 1.., conflicts_with_all = ["sweep", "shard"])]
    pub merge: Vec<PathBuf>,
    /// The rows' CSV file [default: out/<scenario>_sweep.csv, or with a shard
    /// out/<scenario>_sweep_<i>of<N>.csv, or out/merged_sweep.csv]; the statistics go beside it
    /// with `_stats` before the extension.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Each run's budgets, over the sweep and scenario files'.
    #[command(flatten)]
    pub budgets: Budgets,
    /// Exit with success even when runs failed (their rows carry the error).
    #[arg(long)]
    pub allow_failures: bool,
    /// The model to run it on, over the scenario's.
    #[command(flatten)]
    pub model: ModelChoice,
    /// The signal whose envelope over the runs (min–max band, mean ± 1 std dev, mean) is
    /// drawn beside the rows as `<rows>_envelope.png` [default: the first summarized signal].
    #[arg(long, value_name = "SIGNAL")]
    pub envelope: Option<String>,
    /// Draw no plots (the metrics' histograms and the envelope).
    #[arg(long)]
    pub no_plots: bool,
}

/// What a sweep (or a merge) leaves for its plots.
struct Outcome {
    tally: Tally,
    rows: PathBuf,
    metrics: Vec<String>,
    envelope: Option<(EnvelopeFeed, EnvelopeSum)>,
    title: String,
}

/// What the rows of a sweep (or of merged shards) add up to.
struct Tally {
    rows: usize,
    failures: usize,
    first_failure: Option<String>,
    stats: Statistics,
}

impl Tally {
    fn new(params: &[String], metrics: &[String]) -> Self {
        Self {
            rows: 0,
            failures: 0,
            first_failure: None,
            stats: Statistics::new(params, metrics),
        }
    }

    fn add(&mut self, row: &SweepRow) {
        self.rows += 1;
        self.stats.add(row);
        if let Some(e) = &row.error {
            self.failures += 1;
            self.first_failure.get_or_insert_with(|| e.clone());
        }
    }
}

/// Runs `gimbalgen sweep`.
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let rerun = args.sweep.as_ref().filter(|_| args.merge.is_empty());
    let outcome = if args.merge.is_empty() {
        let Some(sweep_path) = &args.sweep else {
            return Err(CliError::usage(
                "give a sweep file, or --merge with shard files",
            ));
        };
        run_file(sweep_path, args, out)?
    } else {
        let table = merge(&args.merge).map_err(|e| CliError::usage(e.to_string()))?;
        writeln!(
            out,
            "merged {} rows from {} files",
            table.rows.len(),
            args.merge.len()
        )?;
        let path = args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/merged_sweep.csv"));
        let mut tally = Tally::new(&table.params, &table.metrics);
        table.rows.iter().for_each(|r| tally.add(r));
        write_file(&path, &|w| table.write_csv(w))?;
        Outcome {
            tally,
            rows: path,
            metrics: table.metrics.clone(),
            envelope: None,
            title: "merged sweep".into(),
        }
    };
    let Outcome {
        tally,
        rows: path,
        metrics,
        envelope,
        title,
    } = outcome;
    let stats = tally.stats.columns();
    let stats_path = path.with_file_name(format!(
        "{}_stats.csv",
        path.file_stem().and_then(|s| s.to_str()).unwrap_or("sweep")
    ));
    write_file(&stats_path, &|w| write_statistics_csv(&stats, w))?;
    writeln!(out, "wrote {}", path.display())?;
    writeln!(out, "wrote {}", stats_path.display())?;
    if !args.no_plots {
        for plot in write_sweep_plots(&path, &stats, &metrics, envelope.as_ref(), &title)? {
            writeln!(out, "wrote {}", plot.display())?;
        }
    }
    writeln!(out)?;
    print_statistics(&stats, tally.rows - tally.failures, rerun, out)?;
    match tally.first_failure {
        Some(error) if !args.allow_failures => Err(CliError::usage(format!(
            "{} of {} runs failed; the first: {error}. The rows are in {}; \
             --allow-failures accepts failed runs",
            tally.failures,
            tally.rows,
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// A sweep file with its scenario (the budgets of the command line, the sweep and the scenario
/// applied) and the scenario's plant factory.
struct SweepFile {
    spec: SweepSpec,
    scenario: Scenario,
    scenario_path: PathBuf,
    factory: Box<dyn PlantFactory>,
}

impl SweepFile {
    /// Reads the sweep file `path` and its scenario.
    fn load(path: &Path, budgets: &Budgets, model: &ModelChoice) -> Result<Self, CliError> {
        let spec = SweepSpec::load(path).map_err(scenario_error)?;
        let scenario_path = base_dir(path).join(&spec.scenario);
        let mut scenario = Scenario::load(&scenario_path).map_err(scenario_error)?;
        spec.apply_to(&mut scenario);
        scenario.max_steps = budgets.max_steps.or(scenario.max_steps);
        scenario.max_wall_s = budgets.max_wall_s.or(scenario.max_wall_s);
        let factory = model.factory(&mut scenario, &scenario_path)?;
        Ok(Self {
            spec,
            scenario,
            scenario_path,
            factory,
        })
    }

    /// The scenario prepared and the plan of the runs; errors name the file (`path` is the
    /// sweep file's).
    fn prepare(&self, path: &Path) -> Result<(Prepared<'_>, Plan), CliError> {
        let prepared = Prepared::new(
            &self.scenario,
            &base_dir(&self.scenario_path),
            self.factory.as_ref(),
            self.spec.plant,
        )
        .map_err(in_scenario(&self.scenario_path))?;
        let plan = self.spec.plan(&prepared).map_err(in_scenario(path))?;
        Ok((prepared, plan))
    }
}

/// `gimbalgen run --from-sweep SWEEP --run K`: run K of the sweep file `path`, written like a
/// scenario's run, with its row of the sweep in `sweep_row.csv` beside.
pub(super) fn rerun(path: &Path, args: &RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let file = SweepFile::load(path, &args.budgets, &args.model)?;
    let (prepared, plan) = file.prepare(path)?;
    let k = args.run.unwrap_or(0);
    if k >= plan.len() {
        return Err(CliError::usage(format!(
            "--run {k}: {} has runs 0 to {}",
            path.display(),
            plan.len() - 1
        )));
    }
    let values = plan.run(k);
    let setup = plan.setup(&prepared, &values).map_err(in_scenario(path))?;
    let name = &file.scenario.name;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{name}_run{k}")));
    let result = run_with_progress(setup.prepared(), Some(&setup.params), "run")
        .map_err(|e| CliError::usage(format!("run {k} of {}: {e}", path.display())))?;
    let metrics = prepared.metric_names();
    let row = row_of(&metrics, k, values, Ok(&result));
    let row_path = dir.join("sweep_row.csv");
    write_file(&row_path, &|w| {
        write_header(w, &plan.names, &metrics)?;
        write_row(w, &row)
    })?;
    writeln!(out, "run {k} of {}:", path.display())?;
    for (name, v) in plan.names.iter().zip(&row.params) {
        writeln!(out, "  {name} = {v}")?;
    }
    writeln!(out, "wrote {}", row_path.display())?;
    write_outputs(setup.prepared(), &result, None, &dir, args.no_plots, out)
}

/// Runs the sweep file at `path` (its shard `--shard`), writing the rows as they come and
/// folding each run into the envelope.
fn run_file(path: &Path, args: &SweepArgs, out: &mut dyn Write) -> Result<Outcome, CliError> {
    let shard = args.shard.unwrap_or(Shard::ALL);
    let file = SweepFile::load(path, &args.budgets, &args.model)?;
    let scenario = &file.scenario;
    let (prepared, plan) = file.prepare(path)?;
    let selected = plan.shard_len(shard).map_err(in_scenario(path))?;
    let threads = thread_count();
    writeln!(
        out,
        "sweep of {} ({} runs{}) on {threads} thread(s)",
        scenario.name,
        selected,
        if shard == Shard::ALL {
            String::new()
        } else {
            format!(", shard {shard} of {} runs", plan.len())
        }
    )?;
    let default = if shard == Shard::ALL {
        format!("out/{}_sweep.csv", scenario.name)
    } else {
        format!(
            "out/{}_sweep_{}of{}.csv",
            scenario.name, shard.index, shard.count
        )
    };
    let rows_path = args.out.clone().unwrap_or_else(|| PathBuf::from(default));
    let metrics = prepared.metric_names();
    let fail = |source| CliError::Write {
        path: rows_path.clone(),
        source,
    };
    // Created before the first run, so an unwritable path is reported at once.
    let mut w = create(&rows_path)?;
    write_header(&mut w, &plan.names, &metrics).map_err(fail)?;
    let mut tally = Tally::new(&plan.names, &metrics);
    let options = prepared.options();
    let (feed, mut sum) = if args.no_plots {
        None
    } else {
        EnvelopeFeed::new(
            args.envelope.as_deref(),
            &metrics,
            options.t0,
            options.t_end,
        )
    }
    .unzip();
    let start = Instant::now();
    let progress = SweepProgress::new(selected);
    run_sweep_observed(
        &prepared,
        &plan,
        shard,
        &|| progress.inc(),
        &|run| feed.as_ref().map(|f| f.observe(run)),
        &mut |row, profile| {
            write_row(&mut w, &row).map_err(fail)?;
            tally.add(&row);
            if let (Some(sum), Some(Some(p))) = (sum.as_mut(), profile) {
                sum.add(p);
            }
            Ok::<_, CliError>(())
        },
    )?;
    w.flush().map_err(fail)?;
    progress.finish();
    writeln!(
        out,
        "{} runs in {:.2} s ({} failed)",
        tally.rows,
        start.elapsed().as_secs_f64(),
        tally.failures
    )?;
    Ok(Outcome {
        tally,
        rows: rows_path,
        metrics,
        envelope: feed.zip(sum),
        title: format!("sweep of {}", scenario.name),
    })
}

/// Prints the statistics, a value a column does not have (no finite values, or for the
/// standard deviation fewer than two) as `-`, and how to rerun the run of a column's largest
/// value (`max run`); without a successful run there are none to print.
fn print_statistics(
    stats: &[ColumnStats],
    successful: usize,
    sweep: Option<&PathBuf>,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    if successful == 0 {
        writeln!(out, "no successful runs: no statistics")?;
        return Ok(());
    }
    let width = stats.iter().map(|s| s.name.len()).max().unwrap_or(0).max(6);
    writeln!(
        out,
        "{:<width$} {:>6} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>7}",
        "column", "count", "mean", "std dev", "min", "p5", "median", "p95", "max", "max run"
    )?;
    let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4e}"));
    for s in stats {
        writeln!(
            out,
            "{:<width$} {:>6} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>7}",
            s.name,
            s.count,
            cell(s.mean),
            cell(s.std_dev),
            cell(s.min),
            cell(s.p5),
            cell(s.median),
            cell(s.p95),
            cell(s.max),
            s.max_run.map_or("-".to_string(), |r| r.to_string())
        )?;
    }
    if stats.iter().any(|s| !s.exact_percentiles) {
        writeln!(
            out,
            "(percentiles past the values kept per column are P² estimates)"
        )?;
    }
    let sweep = sweep.map_or("SWEEP".to_string(), |p| p.display().to_string());
    writeln!(
        out,
        "rerun a column's largest (max run K) with: gimbalgen run --from-sweep {sweep} --run K"
    )?;
    Ok(())
}

/// Creates `path` and its folder for writing.
fn create(path: &Path) -> Result<BufWriter<File>, CliError> {
    let fail = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(fail)?;
    }
    Ok(BufWriter::new(File::create(path).map_err(fail)?))
}

/// Creates `path` (and its folder) and fills it with `write`.
fn write_file(
    path: &Path,
    write: &dyn Fn(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let mut w = create(path)?;
    write(&mut w).map_err(|source| CliError::Write {
        path: path.to_path_buf(),
        source,
    })
}
