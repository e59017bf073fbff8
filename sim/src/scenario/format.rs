//! The scenario file format: the serde types of a scenario file ([`Scenario`] and its parts),
//! with the profile specs' resolution into [`Profile`]s and the reading of a file. Names in
//! these types are plain strings, checked against a model only by
//! [`preparation`](super::preparation); nothing here defaults to a particular model's names.

use super::ScenarioError;
use crate::profile::{Interval, Profile, ProfileError};
use crate::sampled::IntervalMethod;
use gimbalgen_runtime::Method;
use gimbalgen_spec::{json_from_str, read_text};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The largest scenario (and sweep) file read: 1 MiB, where the shipped ones are about a
/// kilobyte.
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Where the JSON Schema of scenario files is, for editors (e.g.
    /// `"scenario.schema.json"`); ignored by the tools.
    #[serde(rename = "$schema", default, skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
    /// Short name, used for output file names.
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub doc: String,
    /// The compiled model (a module of `gimbalgen-models`, e.g. `balloon_pointing`), or a spec
    /// file's path (ending in `.json` or with a path separator; relative to the scenario
    /// file's folder), which the `gimbalgen` tool runs through the evaluator unless a compiled
    /// model was generated from it.
    pub model: String,
    /// Which plant to run.
    #[serde(default)]
    pub plant: PlantSpec,
    /// Parameter values that replace the model's defaults.
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
    /// Start time (s).
    #[serde(default)]
    pub t0: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// The controller's sample time (s); also the recording interval.
    pub sample_time: f64,
    /// The integrator between samples.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Most integrator step attempts of a run; by default 10,000 plus 100 per sample (plus
    /// the steps the integrator's `step` or `max_step` forces per sample).
    #[serde(default)]
    pub max_steps: Option<usize>,
    /// Most wall-clock seconds of a run; no limit by default.
    #[serde(default)]
    pub max_wall_s: Option<f64>,
    /// Initial state values that replace the model's initial state.
    #[serde(default)]
    pub initial_state: BTreeMap<String, f64>,
    /// Profiles of the inputs the controller does not drive (unlisted ones are zero).
    #[serde(default)]
    pub inputs: BTreeMap<String, ProfileSpec>,
    /// The controller; none runs the plant open loop.
    #[serde(default)]
    pub controller: Option<ControllerSpec>,
    /// A condition that ends the run when it becomes true, `"<state or output> > <number>"`
    /// (or `<`, `>=`, `<=`), located between the samples; none runs the whole duration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_when: Option<String>,
    /// What the summary reports.
    #[serde(default)]
    pub summary: SummarySpec,
    /// Units to show signals in, in the summary and the plots: `{"theta_1": "arcsec"}`; each
    /// must measure what the signal's model unit does (rad, deg, arcsec; m, ft). The CSV stays
    /// in the model's units.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub display_units: BTreeMap<String, String>,
    /// The plots to draw.
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

/// Nonlinear model or linearization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlantKind {
    /// The generated nonlinear model.
    #[default]
    Nonlinear,
    /// Its linearization at the operating point.
    Linear,
}

/// The plant of a scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Nonlinear or linear.
    #[serde(default)]
    pub kind: PlantKind,
    /// Linear: the operating point's states (the rest from the model's initial state).
    #[serde(default)]
    pub state: BTreeMap<String, f64>,
    /// Linear: the operating point's inputs (the rest zero).
    #[serde(default)]
    pub inputs: BTreeMap<String, f64>,
    /// Linear: inputs that multiply states and enter `A` (the report's `a_B(LS1)`).
    #[serde(default)]
    pub scheduled_inputs: Vec<String>,
}

/// The integrator between samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum IntegratorSpec {
    /// Adaptive Dormand–Prince 5(4).
    Dopri5 {
        /// Relative tolerance.
        #[serde(default = "default_rtol")]
        rtol: f64,
        /// Absolute tolerance.
        #[serde(default = "default_atol")]
        atol: f64,
        /// Largest step (s); none by default.
        #[serde(default)]
        max_step: Option<f64>,
    },
    /// The stiff Rosenbrock method (RODAS) with the model's exact Jacobian when it has one.
    Rosenbrock {
        /// Relative tolerance.
        #[serde(default = "default_rtol")]
        rtol: f64,
        /// Absolute tolerance.
        #[serde(default = "default_atol")]
        atol: f64,
        /// Largest step (s); none by default.
        #[serde(default)]
        max_step: Option<f64>,
    },
    /// Classical RK4 with a fixed step.
    Rk4 {
        /// The longest step (s); each sample interval is cut into equal steps.
        step: f64,
    },
    /// No integrator: the linear plant's exact zero-order-hold step from sample to sample (one
    /// matrix exponential per sample time), for `plant.kind` `linear` with every input held
    /// between samples (constant, or steps at sample instants) and no `stop_when`.
    ExactZoh,
    /// A fixed number of classical RK4 steps per sample interval, every step on the sample
    /// grid and nothing adapted: the fast choice for a smooth nonlinear plant sampled well
    /// above its fastest mode. Without `steps_per_sample`, enough steps that the fastest mode
    /// of the plant linearized at its initial state turns at most 0.25 rad per step (one per
    /// sample for the balloon, whose 15 s step it runs within 1e-6 of the pointing angles'
    /// range of Dormand–Prince at rtol 1e-12). No error estimate; no `stop_when` or hybrid
    /// plant (it locates no events).
    Rk4Aligned {
        /// RK4 steps per sample interval, 1 to 1,000,000; by default from the fastest mode.
        #[serde(default)]
        steps_per_sample: Option<usize>,
    },
}

fn default_rtol() -> f64 {
    1e-9
}

fn default_atol() -> f64 {
    1e-12
}

impl Default for IntegratorSpec {
    /// Dormand–Prince with rtol 1e-9, atol 1e-12.
    fn default() -> Self {
        Self::Dopri5 {
            rtol: default_rtol(),
            atol: default_atol(),
            max_step: None,
        }
    }
}

impl IntegratorSpec {
    /// The interval method; `fastest_mode_steps` gives the RK4 steps per sample of
    /// `rk4_aligned` without `steps_per_sample`.
    pub(super) fn method(&self, fastest_mode_steps: impl FnOnce() -> usize) -> IntervalMethod {
        IntervalMethod::Integrate(match *self {
            Self::ExactZoh => return IntervalMethod::ExactZoh,
            Self::Rk4Aligned { steps_per_sample } => {
                return IntervalMethod::Rk4Aligned {
                    steps_per_sample: steps_per_sample.unwrap_or_else(fastest_mode_steps),
                };
            }
            Self::Dopri5 {
                rtol,
                atol,
                max_step,
            } => Method::Dopri5 {
                rtol,
                atol,
                max_step: max_step.unwrap_or(f64::INFINITY),
            },
            Self::Rosenbrock {
                rtol,
                atol,
                max_step,
            } => Method::Rosenbrock {
                rtol,
                atol,
                max_step: max_step.unwrap_or(f64::INFINITY),
            },
            Self::Rk4 { step } => Method::Rk4 { step },
        })
    }
}

/// A profile of time in a scenario file: a number, or one of the forms below.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ProfileSpec {
    /// `{"step": {"at": 1, "before": 0, "after": 0.003}}`.
    Step {
        /// Step time (s).
        at: f64,
        /// Value before (default 0).
        #[serde(default)]
        before: f64,
        /// Value from `at` on.
        after: f64,
    },
    /// `{"ramp": {"start": 2, "slope": 0.01, "initial": 0, "end": 8}}`.
    Ramp {
        /// Start time (s, default 0).
        #[serde(default)]
        start: f64,
        /// Slope per second.
        slope: f64,
        /// Value until the start (default 0).
        #[serde(default)]
        initial: f64,
        /// End time (s) after which the value is held; none by default.
        #[serde(default)]
        end: Option<f64>,
    },
    /// `{"sine": {"amplitude": 1, "frequency": 0.5, "phase": 0, "offset": 0}}`, frequency in Hz.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
        /// Phase (rad, default 0).
        #[serde(default)]
        phase: f64,
        /// Offset (default 0).
        #[serde(default)]
        offset: f64,
    },
    /// `{"intervals": [{"from": 2, "to": 6, "coefficients": [c0, c1, c2]}]}`: `c0 + c1 t + c2 t²`
    /// in absolute time on `[from, to]`, zero outside (the report's `UCALC`).
    Intervals(Vec<IntervalSpec>),
    /// `{"piecewise_linear": [[t0, v0], [t1, v1], ...]}`, held outside.
    PiecewiseLinear(Vec<[f64; 2]>),
    /// `{"table": {"csv": "motion.csv", "time": "t", "column": "roll"}}`: a column of a CSV file
    /// (path relative to the scenario file) interpolated linearly in time.
    Table {
        /// The CSV file.
        csv: PathBuf,
        /// The time column's name (default `t`).
        #[serde(default = "default_time_column")]
        time: String,
        /// The value column's name.
        column: String,
    },
    /// `{"sum": [p, q, ...]}`.
    Sum(Vec<ProfileSpec>),
    /// `{"product": [p, q, ...]}`.
    Product(Vec<ProfileSpec>),
    /// `{"scaled": {"gain": 2, "profile": p}}`.
    Scaled {
        /// The factor.
        gain: f64,
        /// The profile.
        profile: Box<ProfileSpec>,
    },
    /// `{"delayed": {"delay": 1.5, "profile": p}}`: `p(t − delay)`.
    Delayed {
        /// The delay (s).
        delay: f64,
        /// The profile.
        profile: Box<ProfileSpec>,
    },
    /// A constant: a bare number.
    #[serde(untagged)]
    Constant(f64),
}

fn default_time_column() -> String {
    "t".into()
}

/// One interval of [`ProfileSpec::Intervals`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IntervalSpec {
    /// Start (s), inclusive.
    pub from: f64,
    /// End (s), inclusive.
    pub to: f64,
    /// Polynomial coefficients in absolute time, lowest power first.
    pub coefficients: Vec<f64>,
}

impl ProfileSpec {
    /// The runtime profile; tables are read relative to `base`. `path` names the field.
    pub fn resolve(&self, base: &Path, path: &str) -> Result<Profile, ProfileError> {
        let list = |items: &[ProfileSpec], kind: &str| {
            items
                .iter()
                .enumerate()
                .map(|(k, p)| p.resolve(base, &format!("{path}.{kind}[{k}]")))
                .collect::<Result<Vec<_>, _>>()
        };
        let profile = match self {
            Self::Constant(v) => Profile::Constant(*v),
            Self::Step { at, before, after } => Profile::Step {
                at: *at,
                before: *before,
                after: *after,
            },
            Self::Ramp {
                start,
                slope,
                initial,
                end,
            } => Profile::Ramp {
                start: *start,
                slope: *slope,
                initial: *initial,
                end: end.unwrap_or(f64::INFINITY),
            },
            Self::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => Profile::Sine {
                amplitude: *amplitude,
                frequency: *frequency,
                phase: *phase,
                offset: *offset,
            },
            Self::Intervals(intervals) => Profile::Intervals(
                intervals
                    .iter()
                    .map(|i| Interval {
                        from: i.from,
                        to: i.to,
                        coefficients: i.coefficients.clone(),
                    })
                    .collect(),
            ),
            Self::PiecewiseLinear(points) => {
                Profile::PiecewiseLinear(points.iter().map(|&[t, v]| (t, v)).collect())
            }
            Self::Table { csv, time, column } => Profile::from_csv(&base.join(csv), time, column)?,
            Self::Sum(items) => Profile::Sum(list(items, "sum")?),
            Self::Product(items) => Profile::Product(list(items, "product")?),
            Self::Scaled { gain, profile } => Profile::Scaled {
                gain: *gain,
                profile: Box::new(profile.resolve(base, &format!("{path}.scaled.profile"))?),
            },
            Self::Delayed { delay, profile } => Profile::Delayed {
                delay: *delay,
                profile: Box::new(profile.resolve(base, &format!("{path}.delayed.profile"))?),
            },
        };
        profile.validate(path)?;
        Ok(profile)
    }
}

/// A number, or the name of a model parameter (its nominal value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum ValueSpec {
    /// A number.
    Number(f64),
    /// A parameter's name.
    Parameter(String),
}

/// The controller of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// The balloon report's three-axis pointing law.
    PointingLaw(Box<PointingLawSpec>),
    /// Independent PID loops.
    Pid(Vec<PidLoopSpec>),
    /// Inputs that follow profiles (open loop, but sampled and held).
    OpenLoop(BTreeMap<String, ProfileSpec>),
}

/// The pointing law's settings; every name (inertias, signals, torques) is given explicitly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PointingLawSpec {
    /// Gain crossover `WC` (rad/s).
    pub crossover: f64,
    /// Phase margins `PM1..3` (degrees).
    pub phase_margin_deg: [f64; 3],
    /// The instrument inertias the gains use (numbers or parameter names).
    pub inertia: [ValueSpec; 3],
    /// Commanded pointing angles `TC1..3` (rad).
    pub commands: [ProfileSpec; 3],
    /// `WCT1..3`: proportional-path rate-command limits (rad/s).
    pub rate_command_limit: [f64; 3],
    /// `WCI1..3`: integral-path rate-command limits (rad/s).
    pub integral_rate_limit: [f64; 3],
    /// Clamp the integrator at its limit (true, the report's) or let it wind up.
    #[serde(default = "yes")]
    pub anti_windup: bool,
    /// `TQMAX`: the motor torque limit of every axis.
    pub torque_limit: f64,
    /// The coarse elevation angle (a number or a parameter name).
    pub coarse_elevation: ValueSpec,
    /// Outputs (or states) holding `θ_1..3`.
    pub pointing_angles: [String; 3],
    /// States (or outputs) holding `ω_P1..3`.
    pub body_rates: [String; 3],
    /// The fine elevation and roll angle states.
    pub gimbal_angles: [String; 2],
    /// The torque inputs (azimuth, elevation, roll).
    pub torques: [String; 3],
    /// Only rate feedback at the first sample, as the listing (`IF(T.EQ.TI) GOTO 9`).
    #[serde(default)]
    pub hold_first_sample: bool,
}

fn yes() -> bool {
    true
}

/// One PID loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PidLoopSpec {
    /// The plant input driven.
    pub input: String,
    /// The controlled signal (an output or a state).
    pub measured: String,
    /// Its command.
    pub command: ProfileSpec,
    /// Its measured rate (an output or a state) for the derivative path; without one the
    /// error is differenced.
    #[serde(default)]
    pub rate: Option<String>,
    /// Proportional gain.
    #[serde(default)]
    pub kp: f64,
    /// Integral gain.
    #[serde(default)]
    pub ki: f64,
    /// Derivative (rate) gain.
    #[serde(default)]
    pub kd: f64,
    /// Symmetric limit on the error feeding the P and I paths.
    #[serde(default)]
    pub error_limit: Option<f64>,
    /// Symmetric limit on the integrator.
    #[serde(default)]
    pub integral_limit: Option<f64>,
    /// Clamp the integrator at its limit (default) or let it wind up.
    #[serde(default = "yes")]
    pub anti_windup: bool,
    /// Symmetric limit on the command.
    #[serde(default)]
    pub output_limit: Option<f64>,
    /// Largest change of the command per second.
    #[serde(default)]
    pub slew_rate: Option<f64>,
}

/// What the summary reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SummarySpec {
    /// The signals; by default every output of the model.
    #[serde(default)]
    pub signals: Vec<SummarySignalSpec>,
    /// The settling band, a fraction of the step (default 0.02).
    #[serde(default = "default_band")]
    pub band: f64,
}

fn default_band() -> f64 {
    0.02
}

impl Default for SummarySpec {
    fn default() -> Self {
        Self {
            signals: Vec::new(),
            band: default_band(),
        }
    }
}

/// One summarized signal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SummarySignalSpec {
    /// The signal.
    pub signal: String,
    /// Its target; by default its final value. A target makes the signal a step: its
    /// default metrics then include overshoot and settling time.
    #[serde(default)]
    pub target: Option<f64>,
    /// What to report (`peak`, `overshoot`, `settling_time`, `final`, `rms`), in this order;
    /// by default `peak`, `overshoot`, `settling_time`, `final` with a target and `peak`,
    /// `final` without.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<Vec<crate::summary::Metric>>,
}

/// One plot: panels of signals against time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// File name (`.png` or `.svg`), relative to the output folder.
    pub file: String,
    /// Title; by default the scenario's name.
    #[serde(default)]
    pub title: Option<String>,
    /// Panels from top to bottom, each a list of signals.
    pub panels: Vec<Vec<String>>,
}

impl Scenario {
    /// Reads and parses the scenario file `path` (at most [`MAX_SCENARIO_BYTES`]).
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = read_text(path, MAX_SCENARIO_BYTES, "a scenario file").map_err(|source| {
            ScenarioError::Read {
                path: path.to_path_buf(),
                source,
            }
        })?;
        Self::from_json(&text, path)
    }

    /// Parses scenario JSON; `path` names it in errors. A leading byte-order mark is skipped;
    /// a key twice in one object and control characters in strings are errors. The names
    /// that become output files (`name`, each `plots[i].file`) must stay inside the output
    /// folder.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        let scenario: Scenario = json_from_str(text).map_err(|e| ScenarioError::json(path, &e))?;
        inside_output_folder("name", &scenario.name)?;
        for (i, p) in scenario.plots.iter().enumerate() {
            inside_output_folder(&format!("plots[{i}].file"), &p.file)?;
        }
        Ok(scenario)
    }
}

/// Fails unless `name` is a relative path of plain names (no `..`, no root, not empty), so
/// that what is written under it stays inside the output folder.
fn inside_output_folder(field: &str, name: &str) -> Result<(), ScenarioError> {
    use std::path::Component;
    let plain = Path::new(name)
        .components()
        .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
    if plain && Path::new(name).file_name().is_some() {
        return Ok(());
    }
    Err(ScenarioError::Invalid {
        field: field.to_string(),
        reason: format!(
            "`{name}` would be written outside the output folder (-o); give a name inside it, \
             such as `angles.png`, without `..` or a leading `/`"
        ),
    })
}
