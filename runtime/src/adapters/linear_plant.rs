//! [`LinearPlant`]: a model's linearization at an operating point `(x₀, u₀)` as a [`Model`],
//!
//! ```text
//! ẋ = f₀ + (A + Σₖ (u_k − u₀ₖ) Nₖ)(x − x₀) + B (u − u₀)
//! y = y₀ + C (x − x₀) + D (u − u₀)
//! ```
//!
//! with optional *scheduled inputs* `k` whose value scales their own matrix `Nₖ = ∂A/∂u_k` —
//! the balloon report's time-varying `A`, whose columns 9, 10, 12 and 13 carry the vertical
//! balloon acceleration `a_B(LS1)` as `W + m a_B(LS1)` terms (the listing refills them in `FCN`
//! at every call).
//!
//! [`LinearPlant::linearize`] builds one from the model's exact Jacobians
//! ([`Model::jacobians`], [`Model::output_jacobians`]). `Nₖ` is the difference of two exact
//! Jacobians a unit of `u_k` apart, which is exact when `A` is affine in `u_k` (as it is for a
//! base acceleration, which enters the equations like gravity); a third Jacobian checks that,
//! and the build fails if `A` is not affine in the input.

use crate::model::Model;

/// Why a linear plant could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearPlantError {
    /// The model cannot be built from the parameter values given.
    #[error(transparent)]
    Params(#[from] crate::ParamError),
    /// A vector or matrix has the wrong size.
    #[error("the linear plant's `{what}` has {got} entries but needs {expected}")]
    Size {
        /// Which one.
        what: &'static str,
        /// Entries needed.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The operating point or a Jacobian entry is not finite.
    #[error(
        "the linearization is not finite at the operating point: `{what}` is {value}; choose \
         another operating point or check the parameters"
    )]
    NonFinite {
        /// Which entry.
        what: String,
        /// Its value.
        value: f64,
    },
    /// The model has no exact Jacobians to linearize with.
    #[error("model `{model}` has no exact Jacobians to linearize with; generate its linearization")]
    NoJacobians {
        /// The model's name.
        model: String,
    },
    /// A scheduled input is not an input of the model.
    #[error("scheduled input {index} does not exist: the model has {n_inputs} inputs")]
    UnknownInput {
        /// The index given.
        index: usize,
        /// The model's number of inputs.
        n_inputs: usize,
    },
    /// `A` is not affine in a scheduled input, so it cannot enter as `(u_k − u₀ₖ) Nₖ`.
    #[error(
        "A is not affine in input `{input}` (entry ({row}, {col}) is off by {mismatch:e}); \
         linearize at the input's value instead of scheduling it"
    )]
    NotAffine {
        /// The input's name.
        input: String,
        /// Row of the worst entry.
        row: usize,
        /// Column of the worst entry.
        col: usize,
        /// How far `A(u₀ − e_k)` is from `A − Nₖ`.
        mismatch: f64,
    },
}

/// A linearized model; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPlant {
    name: String,
    state_names: Vec<String>,
    input_names: Vec<String>,
    output_names: Vec<String>,
    /// The model's state, input and output units, so that plots and CSV files keep them.
    units: [Vec<String>; 3],
    x0: Vec<f64>,
    u0: Vec<f64>,
    f0: Vec<f64>,
    y0: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    scheduled: Vec<(usize, Vec<f64>)>,
}

impl LinearPlant {
    /// The linearization of `model` at `(x0, u0)` (time `t = 0`) from its exact Jacobians
    /// ([`Model::jacobians`] gives `A`, `B`; [`Model::output_jacobians`] gives `C`, `D`), with
    /// the inputs `scheduled` entering `A` as the module docs say. Its name is the model's with
    /// `_linear` appended. Fails with [`LinearPlantError::NoJacobians`] when the model has
    /// none.
    pub fn linearize<M: Model + ?Sized>(
        model: &M,
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<Self, LinearPlantError> {
        let (n, m, p) = (model.n_states(), model.n_inputs(), model.n_outputs());
        check_len("x0", x0, n)?;
        check_len("u0", u0, m)?;
        check_finite("x0", x0)?;
        check_finite("u0", u0)?;
        let mut f0 = vec![0.0; n];
        model.rhs(0.0, x0, u0, &mut f0);
        let mut y0 = vec![0.0; p];
        model.outputs(0.0, x0, u0, &mut y0);
        let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * m]);
        let (mut c, mut d) = (vec![0.0; p * n], vec![0.0; p * m]);
        let exact = model.jacobians(0.0, x0, u0, &mut a, &mut b)
            && model.output_jacobians(0.0, x0, u0, &mut c, &mut d);
        if !exact {
            let model = model.name().to_string();
            return Err(LinearPlantError::NoJacobians { model });
        }
        for (what, v) in [("f(x0, u0)", &f0), ("h(x0, u0)", &y0), ("A", &a), ("B", &b)] {
            check_finite(what, v)?;
        }
        check_finite("C", &c)?;
        check_finite("D", &d)?;
        let mut plant = Self {
            name: format!("{}_linear", model.name()),
            state_names: (0..n).map(|i| model.state_name(i).to_string()).collect(),
            input_names: (0..m).map(|i| model.input_name(i).to_string()).collect(),
            output_names: (0..p).map(|i| model.output_name(i).to_string()).collect(),
            units: [
                (0..n).map(|i| model.state_unit(i).to_string()).collect(),
                (0..m).map(|i| model.input_unit(i).to_string()).collect(),
                (0..p).map(|i| model.output_unit(i).to_string()).collect(),
            ],
            x0: x0.to_vec(),
            u0: u0.to_vec(),
            f0,
            y0,
            a,
            b,
            c,
            d,
            scheduled: Vec::new(),
        };
        for &k in scheduled {
            let nk = plant.schedule_matrix(model, k)?;
            plant.scheduled.push((k, nk));
        }
        Ok(plant)
    }

    /// `Nₖ = A(u₀ + e_k) − A(u₀)`, checked against `A(u₀ − e_k)`.
    fn schedule_matrix<M: Model + ?Sized>(
        &self,
        model: &M,
        k: usize,
    ) -> Result<Vec<f64>, LinearPlantError> {
        let (n, m) = (self.x0.len(), self.u0.len());
        if k >= m {
            return Err(LinearPlantError::UnknownInput {
                index: k,
                n_inputs: m,
            });
        }
        let jac_at = |delta: f64| {
            let mut u = self.u0.clone();
            u[k] += delta;
            let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * m]);
            model.jacobians(0.0, &self.x0, &u, &mut a, &mut b);
            a
        };
        let (plus, minus) = (jac_at(1.0), jac_at(-1.0));
        let nk: Vec<f64> = plus.iter().zip(&self.a).map(|(p, a)| p - a).collect();
        check_finite("N (scheduled A)", &nk)?;
        let scale = self.a.iter().chain(&nk).fold(0.0f64, |s, v| s.max(v.abs()));
        let (mut worst, mut at) = (0.0f64, 0);
        for (i, ((mi, ai), ni)) in minus.iter().zip(&self.a).zip(&nk).enumerate() {
            let off = (mi - (ai - ni)).abs();
            if off > worst {
                (worst, at) = (off, i);
            }
        }
        if worst > 1e-9 * scale.max(f64::MIN_POSITIVE) {
            return Err(LinearPlantError::NotAffine {
                input: self.input_names[k].clone(),
                row: at / n,
                col: at % n,
                mismatch: worst,
            });
        }
        Ok(nk)
    }

    /// `A` (row-major, `n × n`).
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// `B` (row-major, `n × m`).
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// The scheduled inputs and their `Nₖ` (row-major, `n × n`).
    pub fn scheduled(&self) -> &[(usize, Vec<f64>)] {
        &self.scheduled
    }
}

impl Model for LinearPlant {
    fn name(&self) -> &str {
        &self.name
    }
    fn n_states(&self) -> usize {
        self.x0.len()
    }
    fn n_inputs(&self) -> usize {
        self.u0.len()
    }
    fn n_outputs(&self) -> usize {
        self.y0.len()
    }
    fn state_name(&self, i: usize) -> &str {
        &self.state_names[i]
    }
    fn input_name(&self, i: usize) -> &str {
        &self.input_names[i]
    }
    fn output_name(&self, i: usize) -> &str {
        &self.output_names[i]
    }
    fn state_unit(&self, i: usize) -> &str {
        &self.units[0][i]
    }
    fn input_unit(&self, i: usize) -> &str {
        &self.units[1][i]
    }
    fn output_unit(&self, i: usize) -> &str {
        &self.units[2][i]
    }

    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        let (n, m) = (self.x0.len(), self.u0.len());
        for (r, xd) in xdot.iter_mut().enumerate().take(n) {
            let arow = &self.a[r * n..(r + 1) * n];
            let brow = &self.b[r * m..(r + 1) * m];
            let mut sum = self.f0[r];
            for ((aij, xj), x0j) in arow.iter().zip(x).zip(&self.x0) {
                sum += aij * (xj - x0j);
            }
            for ((bij, uj), u0j) in brow.iter().zip(u).zip(&self.u0) {
                sum += bij * (uj - u0j);
            }
            for (k, nk) in &self.scheduled {
                let du = u[*k] - self.u0[*k];
                if du != 0.0 {
                    let nrow = &nk[r * n..(r + 1) * n];
                    let dot: f64 = nrow
                        .iter()
                        .zip(x)
                        .zip(&self.x0)
                        .map(|((nij, xj), x0j)| nij * (xj - x0j))
                        .sum();
                    sum += du * dot;
                }
            }
            *xd = sum;
        }
    }

    fn outputs(&self, _t: f64, x: &[f64], u: &[f64], y: &mut [f64]) {
        let (n, m) = (self.x0.len(), self.u0.len());
        for (r, yr) in y.iter_mut().enumerate().take(self.y0.len()) {
            let crow = &self.c[r * n..(r + 1) * n];
            let drow = &self.d[r * m..(r + 1) * m];
            let mut sum = self.y0[r];
            for ((cij, xj), x0j) in crow.iter().zip(x).zip(&self.x0) {
                sum += cij * (xj - x0j);
            }
            for ((dij, uj), u0j) in drow.iter().zip(u).zip(&self.u0) {
                sum += dij * (uj - u0j);
            }
            *yr = sum;
        }
    }

    /// `A + Σₖ (u_k − u₀ₖ) Nₖ`, exactly.
    fn jacobian(&self, _t: f64, _x: &[f64], u: &[f64], a: &mut [f64]) -> bool {
        a.copy_from_slice(&self.a);
        for (k, nk) in &self.scheduled {
            let du = u[*k] - self.u0[*k];
            for (ai, ni) in a.iter_mut().zip(nk) {
                *ai += du * ni;
            }
        }
        true
    }

    /// A linearization has no energy function: NaN.
    fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
        f64::NAN
    }

    fn initial_state(&self) -> Vec<f64> {
        self.x0.clone()
    }
}

fn check_len(what: &'static str, v: &[f64], expected: usize) -> Result<(), LinearPlantError> {
    if v.len() == expected {
        Ok(())
    } else {
        Err(LinearPlantError::Size {
            what,
            expected,
            got: v.len(),
        })
    }
}

fn check_finite(what: &str, v: &[f64]) -> Result<(), LinearPlantError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(LinearPlantError::NonFinite {
            what: format!("{what}[{i}]"),
            value: v[i],
        }),
        None => Ok(()),
    }
}
