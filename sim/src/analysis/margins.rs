//! Gain and phase margins of a loop and their crossover frequencies.
//!
//! Sign convention (python-control's and MATLAB's `margin`): the channel's `H(s)` from the
//! input to the output is the open loop `L(s)`, closed by *negative* unit feedback
//! `u = r − y`. A phase crossover is a frequency `ω > 0` where `L(jω)` is real and negative;
//! its gain margin is `1/|L(jω)|`. A gain crossover is where `|L(jω)| = 1`; its phase margin is
//! `arg L(jω) − (−180°)`, wrapped into `[−180°, 180°)`. The reported margins are those closest
//! to instability (gain margin with the smallest `|log GM|`, phase margin with the smallest
//! `|PM|`); every crossing is listed too.
//!
//! The crossings are bracketed on a log grid of 200 points a decade, from a thousandth of the
//! smallest nonzero pole magnitude to a thousand times the largest, and refined by bisection on
//! the exact `L(jω)` to the last digits.

use super::frequency::evaluate;
use super::poles::eigenvalues;
use super::{AnalysisError, Siso};
use nalgebra::Complex;

/// One crossing and its margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Frequency (rad/s).
    pub omega: f64,
    /// The gain margin (absolute, not dB) at a phase crossover, the phase margin (deg) at a
    /// gain crossover.
    pub margin: f64,
}

/// The margins of a loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// Every phase crossover with its gain margin, by frequency.
    pub phase_crossovers: Vec<Crossing>,
    /// Every gain crossover with its phase margin, by frequency.
    pub gain_crossovers: Vec<Crossing>,
}

impl Margins {
    /// The gain margin closest to 1 (smallest `|log GM|`), with its frequency.
    pub fn gain_margin(&self) -> Option<Crossing> {
        self.phase_crossovers
            .iter()
            .copied()
            .min_by(|p, q| p.margin.ln().abs().total_cmp(&q.margin.ln().abs()))
    }

    /// The phase margin of smallest magnitude, with its frequency.
    pub fn phase_margin(&self) -> Option<Crossing> {
        self.gain_crossovers
            .iter()
            .copied()
            .min_by(|p, q| p.margin.abs().total_cmp(&q.margin.abs()))
    }
}

/// The margins of the loop `sys` (see the module doc for the convention).
pub fn margins(sys: &Siso) -> Result<Margins, AnalysisError> {
    let magnitudes: Vec<f64> = eigenvalues(&sys.a)
        .iter()
        .map(|p| p.norm())
        .filter(|&m| m > 0.0)
        .collect();
    let lo = magnitudes.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = magnitudes.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if lo.is_finite() {
        (lo * 1e-3, hi * 1e3)
    } else {
        (1e-3, 1e3)
    };
    let decades = (hi / lo).log10();
    let n = (200.0 * decades).ceil() as usize + 1;
    let grid = super::frequency::log_grid(lo, hi, n)?;
    let at = |w: f64| evaluate(sys, Complex::new(0.0, w));
    let mut values = Vec::with_capacity(n);
    for &w in &grid {
        values.push(at(w).ok_or_else(|| {
            AnalysisError::NotFinite(format!(
                "the loop is infinite at {w} rad/s: a pole on the imaginary axis"
            ))
        })?);
    }
    let mut out = Margins {
        phase_crossovers: Vec::new(),
        gain_crossovers: Vec::new(),
    };
    for k in 0..n - 1 {
        let (w0, w1) = (grid[k], grid[k + 1]);
        let (h0, h1) = (values[k], values[k + 1]);
        if h0.im.signum() != h1.im.signum() && (h0.re < 0.0 || h1.re < 0.0) {
            let w = bisect(w0, w1, |w| at(w).map_or(f64::NAN, |h| h.im));
            if let Some(h) = at(w).filter(|h| h.re < 0.0) {
                out.phase_crossovers.push(Crossing {
                    omega: w,
                    margin: 1.0 / h.norm(),
                });
            }
        }
        if (h0.norm() - 1.0).signum() != (h1.norm() - 1.0).signum() {
            let w = bisect(w0, w1, |w| at(w).map_or(f64::NAN, |h| h.norm().ln()));
            if let Some(h) = at(w) {
                let pm = h.arg().to_degrees().rem_euclid(360.0) - 180.0;
                out.gain_crossovers.push(Crossing {
                    omega: w,
                    margin: pm,
                });
            }
        }
    }
    Ok(out)
}

/// A root of `g` between `a` and `b` (where it changes sign), by bisection in log frequency.
fn bisect(mut a: f64, mut b: f64, g: impl Fn(f64) -> f64) -> f64 {
    let ga = g(a);
    for _ in 0..200 {
        let m = (a * b).sqrt();
        if m <= a || m >= b {
            break;
        }
        if g(m).signum() == ga.signum() {
            a = m;
        } else {
            b = m;
        }
    }
    (a * b).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector, RowDVector};

    #[test]
    fn three_lags_have_their_closed_form_margins() {
        // L = k / (s + 1)³: phase -180° at ω = √3, where |L| = k/8: GM = 8/k.
        let k = 4.0;
        let sys = Siso {
            a: DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]),
            b: DVector::from_row_slice(&[0.0, 0.0, 1.0]),
            c: RowDVector::from_row_slice(&[k, 0.0, 0.0]),
            d: 0.0,
        };
        let m = margins(&sys).unwrap();
        let gm = m.gain_margin().unwrap();
        assert!((gm.omega - 3f64.sqrt()).abs() < 1e-12, "{gm:?}");
        assert!((gm.margin - 2.0).abs() < 1e-12);
        // |L| = 1 at ω² = k^(2/3) − 1; PM = 180° − 3 atan ω.
        let wc = (k.powf(2.0 / 3.0) - 1.0).sqrt();
        let pm = m.phase_margin().unwrap();
        assert!((pm.omega - wc).abs() < 1e-12);
        assert!((pm.margin - (180.0 - 3.0 * wc.atan().to_degrees())).abs() < 1e-10);
    }
}
