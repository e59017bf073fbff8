//! Histograms of a sweep's metrics: [`Histogram`] counts values into fixed bins (memory bounded
//! by its bin count, however many runs), [`save_histograms`] draws several as a grid of small
//! charts in one PNG or SVG.

use super::OutputError;
use super::figure::{FONT_FAMILY, Figure, save_figure};
use super::plot::{
    Axis, COLORS, DESC_FONT, LABEL_FONT, MARGIN, TITLE_HEIGHT, axis_labels, draw_axes, fail,
    padded_range, titled, widest, y_label_area,
};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// Counts of one metric's values in equal bins over a range.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// The metric's name, e.g. `theta_1.peak`.
    pub name: String,
    /// Its unit (`rad`, `s`, `%`), empty when unknown.
    pub unit: String,
    lo: f64,
    hi: f64,
    counts: Vec<u64>,
}

impl Histogram {
    /// `bins` (at least one) equal bins over `lo..=hi`; a range without width (every value
    /// the same) or not finite is widened around its middle.
    pub fn new(name: &str, unit: &str, lo: f64, hi: f64, bins: usize) -> Self {
        let range = padded_range([lo, hi].into_iter(), 0.0);
        Self {
            name: name.to_string(),
            unit: unit.to_string(),
            lo: range.start,
            hi: range.end,
            counts: vec![0; bins.max(1)],
        }
    }

    /// Counts `v`; non-finite values and values outside the range are left out.
    pub fn add(&mut self, v: f64) {
        if !(v >= self.lo && v <= self.hi) {
            return;
        }
        let n = self.counts.len();
        let k = ((v - self.lo) / (self.hi - self.lo) * n as f64).floor() as usize;
        self.counts[k.min(n - 1)] += 1;
    }

    /// The counts, bin by bin.
    pub fn counts(&self) -> &[u64] {
        &self.counts
    }

    /// The lower and upper edge of bin `k`.
    pub fn edges(&self, k: usize) -> (f64, f64) {
        let w = (self.hi - self.lo) / self.counts.len() as f64;
        (self.lo + k as f64 * w, self.lo + (k + 1) as f64 * w)
    }

    /// The values counted.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }
}

/// A bin count for `n` values: Rice's rule `2·n^(1/3)`, from 5 to 50.
pub fn bins_for(n: usize) -> usize {
    ((2.0 * (n as f64).cbrt()).ceil() as usize).clamp(5, 50)
}

/// Charts per row of a grid.
const COLUMNS: usize = 4;
/// Size of one chart (px).
const CELL: (u32, u32) = (350, 250);

/// Draws `histograms` (at least one) as a grid, four per row, under `title` into `path` (`.png`
/// or `.svg`), creating its folder.
pub fn save_histograms(
    histograms: &[Histogram],
    title: &str,
    path: impl AsRef<Path>,
) -> Result<(), OutputError> {
    if histograms.is_empty() {
        return Err(OutputError::NothingToPlot {
            reason: "no histograms were given".into(),
        });
    }
    save_figure(&Grid { histograms, title }, path.as_ref())
}

/// A grid of histograms ready to draw.
struct Grid<'a> {
    histograms: &'a [Histogram],
    title: &'a str,
}

impl Figure for Grid<'_> {
    fn size(&self) -> (u32, u32) {
        let columns = self.histograms.len().min(COLUMNS) as u32;
        let rows = self.histograms.len().div_ceil(COLUMNS) as u32;
        (
            columns.saturating_mul(CELL.0),
            rows.saturating_mul(CELL.1).saturating_add(TITLE_HEIGHT),
        )
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        s: u32,
    ) -> Result<(), String> {
        let body = titled(root, self.title, s)?;
        let columns = self.histograms.len().min(COLUMNS);
        let rows = self.histograms.len().div_ceil(COLUMNS);
        let cells = body.split_evenly((rows, columns));
        let font: TextStyle = (FONT_FAMILY, (LABEL_FONT - 2) * s).into_font().into();
        for (cell, h) in cells.iter().zip(self.histograms) {
            // A little room either side, so that the outer bars do not sit on the axes.
            let x_range = padded_range([h.lo, h.hi].into_iter(), 0.04);
            let top_count = h.counts.iter().copied().max().unwrap_or(0).max(1);
            let y_range = 0.0..top_count as f64 * 1.1;
            let x_labels = axis_labels(&x_range, 5);
            let y_labels = axis_labels(&y_range, 5);
            let y_ticks = RangedCoordf64::from(y_range.clone()).key_points(5);
            let label_width = widest(root, y_ticks.iter().map(|&v| y_labels.label(v)), &font)?;
            let x_title = match (x_labels.annotation(), h.unit.is_empty()) {
                (Some(a), false) => format!("[{a} {}]", h.unit),
                (Some(a), true) => format!("[{a}]"),
                (None, false) => format!("[{}]", h.unit),
                (None, true) => String::new(),
            };
            let x_fmt = |v: &f64| x_labels.label(*v);
            let y_fmt = |v: &f64| y_labels.label(*v);
            let mut chart = ChartBuilder::on(cell)
                .margin(MARGIN * s)
                .caption(
                    format!("{} ({} runs)", h.name, h.total()),
                    (FONT_FAMILY, DESC_FONT * s),
                )
                .x_label_area_size(36 * s)
                .y_label_area_size(y_label_area(label_width, s))
                .build_cartesian_2d(x_range, y_range)
                .map_err(fail)?;
            draw_axes(
                &mut chart,
                [
                    Axis::new(5, x_title, &x_fmt),
                    Axis::new(5, "runs".to_string(), &y_fmt),
                ],
                &font,
                (DESC_FONT - 2) * s,
                s,
            )?;
            let bars = h.counts.iter().enumerate().map(|(k, &c)| {
                let (a, b) = h.edges(k);
                Rectangle::new([(a, 0.0), (b, c as f64)], COLORS[0].mix(0.75).filled())
            });
            chart.draw_series(bars).map_err(fail)?;
            let outlines = h
                .counts
                .iter()
                .enumerate()
                .filter(|(_, c)| **c > 0)
                .map(|(k, &c)| {
                    let (a, b) = h.edges(k);
                    Rectangle::new([(a, 0.0), (b, c as f64)], WHITE.stroke_width(s))
                });
            chart.draw_series(outlines).map_err(fail)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{Histogram, bins_for};

    #[test]
    fn values_land_in_their_bins_and_the_edges_close_the_range() {
        let mut h = Histogram::new("m", "s", 0.0, 10.0, 5);
        for v in [0.0, 1.9, 2.0, 5.5, 9.99, 10.0, f64::NAN, -0.1, 10.1] {
            h.add(v);
        }
        assert_eq!(h.counts(), &[2, 1, 1, 0, 2]);
        assert_eq!(h.total(), 6);
        assert_eq!(h.edges(1), (2.0, 4.0));
        // Every value the same: a range around it, the value counted.
        let mut flat = Histogram::new("m", "", 3.0, 3.0, 4);
        flat.add(3.0);
        assert_eq!(flat.total(), 1);
        assert!(flat.edges(0).0 < 3.0 && flat.edges(3).1 > 3.0);
    }

    #[test]
    fn bin_counts_follow_rices_rule_within_bounds() {
        assert_eq!(bins_for(1000), 20);
        assert_eq!(bins_for(3), 5);
        assert_eq!(bins_for(10_000_000), 50);
    }
}
