//! [`Plan`]: the runs of a sweep, found from a run's index (a grid's combinations are never
//! listed), and [`SweepSpec::plan`], which checks a sweep file against its prepared scenario.

use super::shard::Shard;
use super::spec::{Distribution, SweepSpec};
use super::variables::{FieldPath, Target, with_values};
use crate::random::Rng;
use crate::scenario::{Prepared, ScenarioError};
use serde_json::Value;

/// The runs of a sweep: which plant parameters and scenario fields vary, and how run `r`'s
/// values follow from `r` ([`run`](Self::run)); the runs are not listed.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Names of the sweep variables, as the sweep file gives them (a plant parameter's name,
    /// or a scenario field's path); the rows' columns.
    pub names: Vec<String>,
    /// What each sets.
    pub targets: Vec<Target>,
    /// The scenario's JSON value, when a variable is one of its fields.
    scenario: Option<Value>,
    draws: Draws,
    len: usize,
}

/// What run `r` runs: the prepared scenario (the sweep's, or prepared again with the run's
/// scenario fields) and the plant's parameters.
pub struct RunSetup<'p, 'f> {
    prepared: Setup<'p, 'f>,
    /// The plant's parameters.
    pub params: Vec<f64>,
}

enum Setup<'p, 'f> {
    Shared(&'p Prepared<'f>),
    Own(Box<Prepared<'f>>),
}

impl<'f> RunSetup<'_, 'f> {
    /// The prepared scenario the run runs.
    pub fn prepared(&self) -> &Prepared<'f> {
        match &self.prepared {
            Setup::Shared(p) => p,
            Setup::Own(p) => p,
        }
    }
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

    /// What run `r` with the variables' values `values` (from [`run`](Self::run)) runs, on
    /// `prepared` (the scenario the plan was made for).
    pub fn setup<'p, 'f>(
        &self,
        prepared: &'p Prepared<'f>,
        values: &[f64],
    ) -> Result<RunSetup<'p, 'f>, ScenarioError> {
        let paths: Vec<(&FieldPath, f64)> = self
            .targets
            .iter()
            .zip(values)
            .filter_map(|(t, &v)| match t {
                Target::Path(p) => Some((p, v)),
                Target::Param(_) => None,
            })
            .collect();
        let prepared = match &self.scenario {
            Some(scenario) if !paths.is_empty() => {
                let changed = with_values(scenario, &paths)?;
                Setup::Own(Box::new(prepared.with_scenario(&changed)?))
            }
            _ => Setup::Shared(prepared),
        };
        let params = self.plant_params(
            match &prepared {
                Setup::Shared(p) => p.nominal_params(),
                Setup::Own(p) => p.nominal_params(),
            },
            values,
        );
        Ok(RunSetup { prepared, params })
    }

    /// Whether a run may change the scenario (a variable is one of its fields), so that it
    /// is prepared again for the run; otherwise every run runs the plan's prepared scenario
    /// with its own plant parameters ([`plant_params`](Self::plant_params)).
    pub fn varies_scenario(&self) -> bool {
        self.scenario.is_some()
    }

    /// The plant's parameters of the run with the variables' values `values`: `nominal` (its
    /// prepared scenario's) with the varied plant parameters set.
    pub fn plant_params(&self, nominal: &[f64], values: &[f64]) -> Vec<f64> {
        let mut params = nominal.to_vec();
        for (t, &v) in self.targets.iter().zip(values) {
            if let Target::Param(i) = t {
                params[*i] = v;
            }
        }
        params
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
    /// The plan of the runs for `prepared`'s scenario. Fails on an unknown parameter or field,
    /// a bad distribution or grid, no runs, a grid of more runs than a `usize` counts, or a
    /// scenario field that does not take a value the sweep gives it (run 0's, and every grid
    /// value).
    pub fn plan(&self, prepared: &Prepared<'_>) -> Result<Plan, ScenarioError> {
        let scenario =
            serde_json::to_value(prepared.scenario()).map_err(|e| ScenarioError::Invalid {
                field: "scenario".into(),
                reason: format!("cannot be represented as JSON: {e}"),
            })?;
        let nominal = prepared.nominal_params();
        let mut names = Vec::new();
        let mut targets = Vec::new();
        let (draws, len) = match (&self.monte_carlo, &self.grid) {
            (Some(mc), None) => {
                let mut dists = Vec::new();
                for (name, dist) in &mc.parameters {
                    let field = format!("monte_carlo.parameters.{name}");
                    let target = Target::resolve(name, &field, prepared, &scenario)?;
                    dist.validate(&field)?;
                    let at = match &target {
                        Target::Param(i) => Some(nominal[*i]),
                        Target::Path(p) => p.nominal(&scenario),
                    };
                    let nominal = match (at, dist.is_relative()) {
                        (Some(v), _) => v,
                        (None, false) => 0.0,
                        (None, true) => {
                            return Err(ScenarioError::Invalid {
                                field,
                                reason: "a relative distribution needs a nominal value, and \
                                         the scenario sets none there; set one in the \
                                         scenario, or draw it with `uniform` or `normal`"
                                    .into(),
                            });
                        }
                    };
                    names.push(name.clone());
                    targets.push(target);
                    dists.push((*dist, nominal));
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
                    let target = Target::resolve(name, &field, prepared, &scenario)?;
                    if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
                        return Err(ScenarioError::Invalid {
                            field,
                            reason: "needs at least one value, all finite".into(),
                        });
                    }
                    if let Target::Path(path) = &target {
                        for (k, &v) in values.iter().enumerate() {
                            check_value(prepared, &scenario, path, v, &format!("{field}[{k}]"))?;
                        }
                    }
                    names.push(name.clone());
                    targets.push(target);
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
        let any_path = targets.iter().any(|t| matches!(t, Target::Path(_)));
        let plan = Plan {
            names,
            targets,
            scenario: any_path.then_some(scenario),
            draws,
            len,
        };
        if any_path && self.monte_carlo.is_some() {
            let field = "monte_carlo.parameters";
            plan.setup(prepared, &plan.run(0))
                .map_err(|e| ScenarioError::Invalid {
                    field: field.into(),
                    reason: format!("with run 0's draws: {e}"),
                })?;
        }
        Ok(plan)
    }
}

/// Fails unless the scenario prepares with `value` at `path` (the sweep file's `field`).
fn check_value(
    prepared: &Prepared<'_>,
    scenario: &Value,
    path: &FieldPath,
    value: f64,
    field: &str,
) -> Result<(), ScenarioError> {
    with_values(scenario, &[(path, value)])
        .and_then(|s| prepared.with_scenario(&s))
        .map(drop)
        .map_err(|e| ScenarioError::Invalid {
            field: field.into(),
            reason: format!("with `{path}` = {value}: {e}"),
        })
}
