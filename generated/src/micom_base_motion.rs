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
//! ```
//! use gimbalgen_models::micom_base_motion as scenario;
//! use gimbalgen_models::micom_mirror as mm;
//! use gimbalgen_runtime::{Method, Model};
//!
//! let model = mm::System::default();
//! let plant = scenario::closed_loop(&model)?;
//! let traj = scenario::run(&plant, Method::rosenbrock(1e-6, 1e-9), 1.0, 1e-3)?;
//! let los = traj.column("los_elevation").unwrap();
//! // the base swings ±0.05 rad; after the start-up transient the line of sight stays within
//! // about 1 % of that
//! for (t, e) in traj.t.iter().zip(&los) {
//!     assert!(*t < 0.25 || e.abs() < 6e-4, "{e} at {t}");
//! }
//! # Ok::<(), gimbalgen_runtime::SimError>(())
//! ```

use std::sync::OnceLock;

use gimbalgen_runtime::control::StateFeedback;
use gimbalgen_runtime::{
    Method, Model, SimError, SimOptions, StepStats, Trajectory, simulate, zero_input,
};

use crate::micom_mirror as mm;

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

/// The prescribed inputs: the base elevation; every other input zero before the loops add the
/// motor torques.
pub fn feedforward(t: f64, u: &mut [f64]) {
    // called at every right-hand side: the input positions are looked up once
    static ELEVATION: OnceLock<[usize; 3]> = OnceLock::new();
    let at = ELEVATION.get_or_init(|| ["phi_E", "phi_E_dot", "phi_E_ddot"].map(input));
    u.fill(0.0);
    for (&i, v) in at.iter().zip(base_elevation(t)) {
        u[i] = v;
    }
}

/// The loops as the gain matrix of `u = u₀(t) + K x` (`N_INPUTS × N_STATES`, row-major):
/// `T_mP = −k_p β2 − k_d β̇2`, `T_mG = −k_p β1 − k_d β̇1`.
pub fn gain() -> Vec<f64> {
    let mut k = vec![0.0; mm::N_INPUTS * mm::N_STATES];
    for (motor, gyro, (kp, kd)) in [
        ("T_mP", "beta_2", PLATFORM_GAINS),
        ("T_mG", "beta_1", GIMBAL_GAINS),
    ] {
        let row = input(motor) * mm::N_STATES;
        k[row + state(gyro)] = -kp;
        k[row + state(&format!("{gyro}_dot"))] = -kd;
    }
    k
}

/// The model with both loops closed: an input-free model whose Jacobian is the loop's.
pub fn closed_loop(model: &mm::System) -> Result<StateFeedback<'_, mm::System>, SimError> {
    StateFeedback::new(model, &feedforward, gain())
}

/// Runs the scenario from rest for `t_end` seconds, sampled every `output_interval`, with the
/// motor torques and base inputs restored into the trajectory's inputs.
pub fn run(
    plant: &StateFeedback<'_, mm::System>,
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
pub fn integrate(
    plant: &StateFeedback<'_, mm::System>,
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

/// Index of a state by name (the names used here are the model's).
fn state(name: &str) -> usize {
    mm::state_index(name).expect("a state of micom_mirror")
}

/// Index of an input by name.
fn input(name: &str) -> usize {
    mm::input_index(name).expect("an input of micom_mirror")
}
