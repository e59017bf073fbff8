//! The frequency response `H(jω) = c (jωI − A)⁻¹ b + d` of one channel, by an LU solve per
//! frequency (no transfer-function polynomials, which lose digits at high order), with
//! magnitude in dB and phase in degrees unwrapped along the grid, and the log-spaced grid.

use super::{AnalysisError, Siso};
use nalgebra::{Complex, DMatrix, DVector};

/// The response at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyPoint {
    /// Frequency (rad/s).
    pub omega: f64,
    /// `H(jω)`.
    pub h: Complex<f64>,
    /// `20 log10 |H|` (dB).
    pub magnitude_db: f64,
    /// `arg H` (deg), unwrapped: continuous along the grid, starting in `(−180, 180]`.
    pub phase_deg: f64,
}

/// `n` frequencies from `from` to `to` (rad/s), evenly spaced in log.
pub fn log_grid(from: f64, to: f64, n: usize) -> Result<Vec<f64>, AnalysisError> {
    if !(from > 0.0 && to > from && from.is_finite() && to.is_finite()) || n < 2 {
        return Err(AnalysisError::Argument(format!(
            "a frequency grid needs 0 < from < to, finite, and at least 2 points (got {from} to \
             {to}, {n} points)"
        )));
    }
    let (l0, l1) = (from.log10(), to.log10());
    Ok((0..n)
        .map(|k| 10f64.powf(l0 + (l1 - l0) * k as f64 / (n - 1) as f64))
        .collect())
}

/// `H(s)` at the complex frequency `s`; `None` when `s` is a pole (the solve is singular).
pub fn evaluate(sys: &Siso, s: Complex<f64>) -> Option<Complex<f64>> {
    let n = sys.a.nrows();
    let m = DMatrix::from_fn(n, n, |i, j| {
        (if i == j { s } else { Complex::new(0.0, 0.0) }) - Complex::new(sys.a[(i, j)], 0.0)
    });
    let b = DVector::from_fn(n, |i, _| Complex::new(sys.b[i], 0.0));
    let x = m.lu().solve(&b)?;
    let y: Complex<f64> = (0..n).map(|i| x[i] * sys.c[i]).sum();
    let h = y + sys.d;
    (h.re.is_finite() && h.im.is_finite()).then_some(h)
}

/// The response of `sys` at each frequency of `omegas` (rad/s); fails at a frequency that is a
/// pole on the imaginary axis.
pub fn frequency_response(
    sys: &Siso,
    omegas: &[f64],
) -> Result<Vec<FrequencyPoint>, AnalysisError> {
    let mut out: Vec<FrequencyPoint> = Vec::with_capacity(omegas.len());
    for &omega in omegas {
        let h = evaluate(sys, Complex::new(0.0, omega)).ok_or_else(|| {
            AnalysisError::NotFinite(format!(
                "the response is infinite at {omega} rad/s: a pole on the imaginary axis"
            ))
        })?;
        let mut phase = h.arg().to_degrees();
        if let Some(prev) = out.last() {
            phase += 360.0 * ((prev.phase_deg - phase) / 360.0).round();
        }
        out.push(FrequencyPoint {
            omega,
            h,
            magnitude_db: 20.0 * h.norm().log10(),
            phase_deg: phase,
        });
    }
    Ok(out)
}

/// The response as CSV: `omega [rad/s],f [Hz],magnitude [dB],phase [deg],re [u],im [u]`, where
/// `u` is the gain's unit (the output's over the input's, e.g. `rad/N/m`).
pub fn to_csv(points: &[FrequencyPoint], gain_unit: &str) -> String {
    let mut out = format!(
        "omega [rad/s],f [Hz],magnitude [dB],phase [deg],re [{gain_unit}],im [{gain_unit}]\n"
    );
    for p in points {
        out += &format!(
            "{:?},{:?},{:?},{:?},{:?},{:?}\n",
            p.omega,
            p.omega / std::f64::consts::TAU,
            p.magnitude_db,
            p.phase_deg,
            p.h.re,
            p.h.im
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::RowDVector;

    #[test]
    fn a_first_order_lag_has_its_closed_form_response() {
        // H = 2 / (s + 5)
        let sys = Siso {
            a: DMatrix::from_element(1, 1, -5.0),
            b: DVector::from_element(1, 1.0),
            c: RowDVector::from_element(1, 2.0),
            d: 0.0,
        };
        let grid = log_grid(0.1, 1000.0, 41).unwrap();
        let r = frequency_response(&sys, &grid).unwrap();
        for p in &r {
            let want = Complex::new(2.0, 0.0) / Complex::new(5.0, p.omega);
            assert!((p.h - want).norm() < 1e-14);
            assert!((p.phase_deg + (p.omega / 5.0).atan().to_degrees()).abs() < 1e-10);
        }
        assert!(log_grid(1.0, 1.0, 5).is_err());
    }

    #[test]
    fn phase_is_unwrapped_past_minus_180() {
        // Three poles at -1: the phase runs to -270 degrees without jumping.
        let sys = Siso {
            a: DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]),
            b: DVector::from_row_slice(&[0.0, 0.0, 1.0]),
            c: RowDVector::from_row_slice(&[1.0, 0.0, 0.0]),
            d: 0.0,
        };
        let r = frequency_response(&sys, &log_grid(0.01, 100.0, 200).unwrap()).unwrap();
        let last = r.last().unwrap();
        assert!((last.phase_deg + 3.0 * 100f64.atan().to_degrees()).abs() < 1e-9);
    }
}
