//! Display units: showing signals in another unit than the model's (an angle in degrees or
//! arcseconds, a length in feet), for summaries and plots. [`DisplayUnits`] is a checked set of
//! conversions — each only between compatible units ([`gimbalgen_spec::conversion_factor`]) —
//! that turns a copy of a trajectory ([`DisplayUnits::apply`]) or a summary
//! ([`DisplayUnits::apply_summary`]) into the units asked for. CSV files and linearization
//! exports stay in the model's units.

use crate::summary::RunSummary;
use gimbalgen_runtime::Trajectory;
use gimbalgen_spec::UnitError;
use std::collections::BTreeMap;

/// Why a display unit cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct DisplayUnitError {
    /// Where it was asked for (`display_units.theta_1`).
    pub field: String,
    /// What is wrong and what to do.
    pub reason: String,
}

/// Conversions of named signals to display units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisplayUnits {
    /// Per converted signal: its name, the unit shown, and the factor from its model unit.
    conversions: Vec<(String, String, f64)>,
}

impl DisplayUnits {
    /// The conversions `wanted` (signal → unit) for the signals of `signals` (a trajectory,
    /// typically empty, with the run's names and units); `field` names the map in errors
    /// (`display_units`). Fails for a signal `signals` does not have, one without a unit, a
    /// unit that does not parse, or one that measures something else than the signal.
    pub fn new(
        wanted: &BTreeMap<String, String>,
        signals: &Trajectory,
        field: &str,
    ) -> Result<Self, DisplayUnitError> {
        let mut conversions = Vec::new();
        for (name, to) in wanted {
            let error = |reason: String| DisplayUnitError {
                field: format!("{field}.{name}"),
                reason,
            };
            let from = signals.unit(name).ok_or_else(|| {
                let names: Vec<&str> = signals.signal_names().collect();
                let hint = gimbalgen_spec::did_you_mean(name, names.iter().copied());
                error(format!(
                    "no signal `{name}`{hint}; the signals are: {}",
                    names.join(", ")
                ))
            })?;
            if from.is_empty() {
                return Err(error(format!(
                    "`{name}` has no unit in the model, so it cannot be shown in `{to}`; give \
                     it a `unit` in the spec"
                )));
            }
            let factor = gimbalgen_spec::conversion_factor(from, to).map_err(|e| {
                let why = match e {
                    UnitError::Incompatible { .. } => {
                        "they measure different quantities; give a unit of the same kind \
                         (rad, deg, arcsec; m, ft; N m, ft lb; ...)"
                            .to_string()
                    }
                    other => other.to_string(),
                };
                error(format!("cannot show `{name}` ({from}) in `{to}`: {why}"))
            })?;
            conversions.push((name.clone(), to.clone(), factor));
        }
        Ok(Self { conversions })
    }

    /// Whether nothing is converted.
    pub fn is_empty(&self) -> bool {
        self.conversions.is_empty()
    }

    /// A copy of `traj` with every converted signal's values scaled and its unit replaced;
    /// `t` and the other signals unchanged. Signals `traj` does not have are skipped.
    pub fn apply(&self, traj: &Trajectory) -> Trajectory {
        let mut out = traj.clone();
        for (name, unit, factor) in &self.conversions {
            let lists = [
                (&out.state_names, &mut out.state_units, &mut out.x),
                (&out.input_names, &mut out.input_units, &mut out.u),
                (&out.output_names, &mut out.output_units, &mut out.y),
            ];
            for (names, units, rows) in lists {
                let Some(i) = names.iter().position(|n| n == name) else {
                    continue;
                };
                if units.len() < names.len() {
                    units.resize(names.len(), String::new());
                }
                units[i] = unit.clone();
                for row in rows.iter_mut() {
                    if let Some(v) = row.get_mut(i) {
                        *v *= factor;
                    }
                }
                break;
            }
        }
        out
    }

    /// `summary` with the values of every converted signal and limited command scaled and
    /// their units replaced (percentages and times stay).
    pub fn apply_summary(&self, summary: &mut RunSummary) {
        for (name, unit, factor) in &self.conversions {
            for s in summary.signals.iter_mut().filter(|s| &s.name == name) {
                for v in [
                    &mut s.initial,
                    &mut s.final_value,
                    &mut s.target,
                    &mut s.peak,
                    &mut s.rms,
                ] {
                    *v *= factor;
                }
                s.unit = unit.clone();
            }
            for l in summary.limits.iter_mut().filter(|l| &l.name == name) {
                l.bounds = (l.bounds.0 * factor, l.bounds.1 * factor);
                l.unit = unit.clone();
            }
        }
    }
}

/// A copy of `traj` in the display units `wanted` (signal → unit): what a plot draws. Fails as
/// [`DisplayUnits::new`] does, naming `field`.
pub fn to_display_units(
    traj: &Trajectory,
    wanted: &BTreeMap<String, String>,
    field: &str,
) -> Result<Trajectory, DisplayUnitError> {
    Ok(DisplayUnits::new(wanted, traj, field)?.apply(traj))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn traj() -> Trajectory {
        Trajectory {
            state_names: vec!["theta".into(), "n".into()],
            state_units: vec!["rad".into(), String::new()],
            input_names: vec!["tau".into()],
            input_units: vec!["ft lb".into()],
            t: vec![0.0, 1.0],
            x: vec![vec![1.0, 5.0], vec![-0.5, 6.0]],
            u: vec![vec![2.0], vec![3.0]],
            y: vec![vec![], vec![]],
            ..Trajectory::default()
        }
    }

    fn map(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    }

    #[test]
    fn converted_columns_are_scaled_and_relabelled_and_the_rest_kept() {
        let shown =
            to_display_units(&traj(), &map(&[("theta", "deg"), ("tau", "N m")]), "d").unwrap();
        assert_eq!(shown.unit("theta"), Some("deg"));
        assert_eq!(
            shown.column("theta").unwrap(),
            [180.0 / std::f64::consts::PI, -90.0 / std::f64::consts::PI]
        );
        assert_eq!(shown.unit("tau"), Some("N m"));
        assert!((shown.u[1][0] - 3.0 * 1.3558179483314004).abs() < 1e-12);
        assert_eq!(shown.column("n").unwrap(), [5.0, 6.0]);
        assert_eq!(shown.t, [0.0, 1.0]);
    }

    #[test]
    fn a_bad_display_unit_names_its_field() {
        let e = DisplayUnits::new(&map(&[("theta", "m")]), &traj(), "display_units").unwrap_err();
        assert_eq!(e.field, "display_units.theta");
        assert!(e.reason.contains("cannot show `theta` (rad) in `m`"), "{e}");
        let e = DisplayUnits::new(&map(&[("thetta", "deg")]), &traj(), "d").unwrap_err();
        assert!(e.reason.contains("did you mean `theta`"), "{e}");
        let e = DisplayUnits::new(&map(&[("n", "deg")]), &traj(), "d").unwrap_err();
        assert!(e.reason.contains("has no unit"), "{e}");
        let e = DisplayUnits::new(&map(&[("theta", "degs")]), &traj(), "d").unwrap_err();
        assert!(e.reason.contains("unknown unit `degs`"), "{e}");
    }
}
