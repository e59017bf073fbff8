//! The Model Exchange calls of an [`Instance`]: the importer integrates the states, setting
//! time and states and asking for derivatives. These models are event-free (no event
//! indicators, no time events, no discrete states), so event mode only passes through.

use crate::ffi::EventInfo;
use crate::instance::{Instance, Interface, Outcome, Phase, READABLE};

impl Instance {
    fn model_exchange(&self, function: &str, allowed: &[Phase]) -> Outcome {
        self.require_interface(function, Interface::ModelExchange)?;
        self.require(function, allowed)
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Outcome {
        self.model_exchange("fmi2EnterEventMode", &[Phase::Event, Phase::ContinuousTime])?;
        self.enter(Phase::Event);
        Ok(())
    }

    /// `fmi2NewDiscreteStates`: nothing to update, no next time event.
    pub fn new_discrete_states(&mut self) -> Outcome<EventInfo> {
        self.model_exchange("fmi2NewDiscreteStates", &[Phase::Event])?;
        Ok(EventInfo::default())
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.model_exchange("fmi2EnterContinuousTimeMode", &[Phase::Event])?;
        self.enter(Phase::ContinuousTime);
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep`: never asks for event mode or termination.
    pub fn completed_integrator_step(&mut self) -> Outcome {
        self.model_exchange("fmi2CompletedIntegratorStep", &[Phase::ContinuousTime])
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        self.model_exchange("fmi2SetTime", &[Phase::Event, Phase::ContinuousTime])?;
        if !t.is_finite() {
            return Err(format!("fmi2SetTime: time {t} is not finite"));
        }
        self.t = t;
        Ok(())
    }

    /// `fmi2SetContinuousStates`: all states, in state order.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.model_exchange("fmi2SetContinuousStates", &[Phase::ContinuousTime])?;
        self.check_states_len("fmi2SetContinuousStates", x.len())?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "fmi2SetContinuousStates: state `{}` set to {}; give finite numbers",
                self.name_of(crate::refs::Variable::State(i)),
                x[i]
            ));
        }
        self.x.copy_from_slice(x);
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn get_continuous_states(&self, x: &mut [f64]) -> Outcome {
        self.model_exchange("fmi2GetContinuousStates", READABLE)?;
        self.check_states_len("fmi2GetContinuousStates", x.len())?;
        x.copy_from_slice(&self.x);
        Ok(())
    }

    /// `fmi2GetDerivatives`.
    pub fn get_derivatives(&mut self, xdot: &mut [f64]) -> Outcome {
        self.model_exchange("fmi2GetDerivatives", READABLE)?;
        self.check_states_len("fmi2GetDerivatives", xdot.len())?;
        self.derivatives(xdot)
    }

    /// `fmi2GetNominalsOfContinuousStates`: 1 for every state.
    pub fn get_nominals(&self, nominals: &mut [f64]) -> Outcome {
        self.require_interface(
            "fmi2GetNominalsOfContinuousStates",
            Interface::ModelExchange,
        )?;
        self.check_states_len("fmi2GetNominalsOfContinuousStates", nominals.len())?;
        nominals.fill(1.0);
        Ok(())
    }

    /// `fmi2GetEventIndicators`: the model has none, so only `ni = 0` is right.
    pub fn get_event_indicators(&self, ni: usize) -> Outcome {
        self.model_exchange("fmi2GetEventIndicators", READABLE)?;
        if ni != 0 {
            return Err(format!(
                "fmi2GetEventIndicators: asked for {ni} event indicators, but this model has none \
                 (numberOfEventIndicators=\"0\")"
            ));
        }
        Ok(())
    }

    fn check_states_len(&self, function: &str, got: usize) -> Outcome {
        if got != self.layout.states {
            return Err(format!(
                "{function}: {got} values given, but the model has {} continuous states",
                self.layout.states
            ));
        }
        Ok(())
    }
}
