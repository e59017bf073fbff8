//! The statistics of a sweep's columns, accumulated row by row without keeping the rows
//! ([`Statistics`], [`ColumnStats`]), and their CSV form.

use super::table::SweepRow;
use std::io::{self, Write};

/// The statistics of a sweep's columns over its successful runs, accumulated row by row:
/// per column the count of finite values, their sum (the mean is sum / count, as a two-pass
/// mean would add them) and Welford's running mean and sum of squared deviations.
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    names: Vec<String>,
    columns: Vec<Accumulator>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Accumulator {
    count: usize,
    sum: f64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl Statistics {
    /// No rows yet, for these parameter and metric columns.
    pub fn new(params: &[String], metrics: &[String]) -> Self {
        let empty = Accumulator {
            count: 0,
            sum: 0.0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        };
        let names: Vec<String> = params.iter().chain(metrics).cloned().collect();
        Self {
            columns: vec![empty; names.len()],
            names,
        }
    }

    /// Adds `row` if its run succeeded (its finite values; a failed run's are left out).
    pub fn add(&mut self, row: &SweepRow) {
        if row.error.is_some() {
            return;
        }
        for (a, &v) in self
            .columns
            .iter_mut()
            .zip(row.params.iter().chain(&row.metrics))
        {
            if !v.is_finite() {
                continue;
            }
            a.count += 1;
            a.sum += v;
            let delta = v - a.mean;
            a.mean += delta / a.count as f64;
            a.m2 += delta * (v - a.mean);
            a.min = a.min.min(v);
            a.max = a.max.max(v);
        }
    }

    /// Each column's statistics; a value a column has too few finite values for is `None`.
    pub fn columns(&self) -> Vec<ColumnStats> {
        self.names
            .iter()
            .zip(&self.columns)
            .map(|(name, a)| {
                let some = |v: f64| (a.count > 0).then_some(v);
                ColumnStats {
                    name: name.clone(),
                    count: a.count,
                    mean: some(a.sum / a.count as f64),
                    std_dev: (a.count > 1).then(|| (a.m2 / (a.count - 1) as f64).sqrt()),
                    min: some(a.min),
                    max: some(a.max),
                }
            })
            .collect()
    }
}

/// Statistics of one column of a sweep; `None` where the column has no finite values (for
/// the standard deviation: fewer than two).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnStats {
    /// The column.
    pub name: String,
    /// Finite values.
    pub count: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std_dev: Option<f64>,
    /// Smallest.
    pub min: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

/// Writes `stats` as CSV: `column,count,mean,std_dev,min,max`; a value a column does not have
/// is an empty field.
pub fn write_statistics_csv<W: Write>(stats: &[ColumnStats], mut w: W) -> io::Result<()> {
    writeln!(w, "column,count,mean,std_dev,min,max")?;
    let field = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for s in stats {
        writeln!(
            w,
            "{},{},{},{},{},{}",
            s.name,
            s.count,
            field(s.mean),
            field(s.std_dev),
            field(s.min),
            field(s.max)
        )?;
    }
    w.flush()
}
