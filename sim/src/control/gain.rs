//! [`Gain`]: a matrix gain `out = G(x) · v`, optionally affine in plant states,
//! `G(x) = G₀ + Σⱼ x[sⱼ] Gⱼ` — the report's conversion of body-axis torque commands to gimbal
//! torques (Appendix A), whose entries carry the fine elevation and roll angles.

use super::ControlError;

/// A `rows × cols` matrix gain, constant or affine in some plant states.
#[derive(Debug, Clone, PartialEq)]
pub struct Gain {
    rows: usize,
    cols: usize,
    /// `G₀`, row-major.
    constant: Vec<f64>,
    /// `(state index, Gⱼ row-major)`.
    state_terms: Vec<(usize, Vec<f64>)>,
}

impl Gain {
    /// The constant gain `matrix` (a list of equally long, finite rows; at least one row).
    pub fn new(matrix: &[Vec<f64>]) -> Result<Self, ControlError> {
        let rows = matrix.len();
        let cols = matrix.first().map_or(0, Vec::len);
        if rows == 0 || cols == 0 {
            return Err(ControlError::Length {
                what: "gain matrix",
                expected: 1,
                got: 0,
            });
        }
        let constant = flatten(matrix, rows, cols)?;
        Ok(Self {
            rows,
            cols,
            constant,
            state_terms: Vec::new(),
        })
    }

    /// Adds `x[state] · matrix` to the gain (`matrix` of the same shape).
    pub fn with_state_term(
        mut self,
        state: usize,
        matrix: &[Vec<f64>],
    ) -> Result<Self, ControlError> {
        if matrix.len() != self.rows {
            return Err(ControlError::Length {
                what: "state-dependent gain term (rows)",
                expected: self.rows,
                got: matrix.len(),
            });
        }
        let term = flatten(matrix, self.rows, self.cols)?;
        self.state_terms.push((state, term));
        Ok(self)
    }

    /// Number of outputs (rows).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of inputs (columns).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Writes `out = G(x) · v`. `v` has `cols` entries and `out` `rows`; a state index beyond
    /// `x` reads as NaN.
    pub fn apply(&self, x: &[f64], v: &[f64], out: &mut [f64]) {
        for (r, o) in out.iter_mut().enumerate().take(self.rows) {
            let row = &self.constant[r * self.cols..(r + 1) * self.cols];
            let mut sum: f64 = row.iter().zip(v).map(|(g, vi)| g * vi).sum();
            for (state, term) in &self.state_terms {
                let xs = x.get(*state).copied().unwrap_or(f64::NAN);
                let row = &term[r * self.cols..(r + 1) * self.cols];
                let dot: f64 = row.iter().zip(v).map(|(g, vi)| g * vi).sum();
                if dot != 0.0 {
                    sum += xs * dot;
                }
            }
            *o = sum;
        }
    }
}

/// The rows of `matrix` as one row-major vector; fails on a ragged or non-finite matrix.
fn flatten(matrix: &[Vec<f64>], rows: usize, cols: usize) -> Result<Vec<f64>, ControlError> {
    let mut flat = Vec::with_capacity(rows * cols);
    for row in matrix {
        if row.len() != cols {
            return Err(ControlError::Length {
                what: "gain matrix row",
                expected: cols,
                got: row.len(),
            });
        }
        if let Some(&bad) = row.iter().find(|v| !v.is_finite()) {
            return Err(ControlError::InvalidParameter {
                block: "gain",
                parameter: "matrix entry",
                value: bad,
                reason: "every entry must be a finite number".into(),
            });
        }
        flat.extend_from_slice(row);
    }
    Ok(flat)
}
