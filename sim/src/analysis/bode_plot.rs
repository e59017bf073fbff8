//! The Bode plot of a frequency response: magnitude (dB) above phase (deg) against a log
//! frequency axis (rad/s), with the crossovers marked, as PNG or SVG by the file extension.

use super::frequency::FrequencyPoint;
use super::margins::Margins;
use crate::output::OutputError;
use crate::output::plot::{COLORS, FONT_FAMILY, register_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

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
    let draw_error = |message: String| OutputError::Draw {
        path: path.to_path_buf(),
        message,
    };
    register_font().map_err(draw_error)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let size = (1000, 700);
    let drawn = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => draw(
            BitMapBackend::new(path, size).into_drawing_area(),
            points,
            margins,
            title,
        ),
        Some(e) if e.eq_ignore_ascii_case("svg") => draw(
            SVGBackend::new(path, size).into_drawing_area(),
            points,
            margins,
            title,
        ),
        _ => {
            return Err(OutputError::UnsupportedFormat {
                path: path.to_path_buf(),
            });
        }
    };
    drawn.map_err(draw_error)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    points: &[FrequencyPoint],
    margins: Option<&Margins>,
    title: &str,
) -> Result<(), String> {
    let fail = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(fail)?;
    let body = root
        .titled(title, (FONT_FAMILY, 22).into_font())
        .map_err(fail)?;
    let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 / 2);
    let (w0, w1) = (points[0].omega, points[points.len() - 1].omega);
    let panels = [
        (
            &top,
            "magnitude [dB]",
            points.iter().map(|p| p.magnitude_db).collect::<Vec<f64>>(),
            0.0,
        ),
        (
            &bottom,
            "phase [deg]",
            points.iter().map(|p| p.phase_deg).collect(),
            -180.0,
        ),
    ];
    for (k, (area, label, values, reference)) in panels.into_iter().enumerate() {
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
        let (lo, hi) = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d((w0..w1).log_scale(), lo..hi)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .x_desc("ω [rad/s]")
            .y_desc(label)
            .x_label_formatter(&|v: &f64| engineering(*v))
            .y_label_formatter(&|v: &f64| format!("{v:.0}"))
            .label_style((FONT_FAMILY, 14))
            .axis_desc_style((FONT_FAMILY, 16))
            .draw()
            .map_err(fail)?;
        if (lo..=hi).contains(&reference) {
            chart
                .draw_series(LineSeries::new(
                    [(w0, reference), (w1, reference)],
                    BLACK.mix(0.4).stroke_width(1),
                ))
                .map_err(fail)?;
        }
        let line = points
            .iter()
            .zip(&values)
            .filter(|(_, v)| v.is_finite())
            .map(|(p, &v)| (p.omega, v));
        chart
            .draw_series(LineSeries::new(line, COLORS[0].stroke_width(2)))
            .map_err(fail)?;
        let crossings = margins.map_or(Vec::new(), |m| {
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
                    COLORS[3].mix(0.7).stroke_width(1),
                ))
                .map_err(fail)?;
        }
    }
    root.present().map_err(fail)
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
