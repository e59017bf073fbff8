//! [`Plan`]: the runs of a sweep, found from a run's index (a grid's combinations are never
//! listed), and [`SweepSpec::plan`], which checks a sweep file against its prepared scenario.

use super::shard::Shard;
use super::spec::{Distribution, SweepSpec};
use crate::random::Rng;
use crate::scenario::{Prepared, ScenarioError};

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
