//! The numbers of a LuGre friction: at the default parameter values a positive bristle
//! stiffness, nonnegative damping terms, `0 < F_c <= F_s` (so the Stribeck curve
//! `g(v) = F_c + (F_s - F_c) exp(-|v/v_s|^δ)` is positive everywhere), a positive Stribeck rate,
//! a whole Stribeck exponent, and an initial deflection inside the band `|z| <= F_s/σ0` that
//! the model keeps invariant.

use super::formulas::Scope;
use super::{Checker, short};
use crate::types::Scalar;

/// The largest Stribeck exponent accepted (`|v/v_s|^δ` is built as an integer power).
const MAX_EXPONENT: f64 = 16.0;

impl Checker<'_> {
    /// `forces[i]`, a LuGre friction (its coordinate is checked by the caller), with its numbers
    /// `[stiffness, micro_damping, viscous, coulomb, static, stribeck]`.
    pub(super) fn lugre(
        &mut self,
        i: usize,
        numbers: [&Scalar; 6],
        exponent: f64,
        initial: Option<f64>,
    ) {
        let [
            stiffness,
            micro_damping,
            viscous,
            coulomb,
            static_friction,
            stribeck,
        ] = numbers;
        let path = |field: &str| format!("forces[{i}].{field}");
        let mut value = |s, field: &str| self.value(s, &path(field), Scope::State);
        let sigma0 = value(stiffness, "stiffness");
        let sigma1 = value(micro_damping, "micro_damping");
        let sigma2 = value(viscous, "viscous");
        let fc = value(coulomb, "coulomb");
        let fs = value(static_friction, "static");
        let vs = value(stribeck, "stribeck");
        if let Some(s0) = sigma0.filter(|&s| s <= 0.0) {
            self.report(
                path("stiffness"),
                format!(
                    "the bristle stiffness σ0 of a LuGre friction must be > 0 at the default \
                     parameter values, got {}: it is the slope dF/dq of the friction at rest",
                    short(s0)
                ),
            );
        }
        for (v, field, what) in [
            (sigma1, "micro_damping", "bristle damping σ1"),
            (sigma2, "viscous", "viscous coefficient σ2"),
        ] {
            if let Some(v) = v.filter(|&v| v < 0.0) {
                self.report(
                    path(field),
                    format!(
                        "the {what} of a LuGre friction cannot be negative (it would feed \
                         energy in), got {}",
                        short(v)
                    ),
                );
            }
        }
        if let Some(fc) = fc.filter(|&f| f <= 0.0) {
            self.report(
                path("coulomb"),
                format!(
                    "the Coulomb torque F_c of a LuGre friction must be > 0 at the default \
                     parameter values, got {}: it is the friction in fast steady sliding (for \
                     no friction at all remove the element)",
                    short(fc)
                ),
            );
        }
        if let (Some(fc), Some(fs)) = (fc, fs)
            && fc > 0.0
            && fs < fc
        {
            self.report(
                path("static"),
                format!(
                    "the static torque F_s = {} of a LuGre friction is below its Coulomb torque \
                     F_c = {}: the friction at breakaway is at least the sliding one (F_s >= \
                     F_c; equal for no Stribeck effect)",
                    short(fs),
                    short(fc)
                ),
            );
        }
        if let Some(vs) = vs.filter(|&v| v <= 0.0) {
            self.report(
                path("stribeck"),
                format!(
                    "the Stribeck rate v_s of a LuGre friction must be > 0 at the default \
                     parameter values, got {}: the friction falls from F_s to F_c over rates of \
                     about v_s",
                    short(vs)
                ),
            );
        }
        if !(exponent.fract() == 0.0 && (1.0..=MAX_EXPONENT).contains(&exponent)) {
            self.report(
                path("exponent"),
                format!(
                    "the Stribeck exponent δ of a LuGre friction must be a whole number from 1 \
                     to {MAX_EXPONENT}, got {exponent}: 2 is the paper's Gaussian curve, 1 an \
                     exponential one"
                ),
            );
        }
        let Some(z0) = initial else { return };
        if !z0.is_finite() {
            self.report(path("initial"), format!("{z0} is not a finite number"));
        } else if let (Some(s0), Some(fs)) = (sigma0, fs)
            && s0 > 0.0
            && z0.abs() > fs / s0
        {
            self.report(
                path("initial"),
                format!(
                    "initial bristle deflection {} is outside the band |z| <= F_s/σ0 = {} that \
                     a LuGre friction never leaves",
                    short(z0),
                    short(fs / s0)
                ),
            );
        }
    }
}
