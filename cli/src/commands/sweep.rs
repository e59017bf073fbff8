//! `gimbalgen sweep SWEEP`: runs a sweep file (a scenario over a parameter grid or Monte Carlo
//! draws) in parallel on all cores (`RAYON_NUM_THREADS` to choose), writes one summary row per
//! run to a CSV file and the statistics of every column to a second one, and prints them;
//! `--shard i/N` runs only every N-th run (from the i-th), and `--merge` joins the shard files.

use super::run::{Progress, base_dir, factory, in_scenario, scenario_error};
use crate::error::CliError;
use clap::Args;
use gimbalgen_sim::scenario::{Prepared, Scenario};
use gimbalgen_sim::sweep::{
    Shard, SweepSpec, SweepTable, merge, run_sweep, thread_count, write_statistics_csv,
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
}

/// Runs `gimbalgen sweep`.
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (table, path) = if args.merge.is_empty() {
        let Some(sweep_path) = &args.sweep else {
            return Err(CliError::usage(
                "give a sweep file, or --merge with shard files",
            ));
        };
        run_file(
            sweep_path,
            args.shard.unwrap_or(Shard::ALL),
            args.out.clone(),
            out,
        )?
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
        (table, path)
    };
    write_table(&table, &path, out)
}

/// Runs the sweep file at `path` (its shard `shard`).
fn run_file(
    path: &Path,
    shard: Shard,
    out_path: Option<PathBuf>,
    out: &mut dyn Write,
) -> Result<(SweepTable, PathBuf), CliError> {
    let spec = SweepSpec::load(path).map_err(scenario_error)?;
    let base = base_dir(path);
    let scenario_path = base.join(&spec.scenario);
    let scenario = Scenario::load(&scenario_path).map_err(scenario_error)?;
    let factory = factory(&scenario.model)?;
    let prepared = Prepared::new(
        &scenario,
        &base_dir(&scenario_path),
        factory.as_ref(),
        spec.plant,
    )
    .map_err(in_scenario(&scenario_path))?;
    let plan = spec.plan(&prepared).map_err(in_scenario(path))?;
    let selected = (0..plan.runs.len()).filter(|&r| shard.contains(r)).count();
    let threads = thread_count();
    writeln!(
        out,
        "sweep of {} ({} runs{}) on {threads} thread(s)",
        scenario.name,
        selected,
        if shard == Shard::ALL {
            String::new()
        } else {
            format!(", shard {shard} of {} runs", plan.runs.len())
        }
    )?;
    let start = Instant::now();
    let bar = Mutex::new((Progress::new("sweep", selected as f64, "runs", 0), 0usize));
    let table = run_sweep(&prepared, &plan, shard, &|| {
        if let Ok(mut guard) = bar.lock() {
            let (bar, done) = &mut *guard;
            *done += 1;
            bar.update(*done as f64);
        }
    });
    if let Ok(mut guard) = bar.lock() {
        guard.0.finish();
    }
    writeln!(
        out,
        "{} runs in {:.2} s ({} failed)",
        table.rows.len(),
        start.elapsed().as_secs_f64(),
        table.failures()
    )?;
    let default = if shard == Shard::ALL {
        format!("out/{}_sweep.csv", scenario.name)
    } else {
        format!(
            "out/{}_sweep_{}of{}.csv",
            scenario.name, shard.index, shard.count
        )
    };
    Ok((table, out_path.unwrap_or_else(|| PathBuf::from(default))))
}

/// Writes the rows to `path`, the statistics beside it, and prints the statistics.
fn write_table(table: &SweepTable, path: &Path, out: &mut dyn Write) -> Result<(), CliError> {
    let stats_path = path.with_file_name(format!(
        "{}_stats.csv",
        path.file_stem().and_then(|s| s.to_str()).unwrap_or("sweep")
    ));
    let stats = table.statistics();
    write_file(path, &|w| table.write_csv(w))?;
    write_file(&stats_path, &|w| write_statistics_csv(&stats, w))?;
    writeln!(out, "wrote {}", path.display())?;
    writeln!(out, "wrote {}", stats_path.display())?;
    writeln!(out)?;
    writeln!(
        out,
        "{:<28} {:>6} {:>13} {:>13} {:>13} {:>13}",
        "column", "count", "mean", "std dev", "min", "max"
    )?;
    for s in &stats {
        writeln!(
            out,
            "{:<28} {:>6} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e}",
            s.name, s.count, s.mean, s.std_dev, s.min, s.max
        )?;
    }
    Ok(())
}

/// Creates `path` (and its folder) and fills it with `write`.
fn write_file(
    path: &Path,
    write: &dyn Fn(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let fail = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(fail)?;
    }
    let mut w = BufWriter::new(File::create(path).map_err(fail)?);
    write(&mut w).map_err(fail)
}
