//! Transmission zeros of one channel `ẋ = A x + b u`, `y = c x + d u`: the finite `s` where the
//! Rosenbrock matrix `[[sI − A, −b], [c, d]]` loses rank, i.e. the zeros of
//! `c adj(sI − A) b + d det(sI − A)`.
//!
//! nalgebra has no QZ, so the pencil is reduced by hand:
//! * `d ≠ 0`: the zeros are the eigenvalues of `A − b c / d`;
//! * `d = 0`: with the relative degree `r` (the first `k` with `c Aᵏ⁻¹ b ≠ 0`, relative to
//!   `‖c‖ ‖A‖ᵏ⁻¹ ‖b‖`), the zeros are the eigenvalues of the zero dynamics: `P A` with
//!   `P = I − b (c Aʳ⁻¹ b)⁻¹ c Aʳ⁻¹`, restricted to its invariant subspace
//!   `ker [c; c A; …; c Aʳ⁻¹]` (an orthonormal basis of it from an SVD). There are `n − r`.
//!
//! A channel whose `c Aᵏ b` all vanish has no input-output path and no zeros to speak of: an
//! error.

use super::poles::eigenvalues;
use super::{AnalysisError, Siso};
use nalgebra::{Complex, DMatrix, RowDVector};

/// The relative size below which `c Aᵏ⁻¹ b` counts as zero.
pub const DEGREE_TOLERANCE: f64 = 1e-10;

/// The finite transmission zeros of `sys`, sorted by real part.
pub fn zeros(sys: &Siso) -> Result<Vec<Complex<f64>>, AnalysisError> {
    let n = sys.a.nrows();
    let scale_d = sys.c.norm() * sys.b.norm();
    if sys.d != 0.0 && sys.d.abs() > DEGREE_TOLERANCE * scale_d {
        let m = &sys.a - (&sys.b * &sys.c) / sys.d;
        return Ok(eigenvalues(&m));
    }
    let a_norm = sys.a.norm();
    let mut rows: Vec<RowDVector<f64>> = Vec::new();
    let mut row = sys.c.clone();
    for k in 0..n {
        let markov = (&row * &sys.b)[0];
        let scale = scale_d * a_norm.powi(k as i32);
        if markov.abs() > DEGREE_TOLERANCE * scale {
            let p = DMatrix::identity(n, n) - (&sys.b * &row) / markov;
            let pa = p * &sys.a;
            let o = DMatrix::from_fn(rows.len() + 1, n, |i, j| {
                if i < rows.len() { rows[i][j] } else { row[j] }
            });
            let basis = null_space(&o);
            let reduced = basis.transpose() * pa * &basis;
            return Ok(eigenvalues(&reduced));
        }
        rows.push(row.clone());
        row = &row * &sys.a;
    }
    Err(AnalysisError::Argument(
        "the input does not reach the output (every Markov parameter c Aᵏ b is zero): the \
         channel has no transfer function to take zeros of"
            .into(),
    ))
}

/// An orthonormal basis (columns) of the null space of the full-row-rank `o`.
fn null_space(o: &DMatrix<f64>) -> DMatrix<f64> {
    let (r, n) = o.shape();
    // The SVD of oᵀ (n × r, n ≥ r) with the full U: its last n − r columns span ker o.
    let t = o.transpose();
    let square = DMatrix::from_fn(n, n, |i, j| if j < r { t[(i, j)] } else { 0.0 });
    let svd = square.svd(true, false);
    let u = svd.u.expect("the SVD was asked for U");
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&p, &q| svd.singular_values[q].total_cmp(&svd.singular_values[p]));
    DMatrix::from_fn(n, n - r, |i, j| u[(i, order[r + j])])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    #[test]
    fn the_zeros_of_a_known_transfer_function_are_found() {
        // Controllable canonical form of (s + 2)(s + 3) / ((s + 1)(s + 4)(s + 5)):
        // denominator s³ + 10 s² + 29 s + 20, numerator s² + 5 s + 6.
        let sys = Siso {
            a: DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -20.0, -29.0, -10.0]),
            b: DVector::from_row_slice(&[0.0, 0.0, 1.0]),
            c: RowDVector::from_row_slice(&[6.0, 5.0, 1.0]),
            d: 0.0,
        };
        let z = zeros(&sys).unwrap();
        assert_eq!(z.len(), 2);
        assert!((z[0] - Complex::new(-3.0, 0.0)).norm() < 1e-12, "{z:?}");
        assert!((z[1] - Complex::new(-2.0, 0.0)).norm() < 1e-12, "{z:?}");
        // With d = 1: zeros of (s+2)(s+3) + (s+1)(s+4)(s+5) = s³ + 11 s² + 34 s + 26.
        let sys = Siso { d: 1.0, ..sys };
        let z = zeros(&sys).unwrap();
        for s in z {
            let p = s * s * s + s * s * 11.0 + s * 34.0 + 26.0;
            assert!(p.norm() < 1e-10, "{s}");
        }
    }

    #[test]
    fn a_channel_without_a_path_is_an_error() {
        let sys = Siso {
            a: DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
            b: DVector::from_row_slice(&[1.0, 0.0]),
            c: RowDVector::from_row_slice(&[0.0, 1.0]),
            d: 0.0,
        };
        assert!(zeros(&sys).is_err());
    }
}
