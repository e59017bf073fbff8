//! The plots of `gimbalgen sweep`: a histogram of every summarized metric (a grid of at most
//! [`PER_PAGE`] per PNG, `<rows>_histograms.png`, `_histograms_2.png`, ...) and the envelope of
//! one signal across the runs (`<rows>_envelope.png`), beside the rows' CSV file.
//!
//! Both keep memory bounded for any number of runs: the envelope is folded in run by run
//! ([`EnvelopeFeed`] on the worker threads, [`EnvelopeSum`] in run order), and the histograms are filled by reading the rows' CSV file back line by
//! line once the statistics have given each metric's range.

use crate::error::CliError;
use gimbalgen_sim::output::envelope::{Envelope, EnvelopeGrid, RunProfile, save_envelope};
use gimbalgen_sim::output::histogram::{Histogram, bins_for, save_histograms};
use gimbalgen_sim::scenario::ScenarioRun;
use gimbalgen_sim::sweep::ColumnStats;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Histograms per PNG.
const PER_PAGE: usize = 24;
/// Time bins of the envelope.
const ENVELOPE_BINS: usize = 500;

/// What the sweep's runs feed into the plots (read on the worker threads): each run's profile
/// of the envelope's signal, and once the units of the summarized signals.
pub(super) struct EnvelopeFeed {
    grid: EnvelopeGrid,
    /// The signals of the metrics, and from the first run that has them their units.
    signals: Vec<String>,
    units: OnceLock<Vec<String>>,
}

/// The envelope the runs' profiles are folded into, in run order.
pub(super) struct EnvelopeSum {
    envelope: Envelope,
    /// The trajectory's signals, when a run lacked the envelope's signal.
    missing: Option<String>,
}

impl EnvelopeFeed {
    /// An envelope of `signal` (default: the first metric's signal) from `t0` to `t_end`, and
    /// the sum its runs go into.
    pub(super) fn new(
        signal: Option<&str>,
        metrics: &[String],
        t0: f64,
        t_end: f64,
    ) -> Option<(Self, EnvelopeSum)> {
        let signals: Vec<String> = metrics
            .iter()
            .map(|m| {
                m.rsplit_once('.')
                    .map_or(m.as_str(), |(s, _)| s)
                    .to_string()
            })
            .collect();
        let signal = signal
            .map(str::to_string)
            .or_else(|| signals.first().cloned())?;
        let grid = EnvelopeGrid {
            signal,
            t0,
            t_end,
            bins: ENVELOPE_BINS,
        };
        let sum = EnvelopeSum {
            envelope: Envelope::new(grid.clone()),
            missing: None,
        };
        let feed = Self {
            grid,
            signals,
            units: OnceLock::new(),
        };
        Some((feed, sum))
    }

    /// Taken from each run on the worker threads: its profile, or the available signal names
    /// when it lacks the envelope's signal.
    pub(super) fn observe(&self, run: &ScenarioRun) -> Result<RunProfile, String> {
        let traj = &run.run.trajectory;
        self.units.get_or_init(|| {
            self.signals
                .iter()
                .map(|s| traj.unit(s).unwrap_or("").to_string())
                .collect()
        });
        self.grid
            .profile(traj)
            .ok_or_else(|| traj.signal_names().collect::<Vec<_>>().join(", "))
    }

    /// The unit of `metric` (`<signal>.<kind>`): its signal's for values, seconds for times,
    /// percent for overshoots; empty when unknown.
    fn metric_unit(&self, metric: &str) -> String {
        let (signal, kind) = metric.rsplit_once('.').unwrap_or((metric, ""));
        match kind {
            "peak_time" | "settling_time" | "time_at_limit" | "time_at_stops" => "s".into(),
            "overshoot_pct" => "%".into(),
            "peak" | "final" => self
                .units
                .get()
                .and_then(|u| {
                    let i = self.signals.iter().position(|s| s == signal)?;
                    u.get(i).cloned()
                })
                .unwrap_or_default(),
            _ => String::new(),
        }
    }
}

impl EnvelopeSum {
    /// Folds in what [`EnvelopeFeed::observe`] took from a run (in run order).
    pub(super) fn add(&mut self, observed: Result<RunProfile, String>) {
        match observed {
            Ok(profile) => self.envelope.add(&profile),
            Err(available) => {
                self.missing.get_or_insert(available);
            }
        }
    }
}

/// The file beside `rows` named `<stem>_<suffix>`.
fn beside(rows: &Path, suffix: &str) -> PathBuf {
    let stem = rows.file_stem().and_then(|s| s.to_str()).unwrap_or("sweep");
    rows.with_file_name(format!("{stem}_{suffix}"))
}

/// Draws the histograms of the metrics in `stats` from the rows' CSV file `rows`, and the
/// envelope of `feed` if given; returns the files written. `title` names the sweep.
pub(super) fn write_sweep_plots(
    rows: &Path,
    stats: &[ColumnStats],
    metrics: &[String],
    envelope: Option<&(EnvelopeFeed, EnvelopeSum)>,
    title: &str,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    let feed = envelope.map(|(feed, _)| feed);
    if let Some((feed, sum)) = envelope {
        if let Some(available) = &sum.missing {
            return Err(CliError::usage(format!(
                "--envelope: the runs have no signal named `{}`; available: {available}",
                feed.grid.signal
            )));
        }
        if sum.envelope.runs > 0 {
            let path = beside(rows, "envelope.png");
            save_envelope(
                &sum.envelope,
                &format!(
                    "{title}: {} over {} runs",
                    feed.grid.signal, sum.envelope.runs
                ),
                &path,
            )?;
            written.push(path);
        }
    }
    let mut histograms: Vec<(usize, Histogram)> = Vec::new();
    for (k, m) in metrics.iter().enumerate() {
        let Some(s) = stats.iter().find(|s| &s.name == m) else {
            continue;
        };
        if let (Some(lo), Some(hi)) = (s.min, s.max) {
            let unit = feed.map_or_else(String::new, |f| f.metric_unit(m));
            histograms.push((k, Histogram::new(m, &unit, lo, hi, bins_for(s.count))));
        }
    }
    if histograms.is_empty() {
        return Ok(written);
    }
    fill_from_csv(rows, metrics, &mut histograms)?;
    let histograms: Vec<Histogram> = histograms.into_iter().map(|(_, h)| h).collect();
    for (page, chunk) in histograms.chunks(PER_PAGE).enumerate() {
        let path = if page == 0 {
            beside(rows, "histograms.png")
        } else {
            beside(rows, &format!("histograms_{}.png", page + 1))
        };
        save_histograms(chunk, &format!("{title}: metrics of the runs"), &path)?;
        written.push(path);
    }
    Ok(written)
}

/// Counts every row's value of each histogram's metric (`(index in metrics, histogram)`) from
/// the sweep CSV file `rows`, line by line.
fn fill_from_csv(
    rows: &Path,
    metrics: &[String],
    histograms: &mut [(usize, Histogram)],
) -> Result<(), CliError> {
    let read_error = |e: std::io::Error| {
        CliError::usage(format!(
            "cannot read `{}` back for the histograms: {e}",
            rows.display()
        ))
    };
    let file = std::fs::File::open(rows).map_err(read_error)?;
    let mut lines = BufReader::new(file).lines();
    let header = match lines.next() {
        Some(line) => line.map_err(read_error)?,
        None => return Ok(()),
    };
    let columns: Vec<&str> = header.split(',').collect();
    // Every column but the last (`error`, quoted text) is a number.
    let numbers = columns.len().saturating_sub(1);
    let positions: Vec<Option<usize>> = histograms
        .iter()
        .map(|(k, _)| columns.iter().position(|c| *c == metrics[*k]))
        .collect();
    for line in lines {
        let line = line.map_err(read_error)?;
        let fields: Vec<&str> = line.splitn(numbers + 1, ',').collect();
        for ((_, h), p) in histograms.iter_mut().zip(&positions) {
            if let Some(v) = p
                .and_then(|p| fields.get(p))
                .and_then(|f| f.trim().parse::<f64>().ok())
            {
                h.add(v);
            }
        }
    }
    Ok(())
}
