//! Sweeps: one scenario over a parameter grid or over random parameter draws (Monte Carlo), run
//! in parallel on all cores with the default feature `parallel` (rayon; `RAYON_NUM_THREADS`
//! sets how many) and one after another without it, one summary row per run;
//! [`Shard`]s split the runs over several machines or batch jobs, and [`merge`] joins their
//! CSV files again.
//!
//! Every run's parameters depend only on the sweep file and the run's index (grid order, or the
//! seed and the index through [`Rng::for_run`]), so shards, thread counts and reruns give the
//! same rows. Draws perturb the *plant*; the controller keeps the nominal design.
//!
//! Memory stays bounded however many runs a sweep has: a [`Plan`] finds a run's values from its
//! index (a grid's combinations are not listed), [`run_sweep`] runs them in batches and hands
//! the rows on in run order as each batch finishes, and [`Statistics`] accumulates the
//! columns' count, mean, standard deviation, min and max without keeping the rows.
//! [`run_sweep_observed`] also hands on something small taken from each run as it finishes
//! (e.g. its profile for an envelope plot), in run order with its row.

use crate::random::Rng;
use crate::scenario::{MAX_SCENARIO_BYTES, PlantKind, Prepared, ScenarioError, ScenarioRun};
use gimbalgen_spec::{json_from_str, read_text};
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The scenario file, relative to the sweep file.
    pub scenario: PathBuf,
    /// Overrides the scenario's plant kind.
    #[serde(default)]
    pub plant: Option<PlantKind>,
    /// Random draws.
    #[serde(default)]
    pub monte_carlo: Option<MonteCarloSpec>,
    /// Every combination of these parameter values (a cartesian grid, the first parameter in
    /// name order varying slowest).
    #[serde(default)]
    pub grid: Option<BTreeMap<String, Vec<f64>>>,
    /// Overrides the scenario's `max_steps` (each run's budget of integrator steps).
    #[serde(default)]
    pub max_steps: Option<usize>,
    /// Overrides the scenario's `max_wall_s` (each run's budget of wall-clock seconds).
    #[serde(default)]
    pub max_wall_s: Option<f64>,
}

/// Monte Carlo draws.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloSpec {
    /// Number of runs.
    pub runs: usize,
    /// The seed.
    pub seed: u64,
    /// The distribution of each varied parameter.
    pub parameters: BTreeMap<String, Distribution>,
}

/// How a parameter is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform in `[low, high)`.
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Uniform within `±fraction` of the nominal value: `{"relative_uniform": 0.1}` is ±10%.
    RelativeUniform(f64),
    /// Normal.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std_dev: f64,
    },
    /// Normal about the nominal value with a standard deviation of `fraction` of it.
    RelativeNormal(f64),
}

impl Distribution {
    fn draw(&self, nominal: f64, rng: &mut Rng) -> f64 {
        match *self {
            Self::Uniform { low, high } => low + (high - low) * rng.uniform(),
            Self::RelativeUniform(f) => nominal * (1.0 + f * (2.0 * rng.uniform() - 1.0)),
            Self::Normal { mean, std_dev } => mean + std_dev * rng.normal(),
            Self::RelativeNormal(f) => nominal * (1.0 + f * rng.normal()),
        }
    }

    fn validate(&self, field: &str) -> Result<(), ScenarioError> {
        let ok = match *self {
            Self::Uniform { low, high } => low.is_finite() && high.is_finite() && low <= high,
            Self::RelativeUniform(f) | Self::RelativeNormal(f) => f.is_finite() && f >= 0.0,
            Self::Normal { mean, std_dev } => {
                mean.is_finite() && std_dev.is_finite() && std_dev >= 0.0
            }
        };
        if ok {
            Ok(())
        } else {
            Err(ScenarioError::Invalid {
                field: field.into(),
                reason: "bounds must be finite with low <= high; fractions and standard \
                         deviations finite and not negative"
                    .into(),
            })
        }
    }
}

/// Which part of a sweep to run: shard `index` of `count` (1-based), the runs whose index is
/// `index − 1` modulo `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1..=count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether run `run` belongs to this shard.
    pub fn contains(&self, run: usize) -> bool {
        run % self.count == self.index - 1
    }
}

impl FromStr for Shard {
    type Err = String;

    /// Parses `i/N` with `1 <= i <= N`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("`{s}` is not a shard: write i/N with 1 <= i <= N, e.g. 2/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The runs of a sweep: which parameters vary, and how run `r`'s values follow from `r`
/// ([`run`](Self::run)); the runs are not listed.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Names of the varied parameters.
    pub names: Vec<String>,
    /// Their indices among the model's parameters.
    pub indices: Vec<usize>,
    draws: Draws,
    len: usize,
}

/// Where the runs' values come from.
#[derive(Debug, Clone, PartialEq)]
enum Draws {
    /// Per parameter its distribution and nominal value, drawn from the run's generator.
    MonteCarlo {
        seed: u64,
        dists: Vec<(Distribution, f64)>,
    },
    /// Per parameter its values; run `r` is `r` in mixed radix, the last parameter fastest.
    Grid(Vec<Vec<f64>>),
}

impl Plan {
    /// Number of runs.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no runs (never, for a plan from [`SweepSpec::plan`]).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Run `r`'s values of the varied parameters (`r < len`).
    pub fn run(&self, r: usize) -> Vec<f64> {
        match &self.draws {
            Draws::MonteCarlo { seed, dists } => {
                let mut rng = Rng::for_run(*seed, r as u64);
                dists
                    .iter()
                    .map(|(d, nominal)| d.draw(*nominal, &mut rng))
                    .collect()
            }
            Draws::Grid(values) => {
                let mut rest = r;
                let mut row = vec![0.0; values.len()];
                for (v, slot) in values.iter().zip(&mut row).rev() {
                    *slot = v[rest % v.len()];
                    rest /= v.len();
                }
                row
            }
        }
    }

    /// How many runs `shard` has; fails on a shard with none (one past the run count).
    pub fn shard_len(&self, shard: Shard) -> Result<usize, ScenarioError> {
        let first = shard.index - 1;
        if first >= self.len {
            return Err(ScenarioError::Invalid {
                field: "--shard".into(),
                reason: format!(
                    "shard {shard} has no runs: the sweep has {} run(s), so use at most {} shards",
                    self.len, self.len
                ),
            });
        }
        Ok((self.len - first - 1) / shard.count + 1)
    }
}

impl SweepSpec {
    /// Reads a sweep file (at most [`MAX_SCENARIO_BYTES`]; a byte-order mark skipped, a key
    /// twice in one object an error).
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = read_text(path, MAX_SCENARIO_BYTES, "a sweep file").map_err(|source| {
            ScenarioError::Read {
                path: path.to_path_buf(),
                source,
            }
        })?;
        json_from_str(&text).map_err(|e| ScenarioError::json(path, &e))
    }

    /// The plan of the runs for `prepared`'s model. Fails on an unknown parameter, a bad
    /// distribution or grid, no runs, or a grid of more runs than a `usize` counts.
    pub fn plan(&self, prepared: &Prepared<'_>) -> Result<Plan, ScenarioError> {
        let nominal = prepared.nominal_params();
        let mut names = Vec::new();
        let mut indices = Vec::new();
        let (draws, len) = match (&self.monte_carlo, &self.grid) {
            (Some(mc), None) => {
                let mut dists = Vec::new();
                for (name, dist) in &mc.parameters {
                    let field = format!("monte_carlo.parameters.{name}");
                    let i = prepared.param_index(name, &field)?;
                    dist.validate(&field)?;
                    names.push(name.clone());
                    indices.push(i);
                    dists.push((*dist, nominal[i]));
                }
                let draws = Draws::MonteCarlo {
                    seed: mc.seed,
                    dists,
                };
                (draws, mc.runs)
            }
            (None, Some(grid)) => {
                let mut len: usize = 1;
                for (name, values) in grid {
                    let field = format!("grid.{name}");
                    indices.push(prepared.param_index(name, &field)?);
                    if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
                        return Err(ScenarioError::Invalid {
                            field,
                            reason: "needs at least one value, all finite".into(),
                        });
                    }
                    names.push(name.clone());
                    len = len.checked_mul(values.len()).ok_or_else(|| {
                        let sizes: Vec<String> =
                            grid.values().map(|v| v.len().to_string()).collect();
                        ScenarioError::Invalid {
                            field: "grid".into(),
                            reason: format!(
                                "{} combinations are more runs than can be counted ({}); \
                                 split the grid into several sweeps",
                                sizes.join(" × "),
                                usize::MAX
                            ),
                        }
                    })?;
                }
                (Draws::Grid(grid.values().cloned().collect()), len)
            }
            _ => {
                return Err(ScenarioError::Invalid {
                    field: "monte_carlo / grid".into(),
                    reason: "a sweep needs exactly one of `monte_carlo` and `grid`".into(),
                });
            }
        };
        if len == 0 {
            return Err(ScenarioError::Invalid {
                field: "monte_carlo.runs".into(),
                reason: "a sweep needs at least one run".into(),
            });
        }
        Ok(Plan {
            names,
            indices,
            draws,
            len,
        })
    }
}

/// The rows of a sweep (or of merged shards).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// Varied parameter names.
    pub params: Vec<String>,
    /// Metric names.
    pub metrics: Vec<String>,
    /// The rows, by run index.
    pub rows: Vec<SweepRow>,
}

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The run's index in the plan.
    pub run: usize,
    /// Its varied parameters.
    pub params: Vec<f64>,
    /// Its metrics (NaN where the run failed).
    pub metrics: Vec<f64>,
    /// Why it failed, if it did.
    pub error: Option<String>,
}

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
    let mut start = 0;
    while start < total {
        let end = total.min(start + batch);
        let runs = (start..end).map(|k| shard.index - 1 + k * shard.count);
        #[cfg(feature = "parallel")]
        let rows: Vec<(SweepRow, Option<T>)> = runs
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|r| run_one(prepared, plan, r, done, observe))
            .collect();
        #[cfg(not(feature = "parallel"))]
        let rows: Vec<(SweepRow, Option<T>)> = runs
            .map(|r| run_one(prepared, plan, r, done, observe))
            .collect();
        for (r, observed) in rows {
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

/// Run `r` of `plan`: its row, with the error if it failed, and what `observe` takes from it.
fn run_one<T>(
    prepared: &Prepared<'_>,
    plan: &Plan,
    r: usize,
    done: &(dyn Fn() + Sync),
    observe: &(dyn Fn(&ScenarioRun) -> T + Sync),
) -> (SweepRow, Option<T>) {
    let varied = plan.run(r);
    let mut params = prepared.nominal_params().to_vec();
    for (&i, &v) in plan.indices.iter().zip(&varied) {
        params[i] = v;
    }
    let result = prepared.run(Some(&params), None);
    done();
    let (metrics, error, observed) = match result {
        Ok(run) => (
            run.summary.metrics().into_iter().map(|(_, v)| v).collect(),
            None,
            Some(observe(&run)),
        ),
        Err(e) => (
            vec![f64::NAN; prepared.metric_names().len()],
            Some(format!("run {r} of the sweep: {e}")),
            None,
        ),
    };
    let row = SweepRow {
        run: r,
        params: varied,
        metrics,
        error,
    };
    (row, observed)
}

/// Writes the header of a sweep's CSV: `run`, the parameters, the metrics, `error`.
pub fn write_header<W: Write>(w: &mut W, params: &[String], metrics: &[String]) -> io::Result<()> {
    let header: Vec<&str> = std::iter::once("run")
        .chain(params.iter().map(String::as_str))
        .chain(metrics.iter().map(String::as_str))
        .chain(std::iter::once("error"))
        .collect();
    writeln!(w, "{}", header.join(","))
}

/// Writes one row of a sweep's CSV.
pub fn write_row<W: Write>(w: &mut W, row: &SweepRow) -> io::Result<()> {
    write!(w, "{}", row.run)?;
    for v in row.params.iter().chain(&row.metrics) {
        write!(w, ",{v}")?;
    }
    let error = row.error.as_deref().unwrap_or("");
    let error = error.replace('"', "\"\"").replace(['\n', '\r'], " ");
    writeln!(w, ",\"{error}\"")
}

impl SweepTable {
    /// Writes the table as CSV: `run`, the parameters, the metrics, `error`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        write_header(&mut w, &self.params, &self.metrics)?;
        for row in &self.rows {
            write_row(&mut w, row)?;
        }
        w.flush()
    }

    /// Per parameter and metric: count of finite values, mean, standard deviation, min, max.
    pub fn statistics(&self) -> Vec<ColumnStats> {
        let mut stats = Statistics::new(&self.params, &self.metrics);
        for row in &self.rows {
            stats.add(row);
        }
        stats.columns()
    }

    /// Number of runs that failed.
    pub fn failures(&self) -> usize {
        self.rows.iter().filter(|r| r.error.is_some()).count()
    }
}

/// The statistics of a sweep's columns over its successful runs, accumulated row by row:
/// per column the count of finite values, their sum (the mean is sum / count, as a two-pass
/// mean would add them) and Welford's running mean and sum of squared deviations.
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    names: Vec<String>,
    columns: Vec<Accumulator>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Accumulator {
    count: usize,
    sum: f64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl Statistics {
    /// No rows yet, for these parameter and metric columns.
    pub fn new(params: &[String], metrics: &[String]) -> Self {
        let empty = Accumulator {
            count: 0,
            sum: 0.0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        };
        let names: Vec<String> = params.iter().chain(metrics).cloned().collect();
        Self {
            columns: vec![empty; names.len()],
            names,
        }
    }

    /// Adds `row` if its run succeeded (its finite values; a failed run's are left out).
    pub fn add(&mut self, row: &SweepRow) {
        if row.error.is_some() {
            return;
        }
        for (a, &v) in self
            .columns
            .iter_mut()
            .zip(row.params.iter().chain(&row.metrics))
        {
            if !v.is_finite() {
                continue;
            }
            a.count += 1;
            a.sum += v;
            let delta = v - a.mean;
            a.mean += delta / a.count as f64;
            a.m2 += delta * (v - a.mean);
            a.min = a.min.min(v);
            a.max = a.max.max(v);
        }
    }

    /// Each column's statistics; a value a column has too few finite values for is `None`.
    pub fn columns(&self) -> Vec<ColumnStats> {
        self.names
            .iter()
            .zip(&self.columns)
            .map(|(name, a)| {
                let some = |v: f64| (a.count > 0).then_some(v);
                ColumnStats {
                    name: name.clone(),
                    count: a.count,
                    mean: some(a.sum / a.count as f64),
                    std_dev: (a.count > 1).then(|| (a.m2 / (a.count - 1) as f64).sqrt()),
                    min: some(a.min),
                    max: some(a.max),
                }
            })
            .collect()
    }
}

/// Statistics of one column of a sweep; `None` where the column has no finite values (for
/// the standard deviation: fewer than two).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnStats {
    /// The column.
    pub name: String,
    /// Finite values.
    pub count: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std_dev: Option<f64>,
    /// Smallest.
    pub min: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

/// Writes `stats` as CSV: `column,count,mean,std_dev,min,max`; a value a column does not have
/// is an empty field.
pub fn write_statistics_csv<W: Write>(stats: &[ColumnStats], mut w: W) -> io::Result<()> {
    writeln!(w, "column,count,mean,std_dev,min,max")?;
    let field = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for s in stats {
        writeln!(
            w,
            "{},{},{},{},{},{}",
            s.name,
            s.count,
            field(s.mean),
            field(s.std_dev),
            field(s.min),
            field(s.max)
        )?;
    }
    w.flush()
}

/// Why shard files could not be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// A file could not be read or is not a sweep table.
    #[error("{file}: {reason}")]
    File {
        /// The file (and line).
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// Two files have different columns.
    #[error("{file} has other columns than {first}; merge only shards of one sweep")]
    Columns {
        /// The first file.
        first: String,
        /// The file that differs.
        file: String,
    },
    /// A run appears twice.
    #[error("run {run} is in {first} and in {second}; merge each shard once")]
    Duplicate {
        /// The run.
        run: usize,
        /// Where it was first.
        first: String,
        /// Where it appeared again.
        second: String,
    },
}

/// Reads shard CSV files written by [`SweepTable::write_csv`] and joins them, sorted by run.
/// Fails on unreadable files, files of different sweeps (other columns) and runs that appear
/// twice.
pub fn merge(files: &[PathBuf]) -> Result<SweepTable, MergeError> {
    let mut merged: Option<(String, SweepTable)> = None;
    let mut seen: BTreeMap<usize, String> = BTreeMap::new();
    for path in files {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| MergeError::File {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        let table = parse_table(&text, &file)?;
        for row in &table.rows {
            if let Some(first) = seen.insert(row.run, file.clone()) {
                return Err(MergeError::Duplicate {
                    run: row.run,
                    first,
                    second: file,
                });
            }
        }
        match &mut merged {
            None => merged = Some((file, table)),
            Some((first, m)) => {
                if m.params != table.params || m.metrics != table.metrics {
                    return Err(MergeError::Columns {
                        first: first.clone(),
                        file,
                    });
                }
                m.rows.extend(table.rows);
            }
        }
    }
    let (_, mut table) = merged.ok_or_else(|| MergeError::File {
        file: "(none)".into(),
        reason: "no shard files were given".into(),
    })?;
    table.rows.sort_by_key(|r| r.run);
    Ok(table)
}

/// Parses one sweep CSV file.
fn parse_table(text: &str, file: &str) -> Result<SweepTable, MergeError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let bad = |line: usize, reason: String| MergeError::File {
        file: format!("{file}:{}", line + 1),
        reason,
    };
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad(0, "the file is empty".into()))?;
    let columns: Vec<&str> = header.split(',').collect();
    if columns.first() != Some(&"run") || columns.last() != Some(&"error") {
        return Err(bad(
            0,
            "not a sweep table: the header must run from `run` to `error`".into(),
        ));
    }
    let inner = &columns[1..columns.len() - 1];
    // Metric names are `<signal>.<metric>`; parameter names have no dot.
    let n_params = inner.iter().take_while(|c| !c.contains('.')).count();
    let params: Vec<String> = inner[..n_params].iter().map(|s| s.to_string()).collect();
    let metrics: Vec<String> = inner[n_params..].iter().map(|s| s.to_string()).collect();
    let mut rows = Vec::new();
    for (n, line) in lines {
        let numbers = inner.len() + 1;
        let mut fields = line.splitn(numbers + 1, ',');
        let mut values = Vec::with_capacity(numbers);
        for _ in 0..numbers {
            let field = fields
                .next()
                .ok_or_else(|| bad(n, "too few columns".into()))?;
            let v: f64 = field
                .trim()
                .parse()
                .map_err(|_| bad(n, format!("`{field}` is not a number")))?;
            values.push(v);
        }
        let error = fields
            .next()
            .unwrap_or("")
            .trim()
            .trim_matches('"')
            .replace("\"\"", "\"");
        let run = values[0];
        if !(run >= 0.0 && run.fract() == 0.0) {
            return Err(bad(n, format!("run index `{run}` is not a whole number")));
        }
        rows.push(SweepRow {
            run: run as usize,
            params: values[1..=n_params].to_vec(),
            metrics: values[n_params + 1..].to_vec(),
            error: (!error.is_empty()).then_some(error),
        });
    }
    Ok(SweepTable {
        params,
        metrics,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::{Shard, SweepRow, SweepTable, parse_table};

    #[test]
    fn shards_parse_and_split_runs_round_robin() {
        let s: Shard = "2/3".parse().unwrap();
        assert_eq!(s, Shard { index: 2, count: 3 });
        let runs: Vec<usize> = (0..8).filter(|&r| s.contains(r)).collect();
        assert_eq!(runs, vec![1, 4, 7]);
        for bad in ["0/3", "4/3", "x", "1-2", "/2"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn a_written_table_parses_back_exactly() {
        let table = SweepTable {
            params: vec!["IP11".into(), "LC".into()],
            metrics: vec!["theta_1.peak".into(), "T_A.time_at_limit".into()],
            rows: vec![
                SweepRow {
                    run: 3,
                    params: vec![79.5, 0.1 + 0.2],
                    metrics: vec![f64::NAN, 1.25],
                    error: None,
                },
                SweepRow {
                    run: 4,
                    params: vec![1.0, 2.0],
                    metrics: vec![f64::NAN, f64::NAN],
                    error: Some("simulation failed: \"x\", y".into()),
                },
            ],
        };
        let mut buf = Vec::new();
        table.write_csv(&mut buf).unwrap();
        let back = parse_table(&String::from_utf8(buf).unwrap(), "t.csv").unwrap();
        assert_eq!(back.params, table.params);
        assert_eq!(back.metrics, table.metrics);
        assert_eq!(back.rows[0].params, table.rows[0].params);
        assert!(back.rows[0].metrics[0].is_nan());
        assert_eq!(back.rows[1].error, table.rows[1].error);
    }
}
