//! The sweep file format: [`SweepSpec`] (the scenario, the grid or the Monte Carlo draws, the
//! budgets), its [`Distribution`]s, and reading a file.

use crate::random::Rng;
use crate::scenario::{IntegratorSpec, MAX_SCENARIO_BYTES, PlantKind, Scenario, ScenarioError};
use gimbalgen_spec::{json_from_str, read_text};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Where the JSON Schema of sweep files is, for editors (e.g. `"sweep.schema.json"`);
    /// ignored by the tools.
    #[serde(rename = "$schema", default, skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
    /// The scenario file, relative to the sweep file.
    pub scenario: PathBuf,
    /// Overrides the scenario's plant kind.
    #[serde(default)]
    pub plant: Option<PlantKind>,
    /// Random draws.
    #[serde(default)]
    pub monte_carlo: Option<MonteCarloSpec>,
    /// Every combination of these values (a cartesian grid, the first variable in name order
    /// varying slowest). A variable is a plant parameter (`IP11`, or `params.IP11`) or a
    /// number of the scenario by its field path (`controller.pid[0].kp`, `sample_time`,
    /// `initial_state.theta_P1`).
    #[serde(default)]
    pub grid: Option<BTreeMap<String, Vec<f64>>>,
    /// Overrides the scenario's integrator, e.g. `{"method": "rk4_aligned"}` for many runs of
    /// a nonlinear plant at a stated accuracy (the scenario file keeps its own for single runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<IntegratorSpec>,
    /// Overrides the scenario's `max_steps` (each run's budget of integrator steps).
    #[serde(default)]
    pub max_steps: Option<usize>,
    /// Overrides the scenario's `max_wall_s` (each run's budget of wall-clock seconds).
    #[serde(default)]
    pub max_wall_s: Option<f64>,
}

/// Monte Carlo draws.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloSpec {
    /// Number of runs.
    pub runs: usize,
    /// The seed.
    pub seed: u64,
    /// The distribution of each sweep variable: a plant parameter (`IP11`, or `params.IP11`)
    /// or a number of the scenario by its field path (`controller.pointing_law.crossover`).
    pub parameters: BTreeMap<String, Distribution>,
}

/// How a parameter is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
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
    pub(super) fn draw(&self, nominal: f64, rng: &mut Rng) -> f64 {
        match *self {
            Self::Uniform { low, high } => low + (high - low) * rng.uniform(),
            Self::RelativeUniform(f) => nominal * (1.0 + f * (2.0 * rng.uniform() - 1.0)),
            Self::Normal { mean, std_dev } => mean + std_dev * rng.normal(),
            Self::RelativeNormal(f) => nominal * (1.0 + f * rng.normal()),
        }
    }

    /// Whether it draws about the nominal value.
    pub(super) fn is_relative(&self) -> bool {
        matches!(self, Self::RelativeUniform(_) | Self::RelativeNormal(_))
    }

    pub(super) fn validate(&self, field: &str) -> Result<(), ScenarioError> {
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

impl SweepSpec {
    /// `scenario` with this sweep's overrides: its integrator and budgets, where it has them.
    pub fn apply_to(&self, scenario: &mut Scenario) {
        if let Some(integrator) = self.integrator {
            scenario.integrator = integrator;
        }
        scenario.max_steps = self.max_steps.or(scenario.max_steps);
        scenario.max_wall_s = self.max_wall_s.or(scenario.max_wall_s);
    }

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
}
