//! Running a sweep: the runs of a [`Plan`] in batches, in parallel with the feature
//! `parallel`, their rows handed on in run order ([`run_sweep`], [`collect_sweep`]).

use super::plan::Plan;
use super::shard::Shard;
use super::table::{SweepRow, SweepTable};
use crate::scenario::{Prepared, ScenarioError};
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
    let total = plan.shard_len(shard)?;
    let batch = BATCH_PER_THREAD * thread_count();
    let mut start = 0;
    while start < total {
        let end = total.min(start + batch);
        let runs = (start..end).map(|k| shard.index - 1 + k * shard.count);
        #[cfg(feature = "parallel")]
        let rows: Vec<SweepRow> = runs
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|r| run_one(prepared, plan, r, done))
            .collect();
        #[cfg(not(feature = "parallel"))]
        let rows: Vec<SweepRow> = runs.map(|r| run_one(prepared, plan, r, done)).collect();
        for r in rows {
            row(r)?;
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

/// Run `r` of `plan`: its row, with the error if it failed.
fn run_one(prepared: &Prepared<'_>, plan: &Plan, r: usize, done: &(dyn Fn() + Sync)) -> SweepRow {
    let varied = plan.run(r);
    let mut params = prepared.nominal_params().to_vec();
    for (&i, &v) in plan.indices.iter().zip(&varied) {
        params[i] = v;
    }
    let result = prepared.run(Some(&params), None);
    done();
    let (metrics, error) = match result {
        Ok(run) => (
            run.summary.metrics().into_iter().map(|(_, v)| v).collect(),
            None,
        ),
        Err(e) => (
            vec![f64::NAN; prepared.metric_names().len()],
            Some(format!("run {r} of the sweep: {e}")),
        ),
    };
    SweepRow {
        run: r,
        params: varied,
        metrics,
        error,
    }
}
