//! Sweeps: one scenario over a parameter grid or over random parameter draws (Monte Carlo), run
//! in parallel on all cores with the default feature `parallel` (rayon; `RAYON_NUM_THREADS`
//! sets how many) and one after another without it, one summary row per run;
//! [`Shard`]s split the runs over several machines or batch jobs, and [`merge()`] joins their
//! CSV files again.
//!
//! Every run's parameters depend only on the sweep file and the run's index (grid order, or the
//! seed and the index through [`Rng::for_run`](crate::Rng::for_run)), so shards, thread
//! counts and reruns give the same rows. A plant parameter's draws perturb the *plant* (the
//! controller keeps the nominal design); a scenario field's draws change the scenario, which is
//! prepared again for the run.
//!
//! A sweep that varies only plant parameters, on the sample-aligned RK4 steps of a nonlinear
//! plant whose model has batched right-hand sides, runs its runs [`LANES`] at a time in
//! lockstep ([`Prepared::run_lockstep`]); each row is the one its run gets alone (the same
//! arithmetic lane by lane), so the groups, shards and thread counts do not change the rows.
//!
//! Memory stays bounded however many runs a sweep has: a [`Plan`] finds a run's values from its
//! index (a grid's combinations are not listed), [`run_sweep`] runs them in batches and hands
//! the rows on in run order as each batch finishes, and [`Statistics`] accumulates the
//! columns' count, mean, standard deviation, extremes (and their runs) and percentiles without
//! keeping the rows.
//!
//! * [`spec`]: the sweep file ([`SweepSpec`], [`Distribution`]);
//! * [`plan`]: the runs' values from their index ([`Plan`]);
//! * [`shard`]: which runs one job runs ([`Shard`]);
//! * [`running`]: running them ([`run_sweep`], [`collect_sweep`]);
//! * [`table`]: the rows and their CSV ([`SweepTable`], [`SweepRow`]);
//! * [`statistics`]: the columns' statistics ([`Statistics`], [`ColumnStats`]), with
//!   [`percentiles`] in bounded memory;
//! * [`variables`]: what a sweep varies (a plant parameter, a scenario field by path);
//! * [`merge`](mod@merge): joining shard files ([`merge()`]).
//!
//! [`LANES`]: gimbalgen_runtime::LANES
//! [`Prepared::run_lockstep`]: crate::scenario::Prepared::run_lockstep

pub mod merge;
pub mod percentiles;
pub mod plan;
pub mod running;
pub mod shard;
pub mod spec;
pub mod statistics;
pub mod table;
pub mod variables;

pub use merge::{MergeError, merge};
pub use plan::{Plan, RunSetup};
pub use running::{collect_sweep, row_of, run_sweep, run_sweep_observed, thread_count};
pub use shard::Shard;
pub use spec::{Distribution, MonteCarloSpec, SweepSpec};
pub use statistics::{ColumnStats, Statistics, write_statistics_csv};
pub use table::{SweepRow, SweepTable, write_header, write_row};
pub use variables::Target;
