//! Preparing a scenario: its names resolved against the model (`ModelNames`), parameters,
//! initial and operating states set, profiles and tables loaded, the controller built, the run
//! options checked — a [`Prepared`] scenario, which runs any number of times ([`ScenarioRun`]),
//! with other plant parameters for sweeps.

use super::controllers::{ControllerProto, build_controller};
use super::error::{ScenarioError, invalid, plant_error};
use super::format::{IntegratorSpec, PlantKind, Scenario};
use super::hybrid_plant::Hybrid;
use super::stop_when::{StopEvent, StopWhen};
use crate::aligned::{MAX_STEPS_PER_SAMPLE, steps_for_fastest_mode};
use crate::control::SignalRef;
use crate::display_units::DisplayUnits;
use crate::plant_factory::PlantFactory;
use crate::profile::Profile;
use crate::sampled::{
    Budget, IntervalMethod, SampledOptions, SampledRun, simulate_sampled_events,
    simulate_sampled_linear,
};
use crate::summary::{Metric, RunSummary, SignalRequest, summarize};
use gimbalgen_runtime::{Chain, Events, LinearPlant, Method, Model, NoEvents, Trajectory};
use std::path::{Path, PathBuf};

mod lockstep;

/// A scenario checked against its model: names resolved, profiles and tables loaded, the
/// controller built on the nominal parameters.
pub struct Prepared<'f> {
    scenario: Scenario,
    base: PathBuf,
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
    stop_when: Option<StopWhen>,
    /// The plant's hybrid element, run by its adapter.
    hybrid: Option<Hybrid>,
    /// The coordinates with impact end stops (whose time at them the summary gives).
    stop_coordinates: Vec<String>,
    /// The scenario's display units, checked against the run's signals.
    display: DisplayUnits,
}

/// The names of a model's states, inputs, outputs and parameters.
#[derive(Debug, Clone)]
pub(super) struct ModelNames {
    pub(super) model: String,
    pub(super) states: Vec<String>,
    pub(super) inputs: Vec<String>,
    pub(super) outputs: Vec<String>,
    pub(super) params: Vec<String>,
}

impl ModelNames {
    pub(super) fn of(model: &dyn Model, params: &[&str]) -> Self {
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
            let hint = gimbalgen_spec::did_you_mean(name, list.iter().map(String::as_str));
            invalid(
                field,
                format!(
                    "model `{}` has no {kind} `{name}`{hint}; its {kind}s are: {}",
                    self.model,
                    list.join(", ")
                ),
            )
        })
    }

    pub(super) fn state(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.find("state", &self.states, name, field)
    }

    pub(super) fn input(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.find("input", &self.inputs, name, field)
    }

    pub(super) fn param(&self, name: &str, field: &str) -> Result<usize, ScenarioError> {
        self.find("parameter", &self.params, name, field)
    }

    /// An output, or else a state, named `name`.
    pub(super) fn signal(&self, name: &str, field: &str) -> Result<SignalRef, ScenarioError> {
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

/// Step attempts a run may take when the scenario does not say: 10,000, and per sample 100
/// plus the steps its integrator's `step` (RK4) or `max_step` forces — several times what
/// a run that goes well needs, so that a run that fails (a diverging draw of a sweep, a
/// stiff plant on Dormand–Prince) stops in seconds rather than after a million steps.
fn default_max_steps(options: &SampledOptions) -> usize {
    let samples = ((options.t_end - options.t0) / options.sample_time).ceil();
    let longest = match options.method {
        IntervalMethod::Integrate(Method::Rk4 { step }) => step,
        IntervalMethod::Integrate(
            Method::Dopri5 { max_step, .. } | Method::Rosenbrock { max_step, .. },
        ) => max_step,
        IntervalMethod::Rk4Aligned { steps_per_sample } => {
            options.sample_time / steps_per_sample as f64
        }
        IntervalMethod::ExactZoh => f64::INFINITY,
    };
    let forced = (options.sample_time / longest).ceil();
    (10_000.0 + samples * (100.0 + forced)).min(usize::MAX as f64) as usize
}

/// The RK4 steps per sample that keep the fastest mode of `model` linearized at `(t0, x, u)`
/// within a quarter radian per step ([`steps_for_fastest_mode`]).
fn fastest_mode_steps(
    model: &dyn Model,
    scenario: &Scenario,
    x: &[f64],
    u: &[f64],
) -> Result<usize, ScenarioError> {
    let n = model.n_states();
    let mut a = vec![0.0; n * n];
    let steps = model
        .jacobian(scenario.t0, x, u, &mut a)
        .then(|| steps_for_fastest_mode(&a, n, scenario.sample_time))
        .flatten();
    steps.ok_or_else(|| {
        invalid(
            "integrator.steps_per_sample",
            format!(
                "`{}` has no finite exact Jacobian at its initial state to choose the RK4 steps \
                 per sample from, or its fastest mode needs more than {MAX_STEPS_PER_SAMPLE}; \
                 give `steps_per_sample`",
                scenario.model
            ),
        )
    })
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
        let hybrid = Hybrid::of(probe.as_ref(), &scenario.model)?;
        let names = match hybrid {
            None => ModelNames::of(probe.as_ref(), param_names),
            Some(h) => h.with(probe.as_ref(), |adapter, _, _| {
                ModelNames::of(adapter, param_names)
            })?,
        };
        let kind = kind.unwrap_or(scenario.plant.kind);
        if let (Some(h), PlantKind::Linear) = (hybrid, kind) {
            return Err(invalid(
                "plant.kind",
                format!(
                    "`{}` has {} on `{}`, which a linearization cannot hold; run it as \
                     \"nonlinear\" (the hybrid element runs exactly)",
                    scenario.model,
                    h.element(),
                    h.coordinates(probe.as_ref())
                ),
            ));
        }
        if scenario.integrator == IntegratorSpec::ExactZoh {
            if kind == PlantKind::Nonlinear {
                return Err(invalid(
                    "integrator",
                    "`exact_zoh` steps a linear plant exactly; the nonlinear plant needs an \
                     integrator (dopri5, rosenbrock or rk4), or run the linear plant",
                ));
            }
            if scenario.stop_when.is_some() {
                return Err(invalid(
                    "integrator",
                    "`exact_zoh` locates no events between samples; a scenario with \
                     `stop_when` needs an integrator",
                ));
            }
        }
        if let IntegratorSpec::Rk4Aligned { .. } = scenario.integrator {
            if let Some(h) = hybrid {
                return Err(invalid(
                    "integrator",
                    format!(
                        "`rk4_aligned` locates no events, and `{}` has {} on `{}`, whose mode \
                         switches are events; use dopri5 or rosenbrock",
                        scenario.model,
                        h.element(),
                        h.coordinates(probe.as_ref())
                    ),
                ));
            }
            if scenario.stop_when.is_some() {
                return Err(invalid(
                    "integrator",
                    "`rk4_aligned` locates no events; a scenario with `stop_when` needs an \
                     integrator such as dopri5",
                ));
            }
        }
        if let IntegratorSpec::Rk4Aligned {
            steps_per_sample: Some(k),
        } = scenario.integrator
            && !(1..=MAX_STEPS_PER_SAMPLE).contains(&k)
        {
            return Err(invalid(
                "integrator.steps_per_sample",
                format!(
                    "{k} RK4 steps per sample: give 1 to {MAX_STEPS_PER_SAMPLE}, or leave it out \
                     to have it chosen from the plant's fastest mode"
                ),
            ));
        }
        for (name, &value) in &scenario.parameters {
            let field = format!("parameters.{name}");
            let i = names.param(name, &field)?;
            if !value.is_finite() {
                return Err(invalid(field, "must be a finite number"));
            }
            nominal[i] = value;
        }
        let defaults = factory.default_params();
        let model = factory
            .nonlinear(&nominal)
            .map_err(|e| plant_error(e, (&names.params, &defaults, &nominal), "parameters."))?;
        let mut x0 = model.initial_state();
        for (name, &value) in &scenario.initial_state {
            x0[names.state(name, &format!("initial_state.{name}"))?] = value;
        }
        let plant = &scenario.plant;
        let mut operating_state = model.initial_state();
        for (name, &value) in &plant.state {
            operating_state[names.state(name, &format!("plant.state.{name}"))?] = value;
        }
        let mut operating_inputs = vec![0.0; names.inputs.len()];
        for (name, &value) in &plant.inputs {
            operating_inputs[names.input(name, &format!("plant.inputs.{name}"))?] = value;
        }
        let scheduled = plant
            .scheduled_inputs
            .iter()
            .enumerate()
            .map(|(k, name)| names.input(name, &format!("plant.scheduled_inputs[{k}]")))
            .collect::<Result<Vec<_>, _>>()?;
        let mut inputs = vec![None; names.inputs.len()];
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
            (names.outputs.iter())
                .map(|n| SignalRequest::new(n.clone(), None))
                .collect()
        } else {
            (scenario.summary.signals.iter())
                .map(|s| SignalRequest {
                    name: s.signal.clone(),
                    target: s.target,
                    metrics: (s.metrics.clone())
                        .unwrap_or_else(|| Metric::defaults(s.target.is_some())),
                })
                .collect()
        };
        let display = {
            let mut signals = match hybrid {
                None => Trajectory::new(model.as_ref()),
                Some(h) => h.with(model.as_ref(), |adapter, _, _| Trajectory::new(adapter))?,
            };
            let instance = controller.instance();
            signals.output_names.extend(instance.signal_names());
            let units = instance.signal_units(&signals);
            signals.output_units.extend(units);
            DisplayUnits::new(&scenario.display_units, &signals, "display_units")
                .map_err(|e| invalid(e.field, e.reason))?
        };
        let band = scenario.summary.band;
        if !(band > 0.0 && band < 1.0) {
            return Err(invalid(
                "summary.band",
                "must be a fraction between 0 and 1, e.g. 0.02",
            ));
        }
        let fastest_mode_steps = match scenario.integrator {
            IntegratorSpec::Rk4Aligned {
                steps_per_sample: None,
            } => {
                let at = match kind {
                    PlantKind::Nonlinear => &x0,
                    PlantKind::Linear => &operating_state,
                };
                let mut u = operating_inputs.clone();
                for (u, p) in u.iter_mut().zip(&inputs) {
                    if let Some(p) = p {
                        *u = p.value(scenario.t0);
                    }
                }
                Some(fastest_mode_steps(model.as_ref(), scenario, at, &u)?)
            }
            _ => None,
        };
        let mut options = SampledOptions {
            t0: scenario.t0,
            t_end: scenario.t0 + scenario.duration,
            sample_time: scenario.sample_time,
            method: scenario
                .integrator
                .method(|| fastest_mode_steps.unwrap_or(1)),
            budget: Budget {
                max_steps: scenario.max_steps,
                max_wall_s: scenario.max_wall_s,
            },
        };
        options.validate().map_err(|e| {
            invalid(
                "duration / sample_time / integrator / max_steps / max_wall_s",
                e.to_string(),
            )
        })?;
        if scenario.max_steps.is_none() {
            options.budget.max_steps = Some(default_max_steps(&options));
        }
        let stop_when = match &scenario.stop_when {
            Some(text) => Some(StopWhen::parse(text, &names, "stop_when")?),
            None => None,
        };
        Ok(Self {
            stop_when,
            scenario: scenario.clone(),
            base: base.to_path_buf(),
            factory,
            kind,
            hybrid,
            stop_coordinates: crate::hybrid::end_stop_coordinates(probe.as_ref()),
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
            display,
        })
    }

    /// The scenario's display units (`display_units`), for its plots: the summary of a run is
    /// already in them.
    pub fn display_units(&self) -> &DisplayUnits {
        &self.display
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// `scenario` (another version of this one, e.g. with a sweep's values) prepared like this
    /// one: on the same plant factory and plant kind, its tables read from the same folder.
    pub fn with_scenario(&self, scenario: &Scenario) -> Result<Prepared<'f>, ScenarioError> {
        Prepared::new(scenario, &self.base, self.factory, Some(self.kind))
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

    /// The model's state names.
    pub fn state_names(&self) -> &[String] {
        &self.names.states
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
        let mut out: Vec<String> = self
            .requests
            .iter()
            .flat_map(SignalRequest::metric_names)
            .collect();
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
        out.extend(
            self.stop_coordinates
                .iter()
                .map(|c| format!("{c}.time_at_stops")),
        );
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
        let defaults = self.factory.default_params();
        let blame = |e| plant_error(e, (&self.names.params, &defaults, params), "");
        let nonlinear;
        let linear;
        let plant: &dyn Model = match self.kind {
            PlantKind::Nonlinear => {
                nonlinear = self.factory.nonlinear(params).map_err(blame)?;
                nonlinear.as_ref()
            }
            PlantKind::Linear => {
                linear = self
                    .factory
                    .linear(
                        params,
                        &self.operating_state,
                        &self.operating_inputs,
                        &self.scheduled,
                    )
                    .map_err(blame)?;
                if self.options.method == IntervalMethod::ExactZoh {
                    let run = self.run_linear(&linear, progress)?;
                    return self.finish(run, Vec::new());
                }
                &linear
            }
        };
        let (run, stops) = match self.hybrid {
            None => (self.run_on(plant, &NoEvents, progress)?, Vec::new()),
            Some(h) => h.with(plant, |adapter, events, stops| {
                let run = self.run_on(adapter, events, progress)?;
                let end = run.trajectory.t.last().copied().unwrap_or(self.options.t0);
                Ok::<_, ScenarioError>((run, stops(end)))
            })??,
        };
        self.finish(run, stops)
    }

    /// The run's summary, with the time at its end stops `stops`.
    fn finish(
        &self,
        run: SampledRun,
        stops: Vec<crate::hybrid::StopTime>,
    ) -> Result<ScenarioRun, ScenarioError> {
        let limits: Vec<(usize, (f64, f64))> = run
            .channel_limits
            .iter()
            .filter_map(|&(c, l)| l.map(|l| (c, l)))
            .collect();
        let mut summary = summarize(
            &run.trajectory,
            &self.requests,
            self.scenario.summary.band,
            &limits,
        )?;
        summary.stops = stops;
        self.display.apply_summary(&mut summary);
        Ok(ScenarioRun { run, summary })
    }

    /// The scenario's input profiles at `t` into `u` (0 for an input without one).
    fn exogenous(&self, t: f64, u: &mut [f64]) {
        for (ui, p) in u.iter_mut().zip(&self.inputs) {
            *ui = p.as_ref().map_or(0.0, |p| p.value(t));
        }
    }

    /// One sampled run of the linear plant `plant`, stepped as the scenario's integrator says
    /// (exactly, for `exact_zoh`).
    fn run_linear(
        &self,
        plant: &LinearPlant,
        progress: Option<&mut dyn FnMut(f64)>,
    ) -> Result<SampledRun, ScenarioError> {
        let exogenous = |t: f64, _x: &[f64], u: &mut [f64]| self.exogenous(t, u);
        let mut controller = self.controller.instance();
        Ok(simulate_sampled_linear(
            plant,
            controller.as_mut(),
            &self.x0,
            &exogenous,
            &self.options,
            progress,
        )?)
    }

    /// One sampled run on `plant` (the model, or its hybrid adapter) with `hybrid`'s events,
    /// and the scenario's stop condition, if any, beside them.
    fn run_on(
        &self,
        plant: &dyn Model,
        hybrid: &dyn Events,
        progress: Option<&mut dyn FnMut(f64)>,
    ) -> Result<SampledRun, ScenarioError> {
        let exogenous = |t: f64, _x: &[f64], u: &mut [f64]| self.exogenous(t, u);
        let mut controller = self.controller.instance();
        let stop = self.stop_when.as_ref().map(|c| StopEvent::new(c, plant));
        let both;
        let events: &dyn Events = match &stop {
            Some(stop) => {
                both = Chain(hybrid, stop);
                &both
            }
            None => hybrid,
        };
        Ok(simulate_sampled_events(
            plant,
            controller.as_mut(),
            &self.x0,
            &exogenous,
            &self.options,
            events,
            progress,
        )?)
    }
}
