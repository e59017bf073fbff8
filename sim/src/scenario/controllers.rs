//! Building a scenario's controller from its [`ControllerSpec`]: names resolved against the
//! model, values and profiles resolved, blocks built on the nominal parameters, into a
//! [`ControllerProto`] that hands out a fresh controller for every run.

use super::error::{ScenarioError, invalid};
use super::format::{ControllerSpec, ValueSpec};
use super::preparation::ModelNames;
use crate::control::{
    AntiWindup, Controller, Integrator, Measurement, OpenLoop, Pid, PidLoop, PidLoops, RateLimit,
    Saturation,
};
use crate::reports::balloon_pointing_law::{PointingGains, PointingLaw, PointingLawConfig};
use std::path::Path;

/// The controller of a prepared scenario, cloned fresh for every run.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum ControllerProto {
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
    fn sample(&mut self, _: &Measurement<'_>, _: f64, _: &mut [f64], _: &mut [f64]) {}
}

impl ControllerProto {
    pub(super) fn instance(&self) -> Box<dyn Controller> {
        match self {
            Self::None => Box::new(NoController),
            Self::Pointing(law) => Box::new((**law).clone()),
            Self::Pid(loops) => Box::new(loops.clone()),
            Self::OpenLoop(open) => Box::new(open.clone()),
        }
    }
}

/// Builds the controller of `spec` on the nominal parameters.
pub(super) fn build_controller(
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
