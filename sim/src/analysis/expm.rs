//! The matrix exponential `e^M` by scaling and squaring with the degree-13 Padé approximant
//! (Higham, "The scaling and squaring method for the matrix exponential revisited", SIAM J.
//! Matrix Anal. Appl. 26, 2005, algorithm 2.3 with its degree-13 branch only): `M` is scaled by
//! `2⁻ˢ` until its 1-norm is at most `θ₁₃ = 5.37`, the approximant `(V − U)⁻¹ (V + U)` is
//! formed, and squared `s` times. nalgebra has no `expm` for general matrices.

use super::AnalysisError;
use nalgebra::DMatrix;

/// Padé(13) coefficients `b₀ … b₁₃`.
const B: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// The largest 1-norm for which Padé(13) is accurate to double precision unscaled.
const THETA_13: f64 = 5.371920351148152;

/// `e^m` of a square matrix; fails on a non-finite entry.
pub fn expm(m: &DMatrix<f64>) -> Result<DMatrix<f64>, AnalysisError> {
    let n = m.nrows();
    if m.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NotFinite(
            "the matrix exponential of a matrix with a non-finite entry".into(),
        ));
    }
    let norm1 = (0..n)
        .map(|j| m.column(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let s = if norm1 > THETA_13 {
        (norm1 / THETA_13).log2().ceil() as i32
    } else {
        0
    };
    let a = m * 2f64.powi(-s);
    let id = DMatrix::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let inner_u = &a6 * (&a6 * B[13] + &a4 * B[11] + &a2 * B[9]);
    let u = &a * (inner_u + &a6 * B[7] + &a4 * B[5] + &a2 * B[3] + &id * B[1]);
    let inner_v = &a6 * (&a6 * B[12] + &a4 * B[10] + &a2 * B[8]);
    let v = inner_v + &a6 * B[6] + &a4 * B[4] + &a2 * B[2] + &id * B[0];
    let mut r = (&v - &u)
        .lu()
        .solve(&(&v + &u))
        .ok_or_else(|| AnalysisError::NotFinite("the Padé denominator is singular".into()))?;
    for _ in 0..s {
        r = &r * &r;
    }
    if r.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NotFinite(
            "the matrix exponential overflows: the step is too long for the fastest mode".into(),
        ));
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotation_generator_exponentiates_to_the_rotation() {
        // e^[[0, w], [-w, 0]] t = [[cos wt, sin wt], [-sin wt, cos wt]], here with |w t| = 40
        // so the scaling branch is taken.
        let wt = 40.0f64;
        let e = expm(&DMatrix::from_row_slice(2, 2, &[0.0, wt, -wt, 0.0])).unwrap();
        let want = DMatrix::from_row_slice(2, 2, &[wt.cos(), wt.sin(), -wt.sin(), wt.cos()]);
        assert!((e - want).norm() < 1e-13);
    }

    #[test]
    fn a_jordan_block_gives_t_times_exponential() {
        // e^[[l, 1], [0, l]] = e^l [[1, 1], [0, 1]].
        let l = -0.7f64;
        let e = expm(&DMatrix::from_row_slice(2, 2, &[l, 1.0, 0.0, l])).unwrap();
        let want = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]) * l.exp();
        assert!((e - want).norm() < 1e-15);
    }
}
