//! Poles (eigenvalues of `A`, from nalgebra's real Schur form) with their damping ratio
//! `ζ = −Re λ / |λ|` and natural frequency `ω_n = |λ|`, and each mode's dominant states: the
//! largest components of its eigenvector, found by inverse iteration at the eigenvalue,
//! normalized to a largest magnitude of 1.

use super::{AnalysisError, LinearSystem};
use nalgebra::{Complex, DMatrix, DVector};

/// One pole and its mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Pole {
    /// The eigenvalue (1/s).
    pub value: Complex<f64>,
    /// Natural frequency `|λ|` (rad/s).
    pub omega_n: f64,
    /// Damping ratio `−Re λ / |λ|` (1 for a pole at 0 by convention: it does not oscillate).
    pub zeta: f64,
    /// The states whose eigenvector components are largest, with their magnitudes relative to
    /// the largest (1), at least 0.1 of it, largest first, at most 3.
    pub dominant: Vec<(usize, f64)>,
}

impl Pole {
    /// The natural frequency in Hz.
    pub fn hz(&self) -> f64 {
        self.omega_n / std::f64::consts::TAU
    }
}

/// The eigenvalues of the square matrix `a`, sorted by real part, then imaginary part.
pub fn eigenvalues(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    if a.nrows() == 0 {
        return Vec::new();
    }
    let mut values: Vec<Complex<f64>> = a.clone().complex_eigenvalues().iter().copied().collect();
    values.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
    values
}

/// The poles of `sys` with their modes; one of each complex-conjugate pair (`Im λ ≥ 0`) is
/// listed, real poles once each.
pub fn poles(sys: &LinearSystem) -> Result<Vec<Pole>, AnalysisError> {
    if sys.a.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NotFinite("A has a non-finite entry".into()));
    }
    Ok(eigenvalues(&sys.a)
        .into_iter()
        .filter(|l| l.im >= 0.0)
        .map(|value| {
            let omega_n = value.norm();
            let zeta = if omega_n == 0.0 {
                1.0
            } else {
                -value.re / omega_n
            };
            let v = eigenvector(&sys.a, value);
            let top = v.iter().map(|c| c.norm()).fold(0.0, f64::max);
            let mut dominant: Vec<(usize, f64)> = v
                .iter()
                .enumerate()
                .map(|(i, c)| (i, if top > 0.0 { c.norm() / top } else { 0.0 }))
                .filter(|(_, r)| *r >= 0.1)
                .collect();
            dominant.sort_by(|p, q| q.1.total_cmp(&p.1));
            dominant.truncate(3);
            Pole {
                value,
                omega_n,
                zeta,
                dominant,
            }
        })
        .collect())
}

/// An eigenvector of `a` at its eigenvalue `lambda`, by three steps of inverse iteration with
/// a shift just off `lambda` (so the shifted matrix is invertible), normalized to norm 1.
pub fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let scale = a.norm().max(1.0);
    let shift = lambda + Complex::new(1e-10 * scale, 1e-10 * scale);
    let shifted = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0)
            - if i == j {
                shift
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = shifted.lu();
    // A start vector with no special structure, so no eigenvector is orthogonal to it.
    let mut v = DVector::from_fn(n, |i, _| {
        Complex::new(1.0 + 0.37 * i as f64, 0.11 * i as f64)
    });
    for _ in 0..3 {
        match lu.solve(&v) {
            Some(w) if w.iter().all(|c| c.re.is_finite() && c.im.is_finite()) => {
                let norm = w.norm();
                if norm == 0.0 {
                    break;
                }
                v = w.unscale(norm);
            }
            _ => break,
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Signal;

    fn signal(name: &str) -> Signal {
        Signal {
            name: name.into(),
            unit: String::new(),
        }
    }

    #[test]
    fn a_damped_oscillator_has_its_closed_form_damping_and_frequency() {
        // x'' + 2 ζ ω x' + ω² x = 0 with ω = 3, ζ = 0.2.
        let (w, z) = (3.0, 0.2);
        let sys = LinearSystem::from_rows(
            &[vec![0.0, 1.0], vec![-w * w, -2.0 * z * w]],
            &[vec![0.0], vec![1.0]],
            &[],
            &[],
            vec![signal("x"), signal("v")],
            vec![signal("u")],
            vec![],
        )
        .unwrap();
        let p = poles(&sys).unwrap();
        assert_eq!(p.len(), 1);
        assert!((p[0].omega_n - w).abs() < 1e-12);
        assert!((p[0].zeta - z).abs() < 1e-12);
        assert!((p[0].value.im - w * (1.0 - z * z).sqrt()).abs() < 1e-12);
        // |v| = ω |x| for the mode: the rate dominates.
        assert_eq!(p[0].dominant[0].0, 1);
        assert!((p[0].dominant[1].1 - 1.0 / w).abs() < 1e-8);
    }
}
