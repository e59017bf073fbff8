//! [`Decimator`]: a bounded copy of a long run for its plot. The span is cut into time columns
//! (about two per pixel of a plot's width); a run of at most two samples per column is kept
//! whole, a longer one as each signal's smallest and largest value per column, so peaks
//! survive however many samples the run has. [`decimate_line`] does the same for one line of a
//! plot already in memory.

use gimbalgen_runtime::{Model, Trajectory};

/// Samples per plot: at most two per column.
pub struct Decimator {
    /// The names, and every sample while there are at most two per column.
    whole: Trajectory,
    kept_whole: bool,
    t0: f64,
    t_end: f64,
    sizes: (usize, usize),
    columns: Vec<Option<Column>>,
}

/// One time column: its first and last sample time and each signal's extremes.
struct Column {
    first: f64,
    last: f64,
    /// Per signal (states, inputs, outputs): (smallest, its time), (largest, its time).
    extremes: Vec<[(f64, f64); 2]>,
}

impl Decimator {
    /// For the signals of `model` sampled from `t0` to `t_end` in `columns` time columns.
    pub fn new<M: Model + ?Sized>(model: &M, t0: f64, t_end: f64, columns: usize) -> Self {
        let mut slots = Vec::new();
        slots.resize_with(columns.max(1), || None);
        Self {
            whole: Trajectory::new(model),
            kept_whole: true,
            t0,
            t_end,
            sizes: (model.n_states(), model.n_inputs()),
            columns: slots,
        }
    }

    /// Takes the sample `(t, x, u, y)`.
    pub fn push(&mut self, t: f64, x: &[f64], u: &[f64], y: &[f64]) {
        if self.kept_whole {
            if self.whole.len() < 2 * self.columns.len() {
                self.whole.push(t, x, u, y);
            } else {
                self.kept_whole = false;
                self.whole.t = Vec::new();
                self.whole.x = Vec::new();
                self.whole.u = Vec::new();
                self.whole.y = Vec::new();
            }
        }
        let n = self.columns.len();
        let span = self.t_end - self.t0;
        let k = if span > 0.0 {
            (((t - self.t0) / span * n as f64).floor().max(0.0) as usize).min(n - 1)
        } else {
            0
        };
        let values = x.iter().chain(u).chain(y).copied();
        match &mut self.columns[k] {
            None => {
                self.columns[k] = Some(Column {
                    first: t,
                    last: t,
                    extremes: values.map(|v| [(v, t), (v, t)]).collect(),
                });
            }
            Some(c) => {
                c.last = t;
                for ([lo, hi], v) in c.extremes.iter_mut().zip(values) {
                    if v < lo.0 {
                        *lo = (v, t);
                    }
                    if v > hi.0 {
                        *hi = (v, t);
                    }
                }
            }
        }
    }

    /// The samples to plot: every sample, or per column two: at its first time each signal's
    /// extreme that came first, at its last time the other.
    pub fn finish(self) -> Trajectory {
        if self.kept_whole {
            return self.whole;
        }
        let mut out = self.whole;
        let (nx, nu) = self.sizes;
        let mut push = |t: f64, row: Vec<f64>| {
            out.push(t, &row[..nx], &row[nx..nx + nu], &row[nx + nu..]);
        };
        for c in self.columns.into_iter().flatten() {
            let ordered = |e: &[(f64, f64); 2]| {
                if e[0].1 <= e[1].1 {
                    [e[0].0, e[1].0]
                } else {
                    [e[1].0, e[0].0]
                }
            };
            push(c.first, c.extremes.iter().map(|e| ordered(e)[0]).collect());
            if c.last > c.first {
                push(c.last, c.extremes.iter().map(|e| ordered(e)[1]).collect());
            }
        }
        out
    }
}

/// The line through `(t[k], v[k])` for drawing `columns` pixel columns wide over the time
/// range `range`: cut at non-finite values into segments, and within each segment a column of
/// more than two samples kept as its smallest and largest value, in time order, so the drawn
/// line covers the same pixels with at most two points per column.
pub fn decimate_line(
    t: &[f64],
    v: &[f64],
    range: (f64, f64),
    columns: usize,
) -> Vec<Vec<(f64, f64)>> {
    let columns = columns.max(1);
    let span = range.1 - range.0;
    let column = |t: f64| {
        if span > 0.0 {
            ((t - range.0) / span * columns as f64)
                .floor()
                .clamp(0.0, (columns - 1) as f64) as usize
        } else {
            0
        }
    };
    let mut segments = Vec::new();
    let mut segment: Vec<(f64, f64)> = Vec::new();
    let mut current: Option<Pending> = None;
    let flush = |current: &mut Option<Pending>, segment: &mut Vec<(f64, f64)>| {
        if let Some(c) = current.take() {
            if c.count <= 2 {
                segment.push(c.first);
                if c.count == 2 {
                    segment.push(c.last);
                }
            } else if c.lo.0 <= c.hi.0 {
                segment.extend([c.lo, c.hi]);
            } else {
                segment.extend([c.hi, c.lo]);
            }
        }
    };
    for (&t, &v) in t.iter().zip(v) {
        if !(t.is_finite() && v.is_finite()) {
            flush(&mut current, &mut segment);
            if !segment.is_empty() {
                segments.push(std::mem::take(&mut segment));
            }
            continue;
        }
        let k = column(t);
        let p = (t, v);
        match &mut current {
            Some(c) if c.column == k => {
                c.count += 1;
                if v < c.lo.1 {
                    c.lo = p;
                }
                if v > c.hi.1 {
                    c.hi = p;
                }
                c.last = p;
            }
            _ => {
                flush(&mut current, &mut segment);
                current = Some(Pending {
                    column: k,
                    count: 1,
                    first: p,
                    lo: p,
                    hi: p,
                    last: p,
                });
            }
        }
    }
    flush(&mut current, &mut segment);
    if !segment.is_empty() {
        segments.push(segment);
    }
    segments
}

/// The samples of one pixel column of [`decimate_line`] so far: how many, the first, the
/// smallest, the largest and the last.
struct Pending {
    column: usize,
    count: usize,
    first: (f64, f64),
    lo: (f64, f64),
    hi: (f64, f64),
    last: (f64, f64),
}

#[cfg(test)]
mod tests {
    use super::{Decimator, decimate_line};

    #[test]
    fn a_plot_line_keeps_its_extremes_and_breaks_at_gaps() {
        // 10,000 samples of a fast sine over 100 columns, a NaN in the middle.
        let n = 10_000;
        let t: Vec<f64> = (0..n).map(|k| k as f64 / n as f64).collect();
        let mut v: Vec<f64> = t.iter().map(|t| (700.0 * t).sin()).collect();
        v[1234] = 3.0;
        v[5000] = f64::NAN;
        let segments = decimate_line(&t, &v, (0.0, 1.0), 100);
        assert_eq!(segments.len(), 2);
        let points: Vec<(f64, f64)> = segments.concat();
        assert!(points.len() <= 2 * 100 + 2, "{}", points.len());
        assert!(points.contains(&(t[1234], 3.0)));
        let lowest = points.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!(lowest < -0.999, "{lowest}");
        assert!(points.windows(2).all(|w| w[1].0 > w[0].0));
        assert!(segments[0].last().unwrap().0 < 0.5 && segments[1][0].0 > 0.5);
        // Few samples per column: kept as they are.
        let few = decimate_line(&t[..50], &v[..50], (0.0, 0.005), 100);
        assert_eq!(
            few,
            vec![
                t[..50]
                    .iter()
                    .copied()
                    .zip(v[..50].iter().copied())
                    .collect::<Vec<_>>()
            ]
        );
    }
    use gimbalgen_test_support::models::Oscillator;

    #[test]
    fn a_short_run_is_kept_whole() {
        let mut d = Decimator::new(&Oscillator { omega: 1.0 }, 0.0, 1.0, 11);
        for j in 0..=20 {
            let t = j as f64 / 20.0;
            d.push(t, &[t, -t], &[], &[2.0 * t]);
        }
        let traj = d.finish();
        assert_eq!(traj.len(), 21);
        assert_eq!(traj.y[7], vec![2.0 * (7.0 / 20.0)]);
        assert_eq!(traj.x[20], vec![1.0, -1.0]);
    }

    #[test]
    fn a_long_run_keeps_each_columns_extremes_and_its_peaks() {
        // A fast sine with one spike: 100,000 samples into 50 columns.
        let n = 100_000;
        let mut d = Decimator::new(&Oscillator { omega: 1.0 }, 0.0, 1.0, 50);
        let mut peak = (0.0, 0.0);
        for j in 0..=n {
            let t = j as f64 / n as f64;
            let mut v = (2000.0 * t).sin();
            if j == 31_337 {
                v = 7.5;
                peak = (t, v);
            }
            d.push(t, &[v, 0.0], &[], &[-v]);
        }
        let traj = d.finish();
        assert!(traj.len() <= 100, "{}", traj.len());
        let x = traj.column("x").unwrap();
        let y = traj.column("position").unwrap();
        assert_eq!(x.iter().copied().fold(f64::MIN, f64::max), peak.1);
        assert_eq!(y.iter().copied().fold(f64::MAX, f64::min), -peak.1);
        // Every column swings through nearly the whole sine.
        let lows = x.iter().filter(|v| **v < -0.99).count();
        assert!(lows >= 49, "{lows}");
        assert!(traj.t.windows(2).all(|w| w[1] > w[0]));
    }
}
