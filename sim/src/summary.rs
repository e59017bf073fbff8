//! [`RunSummary`]: the numbers a control engineer reads off a step or disturbance response —
//! per signal the [`Metric`]s asked for (peak, overshoot, settling time, final value, RMS) in
//! its unit, and per limited command the time spent at its limit — and [`compare`], the
//! largest difference between two runs.
//!
//! Which metrics a signal gets is the scenario's choice ([`SignalRequest::metrics`]): by
//! default the step metrics (overshoot, settling time) only for a signal with a target (a
//! step), and peak and final value for every signal.
//!
//! Definitions, for a signal `v` sampled at `t_j` with initial value `v₀` and target `r`
//! (the command, or the final value when none is given), step `s = r − v₀`:
//! * peak: the sample of largest `|v|`, and its time;
//! * overshoot: `max_j (v_j − r)·sign(s) / |s|` in percent, at least 0;
//! * settling time: the first `t_j` after which every sample stays within `band·|s|` of `r`
//!   (`None` when the last sample is outside);
//! * a signal without a target whose final value is within `band` of its largest excursion
//!   from where it started (a rate that returns to zero, a disturbance response) is a
//!   *transient*: its overshoot is NaN and it has settled once it stays within `band` of its
//!   largest departure from its final value;
//! * time at limit: the total time a zero-order-held command sits at a bound of its limit
//!   (each record holds until the next).

use crate::hybrid::StopTime;
use gimbalgen_runtime::Trajectory;
use std::fmt;

/// One number a summary reports about a signal.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// The value of largest magnitude, and its time.
    Peak,
    /// Overshoot beyond the target, percent of the step (a step metric).
    Overshoot,
    /// When the signal enters the settling band for good (a step metric).
    SettlingTime,
    /// The last value.
    Final,
    /// The root mean square over the samples (a disturbance response's size).
    Rms,
}

impl Metric {
    /// The metrics of a signal that asks for none: with a target (a step) peak, overshoot,
    /// settling time and final value; without, peak and final value.
    pub fn defaults(step: bool) -> Vec<Metric> {
        if step {
            vec![
                Metric::Peak,
                Metric::Overshoot,
                Metric::SettlingTime,
                Metric::Final,
            ]
        } else {
            vec![Metric::Peak, Metric::Final]
        }
    }

    /// The names of the numbers it gives for a sweep row (`peak` gives two).
    fn keys(self) -> &'static [&'static str] {
        match self {
            Metric::Peak => &["peak", "peak_time"],
            Metric::Overshoot => &["overshoot_pct"],
            Metric::SettlingTime => &["settling_time"],
            Metric::Final => &["final"],
            Metric::Rms => &["rms"],
        }
    }
}

/// What to summarize about one signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalRequest {
    /// The signal (a state, input or output of the trajectory).
    pub name: String,
    /// The value it should reach; `None` takes its final value.
    pub target: Option<f64>,
    /// What to report, in this order (see [`Metric::defaults`]).
    pub metrics: Vec<Metric>,
}

impl SignalRequest {
    /// A request for `name` with the default metrics for `target` ([`Metric::defaults`]).
    pub fn new(name: impl Into<String>, target: Option<f64>) -> Self {
        Self {
            name: name.into(),
            target,
            metrics: Metric::defaults(target.is_some()),
        }
    }

    /// The names of the numbers [`RunSummary::metrics`] gives for this signal, in order:
    /// `<signal>.peak`, `.peak_time`, `.overshoot_pct`, `.settling_time`, `.final`, `.rms`
    /// for the metrics asked for.
    pub fn metric_names(&self) -> Vec<String> {
        self.metrics
            .iter()
            .flat_map(|m| m.keys())
            .map(|k| format!("{}.{k}", self.name))
            .collect()
    }
}

/// The step-response numbers of one signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalSummary {
    /// The signal.
    pub name: String,
    /// Its unit (empty for none): every value below is in it.
    pub unit: String,
    /// The metrics reported, in order (the others are computed but not shown).
    pub metrics: Vec<Metric>,
    /// The first value.
    pub initial: f64,
    /// The last value.
    pub final_value: f64,
    /// The target the overshoot and settling time refer to.
    pub target: f64,
    /// The value of largest magnitude.
    pub peak: f64,
    /// When it occurs (s).
    pub peak_time: f64,
    /// Overshoot beyond the target, percent of the step (NaN for a transient).
    pub overshoot_percent: f64,
    /// When the signal enters the band for good (s), if it does.
    pub settling_time: Option<f64>,
    /// The root mean square of the samples.
    pub rms: f64,
}

/// Time one limited command spent at its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSummary {
    /// The input.
    pub name: String,
    /// Its unit (empty for none), the bounds' unit.
    pub unit: String,
    /// Its bounds.
    pub bounds: (f64, f64),
    /// Total time at a bound (s).
    pub time_at_limit: f64,
}

/// The summary of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// The settling band, as a fraction of each step.
    pub band: f64,
    /// Per requested signal.
    pub signals: Vec<SignalSummary>,
    /// Per limited command.
    pub limits: Vec<LimitSummary>,
    /// Per coordinate with impact end stops, when the run had them (the plant run by
    /// [`EndStops`](crate::hybrid::EndStops)): the time it spent at rest against each stop.
    pub stops: Vec<StopTime>,
}

/// Why a summary could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SummaryError {
    /// A requested signal is not in the trajectory.
    #[error("cannot summarize `{name}`: no such signal; available: {available}")]
    UnknownSignal {
        /// The name asked for.
        name: String,
        /// The trajectory's signals.
        available: String,
    },
    /// The trajectory has no samples.
    #[error("cannot summarize an empty trajectory")]
    Empty,
}

/// Summarizes `traj`: the signals `requests` with settling band `band` (e.g. 0.02), and the
/// time each input in `limits` (`(input index, (lower, upper))`) spends at a bound.
pub fn summarize(
    traj: &Trajectory,
    requests: &[SignalRequest],
    band: f64,
    limits: &[(usize, (f64, f64))],
) -> Result<RunSummary, SummaryError> {
    if traj.is_empty() {
        return Err(SummaryError::Empty);
    }
    let signals = requests
        .iter()
        .map(|r| {
            let values = traj
                .column(&r.name)
                .ok_or_else(|| SummaryError::UnknownSignal {
                    name: r.name.clone(),
                    available: traj.signal_names().collect::<Vec<_>>().join(", "),
                })?;
            let mut s = signal_summary(&r.name, &traj.t, &values, r.target, band);
            s.unit = traj.unit(&r.name).unwrap_or("").to_string();
            s.metrics = r.metrics.clone();
            Ok(s)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let limits = limits
        .iter()
        .filter(|(i, _)| *i < traj.input_names.len())
        .map(|&(i, bounds)| {
            let time_at_limit = traj
                .t
                .windows(2)
                .zip(&traj.u)
                .filter(|(_, u)| {
                    let v = u[i];
                    v <= bounds.0 || v >= bounds.1
                })
                .map(|(w, _)| w[1] - w[0])
                .fold(0.0, |sum, dt| sum + dt);
            LimitSummary {
                name: traj.input_names[i].clone(),
                unit: traj.input_units.get(i).cloned().unwrap_or_default(),
                bounds,
                time_at_limit,
            }
        })
        .collect();
    Ok(RunSummary {
        band,
        signals,
        limits,
        stops: Vec::new(),
    })
}

fn signal_summary(
    name: &str,
    t: &[f64],
    v: &[f64],
    target: Option<f64>,
    band: f64,
) -> SignalSummary {
    let initial = v[0];
    let final_value = v[v.len() - 1];
    let (peak_index, peak) = v
        .iter()
        .copied()
        .enumerate()
        .fold((0, v[0]), |best, (j, x)| {
            if x.abs() > best.1.abs() { (j, x) } else { best }
        });
    let excursion = v.iter().fold(0.0f64, |s, x| s.max((x - initial).abs()));
    let step = target.unwrap_or(final_value) - initial;
    let is_step = target.is_some() || step.abs() >= band * excursion;
    let (target, overshoot_percent, tolerance) = if is_step && step != 0.0 && step.is_finite() {
        let target = initial + step;
        let beyond = v
            .iter()
            .map(|x| (x - target) * step.signum())
            .fold(0.0f64, f64::max);
        (target, 100.0 * beyond / step.abs(), band * step.abs())
    } else {
        // A transient that returns (near) to where it started: no step to overshoot; it has
        // settled once it stays within the band of its largest departure from its final value.
        let departure = v.iter().fold(0.0f64, |s, x| s.max((x - final_value).abs()));
        (final_value, f64::NAN, band * departure)
    };
    let settled_from = v
        .iter()
        .rposition(|x| (x - target).abs() > tolerance)
        .map_or(Some(0), |j| (j + 1 < v.len()).then_some(j + 1));
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    SignalSummary {
        name: name.to_string(),
        unit: String::new(),
        metrics: Metric::defaults(true),
        initial,
        final_value,
        target,
        peak,
        peak_time: t[peak_index],
        overshoot_percent,
        settling_time: settled_from.map(|j| t[j]),
        rms,
    }
}

impl RunSummary {
    /// The summary as named numbers, in a fixed order (for one row of a sweep): per signal
    /// the numbers of its metrics as [`SignalRequest::metric_names`] names them (a settling
    /// time is NaN when not settled), then per limit `<input>.time_at_limit`, then per
    /// coordinate with end stops `<coordinate>.time_at_stops` (at either stop).
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for s in &self.signals {
            for m in &s.metrics {
                let values: &[f64] = match m {
                    Metric::Peak => &[s.peak, s.peak_time],
                    Metric::Overshoot => &[s.overshoot_percent],
                    Metric::SettlingTime => &[s.settling_time.unwrap_or(f64::NAN)],
                    Metric::Final => &[s.final_value],
                    Metric::Rms => &[s.rms],
                };
                for (k, v) in m.keys().iter().zip(values) {
                    out.push((format!("{}.{k}", s.name), *v));
                }
            }
        }
        for l in &self.limits {
            out.push((format!("{}.time_at_limit", l.name), l.time_at_limit));
        }
        for s in &self.stops {
            out.push((format!("{}.time_at_stops", s.coordinate), s.lower + s.upper));
        }
        out
    }
}

impl fmt::Display for RunSummary {
    /// A table: one line per signal with its unit and the metrics it asked for (`-` for one it
    /// did not, or a value that is not a number), then one line per limited command, then one
    /// per coordinate with end stops.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rms = self
            .signals
            .iter()
            .any(|s| s.metrics.contains(&Metric::Rms));
        let unit_width = self
            .signals
            .iter()
            .map(|s| s.unit.chars().count())
            .chain([4])
            .max()
            .unwrap_or(4);
        write!(
            f,
            "{:<16} {:<unit_width$} {:>13} {:>9} {:>11} {:>13} {:>13}",
            "signal",
            "unit",
            "peak",
            "at [s]",
            "overshoot",
            format!("settle {}%", self.band * 100.0),
            "final"
        )?;
        if rms {
            write!(f, " {:>13}", "rms")?;
        }
        writeln!(f)?;
        for s in &self.signals {
            let has = |m: Metric| s.metrics.contains(&m);
            let number = |m: Metric, v: f64| {
                if has(m) && !v.is_nan() {
                    format!("{v:.6e}")
                } else {
                    "-".into()
                }
            };
            let peak_time = if has(Metric::Peak) && !s.peak.is_nan() {
                format!("{:.3}", s.peak_time)
            } else {
                "-".into()
            };
            let overshoot = if has(Metric::Overshoot) && !s.overshoot_percent.is_nan() {
                format!("{:.2}%", s.overshoot_percent)
            } else {
                "-".into()
            };
            let settle = match (has(Metric::SettlingTime), s.settling_time) {
                (false, _) => "-".into(),
                (true, None) => "not settled".into(),
                (true, Some(t)) => format!("{t:.3} s"),
            };
            let unit = if s.unit.is_empty() { "-" } else { &s.unit };
            write!(
                f,
                "{:<16} {unit:<unit_width$} {:>13} {peak_time:>9} {overshoot:>11} {settle:>13} {:>13}",
                s.name,
                number(Metric::Peak, s.peak),
                number(Metric::Final, s.final_value),
            )?;
            if rms {
                write!(f, " {:>13}", number(Metric::Rms, s.rms))?;
            }
            writeln!(f)?;
        }
        for l in &self.limits {
            let unit = if l.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", l.unit)
            };
            writeln!(
                f,
                "{:<16} at its limit [{}, {}]{unit} for {:.3} s",
                l.name, l.bounds.0, l.bounds.1, l.time_at_limit
            )?;
        }
        for s in &self.stops {
            writeln!(
                f,
                "{:<16} at its end stops for {:.3} s (lower {:.3} s, upper {:.3} s)",
                s.coordinate,
                s.lower + s.upper,
                s.lower,
                s.upper
            )?;
        }
        Ok(())
    }
}

/// How far one signal of two runs is apart.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// The signal.
    pub name: String,
    /// `max_j |a_j − b_j|` over the common samples.
    pub max_abs: f64,
    /// `max_abs / max_j |b_j|` (the reference run's peak magnitude).
    pub relative: f64,
}

/// The largest difference of each signal in `names` between `a` and the reference `b`, over
/// the samples they share by index (runs of the same scenario have the same sample times).
pub fn compare(
    a: &Trajectory,
    b: &Trajectory,
    names: &[&str],
) -> Result<Vec<Difference>, SummaryError> {
    names
        .iter()
        .map(|&name| {
            let column = |traj: &Trajectory| {
                traj.column(name)
                    .ok_or_else(|| SummaryError::UnknownSignal {
                        name: name.to_string(),
                        available: traj.signal_names().collect::<Vec<_>>().join(", "),
                    })
            };
            let (va, vb) = (column(a)?, column(b)?);
            let max_abs = va
                .iter()
                .zip(&vb)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            let scale = vb.iter().fold(0.0f64, |s, y| s.max(y.abs()));
            Ok(Difference {
                name: name.to_string(),
                max_abs,
                relative: if scale > 0.0 {
                    max_abs / scale
                } else {
                    max_abs
                },
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `v = sin(2π t)` over one period, in rad, sampled 1000 times, and an all-NaN output.
    fn sine() -> Trajectory {
        let mut traj = Trajectory {
            state_names: vec!["v".into()],
            state_units: vec!["rad".into()],
            output_names: vec!["gone".into()],
            ..Trajectory::default()
        };
        for j in 0..1000 {
            let t = f64::from(j) / 1000.0;
            traj.push(t, &[(std::f64::consts::TAU * t).sin()], &[], &[f64::NAN]);
        }
        traj
    }

    #[test]
    fn a_signal_without_a_target_reports_no_step_metrics() {
        let request = SignalRequest::new("v", None);
        let s = summarize(&sine(), std::slice::from_ref(&request), 0.02, &[]).unwrap();
        let names: Vec<String> = s.metrics().into_iter().map(|(n, _)| n).collect();
        assert_eq!(names, ["v.peak", "v.peak_time", "v.final"]);
        assert_eq!(names, request.metric_names());
        let table = s.to_string();
        assert!(table.lines().skip(1).all(|l| !l.contains('%')), "{table}");
        assert!(
            table
                .lines()
                .nth(1)
                .unwrap()
                .starts_with("v                rad "),
            "{table}"
        );
        let step = SignalRequest::new("v", Some(0.0));
        assert_eq!(step.metric_names().len(), 5);
    }

    #[test]
    fn rms_is_the_closed_form_and_an_all_nan_column_prints_dashes() {
        let request = SignalRequest {
            metrics: vec![Metric::Rms, Metric::Peak, Metric::Final],
            ..SignalRequest::new("v", None)
        };
        let gone = SignalRequest::new("gone", None);
        let s = summarize(&sine(), &[request, gone], 0.02, &[]).unwrap();
        // The RMS of a sine over whole periods is 1/√2.
        assert!((s.signals[0].rms - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        let table = s.to_string();
        let gone = table.lines().find(|l| l.starts_with("gone")).unwrap();
        assert!(!gone.contains("NaN") && !gone.contains("inf"), "{table}");
        assert_eq!(
            gone.split_whitespace().collect::<Vec<_>>(),
            ["gone", "-", "-", "-", "-", "-", "-", "-"]
        );
    }
}
