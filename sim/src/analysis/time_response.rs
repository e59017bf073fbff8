//! Step and impulse responses of one channel of the linear model, exact at the sample times:
//! `e^([[A, b], [0, 0]] h) = [[Φ, Γ], [0, 1]]` gives `x_{k+1} = Φ x_k + Γ u_k` for an input
//! held over each step `h` ([`expm`]). The step response starts at rest with `u = 1`; the
//! impulse response is that of a unit impulse at `t = 0`, `x(0⁺) = b`, `u = 0` after it (the
//! `d δ(t)` term is left out, as python-control and MATLAB do).

use super::expm::expm;
use super::{AnalysisError, Siso};
use nalgebra::{DMatrix, DVector};

/// A sampled response.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeResponse {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// The output at each time.
    pub y: Vec<f64>,
}

/// Which response.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Excitation {
    /// A unit step at `t = 0`.
    Step,
    /// A unit impulse at `t = 0`.
    Impulse,
}

/// The response of `sys` to `excitation` at `t = 0, h, …, steps·h`.
pub fn time_response(
    sys: &Siso,
    excitation: Excitation,
    h: f64,
    steps: usize,
) -> Result<TimeResponse, AnalysisError> {
    if !(h > 0.0 && h.is_finite()) || steps == 0 {
        return Err(AnalysisError::Argument(format!(
            "a time response needs a positive, finite step and at least one step (got {h} s, \
             {steps} steps)"
        )));
    }
    let n = sys.a.nrows();
    let augmented = DMatrix::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
        (true, true) => sys.a[(i, j)] * h,
        (true, false) => sys.b[i] * h,
        _ => 0.0,
    });
    let e = expm(&augmented)?;
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, 1)).column(0).into_owned();
    let (mut x, u, d) = match excitation {
        Excitation::Step => (DVector::zeros(n), 1.0, sys.d),
        Excitation::Impulse => (sys.b.clone(), 0.0, 0.0),
    };
    let mut out = TimeResponse {
        t: Vec::with_capacity(steps + 1),
        y: Vec::with_capacity(steps + 1),
    };
    for k in 0..=steps {
        out.t.push(k as f64 * h);
        out.y.push((&sys.c * &x)[0] + d * u);
        x = &phi * x + &gamma * u;
    }
    Ok(out)
}

/// Step and impulse responses on the same times as CSV: `t [s],step [unit],impulse [unit]`,
/// the output (in its `unit`) after a unit step (1 input unit from `t = 0`) and a unit impulse
/// (of area 1 input unit times 1 s); a bare column name where the output has no unit.
pub fn to_csv(step: &TimeResponse, impulse: &TimeResponse, unit: &str) -> String {
    let column = |name: &str| match unit {
        "" => name.to_string(),
        unit => format!("{name} [{unit}]"),
    };
    let mut out = format!("t [s],{},{}\n", column("step"), column("impulse"));
    for ((t, s), i) in step.t.iter().zip(&step.y).zip(&impulse.y) {
        out += &format!("{t:?},{s:?},{i:?}\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::RowDVector;

    #[test]
    fn an_oscillator_steps_and_rings_as_its_closed_form() {
        // x'' + ω² x = u: step x = (1 − cos ωt)/ω², impulse x = sin(ωt)/ω.
        let w = 2.5f64;
        let sys = Siso {
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, 0.0]),
            b: DVector::from_row_slice(&[0.0, 1.0]),
            c: RowDVector::from_row_slice(&[1.0, 0.0]),
            d: 0.0,
        };
        let s = time_response(&sys, Excitation::Step, 0.01, 1000).unwrap();
        let i = time_response(&sys, Excitation::Impulse, 0.01, 1000).unwrap();
        for k in 0..=1000 {
            let t = s.t[k];
            assert!((s.y[k] - (1.0 - (w * t).cos()) / (w * w)).abs() < 1e-12);
            assert!((i.y[k] - (w * t).sin() / w).abs() < 1e-12);
        }
        assert!(time_response(&sys, Excitation::Step, 0.0, 10).is_err());
    }

    #[test]
    fn the_csv_labels_the_responses_with_the_output_unit() {
        let r = TimeResponse {
            t: vec![0.0, 0.5],
            y: vec![0.0, 0.25],
        };
        let csv = to_csv(&r, &r, "rad");
        assert_eq!(csv.lines().next(), Some("t [s],step [rad],impulse [rad]"));
        assert_eq!(csv.lines().nth(2), Some("0.5,0.25,0.25"));
        assert!(to_csv(&r, &r, "").starts_with("t [s],step,impulse\n"));
    }
}
