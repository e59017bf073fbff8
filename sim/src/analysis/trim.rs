//! Trim: an equilibrium `f(t, x, u) = 0` of a [`Model`], as Simulink's `findop`/`trim` find
//! one, with chosen states and inputs free and the others held at their given values.
//!
//! Every equation is a state derivative, so `f = 0` asks for every rate state's derivative
//! (an acceleration) *and* every angle's derivative (the rate itself) to vanish: a trimmed
//! point is at rest in the model's coordinates. The unknowns are the free states and inputs;
//! the equations are all `n` derivatives, so the system may be non-square.
//!
//! The method is Gauss–Newton on the exact Jacobians `[∂f/∂x, ∂f/∂u]` restricted to the free
//! columns, each step the minimum-norm least-squares solution by SVD (so an unknown no
//! equation depends on, like a free wheel's angle, stays where it started), damped by
//! backtracking on `‖f‖`; when no Gauss–Newton step decreases `‖f‖`, Levenberg–Marquardt steps
//! with growing damping are tried. It stops at an equilibrium (`max |fᵢ| ≤ tolerance`) or when
//! nothing decreases `‖f‖` any more: then there is no equilibrium near the start, and
//! [`TrimFailure`] holds the best point and its residual.

use gimbalgen_runtime::Model;
use nalgebra::{DMatrix, DVector};

/// What is free, where to start, and when to stop.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimProblem {
    /// The time of the operating point (s).
    pub t: f64,
    /// The starting state; fixed states keep their values.
    pub x: Vec<f64>,
    /// The starting input; fixed inputs keep their values.
    pub u: Vec<f64>,
    /// Which states are free (one flag a state).
    pub free_states: Vec<bool>,
    /// Which inputs are free (one flag an input).
    pub free_inputs: Vec<bool>,
    /// The equilibrium test: every `|fᵢ|` at most this (in each derivative's unit).
    pub tolerance: f64,
    /// The most Newton iterations.
    pub max_iterations: usize,
}

impl TrimProblem {
    /// The default problem at `(x, u)`: every state free, every input fixed, tolerance
    /// 1e-10, 100 iterations.
    pub fn new(t: f64, x: Vec<f64>, u: Vec<f64>) -> Self {
        TrimProblem {
            t,
            free_states: vec![true; x.len()],
            free_inputs: vec![false; u.len()],
            x,
            u,
            tolerance: 1e-10,
            max_iterations: 100,
        }
    }
}

/// A point found by the search (an equilibrium, or the best one when there is none).
#[derive(Debug, Clone, PartialEq)]
pub struct TrimPoint {
    /// The state.
    pub x: Vec<f64>,
    /// The input.
    pub u: Vec<f64>,
    /// `f(t, x, u)` there.
    pub residual: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
}

impl TrimPoint {
    /// The Euclidean norm of the residual.
    pub fn residual_norm(&self) -> f64 {
        self.residual.iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}

/// Why trim found no equilibrium.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimFailure {
    /// The search stopped with a residual above the tolerance.
    #[error(
        "no equilibrium: the residual norm stays {} after {} iterations",
        best.residual_norm(), best.iterations
    )]
    NoEquilibrium {
        /// The point of smallest residual.
        best: TrimPoint,
        /// The indices of the equations `|fᵢ| >` tolerance there.
        nonzero: Vec<usize>,
    },
    /// The model has no exact Jacobians, or the problem does not fit it.
    #[error("{0}")]
    Unusable(String),
}

/// Finds an equilibrium of `model` for `problem`.
pub fn trim(model: &dyn Model, problem: &TrimProblem) -> Result<TrimPoint, TrimFailure> {
    let (n, m) = (model.n_states(), model.n_inputs());
    let p = problem;
    if p.x.len() != n || p.u.len() != m || p.free_states.len() != n || p.free_inputs.len() != m {
        return Err(TrimFailure::Unusable(format!(
            "the trim problem has {} states and {} inputs, the model {n} and {m}",
            p.x.len(),
            p.u.len()
        )));
    }
    let columns: Vec<usize> = (0..n + m)
        .filter(|&j| {
            if j < n {
                p.free_states[j]
            } else {
                p.free_inputs[j - n]
            }
        })
        .collect();
    let residual = |x: &[f64], u: &[f64]| {
        let mut f = vec![0.0; n];
        model.rhs(p.t, x, u, &mut f);
        f
    };
    let norm = |f: &[f64]| {
        let s = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        if s.is_finite() { s } else { f64::INFINITY }
    };
    let (mut x, mut u) = (p.x.clone(), p.u.clone());
    let mut f = residual(&x, &u);
    let mut iterations = 0;
    let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * m]);
    while iterations < p.max_iterations && !f.iter().all(|v| v.abs() <= p.tolerance) {
        if columns.is_empty() {
            break;
        }
        if !model.jacobians(p.t, &x, &u, &mut a, &mut b) {
            return Err(TrimFailure::Unusable(format!(
                "model `{}` has no exact Jacobians to trim with",
                model.name()
            )));
        }
        let j = DMatrix::from_fn(n, columns.len(), |i, k| {
            let c = columns[k];
            if c < n {
                a[i * n + c]
            } else {
                b[i * m + c - n]
            }
        });
        let r = DVector::from_column_slice(&f);
        let current = norm(&f);
        let step_at = |delta: &DVector<f64>, scale: f64| {
            let (mut x1, mut u1) = (x.clone(), u.clone());
            for (k, &c) in columns.iter().enumerate() {
                if c < n {
                    x1[c] += scale * delta[k];
                } else {
                    u1[c - n] += scale * delta[k];
                }
            }
            let f1 = residual(&x1, &u1);
            (x1, u1, f1)
        };
        let mut accepted = None;
        if let Some(delta) = gauss_newton(&j, &r) {
            let mut scale = 1.0;
            for _ in 0..30 {
                let (x1, u1, f1) = step_at(&delta, scale);
                if norm(&f1) < current {
                    accepted = Some((x1, u1, f1));
                    break;
                }
                scale *= 0.5;
            }
        }
        if accepted.is_none() {
            let jtj = j.transpose() * &j;
            let g = j.transpose() * &r;
            let base = jtj.norm().max(f64::MIN_POSITIVE);
            let mut mu = 1e-8 * base;
            while mu < 1e8 * base && accepted.is_none() {
                let damped = &jtj + DMatrix::identity(columns.len(), columns.len()) * mu;
                if let Some(delta) = damped.lu().solve(&(-&g)) {
                    let (x1, u1, f1) = step_at(&delta, 1.0);
                    if norm(&f1) < current {
                        accepted = Some((x1, u1, f1));
                    }
                }
                mu *= 10.0;
            }
        }
        iterations += 1;
        match accepted {
            Some((x1, u1, f1)) => (x, u, f) = (x1, u1, f1),
            None => break,
        }
    }
    let point = TrimPoint {
        x,
        u,
        residual: f,
        iterations,
    };
    let nonzero: Vec<usize> = (0..n)
        .filter(|&i| point.residual[i].abs() > p.tolerance || point.residual[i].is_nan())
        .collect();
    if nonzero.is_empty() {
        Ok(point)
    } else {
        Err(TrimFailure::NoEquilibrium {
            best: point,
            nonzero,
        })
    }
}

/// The minimum-norm least-squares solution `δ` of `J δ = −r`, by SVD with singular values
/// below `1e-12 σ_max` dropped.
fn gauss_newton(j: &DMatrix<f64>, r: &DVector<f64>) -> Option<DVector<f64>> {
    let svd = j.clone().svd(true, true);
    let cut = 1e-12 * svd.singular_values.max();
    let delta = svd.solve(&(-r), cut).ok()?;
    delta.iter().all(|v| v.is_finite()).then_some(delta)
}
