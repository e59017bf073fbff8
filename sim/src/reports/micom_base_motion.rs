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
//! The study looks its inputs (`phi_E`, `phi_E_dot`, `phi_E_ddot`, `T_mP`, `T_mG`) and gyro
//! states (`beta_1`, `beta_2` and their rates) up by name in any [`Model`] ([`BaseMotion::of`]),
//! so it runs on the shipped `micom_mirror` (or a variant of it) without this crate depending
//! on the generated models; a model without them is refused with the name it lacks.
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

use gimbalgen_runtime::{
    Dopri5, Dopri5Options, Dopri5Stats, Feedforward, Method, Model, Rosenbrock, RosenbrockOptions,
    RosenbrockStats, SimError, SimOptions, StateFeedback, Trajectory, simulate, zero_input,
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

/// The base-elevation inputs the study drives, in the order of [`base_elevation`].
const ELEVATION_INPUTS: [&str; 3] = ["phi_E", "phi_E_dot", "phi_E_ddot"];
/// The loops: motor input, gyro state (its rate is `<gyro>_dot`) and gains.
const LOOPS: [(&str, &str, (f64, f64)); 2] = [
    ("T_mP", "beta_2", PLATFORM_GAINS),
    ("T_mG", "beta_1", GIMBAL_GAINS),
];

/// The study's inputs and loops located in a model: where the base elevation enters, and the
/// loops' gain matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseMotion {
    /// Input positions of `φ_E`, `φ̇_E`, `φ̈_E`.
    elevation: [usize; 3],
    /// `K` of `u = u₀(t) + K x`, `n_inputs × n_states`, row-major.
    gain: Vec<f64>,
}

impl BaseMotion {
    /// Looks the study's inputs and states up in `model` by name; fails with
    /// [`SimError::InvalidOption`] (option `model`) naming the first one it lacks.
    pub fn of<M: Model + ?Sized>(model: &M) -> Result<Self, SimError> {
        let elevation = [
            input(model, ELEVATION_INPUTS[0])?,
            input(model, ELEVATION_INPUTS[1])?,
            input(model, ELEVATION_INPUTS[2])?,
        ];
        Ok(Self {
            elevation,
            gain: gain(model)?,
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

    /// The loops as the gain matrix of `u = u₀(t) + K x` (`n_inputs × n_states`, row-major):
    /// `T_mP = −k_p β2 − k_d β̇2`, `T_mG = −k_p β1 − k_d β̇1`.
    pub fn gain(&self) -> &[f64] {
        &self.gain
    }

    /// `model` with both loops closed around the feedforward `feedforward` (normally
    /// `|t, u| self.feedforward(t, u)`): an input-free model whose Jacobian is the loop's.
    pub fn closed_loop<'a, M: Model>(
        &self,
        model: &'a M,
        feedforward: &'a Feedforward<'a>,
    ) -> Result<StateFeedback<'a, M>, SimError> {
        StateFeedback::new(model, feedforward, self.gain.clone())
    }
}

/// The loops' gain matrix on `model` (see [`BaseMotion::gain`]).
fn gain<M: Model + ?Sized>(model: &M) -> Result<Vec<f64>, SimError> {
    let n = model.n_states();
    let mut k = vec![0.0; model.n_inputs() * n];
    for (motor, gyro, (kp, kd)) in LOOPS {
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

/// Integrates the scenario from rest to `t_end` with adaptive Dormand–Prince at `(rtol, atol)`,
/// step by step (no sampling): the final state and the step counts.
pub fn integrate_dopri5<M: Model>(
    plant: &StateFeedback<'_, M>,
    t_end: f64,
    rtol: f64,
    atol: f64,
) -> Result<(Vec<f64>, Dopri5Stats), SimError> {
    let opts = Dopri5Options::new(rtol, atol).with_t_end(t_end);
    let x0 = plant.model().initial_state();
    let mut dp = Dopri5::new(plant, 0.0, &x0, &zero_input, &opts)?;
    while !dp.is_finished() {
        dp.step()?;
    }
    Ok((dp.x().to_vec(), dp.stats()))
}

/// The same with the stiff RODAS method and the loop's exact Jacobian.
pub fn integrate_rodas<M: Model>(
    plant: &StateFeedback<'_, M>,
    t_end: f64,
    rtol: f64,
    atol: f64,
) -> Result<(Vec<f64>, RosenbrockStats), SimError> {
    let opts = RosenbrockOptions::new(rtol, atol).with_t_end(t_end);
    let x0 = plant.model().initial_state();
    let mut rb = Rosenbrock::new(plant, 0.0, &x0, &zero_input, &opts)?;
    while !rb.is_finished() {
        rb.step()?;
    }
    Ok((rb.x().to_vec(), rb.stats()))
}

/// Index of the state `name` of `model`, or an error naming it and the study.
fn state<M: Model + ?Sized>(model: &M, name: &str) -> Result<usize, SimError> {
    let names: Vec<&str> = (0..model.n_states()).map(|i| model.state_name(i)).collect();
    find(model, "state", name, &names)
}

/// Index of the input `name` of `model`, or an error naming it and the study.
fn input<M: Model + ?Sized>(model: &M, name: &str) -> Result<usize, SimError> {
    let names: Vec<&str> = (0..model.n_inputs()).map(|i| model.input_name(i)).collect();
    find(model, "input", name, &names)
}

/// The position of `name` in `names` (the model's states or inputs, as `kind` says).
fn find<M: Model + ?Sized>(
    model: &M,
    kind: &str,
    name: &str,
    names: &[&str],
) -> Result<usize, SimError> {
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| SimError::InvalidOption {
            option: "model",
            value: model.name().to_string(),
            reason: format!(
                "the MICOM base-motion study needs the {kind} `{name}` (of `micom_mirror`), \
                 which this model does not have; its {kind}s are: {}",
                names.join(", ")
            ),
        })
}
