//! The envelope of a sweep's runs: one signal over time across all runs, as the band between
//! its smallest and largest value, the band of one standard deviation around the mean, and the
//! mean. Memory is bounded by the number of time bins, not of runs: [`EnvelopeGrid::profile`]
//! cuts one run's trajectory into the bins (each bin's min, max and mean over the run's samples
//! in it, or the line interpolated at its middle when it holds none) as the run finishes, and
//! [`Envelope::add`] folds the profile in (running min and max, Welford's mean and variance).
//! [`save_envelope`] draws it.

use super::OutputError;
use super::figure::{FONT_FAMILY, Figure, save_figure};
use super::legend::{GAP, SAMPLE, legend_layout};
use super::plot::{
    Axis, COLORS, DESC_FONT, LABEL_FONT, MARGIN, axis_labels, draw_axes, fail, line_width,
    padded_range, time_title, titled, widest, y_label_area, y_title,
};
use gimbalgen_runtime::Trajectory;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// The time bins an envelope is taken over, and its signal.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeGrid {
    /// The signal.
    pub signal: String,
    /// Start and end time (s).
    pub t0: f64,
    /// See `t0`.
    pub t_end: f64,
    /// Number of equal time bins (at least one).
    pub bins: usize,
}

/// One run cut into an [`EnvelopeGrid`]'s bins: per bin its min, max and mean (NaN where the
/// run has no value, e.g. after it stopped), and the signal's unit.
#[derive(Debug, Clone, PartialEq)]
pub struct RunProfile {
    /// The signal's unit in that run.
    pub unit: String,
    /// Per bin: min, max, mean.
    pub bins: Vec<[f64; 3]>,
}

impl EnvelopeGrid {
    /// The middle of bin `k` (s).
    pub fn center(&self, k: usize) -> f64 {
        self.t0 + (k as f64 + 0.5) * (self.t_end - self.t0) / self.bins.max(1) as f64
    }

    /// `traj` cut into the bins, or `None` if it has no such signal.
    pub fn profile(&self, traj: &Trajectory) -> Option<RunProfile> {
        let values = traj.column(&self.signal)?;
        let n = self.bins.max(1);
        let span = self.t_end - self.t0;
        let mut acc = vec![(f64::INFINITY, f64::NEG_INFINITY, 0.0, 0u32); n];
        for (&t, &v) in traj.t.iter().zip(&values) {
            if !(t.is_finite() && v.is_finite() && t >= self.t0 && t <= self.t_end) {
                continue;
            }
            let k = if span > 0.0 {
                (((t - self.t0) / span * n as f64).floor() as usize).min(n - 1)
            } else {
                0
            };
            let a = &mut acc[k];
            a.0 = a.0.min(v);
            a.1 = a.1.max(v);
            a.2 += v;
            a.3 += 1;
        }
        let bins = acc
            .iter()
            .enumerate()
            .map(|(k, &(lo, hi, sum, count))| {
                if count > 0 {
                    [lo, hi, sum / f64::from(count)]
                } else {
                    let v = interpolate(&traj.t, &values, self.center(k));
                    [v, v, v]
                }
            })
            .collect();
        Some(RunProfile {
            unit: traj.unit(&self.signal).unwrap_or("").to_string(),
            bins,
        })
    }
}

/// The line through `(t, v)` at `at`, NaN outside the samples or next to a non-finite one.
fn interpolate(t: &[f64], v: &[f64], at: f64) -> f64 {
    let j = t.partition_point(|&s| s <= at);
    if j == 0 || j >= t.len() {
        return f64::NAN;
    }
    let (t0, t1, v0, v1) = (t[j - 1], t[j], v[j - 1], v[j]);
    if t1 > t0 {
        v0 + (v1 - v0) * (at - t0) / (t1 - t0)
    } else {
        v0
    }
}

/// A signal across runs, bin by bin: count, min, max, mean, and the sum of squared deviations
/// of the runs' bin means (Welford).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// The bins.
    pub grid: EnvelopeGrid,
    /// The signal's unit (from the first run).
    pub unit: String,
    /// Runs added.
    pub runs: u64,
    bins: Vec<Bin>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Bin {
    count: u64,
    min: f64,
    max: f64,
    mean: f64,
    m2: f64,
}

impl Envelope {
    /// An empty envelope over `grid`.
    pub fn new(grid: EnvelopeGrid) -> Self {
        let bins = vec![
            Bin {
                count: 0,
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
                mean: 0.0,
                m2: 0.0,
            };
            grid.bins.max(1)
        ];
        Self {
            grid,
            unit: String::new(),
            runs: 0,
            bins,
        }
    }

    /// Folds in one run's profile (from this envelope's grid).
    pub fn add(&mut self, profile: &RunProfile) {
        if self.runs == 0 {
            self.unit = profile.unit.clone();
        }
        self.runs += 1;
        for (b, &[lo, hi, mean]) in self.bins.iter_mut().zip(&profile.bins) {
            if !(lo.is_finite() && hi.is_finite() && mean.is_finite()) {
                continue;
            }
            b.count += 1;
            b.min = b.min.min(lo);
            b.max = b.max.max(hi);
            let d = mean - b.mean;
            b.mean += d / b.count as f64;
            b.m2 += d * (mean - b.mean);
        }
    }

    /// Bin `k`: how many runs have a value there, the smallest and largest value, the mean of
    /// the runs' bin means and their standard deviation (0 for one run); `None` where no run
    /// has a value.
    pub fn bin(&self, k: usize) -> Option<(u64, f64, f64, f64, f64)> {
        let b = self.bins.get(k)?;
        (b.count > 0).then(|| {
            let std = if b.count > 1 {
                (b.m2 / (b.count - 1) as f64).sqrt()
            } else {
                0.0
            };
            (b.count, b.min, b.max, b.mean, std)
        })
    }
}

/// Draws `envelope` under `title` into `path` (`.png` or `.svg`), creating its folder. Fails
/// without a run in it.
pub fn save_envelope(
    envelope: &Envelope,
    title: &str,
    path: impl AsRef<Path>,
) -> Result<(), OutputError> {
    if (0..envelope.bins.len()).all(|k| envelope.bin(k).is_none()) {
        return Err(OutputError::NothingToPlot {
            reason: format!("no run has values of `{}`", envelope.grid.signal),
        });
    }
    save_figure(&EnvelopePlot { envelope, title }, path.as_ref())
}

/// One bin as drawn: its middle time and the values across runs.
struct Drawn {
    t: f64,
    min: f64,
    max: f64,
    mean: f64,
    std: f64,
}

/// An envelope ready to draw.
struct EnvelopePlot<'a> {
    envelope: &'a Envelope,
    title: &'a str,
}

const SIZE: (u32, u32) = (1000, 420);
const LEGEND_ROW: u32 = 18;

impl Figure for EnvelopePlot<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        s: u32,
    ) -> Result<(), String> {
        let env = self.envelope;
        let body = titled(root, self.title, s)?;
        // Runs of consecutive bins with values.
        let mut runs_of_bins: Vec<Vec<Drawn>> = vec![Vec::new()];
        for k in 0..env.bins.len() {
            match env.bin(k) {
                Some((_, min, max, mean, std)) => {
                    runs_of_bins.last_mut().into_iter().for_each(|r| {
                        r.push(Drawn {
                            t: env.grid.center(k),
                            min,
                            max,
                            mean,
                            std,
                        });
                    });
                }
                None => runs_of_bins.push(Vec::new()),
            }
        }
        runs_of_bins.retain(|r| !r.is_empty());
        let all = runs_of_bins.iter().flatten();
        let y_range = padded_range(all.flat_map(|b| [b.min, b.max]), 0.05);
        let x_range = padded_range([env.grid.t0, env.grid.t_end].into_iter(), 0.0);
        let font: TextStyle = (FONT_FAMILY, LABEL_FONT * s).into_font().into();
        let (x_labels, y_labels) = (axis_labels(&x_range, 10), axis_labels(&y_range, 8));
        let y_ticks = RangedCoordf64::from(y_range.clone()).key_points(8);
        let label_width = widest(root, y_ticks.iter().map(|&v| y_labels.label(v)), &font)?;
        let color = COLORS[0];
        let entries = [
            (format!("min–max of {} runs", env.runs), color.mix(0.18)),
            ("mean ± 1 std dev".to_string(), color.mix(0.4)),
            ("mean".to_string(), color.to_rgba()),
        ];
        let widths: Vec<u32> = entries
            .iter()
            .map(|(t, _)| widest(root, std::iter::once(t.clone()), &font).map(|w| w.div_ceil(s)))
            .collect::<Result<_, _>>()?;
        let layout = legend_layout(&widths, LEGEND_ROW, SIZE.1);
        let (w, _) = body.dim_in_pixel();
        let (chart_area, legend_area) =
            body.split_horizontally(w.saturating_sub((layout.width + MARGIN) * s));
        let x_fmt = |v: &f64| x_labels.label(*v);
        let y_fmt = |v: &f64| y_labels.label(*v);
        let names = [env.grid.signal.clone()];
        let units = [env.unit.clone()];
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(MARGIN * s)
            .x_label_area_size(42 * s)
            .y_label_area_size(y_label_area(label_width, s))
            .build_cartesian_2d(x_range, y_range)
            .map_err(fail)?;
        let y_desc = y_title(&names, &units, y_labels.annotation().as_deref());
        draw_axes(
            &mut chart,
            [
                Axis::new(10, time_title(x_labels.annotation().as_deref()), &x_fmt),
                Axis::new(8, y_desc, &y_fmt),
            ],
            &font,
            DESC_FONT * s,
            s,
        )?;
        for bins in &runs_of_bins {
            let band = |lo: &dyn Fn(&Drawn) -> f64, hi: &dyn Fn(&Drawn) -> f64| {
                let mut points: Vec<(f64, f64)> = bins.iter().map(|b| (b.t, hi(b))).collect();
                points.extend(bins.iter().rev().map(|b| (b.t, lo(b))));
                points
            };
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band(&|b| b.min, &|b| b.max),
                    entries[0].1.filled(),
                )))
                .map_err(fail)?;
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band(&|b| b.mean - b.std, &|b| b.mean + b.std),
                    entries[1].1.filled(),
                )))
                .map_err(fail)?;
            chart
                .draw_series(LineSeries::new(
                    bins.iter().map(|b| (b.t, b.mean)),
                    color.stroke_width(line_width(s)),
                ))
                .map_err(fail)?;
        }
        let top = (MARGIN * s) as i32;
        legend_area
            .draw(&Rectangle::new(
                [
                    (0, top),
                    (
                        (layout.width * s) as i32 - 1,
                        top + (layout.height * s) as i32,
                    ),
                ],
                BLACK.mix(0.25).stroke_width(s),
            ))
            .map_err(fail)?;
        for (i, (text, style)) in entries.iter().enumerate() {
            let (x, y) = layout.entry(i, LEGEND_ROW);
            let (x, y) = ((x * s) as i32, top + (y * s) as i32);
            let mid = y + (LEGEND_ROW * s / 2) as i32;
            let len = (SAMPLE * s) as i32;
            if i < 2 {
                let h = (5 * s) as i32;
                legend_area
                    .draw(&Rectangle::new(
                        [(x, mid - h), (x + len, mid + h)],
                        style.filled(),
                    ))
                    .map_err(fail)?;
            } else {
                legend_area
                    .draw(&PathElement::new(
                        vec![(x, mid), (x + len, mid)],
                        color.stroke_width(line_width(s)),
                    ))
                    .map_err(fail)?;
            }
            legend_area
                .draw_text(
                    text,
                    &font.pos(Pos::new(HPos::Left, VPos::Center)),
                    (x + ((SAMPLE + GAP) * s) as i32, mid),
                )
                .map_err(fail)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{Envelope, EnvelopeGrid, RunProfile};
    use crate::random::Rng;

    fn grid(bins: usize) -> EnvelopeGrid {
        EnvelopeGrid {
            signal: "x".into(),
            t0: 0.0,
            t_end: 1.0,
            bins,
        }
    }

    #[test]
    fn the_envelope_equals_the_statistics_of_all_runs_kept_in_memory() {
        // 500 runs of 3 bins; the truth from the kept values.
        let mut rng = Rng::for_run(7, 0);
        let mut env = Envelope::new(grid(3));
        let mut kept: Vec<[f64; 3]> = Vec::new();
        for _ in 0..500 {
            let means = [
                2.0 * rng.uniform() - 1.0,
                2.0 + rng.uniform(),
                1e-8 * rng.normal(),
            ];
            kept.push(means);
            env.add(&RunProfile {
                unit: "rad".into(),
                bins: means.iter().map(|&m| [m - 0.5, m + 0.5, m]).collect(),
            });
        }
        assert_eq!((env.runs, env.unit.as_str()), (500, "rad"));
        for k in 0..3 {
            let column: Vec<f64> = kept.iter().map(|r| r[k]).collect();
            let n = column.len() as f64;
            let mean = column.iter().sum::<f64>() / n;
            let std = (column.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let lo = column.iter().copied().fold(f64::MAX, f64::min) - 0.5;
            let hi = column.iter().copied().fold(f64::MIN, f64::max) + 0.5;
            let (count, min, max, m, s) = env.bin(k).unwrap();
            assert_eq!((count, min, max), (500, lo, hi));
            assert!((m - mean).abs() <= 1e-12 * (1.0 + mean.abs()), "{m} {mean}");
            assert!((s - std).abs() <= 1e-9 * std, "{s} {std}");
        }
    }

    #[test]
    fn a_profile_takes_each_bins_extremes_and_interpolates_empty_bins() {
        use gimbalgen_runtime::Trajectory;
        let mut traj = Trajectory {
            state_names: vec!["x".into()],
            state_units: vec!["m".into()],
            ..Trajectory::default()
        };
        // Samples at 0, 0.1, 0.2, 0.3 and 0.8 of v = 10 t; the run stops at 0.8.
        for t in [0.0, 0.1, 0.2, 0.3, 0.8] {
            traj.push(t, &[10.0 * t], &[], &[]);
        }
        let p = grid(4).profile(&traj).unwrap();
        assert_eq!(p.unit, "m");
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(close(p.bins[0], [0.0, 2.0, 1.0]), "{:?}", p.bins[0]);
        assert!(close(p.bins[1], [3.0, 3.0, 3.0]), "{:?}", p.bins[1]);
        // Bin 2 (0.5..0.75) has no sample: the line at 0.625.
        assert!(close(p.bins[2], [6.25, 6.25, 6.25]), "{:?}", p.bins[2]);
        assert!(close(p.bins[3], [8.0, 8.0, 8.0]), "{:?}", p.bins[3]);
        // Without the signal: none.
        let mut other = grid(4);
        other.signal = "y".into();
        assert!(other.profile(&traj).is_none());
        // A stopped run leaves later bins empty, and they count no run.
        let short = EnvelopeGrid {
            t_end: 2.0,
            ..grid(4)
        };
        let p = short.profile(&traj).unwrap();
        assert!(p.bins[3][0].is_nan());
        let mut env = Envelope::new(short);
        env.add(&p);
        assert!(env.bin(3).is_none() && env.bin(0).is_some());
    }
}
