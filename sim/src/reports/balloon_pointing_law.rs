//! [`PointingLaw`]: the three-axis pointing law of the 1988 balloon report (Lightsey & Polites,
//! eq. 50 and the Appendix D listing), built from the general blocks.
//!
//! Per axis `i` (a [`Pid::rate_loop`] with an error limit and a limited [`Integrator`]):
//!
//! ```text
//! e_i   = sat(θ_com,i − θ_i, ±TE_i,MAX)        TE_MAX = WCT / K_P   (rate command K_P e ≤ WCT)
//! I_i   = clamp(I_i + DELT·e_i, ±I_i,MAX)      I_MAX  = WCI / K_I   (rate command K_I I ≤ WCI)
//! T_Pi  = K_Ri [K_Pi e_i − ω_Pi + K_Ii I_i]    body-axis torque command
//! ```
//!
//! then the body torques become gimbal torques through Appendix A's relation, linearized in the
//! fine elevation and roll angles θ_P2, θ_P3 (a state-dependent [`Gain`]), and each is limited
//! to the motor torque `TQMAX`:
//!
//! ```text
//! T_A =  cos θ_CE T_P1 − θ_P3 T_P2 + sin θ_CE T_P3
//! T_E =  θ_P3 cos θ_CE T_P1 + T_P2 + θ_P3 sin θ_CE T_P3
//! T_R = −(sin θ_CE + θ_P2 cos θ_CE) T_P1 + (cos θ_CE − θ_P2 sin θ_CE) T_P3
//! ```
//!
//! The gains come from the crossover frequency `WC` and the phase margins `PM_i` exactly as the
//! listing computes them ([`PointingGains::from_crossover`]).
//!
//! The listing skips the error update at the first sample (`IF(T.EQ.TI) GOTO 9`), so there
//! only the rate feedback acts (its `TERR`, `I` are still zero); `hold_first_sample` does the
//! same.

use crate::control::{
    AntiWindup, ControlError, Controller, Gain, Integrator, Measurement, Pid, Saturation,
    SignalRef, check_finite,
};
use crate::profile::Profile;
use gimbalgen_runtime::Trajectory;

/// The per-axis gains `K_P`, `K_I`, `K_R` of eq. 50.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointingGains {
    /// Proportional gains `K_P` (1/s).
    pub kp: [f64; 3],
    /// Integral gains `K_I` (1/s²).
    pub ki: [f64; 3],
    /// Rate gains `K_R` (torque per rad/s).
    pub kr: [f64; 3],
}

impl PointingGains {
    /// The listing's design for a gain crossover `wc` (rad/s) and phase margins
    /// `phase_margin_deg` (degrees, in (0, 90)) with instrument inertias `inertia`
    /// (`IP11`, `IP22`, `IP33`):
    ///
    /// ```text
    /// W1 = WC (√(tan²PM + 1) − tan PM)      W2 = WC² / W1
    /// K_I = WC² √(1 + WC²/W2²) / √(1 + WC²/W1²)
    /// K_P = K_I / W1                         K_R = W2 · I_P
    /// ```
    ///
    /// (The listing converts degrees with the literal `3.14159266`, which in its single
    /// precision `REAL` arithmetic is π itself; π is used here.)
    pub fn from_crossover(
        wc: f64,
        phase_margin_deg: [f64; 3],
        inertia: [f64; 3],
    ) -> Result<Self, ControlError> {
        check_finite("pointing law", "crossover", wc, true)?;
        let mut gains = Self {
            kp: [0.0; 3],
            ki: [0.0; 3],
            kr: [0.0; 3],
        };
        for i in 0..3 {
            let pm = phase_margin_deg[i];
            if !(pm > 0.0 && pm < 90.0) {
                return Err(ControlError::InvalidParameter {
                    block: "pointing law",
                    parameter: "phase_margin_deg",
                    value: pm,
                    reason: "a phase margin must be between 0 and 90 degrees".into(),
                });
            }
            check_finite("pointing law", "inertia", inertia[i], true)?;
            let wc2 = wc * wc;
            let tnp = pm.to_radians().tan();
            let w1 = wc * ((tnp * tnp + 1.0).sqrt() - tnp);
            let w2 = wc2 / w1;
            let ki = (wc2 * (1.0 + wc2 / (w2 * w2)).sqrt()) / (1.0 + wc2 / (w1 * w1)).sqrt();
            gains.ki[i] = ki;
            gains.kp[i] = ki / w1;
            gains.kr[i] = w2 * inertia[i];
        }
        Ok(gains)
    }
}

/// Everything [`PointingLaw`] needs: gains, commands, limits and where its signals are.
#[derive(Debug, Clone, PartialEq)]
pub struct PointingLawConfig {
    /// The gains.
    pub gains: PointingGains,
    /// The commanded pointing angles `θ_com,i` (rad) as profiles of time.
    pub commands: [Profile; 3],
    /// `WCT_i`: the limit on the proportional path's rate command `K_P e` (rad/s).
    pub rate_command_limit: [f64; 3],
    /// `WCI_i`: the limit on the integral path's rate command `K_I I` (rad/s).
    pub integral_rate_limit: [f64; 3],
    /// Whether the integrator is clamped at its limit (the report's) or winds up.
    pub anti_windup: AntiWindup,
    /// `TQMAX` per gimbal axis (torque).
    pub torque_limit: [f64; 3],
    /// The locked coarse elevation angle `θ_CE` (rad).
    pub coarse_elevation: f64,
    /// Where the pointing angles `θ_1..3` are measured.
    pub pointing_angles: [SignalRef; 3],
    /// Where the instrument body rates `ω_P1..3` (rate gyros) are measured.
    pub body_rates: [SignalRef; 3],
    /// The states of the fine elevation and roll gimbal angles `θ_P2`, `θ_P3` (Appendix A's
    /// state-dependent terms).
    pub gimbal_angles: [usize; 2],
    /// The plant inputs of the azimuth, fine elevation and roll torques `T_A`, `T_E`, `T_R`.
    pub torques: [usize; 3],
    /// Act on rate feedback only at the first sample, as the listing does.
    pub hold_first_sample: bool,
}

/// The report's pointing law as a sampled [`Controller`]; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct PointingLaw {
    config: PointingLawConfig,
    axes: [Pid; 3],
    conversion: Gain,
    torque_limit: [Saturation; 3],
    started: bool,
}

impl PointingLaw {
    /// The law for `config`; fails on a non-positive limit or a non-finite angle.
    pub fn new(config: PointingLawConfig) -> Result<Self, ControlError> {
        check_finite(
            "pointing law",
            "coarse_elevation",
            config.coarse_elevation,
            false,
        )?;
        let g = &config.gains;
        let mut axes = Vec::with_capacity(3);
        let mut torque_limit = Vec::with_capacity(3);
        for i in 0..3 {
            check_finite(
                "pointing law",
                "rate_command_limit",
                config.rate_command_limit[i],
                true,
            )?;
            check_finite(
                "pointing law",
                "integral_rate_limit",
                config.integral_rate_limit[i],
                true,
            )?;
            check_finite("pointing law", "kp", g.kp[i], true)?;
            check_finite("pointing law", "ki", g.ki[i], true)?;
            let error_limit = Saturation::symmetric(config.rate_command_limit[i] / g.kp[i])?;
            let integral_limit = Saturation::symmetric(config.integral_rate_limit[i] / g.ki[i])?;
            let integrator = Integrator::new(0.0)?.with_limit(integral_limit, config.anti_windup);
            axes.push(
                Pid::rate_loop(g.kr[i], g.kp[i], g.ki[i])?
                    .with_error_limit(error_limit)
                    .with_integrator(integrator),
            );
            if config.torque_limit[i].is_nan() || config.torque_limit[i] <= 0.0 {
                return Err(ControlError::InvalidParameter {
                    block: "pointing law",
                    parameter: "torque_limit",
                    value: config.torque_limit[i],
                    reason: "the motor torque limit must be positive (inf for none)".into(),
                });
            }
            torque_limit.push(Saturation::symmetric(config.torque_limit[i])?);
        }
        let (c, s) = (config.coarse_elevation.cos(), config.coarse_elevation.sin());
        let conversion = Gain::new(&[vec![c, 0.0, s], vec![0.0, 1.0, 0.0], vec![-s, 0.0, c]])?
            // θ_P2 terms: T_R gains −θ_P2 (cos θ_CE T_P1 + sin θ_CE T_P3).
            .with_state_term(
                config.gimbal_angles[0],
                &[vec![0.0; 3], vec![0.0; 3], vec![-c, 0.0, -s]],
            )?
            // θ_P3 terms: T_A gains −θ_P3 T_P2, T_E gains θ_P3 (cos θ_CE T_P1 + sin θ_CE T_P3).
            .with_state_term(
                config.gimbal_angles[1],
                &[vec![0.0, -1.0, 0.0], vec![c, 0.0, s], vec![0.0; 3]],
            )?;
        Ok(Self {
            axes: three(axes),
            torque_limit: three(torque_limit),
            conversion,
            config,
            started: false,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PointingLawConfig {
        &self.config
    }
}

/// The three per-axis items built in [`PointingLaw::new`] as an array.
fn three<T>(items: Vec<T>) -> [T; 3] {
    items
        .try_into()
        .unwrap_or_else(|_| unreachable!("one item per axis was built"))
}

impl Controller for PointingLaw {
    fn channels(&self) -> &[usize] {
        &self.config.torques
    }

    fn signal_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(9);
        names.extend((1..=3).map(|i| format!("theta_com_{i}")));
        names.extend((1..=3).map(|i| format!("integrator_{i}")));
        names.extend((1..=3).map(|i| format!("T_P{i}")));
        names
    }

    /// `θ_com,i` in the pointing angle's unit, `I_i` in that unit times seconds, `T_Pi` in
    /// the torque inputs' unit.
    fn signal_units(&self, plant: &Trajectory) -> Vec<String> {
        let angles = self.config.pointing_angles.map(|a| a.unit(plant));
        let torque = |i: usize| {
            let input = self.config.torques[i];
            plant.input_units.get(input).cloned().unwrap_or_default()
        };
        let mut units = angles.to_vec();
        units.extend(angles.iter().map(|a| {
            if a.is_empty() {
                "s".into()
            } else {
                format!("{a} s")
            }
        }));
        units.extend((0..3).map(torque));
        units
    }

    fn channel_limits(&self) -> Vec<Option<(f64, f64)>> {
        self.torque_limit
            .iter()
            .map(|s| Some((s.lower(), s.upper())))
            .collect()
    }

    fn reset(&mut self) {
        for axis in &mut self.axes {
            axis.reset();
        }
        self.started = false;
    }

    fn sample(&mut self, m: &Measurement<'_>, dt: f64, commands: &mut [f64], signals: &mut [f64]) {
        let hold = self.config.hold_first_sample && !self.started;
        self.started = true;
        let mut body = [0.0; 3];
        for (i, torque) in body.iter_mut().enumerate() {
            let command = self.config.commands[i].value(m.t);
            let error = if hold {
                0.0
            } else {
                command - self.config.pointing_angles[i].read(m)
            };
            let rate = self.config.body_rates[i].read(m);
            let step = self.axes[i].update(error, Some(rate), dt);
            *torque = step.output;
            if let Some(s) = signals.get_mut(i) {
                *s = command;
            }
            if let Some(s) = signals.get_mut(3 + i) {
                *s = step.integrator_state;
            }
            if let Some(s) = signals.get_mut(6 + i) {
                *s = step.output;
            }
        }
        let mut gimbal = [0.0; 3];
        self.conversion.apply(m.x, &body, &mut gimbal);
        for ((c, g), limit) in commands.iter_mut().zip(gimbal).zip(&self.torque_limit) {
            *c = limit.apply(g);
        }
    }
}
