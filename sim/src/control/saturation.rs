//! [`Saturation`]: clamps a signal to `[lower, upper]` — the report's rate-command limits
//! (`IF(ATERR1.GT.TE1MAX) TERR1=TE1MAX*SIGN(1.,TERR1)`) and motor torque limit (`TQMAX`).

use super::ControlError;

/// Clamps values to `[lower, upper]`; either bound may be infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    lower: f64,
    upper: f64,
}

impl Saturation {
    /// Clamps to `[lower, upper]`; fails if a bound is NaN or `lower > upper`.
    pub fn new(lower: f64, upper: f64) -> Result<Self, ControlError> {
        if lower.is_nan() || lower == f64::INFINITY {
            return Err(ControlError::InvalidParameter {
                block: "saturation",
                parameter: "lower",
                value: lower,
                reason: "must be a number below +inf".into(),
            });
        }
        if upper.is_nan() || upper < lower {
            return Err(ControlError::InvalidParameter {
                block: "saturation",
                parameter: "upper",
                value: upper,
                reason: format!("must be a number not below the lower bound {lower}"),
            });
        }
        Ok(Self { lower, upper })
    }

    /// Clamps to `[-limit, limit]`; fails unless `limit >= 0` (it may be infinite).
    pub fn symmetric(limit: f64) -> Result<Self, ControlError> {
        if limit.is_nan() || limit < 0.0 {
            return Err(ControlError::InvalidParameter {
                block: "saturation",
                parameter: "limit",
                value: limit,
                reason: "a symmetric limit must be zero or positive".into(),
            });
        }
        Self::new(-limit, limit)
    }

    /// The lower bound.
    pub fn lower(&self) -> f64 {
        self.lower
    }

    /// The upper bound.
    pub fn upper(&self) -> f64 {
        self.upper
    }

    /// `value` clamped to the bounds (NaN stays NaN).
    pub fn apply(&self, value: f64) -> f64 {
        value.clamp(self.lower, self.upper)
    }

    /// Whether `value` is at (or beyond) one of the bounds.
    pub fn is_at_limit(&self, value: f64) -> bool {
        value <= self.lower || value >= self.upper
    }
}
