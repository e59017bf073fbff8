//! `gimbalgen sweep SWEEP`: runs a sweep file (a scenario over a parameter grid or Monte Carlo
//! draws) in parallel on all cores (`RAYON_NUM_THREADS` to choose), writes one summary row per
//! run to a CSV file as the runs finish and the statistics of every column to a second one, and
//! prints them; `--shard i/N` runs only every N-th run (from the i-th), and `--merge` joins the
//! shard files. Beside the rows it draws a histogram of every metric and the envelope of one
//! signal across the runs ([`sweep_plots`](super::sweep_plots)). Memory stays bounded for any
//! number of runs. A sweep with a failed run exits with an error (after writing its files)
//! unless `--allow-failures` is given.

use super::run::{Budgets, Progress, base_dir, factory, in_scenario, scenario_error};
use super::sweep_plots::{EnvelopeFeed, EnvelopeSum, write_sweep_plots};
use crate::error::CliError;
use clap::Args;
use gimbalgen_sim::scenario::{Prepared, Scenario};
use gimbalgen_sim::sweep::{
    ColumnStats, Shard, Statistics, SweepRow, SweepSpec, merge, run_sweep_observed, thread_count,
    write_header, write_row, write_statistics_csv,
};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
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
    print_statistics(&stats, tally.rows - tally.failures, out)?;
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

/// Runs the sweep file at `path` (its shard `--shard`), writing the rows as they come and
/// folding each run into the envelope.
fn run_file(path: &Path, args: &SweepArgs, out: &mut dyn Write) -> Result<Outcome, CliError> {
    let shard = args.shard.unwrap_or(Shard::ALL);
    let spec = SweepSpec::load(path).map_err(scenario_error)?;
    let base = base_dir(path);
    let scenario_path = base.join(&spec.scenario);
    let mut scenario = Scenario::load(&scenario_path).map_err(scenario_error)?;
    scenario.max_steps = args
        .budgets
        .max_steps
        .or(spec.max_steps)
        .or(scenario.max_steps);
    scenario.max_wall_s = args
        .budgets
        .max_wall_s
        .or(spec.max_wall_s)
        .or(scenario.max_wall_s);
    let factory = factory(&scenario.model)?;
    let prepared = Prepared::new(
        &scenario,
        &base_dir(&scenario_path),
        factory.as_ref(),
        spec.plant,
    )
    .map_err(in_scenario(&scenario_path))?;
    let plan = spec.plan(&prepared).map_err(in_scenario(path))?;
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
    let bar = Mutex::new((Progress::new("sweep", selected as f64, "runs", 0), 0usize));
    run_sweep_observed(
        &prepared,
        &plan,
        shard,
        &|| {
            if let Ok(mut guard) = bar.lock() {
                let (bar, done) = &mut *guard;
                *done += 1;
                bar.update(*done as f64);
            }
        },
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
    if let Ok(mut guard) = bar.lock() {
        guard.0.finish();
    }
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

/// Prints the statistics; a value a column does not have (no finite values, or for the
/// standard deviation fewer than two) is left blank, and without a successful run there are
/// none to print.
fn print_statistics(
    stats: &[ColumnStats],
    successful: usize,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    if successful == 0 {
        writeln!(out, "no successful runs: no statistics")?;
        return Ok(());
    }
    writeln!(
        out,
        "{:<28} {:>6} {:>13} {:>13} {:>13} {:>13}",
        "column", "count", "mean", "std dev", "min", "max"
    )?;
    let cell = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6e}"));
    for s in stats {
        writeln!(
            out,
            "{:<28} {:>6} {:>13} {:>13} {:>13} {:>13}",
            s.name,
            s.count,
            cell(s.mean),
            cell(s.std_dev),
            cell(s.min),
            cell(s.max)
        )?;
    }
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
