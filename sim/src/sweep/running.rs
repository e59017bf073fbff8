//! Running a sweep: the runs of a [`Plan`] in batches, in parallel with the feature
//! `parallel`, their rows handed on in run order ([`run_sweep`], [`collect_sweep`]);
//! [`run_sweep_observed`] also hands on something small taken from each run as it finishes
//! (e.g. its profile for an envelope plot), in run order with its row. Runs of the plan's own
//! prepared scenario go in lockstep groups where it runs so
//! ([`Prepared::runs_in_lockstep`]).

use super::plan::Plan;
use super::shard::Shard;
use super::table::{SweepRow, SweepTable};
use crate::scenario::{Prepared, ScenarioError, ScenarioRun};
use gimbalgen_runtime::LANES;
#[cfg(feature = "parallel")]
use rayon::prelude::*;

/// The number of threads sweeps run on (all cores, or `RAYON_NUM_THREADS`).
#[cfg(feature = "parallel")]
pub fn thread_count() -> usize {
    rayon::current_num_threads()
}

/// The number of threads sweeps run on: one, without the feature `parallel`.
#[cfg(not(feature = "parallel"))]
pub fn thread_count() -> usize {
    1
}

/// Runs per batch and thread: a batch runs in parallel, then its rows are handed on in run
/// order, so at most this many rows per thread wait for a slower one.
const BATCH_PER_THREAD: usize = 32;

/// Runs the runs of `plan` in `shard` (in parallel with the feature `parallel`), handing each
/// run's row to `row` in run order as its batch finishes; `done` is called after each run.
/// Stops at the first error of `row`. Fails on a shard without runs.
pub fn run_sweep<E: From<ScenarioError>>(
    prepared: &Prepared<'_>,
    plan: &Plan,
    shard: Shard,
    done: &(dyn Fn() + Sync),
    row: &mut dyn FnMut(SweepRow) -> Result<(), E>,
) -> Result<(), E> {
    run_sweep_observed(prepared, plan, shard, done, &|_| (), &mut |r, _| row(r))
}

/// [`run_sweep`], also handing `row` what `observe` takes from each successful run (`None`
/// for a failed one). `observe` runs on the worker threads as each run finishes; what it
/// returns waits with the row for its batch, so keep it small.
pub fn run_sweep_observed<E: From<ScenarioError>, T: Send>(
    prepared: &Prepared<'_>,
    plan: &Plan,
    shard: Shard,
    done: &(dyn Fn() + Sync),
    observe: &(dyn Fn(&ScenarioRun) -> T + Sync),
    row: &mut dyn FnMut(SweepRow, Option<T>) -> Result<(), E>,
) -> Result<(), E> {
    let total = plan.shard_len(shard)?;
    let batch = BATCH_PER_THREAD * thread_count();
    // Runs of the plan's prepared scenario go in groups of LANES in lockstep where it runs so
    // (its own groups one run each otherwise); a batch is a whole number of groups.
    let lockstep = !plan.varies_scenario() && prepared.runs_in_lockstep();
    let group = if lockstep { LANES } else { 1 };
    let mut start = 0;
    while start < total {
        let end = total.min(start + batch);
        let runs: Vec<usize> = (start..end)
            .map(|k| shard.index - 1 + k * shard.count)
            .collect();
        let groups = runs.chunks(group);
        #[cfg(feature = "parallel")]
        let rows: Vec<Vec<(SweepRow, Option<T>)>> = groups
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|g| run_group(prepared, plan, (g, lockstep), done, observe))
            .collect();
        #[cfg(not(feature = "parallel"))]
        let rows: Vec<Vec<(SweepRow, Option<T>)>> = groups
            .map(|g| run_group(prepared, plan, (g, lockstep), done, observe))
            .collect();
        for (r, observed) in rows.into_iter().flatten() {
            row(r, observed)?;
        }
        start = end;
    }
    Ok(())
}

/// [`run_sweep`] into a table in memory (for sweeps of a size that fits).
pub fn collect_sweep(
    prepared: &Prepared<'_>,
    plan: &Plan,
    shard: Shard,
    done: &(dyn Fn() + Sync),
) -> Result<SweepTable, ScenarioError> {
    let mut rows = Vec::new();
    run_sweep(prepared, plan, shard, done, &mut |r| {
        rows.push(r);
        Ok::<_, ScenarioError>(())
    })?;
    Ok(SweepTable {
        params: plan.names.clone(),
        metrics: prepared.metric_names(),
        rows,
    })
}

/// The runs `runs` of `plan`: their rows, with the error of each that failed, and what
/// `observe` takes from each: one after another, or with `lockstep` (runs of the plan's
/// prepared scenario) in lockstep.
fn run_group<T>(
    prepared: &Prepared<'_>,
    plan: &Plan,
    (runs, lockstep): (&[usize], bool),
    done: &(dyn Fn() + Sync),
    observe: &(dyn Fn(&ScenarioRun) -> T + Sync),
) -> Vec<(SweepRow, Option<T>)> {
    let values: Vec<Vec<f64>> = runs.iter().map(|&r| plan.run(r)).collect();
    let results = if lockstep {
        let nominal = prepared.nominal_params();
        let params: Vec<Vec<f64>> = (values.iter())
            .map(|v| plan.plant_params(nominal, v))
            .collect();
        let params: Vec<&[f64]> = params.iter().map(Vec::as_slice).collect();
        prepared.run_lockstep(&params)
    } else {
        (values.iter())
            .map(|v| {
                plan.setup(prepared, v)
                    .and_then(|setup| setup.prepared().run(Some(&setup.params), None))
            })
            .collect()
    };
    let metrics = prepared.metric_names();
    runs.iter()
        .zip(values)
        .zip(results)
        .map(|((&r, values), result)| {
            done();
            let observed = result.as_ref().ok().map(observe);
            (row_of(&metrics, r, values, result.as_ref()), observed)
        })
        .collect()
}

/// The row of run `r` with the variables' values `values` and the outcome `result`, in the
/// columns `metrics` (the sweep's: a metric the run does not have, e.g. the time at a limit
/// its scenario fields removed, is NaN).
pub fn row_of(
    metrics: &[String],
    r: usize,
    values: Vec<f64>,
    result: Result<&ScenarioRun, &ScenarioError>,
) -> SweepRow {
    let (metrics, error) = match result {
        Ok(run) => {
            let got = run.summary.metrics();
            let same =
                got.len() == metrics.len() && got.iter().zip(metrics).all(|((n, _), m)| n == m);
            let values = if same {
                got.into_iter().map(|(_, v)| v).collect()
            } else {
                metrics
                    .iter()
                    .map(|m| {
                        got.iter()
                            .find(|(n, _)| n == m)
                            .map_or(f64::NAN, |(_, v)| *v)
                    })
                    .collect()
            };
            (values, None)
        }
        Err(e) => (
            vec![f64::NAN; metrics.len()],
            Some(format!("run {r} of the sweep: {e}")),
        ),
    };
    SweepRow {
        run: r,
        params: values,
        metrics,
        error,
    }
}
