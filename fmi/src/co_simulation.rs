//! The Co-Simulation calls of an [`Instance`]: `fmi2DoStep` integrates the model over one
//! communication step with the runtime's integrator ([`CoSimulation`]), the inputs held at the
//! values set before the step (`canInterpolateInputs="false"`).

use crate::instance::{Instance, Interface, Outcome, Phase, READABLE};
use gimbalgen_runtime::{Method, Model, SimError};

/// The integrator `fmi2DoStep` runs, fixed when the FMU is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoSimulation {
    /// Dormand–Prince 5(4) or, for stiff models, Rosenbrock (RODAS with the exact Jacobian).
    pub method: CosimMethod,
    /// Relative tolerance when `fmi2SetupExperiment` defines none.
    pub rtol: f64,
    /// Absolute tolerance as a multiple of the relative one (`atol = rtol × this`), so a
    /// tolerance from `fmi2SetupExperiment` scales both.
    pub atol_per_rtol: f64,
}

/// The integrators `fmi2DoStep` can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CosimMethod {
    /// The runtime's `Dopri5`.
    Dopri5,
    /// The runtime's `Rosenbrock`.
    Rosenbrock,
}

impl CoSimulation {
    /// The runtime method for the relative tolerance `rtol`.
    pub fn method(&self, rtol: f64) -> Method {
        let atol = rtol * self.atol_per_rtol;
        match self.method {
            CosimMethod::Dopri5 => Method::dopri5(rtol, atol),
            CosimMethod::Rosenbrock => Method::rosenbrock(rtol, atol),
        }
    }
}

impl Instance {
    /// `fmi2DoStep`: from `t` (which must be the instance's time) over `h > 0`. A failing
    /// integration is the error, with the runtime's message; the instance keeps the state at
    /// the start of the step.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        self.require_interface("fmi2DoStep", Interface::CoSimulation)?;
        self.require("fmi2DoStep", &[Phase::StepComplete])?;
        let slack = 1e-12 * self.t.abs().max(1.0);
        if !t.is_finite() || (t - self.t).abs() > slack {
            return Err(format!(
                "fmi2DoStep: currentCommunicationPoint {t} is not the instance's time {} s",
                self.t
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "fmi2DoStep: communicationStepSize {h}; give a positive number of seconds"
            ));
        }
        let rtol = self.tolerance.unwrap_or(self.def.cosim.rtol);
        let method = self.def.cosim.method(rtol);
        let first = self.next_step;
        let at = self.bound()?;
        let (t0, t_end) = (at.t, at.t + h);
        let (x, next) = integrate(at.model, method, (t0, at.x), at.u, t_end, first)
            .map_err(|e| format!("fmi2DoStep from t = {t0} s over {h} s failed: {e}"))?;
        self.x = x;
        self.t = t_end;
        self.next_step = Some(next);
        Ok(())
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the time of the last completed step.
    pub fn last_successful_time(&self) -> Outcome<f64> {
        self.require_interface("fmi2GetRealStatus", Interface::CoSimulation)?;
        self.require("fmi2GetRealStatus", READABLE)?;
        Ok(self.t)
    }
}

/// Integrates `model` from `(t0, x0)` to `t_end` with the inputs `u` held; returns the state
/// there and the step to try first next time.
fn integrate(
    model: &dyn Model,
    method: Method,
    (t0, x0): (f64, &[f64]),
    u: &[f64],
    t_end: f64,
    first_step: Option<f64>,
) -> Result<(Vec<f64>, f64), SimError> {
    let input = |_t: f64, _x: &[f64], out: &mut [f64]| out.copy_from_slice(u);
    let mut stepper = method.stepper(model, t0, x0, &input, t_end, first_step)?;
    while !stepper.is_finished() {
        stepper.step()?;
    }
    Ok((stepper.x().to_vec(), stepper.next_step_size()))
}
