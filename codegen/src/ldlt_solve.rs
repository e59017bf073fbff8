//! The dense `L D Lᵀ` solve of the Jacobians' loop stage ([`crate::solve_stage`]), written once:
//! the evaluator calls it, and the emitted module carries this file's function as it is
//! (`emit::solve_stage` includes the text), so both solve alike.

/// Overwrites `b` (`n` rows of `k` columns, row-major) with `M⁻¹ b`, for the symmetric
/// positive definite `M` given by its lower triangle in `m` (`n × n`, row-major; the entries
/// above the diagonal are not read), which is overwritten with its `L D Lᵀ` factor.
#[allow(clippy::needless_range_loop)]
pub fn ldlt_solve(n: usize, m: &mut [f64], k: usize, b: &mut [f64]) {
    // factor: the strict lower triangle becomes L, the diagonal D
    for j in 0..n {
        for i in j..n {
            let mut s = m[i * n + j];
            for q in 0..j {
                s -= m[i * n + q] * m[j * n + q] * m[q * n + q];
            }
            m[i * n + j] = if i == j { s } else { s / m[j * n + j] };
        }
    }
    // L y = b, forwards
    for i in 0..n {
        for q in 0..i {
            let l = m[i * n + q];
            for c in 0..k {
                b[i * k + c] -= l * b[q * k + c];
            }
        }
    }
    // D z = y
    for i in 0..n {
        let d = 1.0 / m[i * n + i];
        for c in 0..k {
            b[i * k + c] *= d;
        }
    }
    // Lᵀ x = z, backwards
    for i in (0..n).rev() {
        for q in i + 1..n {
            let l = m[q * n + i];
            for c in 0..k {
                b[i * k + c] -= l * b[q * k + c];
            }
        }
    }
}
