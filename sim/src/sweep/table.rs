//! The rows of a sweep ([`SweepTable`], [`SweepRow`]) and their CSV form.

use super::statistics::{ColumnStats, Statistics};
use std::io::{self, Write};

/// The rows of a sweep (or of merged shards).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// Varied parameter names.
    pub params: Vec<String>,
    /// Metric names.
    pub metrics: Vec<String>,
    /// The rows, by run index.
    pub rows: Vec<SweepRow>,
}

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The run's index in the plan.
    pub run: usize,
    /// Its varied parameters.
    pub params: Vec<f64>,
    /// Its metrics (NaN where the run failed).
    pub metrics: Vec<f64>,
    /// Why it failed, if it did.
    pub error: Option<String>,
}

/// Writes the header of a sweep's CSV: `run`, the parameters, the metrics, `error`.
pub fn write_header<W: Write + ?Sized>(
    w: &mut W,
    params: &[String],
    metrics: &[String],
) -> io::Result<()> {
    let header: Vec<&str> = std::iter::once("run")
        .chain(params.iter().map(String::as_str))
        .chain(metrics.iter().map(String::as_str))
        .chain(std::iter::once("error"))
        .collect();
    writeln!(w, "{}", header.join(","))
}

/// Writes one row of a sweep's CSV.
pub fn write_row<W: Write + ?Sized>(w: &mut W, row: &SweepRow) -> io::Result<()> {
    write!(w, "{}", row.run)?;
    for v in row.params.iter().chain(&row.metrics) {
        write!(w, ",{v}")?;
    }
    let error = row.error.as_deref().unwrap_or("");
    let error = error.replace('"', "\"\"").replace(['\n', '\r'], " ");
    writeln!(w, ",\"{error}\"")
}

impl SweepTable {
    /// Writes the table as CSV: `run`, the parameters, the metrics, `error`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        write_header(&mut w, &self.params, &self.metrics)?;
        for row in &self.rows {
            write_row(&mut w, row)?;
        }
        w.flush()
    }

    /// Per parameter and metric: count of finite values, mean, standard deviation, min, max.
    pub fn statistics(&self) -> Vec<ColumnStats> {
        let mut stats = Statistics::new(&self.params, &self.metrics);
        for row in &self.rows {
            stats.add(row);
        }
        stats.columns()
    }

    /// Number of runs that failed.
    pub fn failures(&self) -> usize {
        self.rows.iter().filter(|r| r.error.is_some()).count()
    }
}
