//! Sweeps: one scenario over a parameter grid or over random parameter draws (Monte Carlo), run
//! in parallel on all cores with the default feature `parallel` (rayon; `RAYON_NUM_THREADS`
//! sets how many) and one after another without it, one summary row per run;
//! [`Shard`]s split the runs over several machines or batch jobs, and [`merge`] joins their
//! CSV files again.
//!
//! Every run's parameters depend only on the sweep file and the run's index (grid order, or the
//! seed and the index through [`Rng::for_run`]), so shards, thread counts and reruns give the
//! same rows. Draws perturb the *plant*; the controller keeps the nominal design.

use crate::random::Rng;
use crate::scenario::{MAX_SCENARIO_BYTES, PlantKind, Prepared, ScenarioError};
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

/// The runs of a sweep: their parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Names of the varied parameters.
    pub names: Vec<String>,
    /// Their indices among the model's parameters.
    pub indices: Vec<usize>,
    /// Per run, the varied parameters' values.
    pub runs: Vec<Vec<f64>>,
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

    /// Every run's parameter values for `prepared`'s model.
    pub fn plan(&self, prepared: &Prepared<'_>) -> Result<Plan, ScenarioError> {
        let nominal = prepared.nominal_params();
        match (&self.monte_carlo, &self.grid) {
            (Some(mc), None) => {
                let mut names = Vec::new();
                let mut indices = Vec::new();
                for (name, dist) in &mc.parameters {
                    let field = format!("monte_carlo.parameters.{name}");
                    indices.push(prepared.param_index(name, &field)?);
                    dist.validate(&field)?;
                    names.push(name.clone());
                }
                let dists: Vec<&Distribution> = mc.parameters.values().collect();
                let runs = (0..mc.runs)
                    .map(|r| {
                        let mut rng = Rng::for_run(mc.seed, r as u64);
                        dists
                            .iter()
                            .zip(&indices)
                            .map(|(d, &i)| d.draw(nominal[i], &mut rng))
                            .collect()
                    })
                    .collect();
                Ok(Plan {
                    names,
                    indices,
                    runs,
                })
            }
            (None, Some(grid)) => {
                let mut names = Vec::new();
                let mut indices = Vec::new();
                let mut runs: Vec<Vec<f64>> = vec![Vec::new()];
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
                    runs = runs
                        .iter()
                        .flat_map(|prefix| {
                            values.iter().map(move |v| {
                                let mut row = prefix.clone();
                                row.push(*v);
                                row
                            })
                        })
                        .collect();
                }
                Ok(Plan {
                    names,
                    indices,
                    runs,
                })
            }
            _ => Err(ScenarioError::Invalid {
                field: "monte_carlo / grid".into(),
                reason: "a sweep needs exactly one of `monte_carlo` and `grid`".into(),
            }),
        }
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

/// Runs the runs of `plan` in `shard` (in parallel with the feature `parallel`); `done` is
/// called after each run.
pub fn run_sweep(
    prepared: &Prepared<'_>,
    plan: &Plan,
    shard: Shard,
    done: &(dyn Fn() + Sync),
) -> SweepTable {
    let metrics = prepared.metric_names();
    let selected: Vec<usize> = (0..plan.runs.len())
        .filter(|&r| shard.contains(r))
        .collect();
    #[cfg(feature = "parallel")]
    let runs = selected.par_iter();
    #[cfg(not(feature = "parallel"))]
    let runs = selected.iter();
    let rows = runs
        .map(|&r| {
            let mut params = prepared.nominal_params().to_vec();
            for (&i, &v) in plan.indices.iter().zip(&plan.runs[r]) {
                params[i] = v;
            }
            let result = prepared.run(Some(&params), None);
            done();
            let (values, error) = match result {
                Ok(run) => (
                    run.summary.metrics().into_iter().map(|(_, v)| v).collect(),
                    None,
                ),
                Err(e) => (vec![f64::NAN; metrics.len()], Some(e.to_string())),
            };
            SweepRow {
                run: r,
                params: plan.runs[r].clone(),
                metrics: values,
                error,
            }
        })
        .collect();
    SweepTable {
        params: plan.names.clone(),
        metrics,
        rows,
    }
}

impl SweepTable {
    /// Writes the table as CSV: `run`, the parameters, the metrics, `error`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        let header: Vec<&str> = std::iter::once("run")
            .chain(self.params.iter().map(String::as_str))
            .chain(self.metrics.iter().map(String::as_str))
            .chain(std::iter::once("error"))
            .collect();
        writeln!(w, "{}", header.join(","))?;
        for row in &self.rows {
            write!(w, "{}", row.run)?;
            for v in row.params.iter().chain(&row.metrics) {
                write!(w, ",{v}")?;
            }
            let error = row.error.as_deref().unwrap_or("");
            let error = error.replace('"', "\"\"").replace(['\n', '\r'], " ");
            writeln!(w, ",\"{error}\"")?;
        }
        w.flush()
    }

    /// Per parameter and metric: count of finite values, mean, standard deviation, min, max.
    pub fn statistics(&self) -> Vec<ColumnStats> {
        let ok: Vec<&SweepRow> = self.rows.iter().filter(|r| r.error.is_none()).collect();
        let column = |name: &str, values: Vec<f64>| {
            let finite: Vec<f64> = values.into_iter().filter(|v| v.is_finite()).collect();
            let n = finite.len();
            let mean = finite.iter().sum::<f64>() / n.max(1) as f64;
            let var =
                finite.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
            ColumnStats {
                name: name.to_string(),
                count: n,
                mean: if n > 0 { mean } else { f64::NAN },
                std_dev: if n > 1 { var.sqrt() } else { f64::NAN },
                min: finite.iter().copied().fold(f64::INFINITY, f64::min),
                max: finite.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            }
        };
        let mut out = Vec::new();
        for (j, name) in self.params.iter().enumerate() {
            out.push(column(name, ok.iter().map(|r| r.params[j]).collect()));
        }
        for (j, name) in self.metrics.iter().enumerate() {
            out.push(column(name, ok.iter().map(|r| r.metrics[j]).collect()));
        }
        out
    }

    /// Number of runs that failed.
    pub fn failures(&self) -> usize {
        self.rows.iter().filter(|r| r.error.is_some()).count()
    }
}

/// Statistics of one column of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnStats {
    /// The column.
    pub name: String,
    /// Finite values.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std_dev: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

/// Writes `stats` as CSV: `column,count,mean,std_dev,min,max`.
pub fn write_statistics_csv<W: Write>(stats: &[ColumnStats], mut w: W) -> io::Result<()> {
    writeln!(w, "column,count,mean,std_dev,min,max")?;
    for s in stats {
        writeln!(
            w,
            "{},{},{},{},{},{}",
            s.name, s.count, s.mean, s.std_dev, s.min, s.max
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
