//! Controllability and observability without the ill-conditioned Kalman matrix
//! `[B, AB, …, Aⁿ⁻¹B]`: the rank is the dimension of the controllable subspace grown by the
//! orthogonal staircase (an orthonormal basis `V` of `range B`, then of `V + A V`, until it
//! stops growing; each basis from an SVD), and the uncontrollable modes are the eigenvalues `λ`
//! at which the PBH matrix `[A − λI, B]` loses rank. Observability is controllability of
//! `(Aᵀ, Cᵀ)`.
//!
//! Tolerance: a singular value counts as zero below [`TOLERANCE`] times the largest of
//! `‖A‖`, `‖B‖` (Frobenius norms) and 1.

use super::poles::eigenvalues;
use nalgebra::{Complex, DMatrix};

/// The relative tolerance of the rank decisions.
pub const TOLERANCE: f64 = 1e-9;

/// The controllability (or observability) of a pair.
#[derive(Debug, Clone, PartialEq)]
pub struct Reachability {
    /// The dimension of the controllable (observable) subspace.
    pub rank: usize,
    /// The number of states.
    pub n: usize,
    /// The eigenvalues that the inputs cannot move (the outputs do not see), one of each
    /// conjugate pair, a repeated one once.
    pub hidden_modes: Vec<Complex<f64>>,
}

/// Controllability of `(a, b)`.
pub fn controllability(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Reachability {
    let n = a.nrows();
    let tol = TOLERANCE * a.norm().max(b.norm()).max(1.0);
    let rank = staircase_rank(a, b, tol);
    let mut hidden_modes: Vec<Complex<f64>> = Vec::new();
    for l in eigenvalues(a).into_iter().filter(|l| l.im >= 0.0) {
        // A repeated eigenvalue is tested (and listed) once.
        let seen = hidden_modes.iter().any(|h| (h - l).norm() <= tol);
        if !seen && pbh_deficient(a, b, l, tol) {
            hidden_modes.push(l);
        }
    }
    Reachability {
        rank,
        n,
        hidden_modes,
    }
}

/// Observability of `(a, c)`: controllability of `(aᵀ, cᵀ)`.
pub fn observability(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Reachability {
    controllability(&a.transpose(), &c.transpose())
}

/// An orthonormal basis (as columns) of the range of `m`, by its SVD.
fn range_basis(m: &DMatrix<f64>, tol: f64) -> DMatrix<f64> {
    if m.ncols() == 0 || m.nrows() == 0 {
        return DMatrix::zeros(m.nrows(), 0);
    }
    let svd = m.clone().svd(true, false);
    let u = svd.u.expect("the SVD was asked for U");
    let keep: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > tol)
        .collect();
    DMatrix::from_fn(m.nrows(), keep.len(), |i, j| u[(i, keep[j])])
}

/// The dimension of the smallest `A`-invariant subspace holding `range B`.
fn staircase_rank(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> usize {
    let mut basis = range_basis(b, tol);
    loop {
        let grown = range_basis(&concat(&basis, &(a * &basis)), tol);
        if grown.ncols() <= basis.ncols() {
            return basis.ncols();
        }
        basis = grown;
    }
}

/// `[p, q]` side by side.
fn concat(p: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(p.nrows(), p.ncols() + q.ncols(), |i, j| {
        if j < p.ncols() {
            p[(i, j)]
        } else {
            q[(i, j - p.ncols())]
        }
    })
}

/// Whether `[A − λI, B]` has rank below `n`.
fn pbh_deficient(a: &DMatrix<f64>, b: &DMatrix<f64>, lambda: Complex<f64>, tol: f64) -> bool {
    let n = a.nrows();
    let m = DMatrix::from_fn(n, n + b.ncols(), |i, j| {
        if j < n {
            Complex::new(a[(i, j)], 0.0)
                - if i == j {
                    lambda
                } else {
                    Complex::new(0.0, 0.0)
                }
        } else {
            Complex::new(b[(i, j - n)], 0.0)
        }
    });
    let s = m.singular_values();
    s.iter().filter(|&&v| v > tol).count() < n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_decoupled_state_is_uncontrollable_and_named_by_its_eigenvalue() {
        // Two first-order lags, the input drives the first only.
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -3.0]);
        let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
        let r = controllability(&a, &b);
        assert_eq!((r.rank, r.n), (1, 2));
        assert_eq!(r.hidden_modes.len(), 1);
        assert!((r.hidden_modes[0].re + 3.0).abs() < 1e-12);
        // The double integrator from its force is controllable, from position unobservable
        // only in the trivial sense of nothing: position sees both states.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        assert_eq!(controllability(&a, &b).rank, 2);
        assert_eq!(observability(&a, &c).rank, 2);
        // Measuring the velocity only misses the position.
        let c = DMatrix::from_row_slice(1, 2, &[0.0, 1.0]);
        let o = observability(&a, &c);
        assert_eq!(o.rank, 1);
        assert_eq!(o.hidden_modes, vec![Complex::new(0.0, 0.0)]);
    }
}
