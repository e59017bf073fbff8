//! The Bode plot of a frequency response: magnitude (dB) above phase (deg) against a log
//! frequency axis (rad/s), with the crossovers marked, as PNG or SVG by the file extension.

use super::frequency::FrequencyPoint;
use super::margins::Margins;
use crate::output::OutputError;
use crate::output::figure::{FONT_FAMILY, Figure, save_figure};
use crate::output::plot::{
    COLORS, DESC_FONT, LABEL_FONT, MARGIN, axis_labels, fail, line_width, titled, widest,
    y_label_area,
};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// At most this many labelled ticks on each y axis.
const Y_LABELS: usize = 8;

/// Draws `points` (at least two) into `path` (`.png` or `.svg`) under `title`, marking the
/// crossovers of `margins` when given; creates the folder.
pub fn save_bode(
    points: &[FrequencyPoint],
    margins: Option<&Margins>,
    title: &str,
    path: &Path,
) -> Result<(), OutputError> {
    if points.len() < 2 {
        return Err(OutputError::NothingToPlot {
            reason: "a Bode plot needs at least two frequencies".into(),
        });
    }
    save_figure(
        &Bode {
            points,
            margins,
            title,
        },
        path,
    )
}

/// A Bode plot ready to draw.
struct Bode<'a> {
    points: &'a [FrequencyPoint],
    margins: Option<&'a Margins>,
    title: &'a str,
}

impl Figure for Bode<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 700)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        s: u32,
    ) -> Result<(), String> {
        let points = self.points;
        let body = titled(root, self.title, s)?;
        let (upper, lower) = body.split_vertically(body.dim_in_pixel().1 / 2);
        let (w0, w1) = (points[0].omega, points[points.len() - 1].omega);
        let panels = [
            (
                &upper,
                "magnitude [dB]",
                points.iter().map(|p| p.magnitude_db).collect::<Vec<f64>>(),
                0.0,
            ),
            (
                &lower,
                "phase [deg]",
                points.iter().map(|p| p.phase_deg).collect(),
                -180.0,
            ),
        ];
        let label_font: TextStyle = (FONT_FAMILY, LABEL_FONT * s).into_font().into();
        let ranges: Vec<std::ops::Range<f64>> = panels
            .iter()
            .map(|(_, _, values, _)| {
                let finite = values.iter().copied().filter(|v| v.is_finite());
                let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
                let (lo, hi) = if lo.is_finite() {
                    (lo, hi)
                } else {
                    (-1.0, 1.0)
                };
                let pad = ((hi - lo) * 0.05).max(1.0);
                lo - pad..hi + pad
            })
            .collect();
        let labels: Vec<_> = ranges.iter().map(|r| axis_labels(r, Y_LABELS)).collect();
        let mut label_width = 0;
        for (range, l) in ranges.iter().zip(&labels) {
            let ticks = RangedCoordf64::from(range.clone()).key_points(Y_LABELS);
            label_width = label_width.max(widest(
                root,
                ticks.iter().map(|&v| l.label(v)),
                &label_font,
            )?);
        }
        for (k, ((area, label, values, reference), range)) in
            panels.into_iter().zip(ranges).enumerate()
        {
            let (lo, hi) = (range.start, range.end);
            let y_labels = &labels[k];
            let title = match y_labels.annotation() {
                Some(a) => label.replace(']', &format!(" {a}]")),
                None => label.to_string(),
            };
            let y_fmt = |v: &f64| y_labels.label(*v);
            let mut chart = ChartBuilder::on(area)
                .margin(MARGIN * s)
                .x_label_area_size(45 * s)
                .y_label_area_size(y_label_area(label_width, s))
                .build_cartesian_2d((w0..w1).log_scale(), lo..hi)
                .map_err(fail)?;
            chart
                .configure_mesh()
                .y_labels(Y_LABELS)
                .x_desc("ω [rad/s]")
                .y_desc(title)
                .x_label_formatter(&|v: &f64| engineering(*v))
                .y_label_formatter(&y_fmt)
                .label_style(label_font.clone())
                .axis_desc_style((FONT_FAMILY, DESC_FONT * s))
                .bold_line_style(BLACK.mix(0.12).stroke_width(s))
                .light_line_style(BLACK.mix(0.04).stroke_width(s))
                .axis_style(BLACK.mix(0.8).stroke_width(s))
                .set_all_tick_mark_size(4 * s)
                .draw()
                .map_err(fail)?;
            if (lo..=hi).contains(&reference) {
                chart
                    .draw_series(LineSeries::new(
                        [(w0, reference), (w1, reference)],
                        BLACK.mix(0.4).stroke_width(s),
                    ))
                    .map_err(fail)?;
            }
            let line = points
                .iter()
                .zip(&values)
                .filter(|(_, v)| v.is_finite())
                .map(|(p, &v)| (p.omega, v));
            chart
                .draw_series(LineSeries::new(line, COLORS[0].stroke_width(line_width(s))))
                .map_err(fail)?;
            let crossings = self.margins.map_or(Vec::new(), |m| {
                let list = if k == 0 {
                    &m.gain_crossovers
                } else {
                    &m.phase_crossovers
                };
                list.iter().map(|c| c.omega).collect()
            });
            for w in crossings.into_iter().filter(|w| (w0..=w1).contains(w)) {
                chart
                    .draw_series(LineSeries::new(
                        [(w, lo), (w, hi)],
                        COLORS[3].mix(0.7).stroke_width(s),
                    ))
                    .map_err(fail)?;
            }
        }
        Ok(())
    }
}

/// A frequency tick label in engineering form: `100m`, `1`, `10`, `2.5k`, `1M`.
fn engineering(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let mut exp3 = ((v.abs().log10() / 3.0).floor() as i32).clamp(-4, 3);
    // 0.9999999 is "1", not "1000m".
    if (v / 10f64.powi(3 * exp3)).abs() >= 999.995 && exp3 < 3 {
        exp3 += 1;
    }
    let prefix = ["p", "n", "µ", "m", "", "k", "M", "G"][(exp3 + 4) as usize];
    let mantissa = v / 10f64.powi(3 * exp3);
    let text = format!("{mantissa:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    format!("{text}{prefix}")
}

#[cfg(test)]
mod tests {
    use super::engineering;

    #[test]
    fn frequency_labels_use_engineering_prefixes() {
        assert_eq!(engineering(0.1), "100m");
        assert_eq!(engineering(1.0), "1");
        assert_eq!(engineering(2500.0), "2.5k");
        assert_eq!(engineering(1e6), "1M");
        assert_eq!(engineering(0.002), "2m");
        assert_eq!(engineering(0.9999999999), "1");
    }
}
