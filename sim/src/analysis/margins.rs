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
//! smallest nonzero pole magnitude to a thousand times the largest, made dense around every
//! lightly damped resonance, and refined by bisection on the exact `L(jω)` to the last digits.
//! A sign change across an undamped pole (where the phase jumps by 180° without passing
//! through −180°) is not a crossing.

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
    let poles = eigenvalues(&sys.a);
    let magnitudes: Vec<f64> = poles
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
    let mut grid = super::frequency::log_grid(lo, hi, n)?;
    grid.extend(near_resonances(&poles, lo, hi));
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let at = |w: f64| evaluate(sys, Complex::new(0.0, w));
    // A frequency exactly at an undamped pole has no value: it is left out, and a sign change
    // across it is a jump of the phase, not a crossing (the checks below refuse it).
    let samples: Vec<(f64, Complex<f64>)> =
        grid.iter().filter_map(|&w| at(w).map(|h| (w, h))).collect();
    let mut out = Margins {
        phase_crossovers: Vec::new(),
        gain_crossovers: Vec::new(),
    };
    for pair in samples.windows(2) {
        let ((w0, h0), (w1, h1)) = (pair[0], pair[1]);
        if h0.im.signum() != h1.im.signum() && (h0.re < 0.0 || h1.re < 0.0) {
            let w = bisect(w0, w1, |w| at(w).map_or(f64::NAN, |h| h.im));
            if let Some(h) = at(w).filter(|h| h.re < 0.0 && h.im.abs() <= CROSSING * h.norm()) {
                out.phase_crossovers.push(Crossing {
                    omega: w,
                    margin: 1.0 / h.norm(),
                });
            }
        }
        if (h0.norm() - 1.0).signum() != (h1.norm() - 1.0).signum() {
            let w = bisect(w0, w1, |w| at(w).map_or(f64::NAN, |h| h.norm().ln()));
            if let Some(h) = at(w).filter(|h| (h.norm() - 1.0).abs() <= CROSSING) {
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

/// How close to a crossing a bisection's end must be to count as one (relative): a sign change
/// across a pole on the imaginary axis ends where `L` is huge and not real.
const CROSSING: f64 = 1e-6;

/// Extra frequencies around each lightly damped resonance in `[lo, hi]`: at relative offsets
/// from 10⁻¹ down to 10⁻¹³ (four a decade) on either side of `|Im p|`. Near an undamped pole the
/// phase turns by 180° within a relative width of the order of the damping ratio, and a loop
/// can cross −180° twice there, a millionth apart; the log grid alone would step over both.
fn near_resonances(poles: &[Complex<f64>], lo: f64, hi: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for p in poles {
        let w = p.im.abs();
        if w < lo || w > hi || p.re.abs() > 0.1 * w {
            continue;
        }
        for k in 4..=52 {
            let offset = 10f64.powf(-(k as f64) / 4.0);
            out.extend([w * (1.0 - offset), w * (1.0 + offset)]);
        }
    }
    out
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

    #[test]
    fn a_phase_jump_across_an_undamped_pole_is_not_a_crossing() {
        // L = 1/((s + 1)(s² + 1)): Im L changes sign at the pole ω = 1 with Re L < 0 on one
        // side, but the phase jumps there by 180° and never passes through −180°: no phase
        // crossover. |L| = 1 where (1 − u)²(1 + u) = 1, u = ω²: u(u² − u − 1) = 0, so ω = √φ
        // (φ the golden ratio), where arg L = 180° − atan ω: a phase margin of −atan √φ.
        let sys = Siso {
            a: DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -1.0, -1.0, -1.0]),
            b: DVector::from_row_slice(&[0.0, 0.0, 1.0]),
            c: RowDVector::from_row_slice(&[1.0, 0.0, 0.0]),
            d: 0.0,
        };
        let m = margins(&sys).unwrap();
        assert!(m.phase_crossovers.is_empty(), "{m:?}");
        let w = ((1.0 + 5f64.sqrt()) / 2.0).sqrt();
        assert_eq!(m.gain_crossovers.len(), 1, "{m:?}");
        let c = m.gain_crossovers[0];
        assert!((c.omega - w).abs() < 1e-12, "{c:?}");
        assert!((c.margin + w.atan().to_degrees()).abs() < 1e-10, "{c:?}");
    }
}
