//! The stiff integrator: RODAS, Hairer and Wanner's linearly implicit Rosenbrock method of order
//! 4 with an embedded order-3 error estimate — 6 stages, L-stable and stiffly accurate — with
//! step-size control and its order-3 continuous extension for dense output.
//!
//! Each step solves six linear systems with the one iteration matrix `I/(hγ) − J` (γ = 1/4),
//! `J = ∂f/∂x` at the start of the step: the model's exact Jacobian when it has one (see
//! [`JacobianSource`]), forward differences otherwise. Non-autonomous models are handled
//! exactly as the method prescribes, with `∂f/∂t` by a forward difference in time (one extra
//! right-hand side per step). No Newton iteration, hence no convergence failure: a step fails
//! only by a too-large error estimate, a non-finite value, or a singular iteration matrix, and
//! each of those shrinks the step until it succeeds or an error names the time and the state.
//!
//! # Discontinuities
//!
//! The step-size controller rejects steps across a jump in the right-hand side and recovers
//! after it (the step grows again by up to `max_factor` per accepted step): each sign change
//! of a sliding Coulomb friction rate, `sgn(rate)`, costs a few rejected steps. A friction that
//! *sticks* is another matter: with `sgn` the rate chatters about zero in steps of about
//! `atol` over the friction's acceleration, so the step count grows with the stick time until
//! the step budget stops the run ([`StiffFailure::TooManySteps`], naming the time and the
//! state). The intended route for Coulomb friction is the spec's smooth option
//! `tanh(rate/ε)`: a smooth, stiff right-hand side, which is what this method is for, and which
//! it crosses a stick phase with in a few steps. (Forward-difference Jacobians taken exactly at
//! a jump, such as `sgn` at a rate of exactly zero, see a spurious slope of the jump over the
//! increment; generated models give exact Jacobians, which leave non-differentiable terms
//! out.) Sampled inputs are handled by the simulation driver, which starts a new integration
//! at each sample instant.
//!
//! # Source
//!
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II: Stiff and
//! Differential-Algebraic Problems*, 2nd ed., Springer 1996: §IV.7 (Rosenbrock methods and
//! their implementation in the transformed variables used here) and §VI.4 (the construction
//! of RODAS). The coefficients (`METH = 1` of subroutine `ROCOE`), the step-size controller
//! with Gustafsson's predictive correction, the singular-matrix handling and the dense output
//! are those of Hairer's Fortran code `rodas.f` that accompanies the book.

use super::adaptive::{AdaptiveOptions, MethodSettings, cannot_advance, check_span, initial_step};
use super::jacobian::{Derivatives, JacobianSource, NonFiniteEntry};
use super::lu::Lu;
use super::stepper::{StepStats, Stepper, check_stop_time, step_fraction};
use super::system::{ClosedLoop, InputFn, check_state, check_state_length};
use crate::error::{SimError, StiffFailure};
use crate::model::Model;

/// γ, the diagonal of the method: the iteration matrix is `I/(hγ) − J`.
const GAMMA: f64 = 0.25;
/// Number of stages.
const STAGES: usize = 6;
/// Stage times `t + αᵢ·h`.
const ALPHA: [f64; STAGES] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];
/// `γᵢ = Σⱼ γᵢⱼ`: the weights of `h·∂f/∂t` in the stages.
const GAMMA_T: [f64; STAGES] = [0.25, -0.1043, 0.1035, -0.03620000000000023, 0.0, 0.0];
/// Stage states `x + Σⱼ aᵢⱼ·kⱼ` in the transformed variables `kⱼ`. Row 5 is row 4 with
/// `a₆₅ = 1`: stage 6 is at the embedded order-3 solution, and the order-4 solution is stage 6
/// plus `k₆`, so `k₆` is the error estimate (the method is stiffly accurate).
const A: [[f64; STAGES - 1]; STAGES] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0],
    [
        3.314825187068521,
        2.896124015972201,
        0.9986419139977817,
        0.0,
        0.0,
    ],
    [
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
        0.0,
    ],
    [
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
        1.0,
    ],
];
/// The coupling `Σⱼ (cᵢⱼ/h)·kⱼ` added to stage `i`'s right-hand side.
const C: [[f64; STAGES - 1]; STAGES] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0],
    [
        -0.1073529058151375,
        -9.594562251023355,
        -20.47028614809616,
        0.0,
        0.0,
    ],
    [
        7.496443313967647,
        -10.24680431464352,
        -33.99990352819905,
        11.7089089320616,
        0.0,
    ],
    [
        8.083246795921522,
        -7.981132988064893,
        -31.52159432874371,
        16.31930543123136,
        -6.058818238834054,
    ],
];
/// Dense output: `x(t_old + s·h) = (1−s)·x_old + s·(x_new + (1−s)·(d₁ + s·d₂))` with
/// `d₁ = Σⱼ D[0][j]·kⱼ` and `d₂ = Σⱼ D[1][j]·kⱼ` (order 3).
const D: [[f64; STAGES - 1]; 2] = [
    [
        10.12623508344586,
        -7.487995877610167,
        -34.80091861555747,
        -7.992771707568823,
        1.025137723295662,
    ],
    [
        -0.6762803392801253,
        6.087714651680015,
        16.43084320892478,
        24.76722511418386,
        -6.594389125716872,
    ],
];
/// Consecutive singular iteration matrices (halving the step each time) before giving up, as in
/// `rodas.f`.
const MAX_SINGULAR: usize = 5;

/// Tolerances, step-size bounds, controller settings and Jacobian source of [`Rosenbrock`].
///
/// The defaults are those of Hairer's `rodas.f`: safety 0.9, step ratio within [0.2, 6].
pub type RosenbrockOptions = AdaptiveOptions<RosenbrockSettings>;

/// The setting of [`Rosenbrock`] beyond those of every [`AdaptiveOptions`].
#[derive(Debug, Clone, PartialEq)]
pub struct RosenbrockSettings {
    /// Where `∂f/∂x` comes from.
    pub jacobian: JacobianSource,
}

impl MethodSettings for RosenbrockSettings {
    fn defaults() -> RosenbrockOptions {
        AdaptiveOptions {
            rtol: 1e-6,
            atol: 1e-9,
            max_step: f64::INFINITY,
            initial_step: None,
            t_end: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 6.0,
            method: Self {
                jacobian: JacobianSource::Model,
            },
        }
    }
}

impl RosenbrockOptions {
    /// With this source of `∂f/∂x`.
    pub fn with_jacobian(self, jacobian: JacobianSource) -> Self {
        Self {
            method: RosenbrockSettings { jacobian },
            ..self
        }
    }
}

/// A RODAS stepper with dense output, for stiff models.
///
/// A [`Stepper`]: [`step`](Stepper::step) takes one accepted step, never past the stop time
/// (`opts.t_end`, until [moved](Stepper::set_stop_time));
/// [`interpolate`](Stepper::interpolate) evaluates the order-3 continuous extension anywhere in
/// that step. All buffers are allocated in [`Rosenbrock::new`]; stepping allocates nothing (an
/// error's message does).
///
/// A trial step whose stages or new state are not finite is rejected and retried with a step
/// ten times shorter; only when the step can no longer shrink does the run stop with
/// [`SimError::NonFinite`]. A singular iteration matrix halves the step. Every other failure is
/// [`SimError::StiffStepFailed`], naming the time and the state: the step budget used up, the
/// step too small to advance time, the iteration matrix singular for five step sizes in a
/// row, or a non-finite Jacobian entry.
pub struct Rosenbrock<'a, M: Model + ?Sized> {
    system: ClosedLoop<'a, M>,
    opts: RosenbrockOptions,
    t: f64,
    x: Vec<f64>,
    /// The next step to try.
    h: f64,
    /// `f(t, x)` at the current point, when `f0_current`.
    f0: Vec<f64>,
    f0_current: bool,
    /// `∂f/∂x` and `∂f/∂t` at the current point, when `derivatives_current`.
    derivatives: Derivatives,
    derivatives_current: bool,
    lu: Lu,
    /// The transformed stage increments `k₁ … k₆`.
    k: [Vec<f64>; STAGES],
    stage: Vec<f64>,
    f_stage: Vec<f64>,
    x_new: Vec<f64>,
    /// The last accepted step: its start, start state and dense-output terms.
    t_old: f64,
    x_old: Vec<f64>,
    dense: [Vec<f64>; 2],
    /// Gustafsson's controller: the last accepted step and its error.
    h_acc: f64,
    err_acc: f64,
    last_rejected: bool,
    stats: StepStats,
}

/// What one step attempt found.
enum Attempt {
    /// The scaled error norm; ≤ 1 accepts.
    Error(f64),
    /// The iteration matrix has no pivot in this column.
    Singular(usize),
    /// A stage or the new state was not finite.
    NonFinite(SimError),
}

impl<'a, M: Model + ?Sized> Rosenbrock<'a, M> {
    /// A stepper at `(t0, x0)` for `model`, driven by `input`.
    ///
    /// Evaluates the right-hand side at `t0` and chooses the first step. Fails on invalid
    /// options, `opts.t_end < t0`, an `x0` of the wrong length, or a non-finite start.
    pub fn new(
        model: &'a M,
        t0: f64,
        x0: &[f64],
        input: &'a InputFn<'a>,
        opts: &RosenbrockOptions,
    ) -> Result<Self, SimError> {
        opts.validate()?;
        check_span(t0, opts.t_end)?;
        check_state_length(model, x0)?;
        check_state(model, t0, x0)?;
        let n = x0.len();
        let zeros = || vec![0.0; n];
        let mut stepper = Self {
            system: ClosedLoop::new(model, input),
            opts: opts.clone(),
            t: t0,
            x: x0.to_vec(),
            h: 0.0,
            f0: zeros(),
            f0_current: false,
            derivatives: Derivatives::new(n, opts.method.jacobian),
            derivatives_current: false,
            lu: Lu::new(n),
            k: std::array::from_fn(|_| zeros()),
            stage: zeros(),
            f_stage: zeros(),
            x_new: zeros(),
            t_old: t0,
            x_old: x0.to_vec(),
            dense: std::array::from_fn(|_| zeros()),
            h_acc: 0.0,
            err_acc: 0.01,
            last_rejected: false,
            stats: StepStats::default(),
        };
        stepper.system.eval(t0, &stepper.x, &mut stepper.f0)?;
        stepper.f0_current = true;
        stepper.h = match opts.initial_step {
            Some(h) => h,
            None if opts.t_end > t0 => stepper.initial_step()?,
            None => 0.0,
        };
        stepper.stats.rhs_evaluations = stepper.system.evaluations();
        Ok(stepper)
    }

    /// Whether the last `∂f/∂x` evaluated was the model's exact Jacobian (`false` before the
    /// first step, and when it came from finite differences).
    pub fn jacobian_is_exact(&self) -> bool {
        self.derivatives.evaluations() > 0 && self.derivatives.is_exact()
    }

    /// Makes `f`, `∂f/∂x` and `∂f/∂t` current at `(t, x)`.
    fn prepare(&mut self) -> Result<(), SimError> {
        if self.derivatives_current {
            return Ok(());
        }
        if !self.f0_current {
            self.system.eval(self.t, &self.x, &mut self.f0)?;
            self.f0_current = true;
        }
        self.derivatives
            .evaluate(&mut self.system, self.t, &self.x, &self.f0)?;
        self.stats.jacobian_evaluations = self.derivatives.evaluations();
        self.stats.rhs_evaluations = self.system.evaluations();
        if let Some(entry) = self.derivatives.non_finite_entry() {
            return Err(self.non_finite_jacobian(entry));
        }
        self.derivatives_current = true;
        Ok(())
    }

    /// Factors `I/(hγ) − J`, computes the six stages of a step of length `h` and leaves the
    /// new state in `x_new`; returns the scaled error norm of `k₆`.
    fn attempt(&mut self, h: f64) -> Attempt {
        let n = self.x.len();
        let diagonal = 1.0 / (h * GAMMA);
        let jac = self.derivatives.jacobian();
        let e = self.lu.matrix_mut();
        for (k, (e, j)) in e.iter_mut().zip(jac).enumerate() {
            *e = if k / n == k % n { diagonal - j } else { -j };
        }
        self.stats.factorizations += 1;
        if let Err(column) = self.lu.factor() {
            return Attempt::Singular(column);
        }
        match self.stages(h) {
            Ok(()) => Attempt::Error(self.error_norm()),
            Err(e) => Attempt::NonFinite(e),
        }
    }

    /// The stages: `(I/(hγ) − J)·kᵢ = f(t + αᵢh, x + Σⱼ aᵢⱼkⱼ) + Σⱼ (cᵢⱼ/h)·kⱼ + h·γᵢ·∂f/∂t`.
    fn stages(&mut self, h: f64) -> Result<(), SimError> {
        let f_t = self.derivatives.time_derivative();
        for i in 0..STAGES {
            let (done, rest) = self.k.split_at_mut(i);
            let ki = &mut rest[0];
            let f = if i == 0 {
                &self.f0
            } else {
                for (r, s) in self.stage.iter_mut().enumerate() {
                    *s = self.x[r] + done.iter().zip(&A[i]).map(|(kj, a)| a * kj[r]).sum::<f64>();
                }
                self.system
                    .eval(self.t + ALPHA[i] * h, &self.stage, &mut self.f_stage)?;
                &self.f_stage
            };
            let h_gamma_t = h * GAMMA_T[i];
            for (r, k) in ki.iter_mut().enumerate() {
                let coupling: f64 = done.iter().zip(&C[i]).map(|(kj, c)| c * kj[r]).sum();
                *k = f[r] + coupling / h + h_gamma_t * f_t[r];
            }
            self.lu.solve(ki);
        }
        // The order-4 solution: the last stage state (the order-3 solution) plus k₆.
        for ((x, s), k) in self.x_new.iter_mut().zip(&self.stage).zip(&self.k[5]) {
            *x = s + k;
        }
        check_state(self.system.model(), self.t + h, &self.x_new)
    }

    /// Hairer's norm of the error estimate `k₆`: the RMS over states scaled by
    /// `atol + rtol·max(|x|, |x_new|)`.
    fn error_norm(&self) -> f64 {
        let n = self.x.len();
        if n == 0 {
            return 0.0;
        }
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let sum: f64 = (0..n)
            .map(|i| {
                let scale = atol + rtol * self.x[i].abs().max(self.x_new[i].abs());
                (self.k[5][i] / scale).powi(2)
            })
            .sum();
        (sum / n as f64).sqrt()
    }

    /// Accepts the attempted step: stores the dense-output terms, moves to the new point.
    fn accept(&mut self, t_new: f64) {
        let [d1, d2] = &mut self.dense;
        for i in 0..self.x.len() {
            let (mut s1, mut s2) = (0.0, 0.0);
            for (j, kj) in self.k[..STAGES - 1].iter().enumerate() {
                s1 += D[0][j] * kj[i];
                s2 += D[1][j] * kj[i];
            }
            d1[i] = s1;
            d2[i] = s2;
        }
        std::mem::swap(&mut self.x_old, &mut self.x);
        std::mem::swap(&mut self.x, &mut self.x_new);
        self.t_old = self.t;
        self.t = t_new;
        self.f0_current = false;
        self.derivatives_current = false;
        self.last_rejected = false;
        self.stats.accepted += 1;
    }

    fn reject(&mut self, h_next: f64) {
        self.h = h_next;
        self.last_rejected = true;
        self.stats.rejected += 1;
    }

    /// [`SimError::StiffStepFailed`] at the current point.
    fn failure(&self, step: f64, reason: StiffFailure) -> SimError {
        let model = self.system.model();
        let state = self
            .x
            .iter()
            .enumerate()
            .map(|(i, v)| format!("{} = {v}", model.state_name(i)))
            .collect::<Vec<_>>()
            .join(", ");
        SimError::StiffStepFailed {
            time: self.t,
            step,
            reason,
            state,
        }
    }

    fn non_finite_jacobian(&self, entry: NonFiniteEntry) -> SimError {
        let model = self.system.model();
        let column = match entry.column {
            Some(j) => model.state_name(j).to_string(),
            None => "t".to_string(),
        };
        let reason = StiffFailure::NonFiniteJacobian {
            row: model.state_name(entry.row).to_string(),
            column,
            value: entry.value,
        };
        self.failure(self.h, reason)
    }

    /// Hairer's `hinit` for a method of order 4.
    fn initial_step(&mut self) -> Result<f64, SimError> {
        let point = (self.t, &self.x[..], &self.f0[..]);
        let scratch = (&mut self.stage[..], &mut self.f_stage[..]);
        initial_step(&mut self.system, point, scratch, &self.opts, 4.0)
    }
}

impl<M: Model + ?Sized> Stepper for Rosenbrock<'_, M> {
    fn step(&mut self) -> Result<(), SimError> {
        let t_end = self.opts.t_end;
        if self.is_finished() {
            return Err(SimError::Finished { t_end });
        }
        self.prepare()?;
        let mut singular = 0;
        loop {
            if self.stats.accepted + self.stats.rejected >= self.opts.max_steps {
                let max_steps = self.opts.max_steps;
                return Err(self.failure(self.h, StiffFailure::TooManySteps { max_steps }));
            }
            let mut h = self.h.min(self.opts.max_step);
            let last = self.t + 1.01 * h >= t_end;
            if last {
                h = t_end - self.t;
            }
            if cannot_advance(self.t, h) {
                return Err(self.failure(h, StiffFailure::StepSizeTooSmall));
            }
            let t_new = if last { t_end } else { self.t + h };
            let attempt = self.attempt(h);
            self.stats.rhs_evaluations = self.system.evaluations();
            let err = match attempt {
                Attempt::Error(err) => err,
                Attempt::Singular(column) => {
                    singular += 1;
                    if singular >= MAX_SINGULAR {
                        let column = self.system.model().state_name(column).to_string();
                        let reason = StiffFailure::SingularMatrix {
                            column,
                            attempts: singular,
                        };
                        return Err(self.failure(h, reason));
                    }
                    self.reject(0.5 * h);
                    continue;
                }
                Attempt::NonFinite(e) if cannot_advance(self.t, 0.1 * h) => return Err(e),
                Attempt::NonFinite(_) => {
                    self.reject(0.1 * h);
                    continue;
                }
            };
            let o = &self.opts;
            let (fac_min, fac_max) = (1.0 / o.max_factor, 1.0 / o.min_factor);
            // The divisor of the step: err^(1/4) for an error of order 4 (in h) estimated.
            let mut fac = (err.powf(0.25) / o.safety).clamp(fac_min, fac_max);
            if err > 1.0 {
                self.reject(h / fac);
                continue;
            }
            if self.stats.accepted > 0 {
                // Gustafsson's predictive controller, as in rodas.f.
                let fac_gus = (self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / o.safety;
                fac = fac.max(fac_gus.clamp(fac_min, fac_max));
            }
            self.h_acc = h;
            self.err_acc = err.max(0.01);
            let mut h_next = h / fac;
            if self.last_rejected {
                h_next = h_next.min(h);
            }
            self.accept(t_new);
            self.h = h_next;
            return Ok(());
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn x(&self) -> &[f64] {
        &self.x
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), SimError> {
        let Some(s) = step_fraction(t, self.last_step(), out, self.x.len())? else {
            out.copy_from_slice(&self.x);
            return Ok(());
        };
        let s1 = 1.0 - s;
        let [d1, d2] = &self.dense;
        for (i, o) in out.iter_mut().enumerate() {
            *o = s1 * self.x_old[i] + s * (self.x[i] + s1 * (d1[i] + s * d2[i]));
        }
        Ok(())
    }

    fn next_step_size(&self) -> f64 {
        self.h
    }

    fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.t)
    }

    fn stop_time(&self) -> f64 {
        self.opts.t_end
    }

    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SimError> {
        check_stop_time(self.t, t_stop)?;
        self.opts.t_end = t_stop;
        if self.h == 0.0 && t_stop > self.t {
            // started at its stop time without a first step: choose one now
            self.h = self.initial_step()?;
            self.stats.rhs_evaluations = self.system.evaluations();
        }
        Ok(())
    }

    fn stats(&self) -> StepStats {
        self.stats
    }
}
