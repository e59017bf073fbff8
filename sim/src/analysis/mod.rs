//! Trim and linear analysis of a model: the equilibrium search ([`trim`](mod@trim)) on a
//! runtime [`Model`](gimbalgen_runtime::Model), and, on a linearization `ẋ = A x + B u`,
//! `y = C x + D u` held as a [`LinearSystem`], one algorithm a module: poles with damping and
//! dominant states ([`poles`]), controllability and observability ([`controllability`]),
//! frequency responses ([`frequency`]), gain and phase margins ([`margins`]), transmission
//! zeros of one channel ([`zeros`]), the matrix exponential ([`expm`]) and the step and impulse
//! responses it gives exactly ([`time_response`]); with the feature `plot`, the Bode plot
//! ([`bode_plot`]).

#[cfg(feature = "plot")]
pub mod bode_plot;
pub mod controllability;
pub mod expm;
pub mod frequency;
pub mod margins;
pub mod poles;
pub mod time_response;
pub mod trim;
pub mod zeros;

use nalgebra::{DMatrix, DVector, RowDVector};

/// A named signal of a linear system: its name and unit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Signal {
    /// The name.
    pub name: String,
    /// The unit (may be empty).
    pub unit: String,
}

/// A linear time-invariant system `ẋ = A x + B u`, `y = C x + D u` with named states, inputs
/// and outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// `n × n`.
    pub a: DMatrix<f64>,
    /// `n × m`.
    pub b: DMatrix<f64>,
    /// `p × n`.
    pub c: DMatrix<f64>,
    /// `p × m`.
    pub d: DMatrix<f64>,
    /// The `n` states.
    pub states: Vec<Signal>,
    /// The `m` inputs.
    pub inputs: Vec<Signal>,
    /// The `p` outputs.
    pub outputs: Vec<Signal>,
}

/// Why a linear analysis could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The matrices' sizes do not fit together.
    #[error("the matrices do not fit: {0}")]
    Shape(String),
    /// A number that must be finite is not (a matrix entry, a frequency, a time step).
    #[error("{0}")]
    NotFinite(String),
    /// An argument is out of its range (an empty grid, a non-positive step).
    #[error("{0}")]
    Argument(String),
}

impl LinearSystem {
    /// A system from row-major rows of `A`, `B`, `C`, `D` and the names and units; fails when
    /// the shapes disagree or an entry is not finite.
    pub fn from_rows(
        a: &[Vec<f64>],
        b: &[Vec<f64>],
        c: &[Vec<f64>],
        d: &[Vec<f64>],
        states: Vec<Signal>,
        inputs: Vec<Signal>,
        outputs: Vec<Signal>,
    ) -> Result<Self, AnalysisError> {
        let (n, m, p) = (states.len(), inputs.len(), outputs.len());
        let matrix = |name: &str, rows: &[Vec<f64>], r: usize, k: usize| {
            if rows.len() != r || rows.iter().any(|row| row.len() != k) {
                return Err(AnalysisError::Shape(format!("{name} must be {r}×{k}")));
            }
            if rows.iter().flatten().any(|v| !v.is_finite()) {
                return Err(AnalysisError::NotFinite(format!(
                    "{name} has a non-finite entry"
                )));
            }
            Ok(DMatrix::from_fn(r, k, |i, j| rows[i][j]))
        };
        Ok(LinearSystem {
            a: matrix("A", a, n, n)?,
            b: matrix("B", b, n, m)?,
            c: matrix("C", c, p, n)?,
            d: matrix("D", d, p, m)?,
            states,
            inputs,
            outputs,
        })
    }

    /// The number of states.
    pub fn n_states(&self) -> usize {
        self.states.len()
    }

    /// The single-input single-output channel from input `input` to `output`, where `output`
    /// is an output or, past the outputs, a state (`Channel::State`).
    pub fn siso(&self, input: usize, output: Channel) -> Siso {
        let (c, d) = match output {
            Channel::Output(k) => (self.c.row(k).into_owned(), self.d[(k, input)]),
            Channel::State(k) => {
                let mut c = RowDVector::zeros(self.n_states());
                c[k] = 1.0;
                (c, 0.0)
            }
        };
        Siso {
            a: self.a.clone(),
            b: self.b.column(input).into_owned(),
            c,
            d,
        }
    }
}

/// What a channel measures: an output of the system or one of its states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Output `k` (row `k` of `C`, `D`).
    Output(usize),
    /// State `k` (`y = x_k`).
    State(usize),
}

/// One input-to-output channel `ẋ = A x + b u`, `y = c x + d u`.
#[derive(Debug, Clone, PartialEq)]
pub struct Siso {
    /// `n × n`.
    pub a: DMatrix<f64>,
    /// The input column.
    pub b: DVector<f64>,
    /// The output row.
    pub c: RowDVector<f64>,
    /// The feedthrough.
    pub d: f64,
}
