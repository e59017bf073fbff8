//! The classical fixed-step fourth-order Runge–Kutta method.

use super::system::{ClosedLoop, InputFn, check_start_time, check_state, check_state_length};
use crate::error::SimError;
use crate::model::Model;

/// A classical RK4 stepper: the caller chooses every step's end time.
///
/// Its global error is O(h⁴): halving the step divides it by 16. The stage buffers are
/// allocated once, in [`Rk4::new`]; stepping allocates nothing.
pub struct Rk4<'a, M: Model + ?Sized> {
    system: ClosedLoop<'a, M>,
    t: f64,
    x: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
    steps: usize,
}

impl<'a, M: Model + ?Sized> Rk4<'a, M> {
    /// A stepper at `(t0, x0)` for `model`, driven by `input`.
    ///
    /// Fails if `t0` is not finite, or `x0` has the wrong length or a non-finite entry.
    pub fn new(
        model: &'a M,
        t0: f64,
        x0: &[f64],
        input: &'a InputFn<'a>,
    ) -> Result<Self, SimError> {
        check_start_time(t0)?;
        check_state_length(model, x0)?;
        check_state(model, t0, x0)?;
        let n = x0.len();
        Ok(Self {
            system: ClosedLoop::new(model, input),
            t: t0,
            x: x0.to_vec(),
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            stage: vec![0.0; n],
            steps: 0,
        })
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Number of steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Number of right-hand-side evaluations (four per step).
    pub fn rhs_evaluations(&self) -> usize {
        self.system.evaluations()
    }

    /// One RK4 step from the current time to `t_next`, which then is the current time exactly.
    ///
    /// Fails if `t_next` is not a finite time after the current one, or if an input, a
    /// derivative or the new state is not finite; the stepper then stays where it was.
    pub fn step_to(&mut self, t_next: f64) -> Result<(), SimError> {
        let t = self.t;
        if !(t_next.is_finite() && t_next > t) {
            return Err(SimError::InvalidOption {
                option: "t_next",
                value: t_next.to_string(),
                reason: format!("the step must end at a finite time after t = {t} s"),
            });
        }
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
        self.t = t_next;
        self.steps += 1;
        Ok(())
    }
}

/// `out = x + a * k`.
fn axpy(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, xi), ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}
