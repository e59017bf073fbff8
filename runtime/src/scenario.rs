//! Scenarios: the JSON files that say what to run — model, plant (nonlinear, or linearized),
//! span, sample time, integrator, parameters, initial state, input profiles, controller,
//! summary and plots — their serde types ([`Scenario`]), and [`Prepared`], a scenario checked
//! against its model and ready to run any number of times (with other plant parameters, for
//! sweeps).
//!
//! The format is described, with examples, in `scenarios/README.md` at the repository's top.
//! Every name (state, input, output, parameter) is checked against the model when the scenario
//! is prepared, and an error names the field (`controller.pointing_law.torques[1]`) and lists
//! what the model has.

use crate::control::{
    AntiWindup, ControlError, Controller, Integrator, OpenLoop, Pid, PidLoop, PidLoops,
    PointingGains, PointingLaw, PointingLawConfig, RateLimit, Saturation, SignalRef,
};
use crate::error::{OutputError, SimError};
use crate::linear_plant::LinearPlantError;
use crate::model::Model;
use crate::plant_factory::PlantFactory;
use crate::profile::{Interval, Profile, ProfileError};
use crate::sampled::{SampledOptions, SampledRun, simulate_sampled};
use crate::simulate::Method;
use crate::summary::{RunSummary, SignalRequest, SummaryError, summarize};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for output file names.
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub doc: String,
    /// The compiled model (a module of `gimbalgen-models`, e.g. `balloon_pointing`).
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
    /// Initial state values that replace the model's initial state.
    #[serde(default)]
    pub initial_state: BTreeMap<String, f64>,
    /// Profiles of the inputs the controller does not drive (unlisted ones are zero).
    #[serde(default)]
    pub inputs: BTreeMap<String, ProfileSpec>,
    /// The controller; none runs the plant open loop.
    #[serde(default)]
    pub controller: Option<ControllerSpec>,
    /// What the summary reports.
    #[serde(default)]
    pub summary: SummarySpec,
    /// The plots to draw.
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

/// Nonlinear model or linearization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantKind {
    /// The generated nonlinear model.
    #[default]
    Nonlinear,
    /// Its linearization at the operating point.
    Linear,
}

/// The plant of a scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
    fn method(&self) -> Method {
        match *self {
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
        }
    }
}

/// A profile of time in a scenario file: a number, or one of the forms below.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ValueSpec {
    /// A number.
    Number(f64),
    /// A parameter's name.
    Parameter(String),
}

/// The controller of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// The balloon report's three-axis pointing law.
    PointingLaw(Box<PointingLawSpec>),
    /// Independent PID loops.
    Pid(Vec<PidLoopSpec>),
    /// Inputs that follow profiles (open loop, but sampled and held).
    OpenLoop(BTreeMap<String, ProfileSpec>),
}

/// The pointing law's settings (names default to the balloon model's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointingLawSpec {
    /// Gain crossover `WC` (rad/s).
    pub crossover: f64,
    /// Phase margins `PM1..3` (degrees).
    pub phase_margin_deg: [f64; 3],
    /// The instrument inertias the gains use (`IP11`, `IP22`, `IP33` by default).
    #[serde(default = "default_inertia")]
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
    /// The coarse elevation angle (`TCE` by default).
    #[serde(default = "default_coarse_elevation")]
    pub coarse_elevation: ValueSpec,
    /// Outputs (or states) holding `θ_1..3`.
    #[serde(default = "default_pointing_angles")]
    pub pointing_angles: [String; 3],
    /// States (or outputs) holding `ω_P1..3`.
    #[serde(default = "default_body_rates")]
    pub body_rates: [String; 3],
    /// The fine elevation and roll angle states.
    #[serde(default = "default_gimbal_angles")]
    pub gimbal_angles: [String; 2],
    /// The torque inputs `T_A`, `T_E`, `T_R`.
    #[serde(default = "default_torques")]
    pub torques: [String; 3],
    /// Only rate feedback at the first sample, as the listing (`IF(T.EQ.TI) GOTO 9`).
    #[serde(default)]
    pub hold_first_sample: bool,
}

fn yes() -> bool {
    true
}

fn names<const N: usize>(names: [&str; N]) -> [String; N] {
    names.map(String::from)
}

fn default_inertia() -> [ValueSpec; 3] {
    names(["IP11", "IP22", "IP33"]).map(ValueSpec::Parameter)
}

fn default_coarse_elevation() -> ValueSpec {
    ValueSpec::Parameter("TCE".into())
}

fn default_pointing_angles() -> [String; 3] {
    names(["theta_1", "theta_2", "theta_3"])
}

fn default_body_rates() -> [String; 3] {
    names(["omega_P1", "omega_P2", "omega_P3"])
}

fn default_gimbal_angles() -> [String; 2] {
    names(["theta_P2", "theta_P3"])
}

fn default_torques() -> [String; 3] {
    names(["T_A", "T_E", "T_R"])
}

/// One PID loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SummarySignalSpec {
    /// The signal.
    pub signal: String,
    /// Its target; by default its final value.
    #[serde(default)]
    pub target: Option<f64>,
}

/// One plot: panels of signals against time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

/// Why a scenario could not be read, prepared or run.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a valid scenario (JSON syntax, a missing or unknown field, a wrong type).
    #[error("{}:{line}:{column}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// serde_json's message.
        message: String,
    },
    /// A field is inconsistent with the model or out of range.
    #[error("scenario field `{field}`: {reason}")]
    Invalid {
        /// The field's path.
        field: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// The scenario names a model this program does not have.
    #[error("no compiled model `{name}`; the compiled models are: {available}")]
    UnknownModel {
        /// The name.
        name: String,
        /// The compiled models.
        available: String,
    },
    /// A profile is invalid or its table unreadable.
    #[error("{0}")]
    Profile(#[from] ProfileError),
    /// A controller block rejected its settings.
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// The plant could not be built.
    #[error("plant: {0}")]
    Plant(#[from] LinearPlantError),
    /// The simulation failed.
    #[error("simulation failed: {0}")]
    Sim(#[from] SimError),
    /// The summary could not be made.
    #[error("{0}")]
    Summary(#[from] SummaryError),
    /// Writing a file failed.
    #[error("{0}")]
    Output(#[from] OutputError),
}

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

impl Scenario {
    /// Reads and parses the scenario file `path`.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json(&text, path)
    }

    /// Parses scenario JSON; `path` names it in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        serde_json::from_str(text).map_err(|e| ScenarioError::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })
    }
}

/// The controller of a prepared scenario, cloned fresh for every run.
#[derive(Debug, Clone, PartialEq)]
enum ControllerProto {
    None,
    Pointing(Box<PointingLaw>),
    Pid(PidLoops),
    OpenLoop(OpenLoop),
}

/// A controller that drives nothing (an open-loop run).
struct NoController;

impl Controller for NoController {
    fn channels(&self) -> &[usize] {
        &[]
    }
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }
    fn channel_limits(&self) -> Vec<Option<(f64, f64)>> {
        Vec::new()
    }
    fn reset(&mut self) {}
    fn sample(
        &mut self,
        _: &crate::control::Measurement<'_>,
        _: f64,
        _: &mut [f64],
        _: &mut [f64],
    ) {
    }
}

impl ControllerProto {
    fn instance(&self) -> Box<dyn Controller> {
        match self {
            Self::None => Box::new(NoController),
            Self::Pointing(law) => Box::new((**law).clone()),
            Self::Pid(loops) => Box::new(loops.clone()),
            Self::OpenLoop(open) => Box::new(open.clone()),
        }
    }
}

/// A scenario checked against its model: names resolved, profiles and tables loaded, the
/// controller built on the nominal parameters.
pub struct Prepared<'f> {
    scenario: Scenario,
    factory: &'f dyn PlantFactory,
    kind: PlantKind,
    nominal: Vec<f64>,
    x0: Vec<f64>,
    operating_state: Vec<f64>,
    operating_inputs: Vec<f64>,
    scheduled: Vec<usize>,
    inputs: Vec<Option<Profile>>,
    controller: ControllerProto,
    requests: Vec<SignalRequest>,
    options: SampledOptions,
    names: ModelNames,
}

/// The names of a model's states, inputs, outputs and parameters.
#[derive(Debug, Clone)]
struct ModelNames {
    model: String,
    states: Vec<String>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    params: Vec<String>,
}

impl ModelNames {
    fn of(model: &dyn Model, params: &[&str]) -> Self {
        Self {
            model: model.name().to_string(),
            states: (0..model.n_states())
                .map(|i| model.state_name(i).into())
                .collect(),
            inputs: (0..model.n_inputs())
                .map(|i| model.input_name(i).into())
                .collect(),
            outputs: (0..model.n_outputs())
                .map(|i| model.output_name(i).into())
                .collect(),
            params: params.iter().map(|p| p.to_string()).collect(),
        }
    }

    fn find(
        &self,
        kind: &str,
        list: &[String],
        name: &str,
        field: &str,
    ) -> Result<usize, ScenarioError> {
        list.iter().position(|n| n == name).ok_or_else(|| {
            invalid(
                field,
                format!(
                    "model `{}` has no {kind} `{name}`; its {kind}s are: {}",
                    self.model,
                    list.join(", ")
                ),
            )
        })
    }

    fn state(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.find("state", &self.states, name, field)
    }

    fn input(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.find("input", &self.inputs, name, field)
    }

    fn param(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.find("parameter", &self.params, name, field)
    }

    /// An output, or else a state, named `name`.
    fn signal(&self, name: &str, field: &str) -> Result<SignalRef, ScenarioError> {
        if let Some(i) = self.outputs.iter().position(|n| n == name) {
            return Ok(SignalRef::Output(i));
        }
        if let Some(i) = self.states.iter().position(|n| n == name) {
            return Ok(SignalRef::State(i));
        }
        Err(invalid(
            field,
            format!(
                "model `{}` has no output or state `{name}`; its outputs are: {}; its states \
                 are: {}",
                self.model,
                self.outputs.join(", "),
                self.states.join(", ")
            ),
        ))
    }
}

/// One run of a prepared scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRun {
    /// The sampled run (trajectory, evaluations).
    pub run: SampledRun,
    /// Its summary.
    pub summary: RunSummary,
}

impl<'f> Prepared<'f> {
    /// Checks `scenario` against the model of `factory`; tables are read relative to `base`
    /// (the scenario file's folder). `kind` overrides the scenario's plant kind.
    pub fn new(
        scenario: &Scenario,
        base: &Path,
        factory: &'f dyn PlantFactory,
        kind: Option<PlantKind>,
    ) -> Result<Self, ScenarioError> {
        if scenario.model != factory.model_name() {
            return Err(invalid(
                "model",
                format!(
                    "the scenario is for `{}` but the plant given is `{}`",
                    scenario.model,
                    factory.model_name()
                ),
            ));
        }
        let param_names = factory.param_names();
        let mut nominal = factory.default_params();
        let probe = factory.nonlinear(&nominal)?;
        let names = ModelNames::of(probe.as_ref(), param_names);
        for (name, &value) in &scenario.parameters {
            let field = format!("parameters.{name}");
            let i = names.param(name, &field)?;
            if !value.is_finite() {
                return Err(invalid(field, "must be a finite number"));
            }
            nominal[i] = value;
        }
        let model = factory.nonlinear(&nominal)?;
        let mut x0 = model.initial_state();
        for (name, &value) in &scenario.initial_state {
            x0[names.state(name, &format!("initial_state.{name}"))?] = value;
        }
        let plant = &scenario.plant;
        let mut operating_state = model.initial_state();
        for (name, &value) in &plant.state {
            operating_state[names.state(name, &format!("plant.state.{name}"))?] = value;
        }
        let mut operating_inputs = vec![0.0; model.n_inputs()];
        for (name, &value) in &plant.inputs {
            operating_inputs[names.input(name, &format!("plant.inputs.{name}"))?] = value;
        }
        let scheduled = plant
            .scheduled_inputs
            .iter()
            .enumerate()
            .map(|(k, name)| names.input(name, &format!("plant.scheduled_inputs[{k}]")))
            .collect::<Result<Vec<_>, _>>()?;
        let mut inputs = vec![None; model.n_inputs()];
        for (name, spec) in &scenario.inputs {
            let field = format!("inputs.{name}");
            let i = names.input(name, &field)?;
            inputs[i] = Some(spec.resolve(base, &field)?);
        }
        let controller = match &scenario.controller {
            None => ControllerProto::None,
            Some(spec) => build_controller(spec, &names, &nominal, base)?,
        };
        let channels = controller.instance().channels().to_vec();
        if let Some(&c) = channels.iter().find(|&&c| inputs[c].is_some()) {
            return Err(invalid(
                format!("inputs.{}", names.inputs[c]),
                "the controller drives this input; remove its profile",
            ));
        }
        let requests = if scenario.summary.signals.is_empty() {
            names
                .outputs
                .iter()
                .map(|n| SignalRequest {
                    name: n.clone(),
                    target: None,
                })
                .collect()
        } else {
            scenario
                .summary
                .signals
                .iter()
                .map(|s| SignalRequest {
                    name: s.signal.clone(),
                    target: s.target,
                })
                .collect()
        };
        let band = scenario.summary.band;
        if !(band > 0.0 && band < 1.0) {
            return Err(invalid(
                "summary.band",
                "must be a fraction between 0 and 1, e.g. 0.02",
            ));
        }
        let options = SampledOptions {
            t0: scenario.t0,
            t_end: scenario.t0 + scenario.duration,
            sample_time: scenario.sample_time,
            method: scenario.integrator.method(),
        };
        options
            .validate()
            .map_err(|e| invalid("duration / sample_time / integrator", e.to_string()))?;
        Ok(Self {
            scenario: scenario.clone(),
            factory,
            kind: kind.unwrap_or(plant.kind),
            nominal,
            x0,
            operating_state,
            operating_inputs,
            scheduled,
            inputs,
            controller,
            requests,
            options,
            names,
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The plant kind it runs.
    pub fn kind(&self) -> PlantKind {
        self.kind
    }

    /// The nominal parameter values (defaults with the scenario's changes).
    pub fn nominal_params(&self) -> &[f64] {
        &self.nominal
    }

    /// The model's parameter names.
    pub fn param_names(&self) -> &[String] {
        &self.names.params
    }

    /// The index of parameter `name`; `field` names where it was asked for in errors.
    pub fn param_index(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.names.param(name, field)
    }

    /// The simulated span and sample time.
    pub fn options(&self) -> &SampledOptions {
        &self.options
    }

    /// The names of the numbers [`RunSummary::metrics`] gives for every run, in order.
    pub fn metric_names(&self) -> Vec<String> {
        let mut out = Vec::new();
        for r in &self.requests {
            for m in [
                "peak",
                "peak_time",
                "overshoot_pct",
                "settling_time",
                "final",
            ] {
                out.push(format!("{}.{m}", r.name));
            }
        }
        let controller = self.controller.instance();
        for (c, limit) in controller
            .channels()
            .iter()
            .zip(controller.channel_limits())
        {
            if limit.is_some() {
                out.push(format!("{}.time_at_limit", self.names.inputs[*c]));
            }
        }
        out
    }

    /// Runs the scenario on the plant with parameters `plant_params` (the nominal ones when
    /// `None`); the controller always uses the nominal ones. `progress` gets the time reached.
    pub fn run(
        &self,
        plant_params: Option<&[f64]>,
        progress: Option<&mut dyn FnMut(f64)>,
    ) -> Result<ScenarioRun, ScenarioError> {
        let params = plant_params.unwrap_or(&self.nominal);
        let plant: Box<dyn Model + Send + Sync> = match self.kind {
            PlantKind::Nonlinear => self.factory.nonlinear(params)?,
            PlantKind::Linear => Box::new(self.factory.linear(
                params,
                &self.operating_state,
                &self.operating_inputs,
                &self.scheduled,
            )?),
        };
        let profiles = &self.inputs;
        let exogenous = |t: f64, _x: &[f64], u: &mut [f64]| {
            for (ui, p) in u.iter_mut().zip(profiles) {
                *ui = p.as_ref().map_or(0.0, |p| p.value(t));
            }
        };
        let mut controller = self.controller.instance();
        let run = simulate_sampled(
            plant.as_ref(),
            controller.as_mut(),
            &self.x0,
            &exogenous,
            &self.options,
            progress,
        )?;
        let limits: Vec<(usize, (f64, f64))> = run
            .channel_limits
            .iter()
            .filter_map(|&(c, l)| l.map(|l| (c, l)))
            .collect();
        let summary = summarize(
            &run.trajectory,
            &self.requests,
            self.scenario.summary.band,
            &limits,
        )?;
        Ok(ScenarioRun { run, summary })
    }
}

/// Builds the controller of `spec` on the nominal parameters.
fn build_controller(
    spec: &ControllerSpec,
    names: &ModelNames,
    nominal: &[f64],
    base: &Path,
) -> Result<ControllerProto, ScenarioError> {
    let value = |v: &ValueSpec, field: &str| -> Result<f64, ScenarioError> {
        match v {
            ValueSpec::Number(x) => Ok(*x),
            ValueSpec::Parameter(name) => Ok(nominal[names.param(name, field)?]),
        }
    };
    match spec {
        ControllerSpec::PointingLaw(p) => {
            let f = "controller.pointing_law";
            let mut inertia = [0.0; 3];
            let mut commands = Vec::with_capacity(3);
            let mut pointing_angles = Vec::with_capacity(3);
            let mut body_rates = Vec::with_capacity(3);
            let mut torques = [0; 3];
            for i in 0..3 {
                inertia[i] = value(&p.inertia[i], &format!("{f}.inertia[{i}]"))?;
                commands.push(p.commands[i].resolve(base, &format!("{f}.commands[{i}]"))?);
                pointing_angles.push(
                    names.signal(&p.pointing_angles[i], &format!("{f}.pointing_angles[{i}]"))?,
                );
                body_rates.push(names.signal(&p.body_rates[i], &format!("{f}.body_rates[{i}]"))?);
                torques[i] = names.input(&p.torques[i], &format!("{f}.torques[{i}]"))?;
            }
            let gimbal_angles = [
                names.state(&p.gimbal_angles[0], &format!("{f}.gimbal_angles[0]"))?,
                names.state(&p.gimbal_angles[1], &format!("{f}.gimbal_angles[1]"))?,
            ];
            let three = |v: Vec<_>| -> Result<[_; 3], ScenarioError> {
                v.try_into().map_err(|_| invalid(f, "needs three axes"))
            };
            let config = PointingLawConfig {
                gains: PointingGains::from_crossover(p.crossover, p.phase_margin_deg, inertia)?,
                commands: three(commands)?,
                rate_command_limit: p.rate_command_limit,
                integral_rate_limit: p.integral_rate_limit,
                anti_windup: if p.anti_windup {
                    AntiWindup::Clamp
                } else {
                    AntiWindup::None
                },
                torque_limit: [p.torque_limit; 3],
                coarse_elevation: value(&p.coarse_elevation, &format!("{f}.coarse_elevation"))?,
                pointing_angles: [pointing_angles[0], pointing_angles[1], pointing_angles[2]],
                body_rates: [body_rates[0], body_rates[1], body_rates[2]],
                gimbal_angles,
                torques,
                hold_first_sample: p.hold_first_sample,
            };
            Ok(ControllerProto::Pointing(Box::new(PointingLaw::new(
                config,
            )?)))
        }
        ControllerSpec::Pid(loops) => {
            let mut built = Vec::with_capacity(loops.len());
            for (k, l) in loops.iter().enumerate() {
                let f = format!("controller.pid[{k}]");
                let mut pid = Pid::new(l.kp, l.ki, l.kd)?;
                if let Some(limit) = l.error_limit {
                    pid = pid.with_error_limit(Saturation::symmetric(limit)?);
                }
                let mut integrator = Integrator::new(0.0)?;
                if let Some(limit) = l.integral_limit {
                    let aw = if l.anti_windup {
                        AntiWindup::Clamp
                    } else {
                        AntiWindup::None
                    };
                    integrator = integrator.with_limit(Saturation::symmetric(limit)?, aw);
                }
                pid = pid.with_integrator(integrator);
                if let Some(limit) = l.output_limit {
                    pid = pid.with_output_limit(Saturation::symmetric(limit)?);
                }
                if let Some(rate) = l.slew_rate {
                    pid = pid.with_slew_limit(RateLimit::new(rate, 0.0)?);
                }
                let input = names.input(&l.input, &format!("{f}.input"))?;
                built.push(PidLoop {
                    pid,
                    measured: names.signal(&l.measured, &format!("{f}.measured"))?,
                    rate: l
                        .rate
                        .as_ref()
                        .map(|r| names.signal(r, &format!("{f}.rate")))
                        .transpose()?,
                    command: l.command.resolve(base, &format!("{f}.command"))?,
                    input,
                    input_name: l.input.clone(),
                });
            }
            Ok(ControllerProto::Pid(PidLoops::new(built)))
        }
        ControllerSpec::OpenLoop(map) => {
            let mut channels = Vec::new();
            let mut profiles = Vec::new();
            for (name, spec) in map {
                let field = format!("controller.open_loop.{name}");
                channels.push(names.input(name, &field)?);
                profiles.push(spec.resolve(base, &field)?);
            }
            Ok(ControllerProto::OpenLoop(OpenLoop::new(
                channels, profiles,
            )?))
        }
    }
}
