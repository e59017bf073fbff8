//! The MICOM mirror's base-motion scenario (hand-written, not generated): the helicopter mount
//! pitches `φ_E = 0.05 sin(2π · 2 t)` rad while two analog loops hold the line of sight — the
//! platform's on the elevation gyro, the gimbal's on the azimuth gyro. The tests, the example
//! `micom_base_motion` and the stiff-integrator benchmark share this set-up.
//!
//! The gyros are rate-integrating: a float's angle is `β ≈ (H/N) ∫ Ω dt`, the integral of the
//! inertial rate about its input axis, so a loop torque `T = −k_p β − k_d β̇` is a PD law on the
//! platform's inertial angle. The mirror follows the platform on the 2:1 wire drive, so the
//! reflected line of sight, `φ_E + 2 θ_M`, is as steady as the platform (`φ_E + θ_P`) plus twice
//! the drive's stretch `θ_M − θ_P/2`.
//!
//! The study finds its inputs and states by name in any [`Model`] ([`BaseMotion::of`]), so this
//! crate does not depend on the generated models; a model without them is an error naming it.
//!
//! ```
//! use gimbalgen_models::micom_mirror as mm;
//! use gimbalgen_runtime::Method;
//! use gimbalgen_sim::reports::micom_base_motion::{self as scenario, BaseMotion};
//!
//! let model = mm::System::default();
//! let motion = BaseMotion::of(&model)?;
//! let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
//! let plant = motion.closed_loop(&model, &feedforward)?;
//! let traj = scenario::run(&plant, Method::rosenbrock(1e-6, 1e-9), 1.0, 1e-3)?;
//! let los = traj.column("los_elevation").unwrap();
//! // the base swings ±0.05 rad; after the start-up transient the line of sight stays within
//! // about 1 % of that
//! for (t, e) in traj.t.iter().zip(&los) {
//!     assert!(*t < 0.25 || e.abs() < 6e-4, "{e} at {t}");
//! }
//! # Ok::<(), gimbalgen_runtime::SimError>(())
//! ```

use crate::hybrid::ClosedLoopEvents;
use gimbalgen_runtime::{
    EventOptions, EventTrajectory, Events, Feedforward, Method, Model, SimError, SimOptions, Span,
    StateFeedback, StepStats, Trajectory, integrate_events, simulate, simulate_events, zero_input,
};

/// Amplitude of the base elevation oscillation (rad).
pub const AMPLITUDE: f64 = 0.05;
/// Its frequency (Hz).
pub const FREQUENCY: f64 = 2.0;
/// Platform loop: torque per radian of elevation-gyro angle `β2` (N m/rad) and per rad/s of its
/// rate (N m s/rad). With `H/N_E = 1` rad per rad, a 30 Hz, well-damped loop on the platform's
/// ~1.1e-3 kg m² (with the gyros and the reflected mirror and balancer).
pub const PLATFORM_GAINS: (f64, f64) = (40.0, 0.3);
/// Gimbal loop on the azimuth gyro angle `β1`, likewise: 10 Hz on G33 ≈ 0.03 kg m².
pub const GIMBAL_GAINS: (f64, f64) = (120.0, 2.5);

/// The base elevation `φ_E(t)` with its rate and acceleration.
pub fn base_elevation(t: f64) -> [f64; 3] {
    let w = 2.0 * std::f64::consts::PI * FREQUENCY;
    let (s, c) = (w * t).sin_cos();
    [AMPLITUDE * s, AMPLITUDE * w * c, -AMPLITUDE * w * w * s]
}

/// The study's base-elevation inputs (`phi_E`, `phi_E_dot`, `phi_E_ddot`) in one model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseMotion {
    elevation: [usize; 3],
}

impl BaseMotion {
    /// Looks the inputs up in `model` once (the feedforward runs at every right-hand side);
    /// fails with [`SimError::InvalidOption`] naming the first it lacks.
    pub fn of<M: Model + ?Sized>(model: &M) -> Result<Self, SimError> {
        let [e, e_dot, e_ddot] = ["phi_E", "phi_E_dot", "phi_E_ddot"].map(|n| input(model, n));
        Ok(Self {
            elevation: [e?, e_dot?, e_ddot?],
        })
    }

    /// The prescribed inputs: the base elevation; every other input zero before the loops add
    /// the motor torques.
    pub fn feedforward(&self, t: f64, u: &mut [f64]) {
        u.fill(0.0);
        for (&i, v) in self.elevation.iter().zip(base_elevation(t)) {
            u[i] = v;
        }
    }

    /// The model with both loops closed around `feedforward` (`|t, u| self.feedforward(t, u)`):
    /// an input-free model whose Jacobian is the loop's.
    pub fn closed_loop<'a, M: Model>(
        &self,
        model: &'a M,
        feedforward: &'a Feedforward<'a>,
    ) -> Result<StateFeedback<'a, M>, SimError> {
        StateFeedback::new(model, feedforward, gain(model)?)
    }
}

/// The loops as the gain matrix of `u = u₀(t) + K x` (`n_inputs × n_states`, row-major):
/// `T_mP = −k_p β2 − k_d β̇2`, `T_mG = −k_p β1 − k_d β̇1`.
pub fn gain<M: Model + ?Sized>(model: &M) -> Result<Vec<f64>, SimError> {
    let n = model.n_states();
    let mut k = vec![0.0; model.n_inputs() * n];
    for (motor, gyro, (kp, kd)) in [
        ("T_mP", "beta_2", PLATFORM_GAINS),
        ("T_mG", "beta_1", GIMBAL_GAINS),
    ] {
        let row = input(model, motor)? * n;
        k[row + state(model, gyro)?] = -kp;
        k[row + state(model, &format!("{gyro}_dot"))?] = -kd;
    }
    Ok(k)
}

/// Runs the scenario from rest for `t_end` seconds, sampled every `output_interval`, with the
/// motor torques and base inputs restored into the trajectory's inputs.
pub fn run<M: Model>(
    plant: &StateFeedback<'_, M>,
    method: Method,
    t_end: f64,
    output_interval: f64,
) -> Result<Trajectory, SimError> {
    let opts = SimOptions::new(0.0, t_end, method).with_output_interval(output_interval);
    let mut traj = simulate(plant, &plant.model().initial_state(), &zero_input, &opts)?;
    plant.restore_inputs(&mut traj);
    Ok(traj)
}

/// Integrates the scenario from rest to `t_end` with `method`, step by step (no sampling): the
/// final state and the step counts. RODAS uses the loop's exact Jacobian.
pub fn integrate<M: Model>(
    plant: &StateFeedback<'_, M>,
    method: Method,
    t_end: f64,
) -> Result<(Vec<f64>, StepStats), SimError> {
    let x0 = plant.model().initial_state();
    let mut stepper = method.stepper(plant, 0.0, &x0, &zero_input, t_end, None)?;
    while !stepper.is_finished() {
        stepper.step()?;
    }
    Ok((stepper.x().to_vec(), stepper.stats()))
}

/// [`run`] with exact stick–slip bearings: `plant` closes the loops around a hybrid model
/// (`StickSlip` of `micom_mirror_stick_slip`), whose mode switches are located as events.
pub fn run_stick_slip<M: Model + Events>(
    plant: &StateFeedback<'_, M>,
    method: Method,
    t_end: f64,
    output_interval: f64,
) -> Result<EventTrajectory, SimError> {
    let opts = SimOptions::new(0.0, t_end, method).with_output_interval(output_interval);
    let events = ClosedLoopEvents::new(plant);
    let x0 = plant.model().initial_state();
    let mut run = simulate_events(
        plant,
        &x0,
        &zero_input,
        &opts,
        &events,
        &EventOptions::default(),
    )?;
    plant.restore_inputs(&mut run.trajectory);
    Ok(run)
}

/// [`integrate`] with exact stick–slip bearings, as [`run_stick_slip`]: the final state, the
/// step counts and the number of event instants.
pub fn integrate_stick_slip<M: Model + Events>(
    plant: &StateFeedback<'_, M>,
    method: Method,
    t_end: f64,
) -> Result<(Vec<f64>, StepStats, usize), SimError> {
    let events = ClosedLoopEvents::new(plant);
    let mut x0 = plant.model().initial_state();
    events.start(0.0, &mut x0, &[]);
    let span = Span {
        t0: 0.0,
        x0: &x0,
        t_end,
        method,
        initial_step: None,
    };
    let opts = EventOptions::default();
    let run = integrate_events(plant, &zero_input, &events, span, &opts, &mut |_| Ok(()))?;
    Ok((run.x, run.stats, run.fired.len()))
}

/// Index of a state by name (the names used here are `micom_mirror`'s).
fn state<M: Model + ?Sized>(model: &M, name: &str) -> Result<usize, SimError> {
    let names: Vec<&str> = (0..model.n_states()).map(|i| model.state_name(i)).collect();
    index(model, "state", &names, name)
}

/// Index of an input by name.
fn input<M: Model + ?Sized>(model: &M, name: &str) -> Result<usize, SimError> {
    let names: Vec<&str> = (0..model.n_inputs()).map(|i| model.input_name(i)).collect();
    index(model, "input", &names, name)
}

/// The position of `name` among `names`, the model's states or inputs (`kind`).
fn index<M: Model + ?Sized>(
    model: &M,
    kind: &str,
    names: &[&str],
    name: &str,
) -> Result<usize, SimError> {
    let missing = || SimError::InvalidOption {
        option: "model",
        value: model.name().to_string(),
        reason: format!(
            "the MICOM base-motion study needs the {kind} `{name}` (of `micom_mirror`); this \
             model's {kind}s are: {}",
            names.join(", ")
        ),
    };
    names.iter().position(|n| *n == name).ok_or_else(missing)
}
