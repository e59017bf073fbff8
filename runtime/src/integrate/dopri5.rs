//! The adaptive Dormand–Prince 5(4) method, as in Hairer's DOPRI5: the 7-stage FSAL tableau,
//! Hairer's error norm and PI step-size controller, his initial step selection (`hinit`), and
//! the order-4 continuous extension (`contd5`) for dense output within the last step.
//!
//! Reference: E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4–II.6, and the DOPRI5 code that accompanies it.

use super::adaptive::{AdaptiveOptions, MethodSettings, cannot_advance, check_span, initial_step};
use super::stepper::{StepStats, Stepper, check_stop_time, step_fraction};
use super::system::{ClosedLoop, InputFn, check_state, check_state_length};
use crate::error::{SimError, invalid_option};
use crate::model::Model;

// The Dormand–Prince tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error estimate: the 5th-order weights minus the embedded 4th-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output of order 4 (Shampine's coefficients, as in Hairer's `contd5`).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Tolerances, step-size bounds and controller settings of [`Dopri5`].
///
/// The defaults are Hairer's: safety 0.9, step ratio within [0.2, 10], PI coefficient
/// β = 0.04.
pub type Dopri5Options = AdaptiveOptions<Dopri5Settings>;

/// The setting of [`Dopri5`] beyond those of every [`AdaptiveOptions`].
#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5Settings {
    /// PI-controller coefficient β in [0, 0.2]; 0 gives the standard (I) controller.
    pub beta: f64,
}

impl MethodSettings for Dopri5Settings {
    fn defaults() -> Dopri5Options {
        AdaptiveOptions {
            rtol: 1e-8,
            atol: 1e-10,
            max_step: f64::INFINITY,
            initial_step: None,
            t_end: f64::INFINITY,
            max_steps: 1_000_000,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            method: Self { beta: 0.04 },
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        if !(0.0..=0.2).contains(&self.beta) {
            return invalid_option("beta", self.beta, "must be in [0, 0.2], typically 0.04");
        }
        Ok(())
    }
}

/// An adaptive Dormand–Prince 5(4) stepper with dense output.
///
/// A [`Stepper`]: [`step`](Stepper::step) takes one accepted step, never past the stop time
/// (`opts.t_end`, until [moved](Stepper::set_stop_time));
/// [`interpolate`](Stepper::interpolate) evaluates the order-4 continuous extension anywhere in
/// that step. All buffers are allocated in [`Dopri5::new`]; stepping allocates nothing.
///
/// A step fails when the step budget is used up, when the step becomes too small to advance
/// time, or on a non-finite value: a trial step whose stages or new state are not finite is
/// rejected and retried with a step ten times shorter, since a too-long trial step can leave
/// the model's domain; only when the step can no longer shrink does the run stop with
/// [`SimError::NonFinite`].
pub struct Dopri5<'a, M: Model + ?Sized> {
    system: ClosedLoop<'a, M>,
    opts: Dopri5Options,
    t: f64,
    x: Vec<f64>,
    /// The next step to try.
    h: f64,
    /// `k[0]` is `f(t, x)` at the current point (first same as last); `k[1..7]` the stages.
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    x_new: Vec<f64>,
    /// Start of the last accepted step, and its dense-output coefficients.
    t_old: f64,
    rcont: [Vec<f64>; 5],
    fac_old: f64,
    last_rejected: bool,
    stats: StepStats,
}

/// What one step attempt found.
enum Attempt {
    /// The scaled error norm; ≤ 1 accepts.
    Error(f64),
    /// A stage or the new state was not finite.
    NonFinite(SimError),
}

impl<'a, M: Model + ?Sized> Dopri5<'a, M> {
    /// A stepper at `(t0, x0)` for `model`, driven by `input`.
    ///
    /// Evaluates the right-hand side at `t0` and chooses the first step. Fails on invalid
    /// options, `opts.t_end < t0`, an `x0` of the wrong length, or a non-finite start.
    pub fn new(
        model: &'a M,
        t0: f64,
        x0: &[f64],
        input: &'a InputFn<'a>,
        opts: &Dopri5Options,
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
            k: std::array::from_fn(|_| zeros()),
            stage: zeros(),
            x_new: zeros(),
            t_old: t0,
            rcont: std::array::from_fn(|_| zeros()),
            fac_old: 1e-4,
            last_rejected: false,
            stats: StepStats::default(),
        };
        stepper.system.eval(t0, &stepper.x, &mut stepper.k[0])?;
        stepper.h = match opts.initial_step {
            Some(h) => h,
            None if opts.t_end > t0 => stepper.initial_step()?,
            None => 0.0,
        };
        stepper.stats.rhs_evaluations = stepper.system.evaluations();
        Ok(stepper)
    }

    /// Computes the stages of a step of length `h` ending at `t_new`, leaving the new state in
    /// `x_new` and `f(t_new, x_new)` in `k[6]`; returns the scaled error norm.
    fn attempt(&mut self, h: f64, t_new: f64) -> Attempt {
        match self.stages(h, t_new) {
            Ok(()) => Attempt::Error(self.error_norm(h)),
            Err(e) => Attempt::NonFinite(e),
        }
    }

    fn stages(&mut self, h: f64, t_new: f64) -> Result<(), SimError> {
        let t = self.t;
        let x = &self.x;
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        combine(&mut self.stage, x, h, &[(A21, k1)]);
        self.system.eval(t + C2 * h, &self.stage, k2)?;
        combine(&mut self.stage, x, h, &[(A31, k1), (A32, k2)]);
        self.system.eval(t + C3 * h, &self.stage, k3)?;
        combine(&mut self.stage, x, h, &[(A41, k1), (A42, k2), (A43, k3)]);
        self.system.eval(t + C4 * h, &self.stage, k4)?;
        combine(
            &mut self.stage,
            x,
            h,
            &[(A51, k1), (A52, k2), (A53, k3), (A54, k4)],
        );
        self.system.eval(t + C5 * h, &self.stage, k5)?;
        combine(
            &mut self.stage,
            x,
            h,
            &[(A61, k1), (A62, k2), (A63, k3), (A64, k4), (A65, k5)],
        );
        self.system.eval(t_new, &self.stage, k6)?;
        combine(
            &mut self.x_new,
            x,
            h,
            &[(A71, k1), (A73, k3), (A74, k4), (A75, k5), (A76, k6)],
        );
        self.system.eval(t_new, &self.x_new, k7)
    }

    /// Hairer's norm: the RMS over states of the error estimate scaled by
    /// `atol + rtol·max(|x|, |x_new|)`.
    fn error_norm(&self, h: f64) -> f64 {
        let n = self.x.len();
        if n == 0 {
            return 0.0;
        }
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let mut sum = 0.0;
        for i in 0..n {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let scale = atol + rtol * self.x[i].abs().max(self.x_new[i].abs());
            sum += (e / scale) * (e / scale);
        }
        (sum / n as f64).sqrt()
    }

    /// Accepts the attempted step: stores the dense-output coefficients, moves to the new point.
    fn accept(&mut self, h: f64, t_new: f64) {
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let [r1, r2, r3, r4, r5] = &mut self.rcont;
        for i in 0..self.x.len() {
            let diff = self.x_new[i] - self.x[i];
            let bspl = h * k1[i] - diff;
            r1[i] = self.x[i];
            r2[i] = diff;
            r3[i] = bspl;
            r4[i] = diff - h * k7[i] - bspl;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        std::mem::swap(&mut self.x, &mut self.x_new);
        self.k.swap(0, 6);
        self.t_old = self.t;
        self.t = t_new;
        self.last_rejected = false;
        self.stats.accepted += 1;
    }

    fn reject(&mut self, h_next: f64) {
        self.h = h_next;
        self.last_rejected = true;
        self.stats.rejected += 1;
    }

    /// Hairer's `hinit` for a method of order 5.
    fn initial_step(&mut self) -> Result<f64, SimError> {
        let [f0, f1, ..] = &mut self.k;
        let point = (self.t, &self.x[..], &f0[..]);
        let scratch = (&mut self.stage[..], &mut f1[..]);
        initial_step(&mut self.system, point, scratch, &self.opts, 5.0)
    }
}

impl<M: Model + ?Sized> Stepper for Dopri5<'_, M> {
    fn step(&mut self) -> Result<(), SimError> {
        let t_end = self.opts.t_end;
        if self.is_finished() {
            return Err(SimError::Finished { t_end });
        }
        loop {
            if self.stats.accepted + self.stats.rejected >= self.opts.max_steps {
                return Err(SimError::TooManySteps {
                    max_steps: self.opts.max_steps,
                    time: self.t,
                });
            }
            let mut h = self.h.min(self.opts.max_step);
            let last = self.t + 1.01 * h >= t_end;
            if last {
                h = t_end - self.t;
            }
            if cannot_advance(self.t, h) {
                return Err(SimError::StepSizeTooSmall {
                    time: self.t,
                    step: h,
                });
            }
            let t_new = if last { t_end } else { self.t + h };
            let attempt = self.attempt(h, t_new);
            self.stats.rhs_evaluations = self.system.evaluations();
            let err = match attempt {
                Attempt::Error(err) => err,
                Attempt::NonFinite(e) if cannot_advance(self.t, 0.1 * h) => return Err(e),
                Attempt::NonFinite(_) => {
                    self.reject(0.1 * h);
                    continue;
                }
            };
            let o = &self.opts;
            let expo1 = 0.2 - 0.75 * o.method.beta;
            let fac11 = err.powf(expo1);
            if err <= 1.0 {
                // PI control (Hairer's LUND stabilization), bounded by the step-ratio limits.
                let fac = (fac11 / self.fac_old.powf(o.method.beta) / o.safety)
                    .clamp(1.0 / o.max_factor, 1.0 / o.min_factor);
                let mut h_next = h / fac;
                if self.last_rejected {
                    h_next = h_next.min(h);
                }
                self.fac_old = err.max(1e-4);
                self.accept(h, t_new);
                self.h = h_next;
                return Ok(());
            }
            let shrink = (fac11 / o.safety).min(1.0 / o.min_factor);
            self.reject(h / shrink);
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn x(&self) -> &[f64] {
        &self.x
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), SimError> {
        let Some(theta) = step_fraction(t, self.last_step(), out, self.x.len())? else {
            out.copy_from_slice(&self.x);
            return Ok(());
        };
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.rcont;
        for (i, o) in out.iter_mut().enumerate() {
            *o = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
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

/// `out = x + h · Σ aⱼ·kⱼ`.
fn combine(out: &mut [f64], x: &[f64], h: f64, terms: &[(f64, &Vec<f64>)]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut sum = 0.0;
        for (a, k) in terms {
            sum += a * k[i];
        }
        *o = x[i] + h * sum;
    }
}
