//! [`Instance`]: one FMU instance — its state machine (FMI 2.0 section 3.2.3 for Model
//! Exchange, 4.2.4 for Co-Simulation), its variables (states, inputs, parameters) and what it
//! computes from them (derivatives, outputs, their directional derivatives).
//!
//! Every operation returns an [`Outcome`]: the error is the message the importer's logger gets
//! with `fmi2Error` (the entry points in [`crate::entry`] log it and put the instance in the
//! error state).

use crate::Definition;
use crate::log::Log;
use crate::refs::{Layout, Variable};
use gimbalgen_runtime::Model;

/// What an operation returns: its value, or the message of its `fmi2Error`.
pub type Outcome<T = ()> = Result<T, String>;

/// The interface an instance was created for (`fmi2Type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange: the importer integrates the states.
    ModelExchange,
    /// Co-Simulation: `fmi2DoStep` integrates with the runtime's integrator.
    CoSimulation,
}

/// Where an instance is in its life (the states of the FMI 2.0 state machines).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate` or `fmi2Reset`: start values may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Model Exchange event mode.
    Event,
    /// Model Exchange continuous-time mode: the importer integrates.
    ContinuousTime,
    /// Co-Simulation, between steps.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`: only getters, `fmi2Reset` and `fmi2FreeInstance`.
    Error,
}

impl Phase {
    fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::Initialization => "initialization mode",
            Phase::Event => "event mode",
            Phase::ContinuousTime => "continuous-time mode",
            Phase::StepComplete => "step complete",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
        }
    }
}

/// Where values may be read: after initialization began, also after a failure (to debug).
pub const READABLE: &[Phase] = &[
    Phase::Initialization,
    Phase::Event,
    Phase::ContinuousTime,
    Phase::StepComplete,
    Phase::Terminated,
    Phase::Error,
];

/// One FMU instance.
pub struct Instance {
    pub(crate) def: &'static Definition,
    pub(crate) interface: Interface,
    /// Where its messages go.
    pub log: Log,
    pub(crate) phase: Phase,
    pub(crate) layout: Layout,
    names: Names,
    params: Vec<f64>,
    /// The model with `params` bound; `None` after a parameter changed, until it is needed.
    model: Option<Box<dyn Model + Send + Sync>>,
    pub(crate) t: f64,
    pub(crate) x: Vec<f64>,
    pub(crate) u: Vec<f64>,
    /// `fmi2SetupExperiment`'s tolerance, when it defined one.
    pub(crate) tolerance: Option<f64>,
    /// `fmi2SetupExperiment`'s stop time, when it defined one.
    pub(crate) stop_time: Option<f64>,
    /// Co-Simulation: the step the integrator tries first in the next `fmi2DoStep`.
    pub(crate) next_step: Option<f64>,
}

/// The bound model and the point it is evaluated at.
pub(crate) struct Bound<'a> {
    pub(crate) model: &'a (dyn Model + Send + Sync),
    pub(crate) t: f64,
    pub(crate) x: &'a [f64],
    pub(crate) u: &'a [f64],
}

/// The variables' names, for messages.
struct Names {
    states: Vec<String>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    params: Vec<String>,
}

impl Instance {
    /// A new instance of `def`'s model at its default parameters and initial state.
    pub fn new(def: &'static Definition, interface: Interface, log: Log) -> Outcome<Instance> {
        let params = def.family.default_params();
        let model = def
            .family
            .instantiate(&params)
            .map_err(|e| format!("the default parameters are rejected: {e}"))?;
        let list = |n: usize, name: &dyn Fn(usize) -> String| (0..n).map(name).collect();
        let names = Names {
            states: list(model.n_states(), &|i| model.state_name(i).to_string()),
            inputs: list(model.n_inputs(), &|i| model.input_name(i).to_string()),
            outputs: list(model.n_outputs(), &|i| model.output_name(i).to_string()),
            params: def
                .family
                .param_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
        };
        let layout = Layout {
            states: model.n_states(),
            inputs: model.n_inputs(),
            outputs: model.n_outputs(),
            parameters: params.len(),
        };
        Ok(Instance {
            def,
            interface,
            log,
            phase: Phase::Instantiated,
            layout,
            names,
            x: model.initial_state(),
            u: vec![0.0; layout.inputs],
            params,
            model: Some(model),
            t: 0.0,
            tolerance: None,
            stop_time: None,
            next_step: None,
        })
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// `fmi2SetupExperiment`: the tolerance (Co-Simulation's relative tolerance), start time
    /// and stop time.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        self.require("fmi2SetupExperiment", &[Phase::Instantiated])?;
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(format!(
                "fmi2SetupExperiment: tolerance {tol}; give a positive number"
            ));
        }
        if !start.is_finite() {
            return Err(format!(
                "fmi2SetupExperiment: start time {start} is not finite"
            ));
        }
        if let Some(stop) = stop.filter(|s| !(s.is_finite() && *s >= start)) {
            return Err(format!(
                "fmi2SetupExperiment: stop time {stop} is before the start time {start}"
            ));
        }
        self.tolerance = tolerance;
        self.t = start;
        self.stop_time = stop;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Outcome {
        self.require("fmi2EnterInitializationMode", &[Phase::Instantiated])?;
        self.enter(Phase::Initialization);
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: binds the parameters (failing on values the spec rejects)
    /// and checks the start point, then event mode (Model Exchange) or step complete.
    pub fn exit_initialization(&mut self) -> Outcome {
        self.require("fmi2ExitInitializationMode", &[Phase::Initialization])?;
        let mut xdot = vec![0.0; self.layout.states];
        self.derivatives(&mut xdot)?;
        self.enter(match self.interface {
            Interface::ModelExchange => Phase::Event,
            Interface::CoSimulation => Phase::StepComplete,
        });
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Outcome {
        use Phase::*;
        self.require(
            "fmi2Terminate",
            &[Initialization, Event, ContinuousTime, StepComplete],
        )?;
        self.enter(Terminated);
        Ok(())
    }

    /// Back to the instantiated state with the default parameters, initial state, zero inputs.
    pub fn reset(&mut self) -> Outcome {
        let fresh = Instance::new(self.def, self.interface, self.log.clone())?;
        *self = fresh;
        Ok(())
    }

    /// Marks the instance failed: only getters, `fmi2Reset` and `fmi2FreeInstance` remain.
    pub fn fail(&mut self) {
        self.phase = Phase::Error;
    }

    /// Fails unless the instance is in one of the `allowed` phases for the call `function`.
    pub fn require(&self, function: &str, allowed: &[Phase]) -> Outcome {
        if allowed.contains(&self.phase) {
            return Ok(());
        }
        let names: Vec<&str> = allowed.iter().map(|p| p.name()).collect();
        let after_error = if self.phase == Phase::Error {
            "; an earlier call failed (see its message): call fmi2Reset or fmi2FreeInstance"
        } else {
            ""
        };
        Err(format!(
            "{function} is not allowed in the {} state (only in: {}){after_error}",
            self.phase.name(),
            names.join(", ")
        ))
    }

    /// Fails unless the instance was created for `interface`.
    pub fn require_interface(&self, function: &str, interface: Interface) -> Outcome {
        if self.interface == interface {
            return Ok(());
        }
        let (is, was) = match interface {
            Interface::ModelExchange => ("Model Exchange", "Co-Simulation"),
            Interface::CoSimulation => ("Co-Simulation", "Model Exchange"),
        };
        Err(format!(
            "{function} is a {is} function, but this instance was instantiated for {was}"
        ))
    }

    /// Moves to `phase`, logged in `logCalls`.
    pub(crate) fn enter(&mut self, phase: Phase) {
        self.log
            .call(&format!("{} -> {}", self.phase.name(), phase.name()));
        self.phase = phase;
    }

    /// The model with the current parameters (bound now if they changed) at the current
    /// point `(t, x, u)`; fails when the parameters break a requirement of the spec.
    pub(crate) fn bound(&mut self) -> Outcome<Bound<'_>> {
        if self.model.is_none() {
            let model = self.def.family.instantiate(&self.params).map_err(|e| {
                format!("the parameter values set are rejected: {e}; set values that meet it")
            })?;
            self.model = Some(model);
        }
        Ok(Bound {
            model: self.model.as_deref().expect("bound just above"),
            t: self.t,
            x: &self.x,
            u: &self.u,
        })
    }

    /// The variable behind value reference `r`, or the error naming it.
    fn variable(&self, r: u32) -> Outcome<Variable> {
        self.layout.variable(r).ok_or_else(|| {
            format!(
                "unknown value reference {r}: this FMU's Real variables are 0..{} (see \
                 modelDescription.xml)",
                self.layout.len()
            )
        })
    }

    /// The name of `v` as the description lists it.
    pub(crate) fn name_of(&self, v: Variable) -> String {
        match v {
            Variable::State(i) => self.names.states[i].clone(),
            Variable::Derivative(i) => format!("der({})", self.names.states[i]),
            Variable::Input(i) => self.names.inputs[i].clone(),
            Variable::Output(i) => self.names.outputs[i].clone(),
            Variable::Parameter(i) => self.names.params[i].clone(),
        }
    }

    /// `fmi2SetReal`: sets states (start values), inputs and parameters.
    pub fn set_real(&mut self, refs: &[u32], values: &[f64]) -> Outcome {
        use Phase::*;
        for (&r, &value) in refs.iter().zip(values) {
            let v = self.variable(r)?;
            let name = self.name_of(v);
            let allowed: &[Phase] = match v {
                Variable::State(_) => &[Instantiated, Initialization],
                Variable::Input(_) => &[
                    Instantiated,
                    Initialization,
                    Event,
                    ContinuousTime,
                    StepComplete,
                ],
                Variable::Parameter(_) => &[Instantiated, Initialization],
                Variable::Derivative(_) | Variable::Output(_) => {
                    return Err(format!(
                        "`{name}` (value reference {r}) is calculated by the model and cannot be set"
                    ));
                }
            };
            self.require(&format!("fmi2SetReal of `{name}`"), allowed)?;
            if !value.is_finite() {
                return Err(format!(
                    "fmi2SetReal: `{name}` (value reference {r}) set to {value}; give a finite number"
                ));
            }
            match v {
                Variable::State(i) => self.x[i] = value,
                Variable::Input(i) => self.u[i] = value,
                Variable::Parameter(i) => {
                    self.params[i] = value;
                    self.model = None;
                }
                Variable::Derivative(_) | Variable::Output(_) => unreachable!("rejected above"),
            }
        }
        Ok(())
    }

    /// `fmi2GetReal`: any variable; derivatives and outputs computed at the current point.
    pub fn get_real(&mut self, refs: &[u32], values: &mut [f64]) -> Outcome {
        self.require("fmi2GetReal", READABLE)?;
        let vars = refs
            .iter()
            .map(|&r| self.variable(r))
            .collect::<Outcome<Vec<_>>>()?;
        let needs = |f: fn(&Variable) -> bool| vars.iter().any(f);
        let mut xdot = vec![0.0; self.layout.states];
        let mut y = vec![0.0; self.layout.outputs];
        if needs(|v| matches!(v, Variable::Derivative(_))) {
            self.derivatives(&mut xdot)?;
        }
        if needs(|v| matches!(v, Variable::Output(_))) {
            self.outputs(&mut y)?;
        }
        for (v, out) in vars.into_iter().zip(values) {
            *out = match v {
                Variable::State(i) => self.x[i],
                Variable::Derivative(i) => xdot[i],
                Variable::Input(i) => self.u[i],
                Variable::Output(i) => y[i],
                Variable::Parameter(i) => self.params[i],
            };
        }
        Ok(())
    }

    /// The state derivatives at the current point; fails on a value that is not finite.
    pub(crate) fn derivatives(&mut self, xdot: &mut [f64]) -> Outcome {
        let b = self.bound()?;
        b.model.rhs(b.t, b.x, b.u, xdot);
        self.check_finite(xdot, Variable::Derivative)
    }

    /// The outputs at the current point; fails on a value that is not finite.
    pub(crate) fn outputs(&mut self, y: &mut [f64]) -> Outcome {
        let b = self.bound()?;
        b.model.outputs(b.t, b.x, b.u, y);
        self.check_finite(y, Variable::Output)
    }

    fn check_finite(&self, values: &[f64], kind: fn(usize) -> Variable) -> Outcome {
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(format!(
                "`{}` is {} at t = {} s: the state or inputs left the model's domain",
                self.name_of(kind(i)),
                values[i],
                self.t
            )),
        }
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown = J dv_known` with `J` the exact
    /// Jacobian of the unknowns (derivatives, outputs) with respect to the knowns (states,
    /// inputs) at the current point: rows and columns of the generated `A`, `B`, `C`, `D`.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        self.require("fmi2GetDirectionalDerivative", READABLE)?;
        let (n, m, p) = (self.layout.states, self.layout.inputs, self.layout.outputs);
        let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * m]);
        let (mut c, mut d) = (vec![0.0; p * n], vec![0.0; p * m]);
        let at = self.bound()?;
        let (model, t, x, u) = (at.model, at.t, at.x, at.u);
        let exact = model.jacobians(t, x, u, &mut a, &mut b)
            && model.output_jacobians(t, x, u, &mut c, &mut d);
        if !exact {
            return Err("fmi2GetDirectionalDerivative: this model has no exact Jacobian".into());
        }
        let columns = knowns
            .iter()
            .map(|&r| match self.variable(r)? {
                Variable::State(j) => Ok((false, j)),
                Variable::Input(j) => Ok((true, j)),
                other => Err(format!(
                    "fmi2GetDirectionalDerivative: known `{}` (value reference {r}) is not a \
                     state or an input",
                    self.name_of(other)
                )),
            })
            .collect::<Outcome<Vec<_>>>()?;
        for (&r, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            let (row_x, row_u) = match self.variable(r)? {
                Variable::Derivative(i) => (&a[i * n..(i + 1) * n], &b[i * m..(i + 1) * m]),
                Variable::Output(i) => (&c[i * n..(i + 1) * n], &d[i * m..(i + 1) * m]),
                other => {
                    return Err(format!(
                        "fmi2GetDirectionalDerivative: unknown `{}` (value reference {r}) is \
                         not a derivative or an output",
                        self.name_of(other)
                    ));
                }
            };
            *out = columns
                .iter()
                .zip(dv_known)
                .map(|(&(input, j), dv)| if input { row_u[j] * dv } else { row_x[j] * dv })
                .sum();
        }
        Ok(())
    }
}
