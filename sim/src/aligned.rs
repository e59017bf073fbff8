//! The sample-aligned integration of a sampled run ([`IntervalMethod::Rk4Aligned`]): each
//! sample interval `[t_k, t_{k+1})` is cut into the same fixed number of classical RK4 steps,
//! so every step ends on the grid, no step straddles a jump of the held commands, and nothing
//! is allocated or adapted per interval — 4 right-hand-side evaluations per step.
//!
//! The step count is chosen once for the run: by the user (`steps_per_sample`) or from the
//! plant's fastest linearized mode ([`steps_for_fastest_mode`]): enough steps that
//! `|λ|max·h ≤ 0.25`, where RK4's error on a mode `e^{λh}` is about `|λh|⁵/120 ≈ 8e-6` of its
//! amplitude per step and the step is far inside RK4's stability region (`|λh| ≤ 2.78`). There
//! is no error estimate: its accuracy is stated by the tests against Dormand–Prince at
//! rtol 1e-12 (the balloon's 15 s step on the nonlinear plant at one step per 0.05 s sample:
//! the pointing angles within 1e-6 of their range, the torques within 1e-5).
//!
//! [`IntervalMethod::Rk4Aligned`]: crate::IntervalMethod::Rk4Aligned

use crate::analysis::poles::eigenvalues;
use gimbalgen_runtime::integrate::InputFn;
use gimbalgen_runtime::{LANES, Model, ModelLanes, SimError};
use nalgebra::DMatrix;

/// Most RK4 steps per sample interval a run may ask for.
pub const MAX_STEPS_PER_SAMPLE: usize = 1_000_000;

/// The largest `|λ|·h` [`steps_for_fastest_mode`] allows.
const MODE_STEP: f64 = 0.25;

/// The fixed-step RK4 propagation over one sample interval, with its scratch vectors.
pub(crate) struct AlignedRk4 {
    steps: usize,
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    u: Vec<f64>,
    /// Right-hand-side evaluations so far.
    pub(crate) evaluations: usize,
}

impl AlignedRk4 {
    /// `steps` RK4 steps per interval of a plant with `n` states and `m` inputs.
    pub(crate) fn new(steps: usize, n: usize, m: usize) -> Self {
        Self {
            steps,
            k: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            u: vec![0.0; m],
            evaluations: 0,
        }
    }

    /// The steps per interval.
    pub(crate) fn steps(&self) -> usize {
        self.steps
    }

    /// Carries `x` from `a` to `b` in place with the inputs `input`. Fails with
    /// [`SimError::NonFinite`] naming the first state that is not finite at `b`.
    pub(crate) fn advance<M: Model + ?Sized>(
        &mut self,
        plant: &M,
        (a, b): (f64, f64),
        x: &mut [f64],
        input: &InputFn<'_>,
    ) -> Result<(), SimError> {
        let h = (b - a) / self.steps as f64;
        let Self { k, stage, u, .. } = self;
        let [k1, k2, k3, k4] = k;
        for s in 0..self.steps {
            // the last step ends exactly on b, whatever the rounding of a + s·h
            let t = a + s as f64 * h;
            let t_half = t + 0.5 * h;
            let t_end = if s + 1 == self.steps { b } else { t + h };
            eval(plant, input, t, x, u, k1);
            axpy(stage, x, 0.5 * h, k1);
            eval(plant, input, t_half, stage, u, k2);
            axpy(stage, x, 0.5 * h, k2);
            eval(plant, input, t_half, stage, u, k3);
            axpy(stage, x, h, k3);
            eval(plant, input, t_end, stage, u, k4);
            let sixth = h / 6.0;
            for i in 0..x.len() {
                x[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        self.evaluations += 4 * self.steps;
        crate::sampled::finite_state(plant, b, x)
    }
}

/// [`AlignedRk4`] for [`LANES`] plants of one family stepped together: their right-hand sides
/// in one batched call ([`ModelLanes::rhs_lanes`]), each lane's inputs its own, every lane doing
/// the arithmetic of its own [`AlignedRk4::advance`].
pub(crate) struct AlignedRk4Lanes {
    steps: usize,
    x: Vec<[f64; LANES]>,
    k: [Vec<[f64; LANES]>; 4],
    stage: Vec<[f64; LANES]>,
    u: Vec<[f64; LANES]>,
    /// One lane's state and inputs, for its input function.
    lane_x: Vec<f64>,
    lane_u: Vec<f64>,
}

/// Lane `l`'s inputs at `(t, x)` into `u`.
pub(crate) type LaneInputs<'a> = dyn Fn(usize, f64, &[f64], &mut [f64]) + 'a;

impl AlignedRk4Lanes {
    /// `steps` RK4 steps per interval of plants with `n` states and `m` inputs.
    pub(crate) fn new(steps: usize, n: usize, m: usize) -> Self {
        let rows = |n: usize| vec![[0.0; LANES]; n];
        Self {
            steps,
            x: rows(n),
            k: std::array::from_fn(|_| rows(n)),
            stage: rows(n),
            u: rows(m),
            lane_x: vec![0.0; n],
            lane_u: vec![0.0; m],
        }
    }

    /// The steps per interval.
    pub(crate) fn steps(&self) -> usize {
        self.steps
    }

    /// Carries each lane's state `xs[l]` from `a` to `b` in place, lane `l`'s inputs by
    /// `input(l, …)`.
    pub(crate) fn advance(
        &mut self,
        plant: &dyn ModelLanes,
        (a, b): (f64, f64),
        xs: &mut [Vec<f64>; LANES],
        input: &LaneInputs<'_>,
    ) {
        let h = (b - a) / self.steps as f64;
        for (i, row) in self.x.iter_mut().enumerate() {
            *row = std::array::from_fn(|l| xs[l][i]);
        }
        let Self {
            k,
            stage,
            x,
            u,
            lane_x,
            lane_u,
            ..
        } = self;
        let [k1, k2, k3, k4] = k;
        let mut eval = |t: f64, x: &[[f64; LANES]], dx: &mut [[f64; LANES]]| {
            for l in 0..LANES {
                lane_x.iter_mut().zip(x).for_each(|(v, r)| *v = r[l]);
                input(l, t, lane_x, lane_u);
                u.iter_mut().zip(lane_u.iter()).for_each(|(r, v)| r[l] = *v);
            }
            plant.rhs_lanes(t, x, u, dx);
        };
        for s in 0..self.steps {
            // the last step ends exactly on b, whatever the rounding of a + s·h
            let t = a + s as f64 * h;
            let t_half = t + 0.5 * h;
            let t_end = if s + 1 == self.steps { b } else { t + h };
            eval(t, x, k1);
            axpy_lanes(stage, x, 0.5 * h, k1);
            eval(t_half, stage, k2);
            axpy_lanes(stage, x, 0.5 * h, k2);
            eval(t_half, stage, k3);
            axpy_lanes(stage, x, h, k3);
            eval(t_end, stage, k4);
            let sixth = h / 6.0;
            for i in 0..x.len() {
                let (a, b, c, d) = (k1[i], k2[i], k3[i], k4[i]);
                x[i] =
                    std::array::from_fn(|l| x[i][l] + sixth * (a[l] + 2.0 * (b[l] + c[l]) + d[l]));
            }
        }
        for (l, lane) in xs.iter_mut().enumerate() {
            lane.iter_mut().zip(&*x).for_each(|(v, r)| *v = r[l]);
        }
    }
}

/// `out = x + c·k`, lane by lane.
fn axpy_lanes(out: &mut [[f64; LANES]], x: &[[f64; LANES]], c: f64, k: &[[f64; LANES]]) {
    for ((o, x), k) in out.iter_mut().zip(x).zip(k) {
        *o = std::array::from_fn(|l| x[l] + c * k[l]);
    }
}

/// `dx = f(t, x, input(t, x))`.
fn eval<M: Model + ?Sized>(
    plant: &M,
    input: &InputFn<'_>,
    t: f64,
    x: &[f64],
    u: &mut [f64],
    dx: &mut [f64],
) {
    input(t, x, u);
    plant.rhs(t, x, u, dx);
}

/// `out = x + c·k`.
fn axpy(out: &mut [f64], x: &[f64], c: f64, k: &[f64]) {
    for ((o, x), k) in out.iter_mut().zip(x).zip(k) {
        *o = x + c * k;
    }
}

/// The RK4 steps per sample of `sample_time` for the Jacobian `a` (row-major, `n × n`): the
/// fewest with `|λ|max·h ≤ 0.25` (at least one). `None` when `a` has a non-finite entry or the
/// count would pass [`MAX_STEPS_PER_SAMPLE`].
pub fn steps_for_fastest_mode(a: &[f64], n: usize, sample_time: f64) -> Option<usize> {
    if a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let fastest = eigenvalues(&DMatrix::from_row_slice(n, n, a))
        .iter()
        .fold(0.0f64, |r, l| r.max(l.norm()));
    let steps = (fastest * sample_time / MODE_STEP).ceil().max(1.0);
    (steps <= MAX_STEPS_PER_SAMPLE as f64).then_some(steps as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_count_keeps_the_fastest_mode_within_a_quarter_radian_per_step() {
        // a 10 rad/s oscillator and a −40 1/s pole: |λ|max = 40, T = 0.05 → 40·0.05/0.25 = 8
        let a = [0.0, 1.0, 0.0, -100.0, 0.0, 0.0, 0.0, 0.0, -40.0];
        assert_eq!(steps_for_fastest_mode(&a, 3, 0.05), Some(8));
        // slow plants take one step per sample; a plant at rest none the less
        assert_eq!(steps_for_fastest_mode(&[-1.0], 1, 0.05), Some(1));
        assert_eq!(steps_for_fastest_mode(&[0.0], 1, 0.05), Some(1));
        assert_eq!(steps_for_fastest_mode(&[f64::NAN], 1, 0.05), None);
        assert_eq!(steps_for_fastest_mode(&[-1e12], 1, 1.0), None);
    }
}
