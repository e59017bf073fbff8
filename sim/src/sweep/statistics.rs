//! The statistics of a sweep's columns, accumulated row by row without keeping the rows
//! ([`Statistics`], [`ColumnStats`]), and their CSV form.

use super::percentiles::Percentiles;
use super::table::SweepRow;
use std::io::{self, Write};

/// The values kept for exact percentiles, over all columns: 2²² (32 MiB); each column keeps
/// its share, and past it reports the P² estimate.
pub const EXACT_PERCENTILE_VALUES: usize = 1 << 22;

/// The statistics of a sweep's columns over its successful runs, accumulated row by row:
/// per column the count of finite values, their sum (the mean is sum / count, as a two-pass
/// mean would add them), Welford's running mean and sum of squared deviations, the extremes
/// and the runs they came from, and the percentiles ([`Percentiles`]: exact while the
/// column's share of [`EXACT_PERCENTILE_VALUES`] holds its values, else estimated).
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    names: Vec<String>,
    columns: Vec<Accumulator>,
}

#[derive(Debug, Clone, PartialEq)]
struct Accumulator {
    count: usize,
    sum: f64,
    mean: f64,
    m2: f64,
    min: (f64, usize),
    max: (f64, usize),
    percentiles: Percentiles,
}

impl Statistics {
    /// No rows yet, for these parameter and metric columns.
    pub fn new(params: &[String], metrics: &[String]) -> Self {
        let columns = (params.len() + metrics.len()).max(1);
        Self::with_exact_limit(params, metrics, EXACT_PERCENTILE_VALUES / columns)
    }

    /// No rows yet; each column's percentiles exact for up to `limit` values.
    pub fn with_exact_limit(params: &[String], metrics: &[String], limit: usize) -> Self {
        let empty = Accumulator {
            count: 0,
            sum: 0.0,
            mean: 0.0,
            m2: 0.0,
            min: (f64::INFINITY, 0),
            max: (f64::NEG_INFINITY, 0),
            percentiles: Percentiles::new(limit),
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
            if v < a.min.0 {
                a.min = (v, row.run);
            }
            if v > a.max.0 {
                a.max = (v, row.run);
            }
            a.percentiles.add(v);
        }
    }

    /// Each column's statistics; a value a column has too few finite values for is `None`.
    pub fn columns(&self) -> Vec<ColumnStats> {
        self.names
            .iter()
            .zip(&self.columns)
            .map(|(name, a)| {
                let some = |v: f64| (a.count > 0).then_some(v);
                let percentiles = a.percentiles.values();
                let level = |k: usize| percentiles.map(|(p, _)| p[k]);
                ColumnStats {
                    name: name.clone(),
                    count: a.count,
                    mean: some(a.sum / a.count as f64),
                    std_dev: (a.count > 1).then(|| (a.m2 / (a.count - 1) as f64).sqrt()),
                    min: some(a.min.0),
                    p5: level(0),
                    median: level(1),
                    p95: level(2),
                    max: some(a.max.0),
                    min_run: (a.count > 0).then_some(a.min.1),
                    max_run: (a.count > 0).then_some(a.max.1),
                    exact_percentiles: percentiles.is_none_or(|(_, exact)| exact),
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
    /// 5th percentile.
    pub p5: Option<f64>,
    /// Median (50th percentile).
    pub median: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
    /// The run of the smallest (the first, of equal ones).
    pub min_run: Option<usize>,
    /// The run of the largest (the first, of equal ones).
    pub max_run: Option<usize>,
    /// Whether the percentiles are exact (else the P² estimate, past the values kept).
    pub exact_percentiles: bool,
}

/// Writes `stats` as CSV: `column,count,mean,std_dev,min,p5,median,p95,max,min_run,max_run,
/// percentiles` (`exact` or `estimated`); a value a column does not have is an empty field.
pub fn write_statistics_csv<W: Write>(stats: &[ColumnStats], mut w: W) -> io::Result<()> {
    writeln!(
        w,
        "column,count,mean,std_dev,min,p5,median,p95,max,min_run,max_run,percentiles"
    )?;
    let field = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let run = |v: Option<usize>| v.map_or(String::new(), |v| v.to_string());
    for s in stats {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            s.name,
            s.count,
            field(s.mean),
            field(s.std_dev),
            field(s.min),
            field(s.p5),
            field(s.median),
            field(s.p95),
            field(s.max),
            run(s.min_run),
            run(s.max_run),
            if s.exact_percentiles {
                "exact"
            } else {
                "estimated"
            }
        )?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::Statistics;
    use crate::sweep::SweepRow;

    fn row(run: usize, v: f64, error: bool) -> SweepRow {
        SweepRow {
            run,
            params: vec![v],
            metrics: vec![f64::NAN],
            error: error.then(|| "failed".into()),
        }
    }

    #[test]
    fn columns_give_percentiles_and_the_runs_of_the_extremes_and_empty_ones_nothing() {
        let mut s = Statistics::new(&["a".into()], &["m.peak".into()]);
        for (r, v) in [3.0, 9.0, 1.0, 7.0, 5.0].into_iter().enumerate() {
            s.add(&row(r, v, false));
        }
        s.add(&row(5, 100.0, true));
        let [a, m] = &s.columns()[..] else { panic!() };
        assert_eq!((a.count, a.min, a.max), (5, Some(1.0), Some(9.0)));
        assert_eq!((a.min_run, a.max_run), (Some(2), Some(1)));
        // numpy.percentile([3, 9, 1, 7, 5], [5, 50, 95]) == [1.4, 5.0, 8.6]
        for (got, want) in [a.p5, a.median, a.p95].iter().zip([1.4, 5.0, 8.6]) {
            assert!((got.unwrap() - want).abs() < 1e-12);
        }
        assert!(a.exact_percentiles);
        assert_eq!(m.count, 0);
        assert_eq!((m.mean, m.p5, m.max, m.max_run), (None, None, None, None));
    }

    #[test]
    fn past_the_exact_limit_the_percentiles_are_estimated_and_say_so() {
        let mut s = Statistics::with_exact_limit(&["a".into()], &[], 100);
        for r in 0..1000 {
            s.add(&row(r, r as f64, false));
        }
        let a = &s.columns()[0];
        assert!(!a.exact_percentiles);
        // Of 0..999: 49.95, 499.5, 949.05 exactly.
        for (got, want) in [a.p5, a.median, a.p95].iter().zip([49.95, 499.5, 949.05]) {
            assert!((got.unwrap() - want).abs() < 5.0, "{got:?} vs {want}");
        }
    }
}
