//! [`Profile`]: prescribed signals of time — balloon accelerations and spin, commands,
//! measured motion — as constants, steps, ramps, sines, polynomials on intervals (the balloon
//! report's `UCALC`), piecewise-linear tables (read from CSV with [`Profile::from_csv`]), and
//! sums, products, scalings and delays of these.

use gimbalgen_spec::read_text;
use std::path::Path;

/// The largest profile table read: 64 MiB (a few million rows of measured data).
pub const MAX_TABLE_BYTES: u64 = 64 << 20;

/// A polynomial `c₀ + c₁t + c₂t² + …` in absolute time on `from ≤ t ≤ to`.
///
/// The report's `UCALC` writes each balloon input this way:
/// `IF(T.GE.TAB11.AND.T.LE.TAB12) AB1=AB10+AB11*T`, and the spin rate
/// `U(7)=OMB0*T+.5*T*T*OMB1+OMGAB` on `[TOMB1, TOMB2]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Interval {
    /// Start time (s), inclusive.
    pub from: f64,
    /// End time (s), inclusive.
    pub to: f64,
    /// Polynomial coefficients in `t`, lowest power first.
    pub coefficients: Vec<f64>,
}

/// A signal of time.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// A constant.
    Constant(f64),
    /// `before` until `at`, then `after` (from `at` on, inclusive).
    Step {
        /// Step time (s).
        at: f64,
        /// Value before the step.
        before: f64,
        /// Value from the step on.
        after: f64,
    },
    /// `initial` until `start`, then rising at `slope` until `end`, then held.
    Ramp {
        /// Start time (s).
        start: f64,
        /// Slope (units per second).
        slope: f64,
        /// Value until `start`.
        initial: f64,
        /// End time (s); `f64::INFINITY` for none.
        end: f64,
    },
    /// `offset + amplitude · sin(2π frequency t + phase)`.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
        /// Phase (rad).
        phase: f64,
        /// Offset.
        offset: f64,
    },
    /// Polynomials on intervals, zero outside them: the first interval that holds `t` gives
    /// the value.
    Intervals(Vec<Interval>),
    /// Linear interpolation between `(t, value)` points with increasing times, held constant
    /// before the first and after the last.
    PiecewiseLinear(Vec<(f64, f64)>),
    /// The sum of the profiles.
    Sum(Vec<Profile>),
    /// The product of the profiles.
    Product(Vec<Profile>),
    /// `gain · profile(t)`.
    Scaled {
        /// The factor.
        gain: f64,
        /// The profile scaled.
        profile: Box<Profile>,
    },
    /// `profile(t − delay)`.
    Delayed {
        /// The delay (s).
        delay: f64,
        /// The profile delayed.
        profile: Box<Profile>,
    },
}

/// Why a profile is invalid or its table could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A number of the profile is out of range; `path` says which (`sum[1].step.at`).
    #[error("profile `{path}`: {reason}")]
    Invalid {
        /// Where in the profile.
        path: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A CSV table could not be read or has no such column.
    #[error("{file}: {reason}")]
    Table {
        /// The file (and line, when it is about one).
        file: String,
        /// What is wrong and what to do.
        reason: String,
    },
}

impl Profile {
    /// The value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Self::Constant(v) => *v,
            Self::Step { at, before, after } => {
                if t >= *at {
                    *after
                } else {
                    *before
                }
            }
            Self::Ramp {
                start,
                slope,
                initial,
                end,
            } => {
                if t <= *start {
                    *initial
                } else {
                    initial + slope * (t.min(*end) - start)
                }
            }
            Self::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => offset + amplitude * (std::f64::consts::TAU * frequency * t + phase).sin(),
            Self::Intervals(intervals) => intervals
                .iter()
                .find(|i| t >= i.from && t <= i.to)
                .map_or(0.0, |i| horner(&i.coefficients, t)),
            Self::PiecewiseLinear(points) => interpolate(points, t),
            Self::Sum(terms) => terms.iter().map(|p| p.value(t)).sum(),
            Self::Product(factors) => factors.iter().map(|p| p.value(t)).product(),
            Self::Scaled { gain, profile } => gain * profile.value(t),
            Self::Delayed { delay, profile } => profile.value(t - delay),
        }
    }

    /// Checks every number and table; `path` names this profile in messages.
    pub fn validate(&self, path: &str) -> Result<(), ProfileError> {
        let bad = |what: &str, reason: &str| {
            Err(ProfileError::Invalid {
                path: format!("{path}.{what}"),
                reason: reason.into(),
            })
        };
        let finite = |what: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                bad(what, &format!("{v} is not a finite number"))
            }
        };
        match self {
            Self::Constant(v) => finite("constant", *v),
            Self::Step { at, before, after } => {
                finite("step.at", *at)?;
                finite("step.before", *before)?;
                finite("step.after", *after)
            }
            Self::Ramp {
                start,
                slope,
                initial,
                end,
            } => {
                finite("ramp.start", *start)?;
                finite("ramp.slope", *slope)?;
                finite("ramp.initial", *initial)?;
                if end.is_nan() || *end < *start {
                    return bad(
                        "ramp.end",
                        "must not be before the start (omit it for none)",
                    );
                }
                Ok(())
            }
            Self::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => {
                finite("sine.amplitude", *amplitude)?;
                finite("sine.frequency", *frequency)?;
                finite("sine.phase", *phase)?;
                finite("sine.offset", *offset)
            }
            Self::Intervals(intervals) => {
                for (k, i) in intervals.iter().enumerate() {
                    finite(&format!("intervals[{k}].from"), i.from)?;
                    finite(&format!("intervals[{k}].to"), i.to)?;
                    if i.to < i.from {
                        return bad(&format!("intervals[{k}].to"), "must not be before `from`");
                    }
                    for (j, c) in i.coefficients.iter().enumerate() {
                        finite(&format!("intervals[{k}].coefficients[{j}]"), *c)?;
                    }
                }
                Ok(())
            }
            Self::PiecewiseLinear(points) => {
                check_points(points, &format!("{path}.piecewise_linear"))
            }
            Self::Sum(terms) | Self::Product(terms) => {
                let kind = if matches!(self, Self::Sum(_)) {
                    "sum"
                } else {
                    "product"
                };
                for (k, p) in terms.iter().enumerate() {
                    p.validate(&format!("{path}.{kind}[{k}]"))?;
                }
                Ok(())
            }
            Self::Scaled { gain, profile } => {
                finite("scaled.gain", *gain)?;
                profile.validate(&format!("{path}.scaled.profile"))
            }
            Self::Delayed { delay, profile } => {
                finite("delayed.delay", *delay)?;
                profile.validate(&format!("{path}.delayed.profile"))
            }
        }
    }

    /// The piecewise-linear profile of column `column` against column `time` of the CSV file
    /// `path` (a header line of names, then rows of numbers separated by commas; times
    /// strictly increasing; at most [`MAX_TABLE_BYTES`]; a byte-order mark is skipped). A
    /// column labelled `name [unit]`, as trajectory CSVs are, is found by its `name`.
    pub fn from_csv(path: &Path, time: &str, column: &str) -> Result<Self, ProfileError> {
        let file = path.display().to_string();
        let text = read_text(path, MAX_TABLE_BYTES, "a profile table").map_err(|e| {
            ProfileError::Table {
                file: file.clone(),
                reason: format!("cannot read the table: {e}"),
            }
        })?;
        let points = parse_csv_columns(&text, &file, time, column)?;
        Ok(Self::PiecewiseLinear(points))
    }
}

/// `Σ cₖ tᵏ` by Horner's rule.
fn horner(coefficients: &[f64], t: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

/// Linear interpolation in `points` (times increasing), held at the ends.
fn interpolate(points: &[(f64, f64)], t: f64) -> f64 {
    let Some(&(t_first, v_first)) = points.first() else {
        return 0.0;
    };
    if t <= t_first {
        return v_first;
    }
    // The first point after t.
    let k = points.partition_point(|&(tk, _)| tk <= t);
    match (points.get(k - 1), points.get(k)) {
        (Some(&(t0, v0)), Some(&(t1, v1))) => v0 + (v1 - v0) * (t - t0) / (t1 - t0),
        (Some(&(_, v)), None) => v,
        _ => v_first,
    }
}

/// Fails unless the points are finite with strictly increasing times, and there is one.
fn check_points(points: &[(f64, f64)], path: &str) -> Result<(), ProfileError> {
    let bad = |reason: String| {
        Err(ProfileError::Invalid {
            path: path.to_string(),
            reason,
        })
    };
    if points.is_empty() {
        return bad("needs at least one point [t, value]".into());
    }
    for (k, &(t, v)) in points.iter().enumerate() {
        if !(t.is_finite() && v.is_finite()) {
            return bad(format!("point {k} ({t}, {v}) is not finite"));
        }
        if k > 0 && t <= points[k - 1].0 {
            return bad(format!(
                "point {k} has time {t} s, not after the previous {} s; times must increase",
                points[k - 1].0
            ));
        }
    }
    Ok(())
}

/// The `(time, column)` pairs of a CSV text with a header line.
fn parse_csv_columns(
    text: &str,
    file: &str,
    time: &str,
    column: &str,
) -> Result<Vec<(f64, f64)>, ProfileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(ProfileError::Table {
            file: file.into(),
            reason: "the table is empty; it needs a header line of column names".into(),
        });
    };
    let names: Vec<&str> = header
        .split(',')
        .map(|n| n.trim().trim_matches('"'))
        .collect();
    // A trajectory CSV labels its columns `name [unit]`: either form finds the column.
    let find = |name: &str| {
        names
            .iter()
            .position(|n| *n == name || crate::output::csv::split_label(n).0 == name)
            .ok_or_else(|| ProfileError::Table {
                file: file.into(),
                reason: format!("no column `{name}`; the columns are: {}", names.join(", ")),
            })
    };
    let (ti, vi) = (find(time)?, find(column)?);
    let mut points = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let number = |i: usize, name: &str| {
            let field = fields.get(i).copied().unwrap_or("");
            field.parse::<f64>().map_err(|_| ProfileError::Table {
                file: format!("{file}:{}", n + 1),
                reason: format!("column `{name}` holds `{field}`, not a number"),
            })
        };
        points.push((number(ti, time)?, number(vi, column)?));
    }
    check_points(&points, &format!("{file} columns {time}, {column}")).map_err(|e| {
        ProfileError::Table {
            file: file.into(),
            reason: e.to_string(),
        }
    })?;
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::parse_csv_columns;

    #[test]
    fn csv_columns_are_found_by_name_and_bad_fields_name_their_line() {
        let labelled = parse_csv_columns("t [s],a [rad]\n0,1\n1,3\n", "f.csv", "t", "a");
        assert_eq!(labelled.unwrap(), [(0.0, 1.0), (1.0, 3.0)]);
        let text = "t, a, b\n0, 1, 2\n1, 3, 4\n";
        assert_eq!(
            parse_csv_columns(text, "f.csv", "t", "b").unwrap(),
            vec![(0.0, 2.0), (1.0, 4.0)]
        );
        let e = parse_csv_columns("t,a\n0,1\n1,x\n", "f.csv", "t", "a").unwrap_err();
        assert!(e.to_string().contains("f.csv:3"), "{e}");
        let e = parse_csv_columns("t,a\n0,1\n", "f.csv", "t", "z").unwrap_err();
        assert!(e.to_string().contains("no column `z`"), "{e}");
        let e = parse_csv_columns("t,a\n1,1\n0,1\n", "f.csv", "t", "a").unwrap_err();
        assert!(e.to_string().contains("times must increase"), "{e}");
    }
}
