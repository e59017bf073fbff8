//! The classical fixed-step fourth-order Runge–Kutta method, with its free continuous extension
//! for dense output.

use super::stepper::{StepStats, Stepper, check_stop_time, step_fraction};
use super::system::{ClosedLoop, InputFn, check_start_time, check_state, check_state_length};
use crate::error::{SimError, invalid_option};
use crate::model::Model;

/// A classical RK4 stepper with a fixed step.
///
/// [`step`](Stepper::step) takes the step given to [`Rk4::new`], shortened so that equal steps
/// of at most that length, from where the stop time was set (or the last
/// [`step_to`](Rk4::step_to), which lets the caller choose a step's end time), land on the
/// stop time (none until [`set_stop_time`](Stepper::set_stop_time)). Its global error is
/// O(h⁴): halving the step divides it by 16.
///
/// Dense output is the method's free continuous extension (Hairer, Nørsett, Wanner, *Solving
/// Ordinary Differential Equations I*, §II.6): the cubic Hermite interpolant through the step's
/// end states with the slopes `k₁ = f(t, x)` at the start and the last stage `k₄` (which
/// differs from `f` at the new state by O(h³)) at the end. It is of order 3 — within a step
/// its error is O(h⁴) — and costs no evaluation. The stage buffers are allocated once, in
/// [`Rk4::new`]; stepping allocates nothing.
pub struct Rk4<'a, M: Model + ?Sized> {
    system: ClosedLoop<'a, M>,
    t: f64,
    x: Vec<f64>,
    step: f64,
    t_stop: f64,
    /// Where the equal steps to the stop time start, and how many of them are taken.
    from: f64,
    taken: usize,
    /// Start of the last step; `t` when there is none (before the first, after a failure).
    t_old: f64,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    /// The stage states during a step; after it, the state at its start.
    stage: Vec<f64>,
    steps: usize,
}

impl<'a, M: Model + ?Sized> Rk4<'a, M> {
    /// A stepper at `(t0, x0)` for `model`, driven by `input`, with steps of `step` seconds.
    ///
    /// Fails if `t0` is not finite, `step` is not positive and finite, or `x0` has the wrong
    /// length or a non-finite entry.
    pub fn new(
        model: &'a M,
        t0: f64,
        x0: &[f64],
        input: &'a InputFn<'a>,
        step: f64,
    ) -> Result<Self, SimError> {
        check_start_time(t0)?;
        if !(step.is_finite() && step > 0.0) {
            return invalid_option(
                "step",
                step,
                "the RK4 step must be a positive number of seconds",
            );
        }
        check_state_length(model, x0)?;
        check_state(model, t0, x0)?;
        let n = x0.len();
        Ok(Self {
            system: ClosedLoop::new(model, input),
            t: t0,
            x: x0.to_vec(),
            step,
            t_stop: f64::INFINITY,
            from: t0,
            taken: 0,
            t_old: t0,
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            stage: vec![0.0; n],
            steps: 0,
        })
    }

    /// One RK4 step from the current time to `t_next`, which then is the current time exactly.
    ///
    /// Fails if `t_next` is not a finite time after the current one and not after the stop
    /// time, or if an input, a derivative or the new state is not finite; the stepper then
    /// stays where it was, with no last step to interpolate in.
    pub fn step_to(&mut self, t_next: f64) -> Result<(), SimError> {
        self.take(t_next)?;
        self.from = t_next;
        self.taken = 0;
        Ok(())
    }

    /// A step to `t_next`, as [`step_to`](Self::step_to) describes.
    fn take(&mut self, t_next: f64) -> Result<(), SimError> {
        let t = self.t;
        if !(t_next.is_finite() && t_next > t && t_next <= self.t_stop) {
            return invalid_option(
                "t_next",
                t_next,
                format!(
                    "the step must end at a finite time after t = {t} s, not after the stop \
                     time {} s",
                    self.t_stop
                ),
            );
        }
        let stepped = self.advance(t_next);
        if stepped.is_err() {
            self.t_old = t;
        }
        stepped
    }

    fn advance(&mut self, t_next: f64) -> Result<(), SimError> {
        let t = self.t;
        let h = t_next - t;
        let half = 0.5 * h;
        let t_mid = t + half;

        self.system.eval(t, &self.x, &mut self.k1)?;
        axpy(&mut self.stage, &self.x, half, &self.k1);
        self.system.eval(t_mid, &self.stage, &mut self.k2)?;
        axpy(&mut self.stage, &self.x, half, &self.k2);
        self.system.eval(t_mid, &self.stage, &mut self.k3)?;
        axpy(&mut self.stage, &self.x, h, &self.k3);
        self.system.eval(t_next, &self.stage, &mut self.k4)?;

        let sixth = h / 6.0;
        for (i, s) in self.stage.iter_mut().enumerate() {
            *s = self.x[i] + sixth * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        check_state(self.system.model(), t_next, &self.stage)?;
        std::mem::swap(&mut self.x, &mut self.stage);
        self.t_old = t;
        self.t = t_next;
        self.steps += 1;
        Ok(())
    }
}

impl<M: Model + ?Sized> Stepper for Rk4<'_, M> {
    fn step(&mut self) -> Result<(), SimError> {
        if self.is_finished() {
            return Err(SimError::Finished { t_end: self.t_stop });
        }
        // Equal steps of at most `step`, up to rounding of the count and of the span (large t).
        let span = self.t_stop - self.from;
        let slack = 4.0 * f64::EPSILON * self.t_stop.abs().max(self.from.abs()) / self.step;
        let n = (span / self.step - slack.clamp(1e-9, 0.5)).ceil().max(1.0);
        let i = (self.taken + 1) as f64;
        let t_next = if i >= n {
            self.t_stop
        } else if span.is_finite() {
            self.from + span * (i / n)
        } else {
            self.t + self.step
        };
        self.take(t_next)?;
        self.taken += 1;
        Ok(())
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
        // The weights of k₁, k₂ = k₃ and k₄ at θ = s; at s = 1 they are RK4's 1/6, 1/3, 1/6.
        let s2 = s * s;
        let s3 = s2 * s;
        let b1 = s - 1.5 * s2 + 2.0 / 3.0 * s3;
        let b23 = s2 - 2.0 / 3.0 * s3;
        let b4 = 2.0 / 3.0 * s3 - 0.5 * s2;
        let h = self.t - self.t_old;
        for (i, o) in out.iter_mut().enumerate() {
            let slope = b1 * self.k1[i] + b23 * (self.k2[i] + self.k3[i]) + b4 * self.k4[i];
            *o = self.stage[i] + h * slope;
        }
        Ok(())
    }

    fn next_step_size(&self) -> f64 {
        self.step
    }

    fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.t)
    }

    fn stop_time(&self) -> f64 {
        self.t_stop
    }

    fn set_stop_time(&mut self, t_stop: f64) -> Result<(), SimError> {
        check_stop_time(self.t, t_stop)?;
        if t_stop != self.t_stop {
            (self.t_stop, self.from, self.taken) = (t_stop, self.t, 0);
        }
        Ok(())
    }

    fn stats(&self) -> StepStats {
        StepStats {
            accepted: self.steps,
            rhs_evaluations: self.system.evaluations(),
            ..StepStats::default()
        }
    }
}

/// `out = x + a * k`.
fn axpy(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, xi), ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}
