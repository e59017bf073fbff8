//! Transmission zeros of one channel `ẋ = A x + b u`, `y = c x + d u`: the finite `s` where the
//! Rosenbrock matrix `[[sI − A, −b], [c, d]]` loses rank, i.e. the zeros of
//! `c adj(sI − A) b + d det(sI − A)`.
//!
//! nalgebra has no QZ, so the pencil is deflated by orthogonal steps (the single-input case
//! of Emami-Naeini and Van Dooren, "Computation of zeros of linear multivariable systems",
//! Automatica 18, 1982), never by powers of `A`, which a stiff model makes meaningless:
//! * `d ≠ 0`: the zeros are the eigenvalues of `A − b c / d`;
//! * `d = 0`: a Householder reflection `H` maps `b` onto the last coordinate, `β e_n`; in those
//!   coordinates `A = [[A₁₁, a₁₂], [a₂₁, a₂₂]]`, `c = [c₁, c₂]`. If `c₂ ≠ 0` (relative to
//!   `‖c‖`, [`TOLERANCE`]), the output pins `x₂ = −c₁ x₁ / c₂` and the zeros are the eigenvalues
//!   of `A₁₁ − a₁₂ c₁ / c₂`. If `c₂ = 0`, `u` reaches `y` only through `x₂`, which it sets
//!   freely: the zeros are those of the smaller system `(A₁₁, a₁₂, c₁, 0)`, deflated again.
//!
//! A channel where the input never reaches the output (`c₁` or `a₁₂` vanishes first) has no
//! transfer function to take zeros of: an error.

use super::poles::eigenvalues;
use super::{AnalysisError, Siso};
use nalgebra::{Complex, DMatrix, DVector};

/// The relative size below which an entry counts as zero.
pub const TOLERANCE: f64 = 1e-12;

/// The finite transmission zeros of `sys`, sorted by real part.
pub fn zeros(sys: &Siso) -> Result<Vec<Complex<f64>>, AnalysisError> {
    let scale_d = sys.c.norm() * sys.b.norm();
    if sys.d != 0.0 && sys.d.abs() > TOLERANCE * scale_d {
        let m = &sys.a - (&sys.b * &sys.c) / sys.d;
        return Ok(eigenvalues(&m));
    }
    let c_scale = sys.c.norm();
    let a_scale = sys.a.norm().max(f64::MIN_POSITIVE);
    let no_path = || {
        AnalysisError::Argument(
            "the input does not reach the output (the deflated input or output vanishes): the \
             channel has no transfer function to take zeros of"
                .into(),
        )
    };
    let (mut a, mut b, mut c) = (sys.a.clone(), sys.b.clone(), sys.c.clone());
    let mut b_scale = b.norm();
    loop {
        let n = a.nrows();
        if n == 0 || b.norm() <= TOLERANCE * b_scale || c.norm() <= TOLERANCE * c_scale {
            return Err(no_path());
        }
        let h = householder_to_last(&b);
        let a2 = &h * &a * &h;
        let c2 = &c * &h;
        let k = n - 1;
        let a11 = a2.view((0, 0), (k, k)).into_owned();
        let a12 = a2.view((0, k), (k, 1)).column(0).into_owned();
        let c1 = c2.columns(0, k).into_owned();
        let c_last = c2[k];
        if c_last.abs() > TOLERANCE * c_scale {
            return Ok(eigenvalues(&(a11 - &a12 * &c1 / c_last)));
        }
        if k == 0 {
            return Err(no_path());
        }
        (a, b, c) = (a11, a12, c1);
        b_scale = a_scale;
    }
}

/// The symmetric orthogonal reflection `H = I − 2 v vᵀ / vᵀv` with `H b = ±‖b‖ e_n`.
fn householder_to_last(b: &DVector<f64>) -> DMatrix<f64> {
    let n = b.len();
    let norm = b.norm();
    let mut v = b.clone();
    // The sign that avoids cancellation.
    v[n - 1] += if b[n - 1] >= 0.0 { norm } else { -norm };
    let vv = v.dot(&v);
    let mut h = DMatrix::identity(n, n);
    if vv > 0.0 {
        h -= &v * v.transpose() * (2.0 / vv);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::RowDVector;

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
