//! Plots of chosen signals against time, one panel per group of signals, as PNG or SVG (chosen
//! by the file extension), through plotters.
//!
//! Text is drawn with the DejaVu Sans subset bundled in `assets/` through plotters' pure-Rust
//! `ab_glyph` renderer, so plotting needs no system fonts and no fontconfig.

use super::{OutputError, create_parent};
use gimbalgen_runtime::Trajectory;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

/// The bundled font (DejaVu Sans 2.37, subset; see `assets/README.md`).
const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans-subset.ttf");
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// Line colours, cycled through within a panel (Tableau 10).
pub(crate) const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Size and title of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Title above the panels; `None` uses the model name.
    pub title: Option<String>,
    /// Image width (px).
    pub width: u32,
    /// Height of each panel (px).
    pub panel_height: u32,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            title: None,
            width: 1000,
            panel_height: 300,
        }
    }
}

/// The image formats, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

/// One panel: its signals' names and values.
struct Panel {
    names: Vec<String>,
    values: Vec<Vec<f64>>,
}

/// Plots signals of `traj` against time into `path` (`.png` or `.svg`), creating its folder if
/// needed.
///
/// `panels` lists the panels from top to bottom, each a list of signal names (states, inputs,
/// outputs or `t`), drawn in one panel with a legend; the y axis is labelled with the names.
/// Non-finite values are left out of the lines. Fails on an unknown signal, an empty panel
/// list or panel, an empty trajectory, an unknown extension, or a write error.
pub fn save_plot<G, S>(
    traj: &Trajectory,
    panels: &[G],
    path: impl AsRef<Path>,
    opts: &PlotOptions,
) -> Result<(), OutputError>
where
    G: AsRef<[S]>,
    S: AsRef<str>,
{
    let path = path.as_ref();
    let format = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Format::Png,
        Some(e) if e.eq_ignore_ascii_case("svg") => Format::Svg,
        _ => {
            return Err(OutputError::UnsupportedFormat {
                path: path.to_path_buf(),
            });
        }
    };
    let panels = collect_panels(traj, panels)?;
    if opts.width == 0 || opts.panel_height == 0 {
        return Err(OutputError::NothingToPlot {
            reason: format!(
                "the image size {}×{} px per panel has no area",
                opts.width, opts.panel_height
            ),
        });
    }
    register_font().map_err(|message| OutputError::Draw {
        path: path.to_path_buf(),
        message,
    })?;
    create_parent(path)?;
    // The drawing library reports a file it cannot write in its own debug text: try the
    // file first, so that the error is the system's, with the path.
    std::fs::File::create(path).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let title = opts.title.clone().unwrap_or_else(|| traj.model.clone());
    let height = opts
        .panel_height
        .saturating_mul(panels.len() as u32)
        .saturating_add(TITLE_HEIGHT);
    let size = (opts.width, height);
    let drawn = match format {
        Format::Png => draw(
            BitMapBackend::new(path, size).into_drawing_area(),
            &title,
            &traj.t,
            &panels,
        ),
        Format::Svg => draw(
            SVGBackend::new(path, size).into_drawing_area(),
            &title,
            &traj.t,
            &panels,
        ),
    };
    drawn.map_err(|message| OutputError::Draw {
        path: path.to_path_buf(),
        message,
    })
}

/// Height of the title band (px).
const TITLE_HEIGHT: u32 = 40;

/// Looks up every panel's signals; fails on an unknown name or an empty panel.
fn collect_panels<G, S>(traj: &Trajectory, panels: &[G]) -> Result<Vec<Panel>, OutputError>
where
    G: AsRef<[S]>,
    S: AsRef<str>,
{
    if traj.is_empty() {
        return Err(OutputError::NothingToPlot {
            reason: "the trajectory has no samples".into(),
        });
    }
    if panels.is_empty() {
        return Err(OutputError::NothingToPlot {
            reason: "no panels were given; name at least one signal".into(),
        });
    }
    panels
        .iter()
        .enumerate()
        .map(|(p, group)| {
            let names: Vec<String> = group
                .as_ref()
                .iter()
                .map(|s| s.as_ref().to_string())
                .collect();
            if names.is_empty() {
                return Err(OutputError::NothingToPlot {
                    reason: format!("panel {} names no signal", p + 1),
                });
            }
            let values = names
                .iter()
                .map(|name| {
                    traj.column(name).ok_or_else(|| OutputError::UnknownSignal {
                        name: name.clone(),
                        available: traj.signal_names().collect::<Vec<_>>().join(", "),
                    })
                })
                .collect::<Result<_, _>>()?;
            Ok(Panel { names, values })
        })
        .collect()
}

/// Registers the bundled font with plotters, once per process.
pub(crate) fn register_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT)
                .map_err(|_| "the bundled font could not be read".to_string())
        })
        .clone()
}

/// Draws the title and the panels on `root`, and writes the file.
fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    t: &[f64],
    panels: &[Panel],
) -> Result<(), String> {
    let fail = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(fail)?;
    let body = root
        .titled(title, (FONT_FAMILY, 24).into_font())
        .map_err(fail)?;
    let areas = body.split_evenly((panels.len(), 1));
    let t_range = padded_range(t.iter().copied(), 0.0);
    let t_span = t_range.end - t_range.start;
    let t_label = |v: &f64| tick_label(*v, t_span);
    for (area, panel) in areas.iter().zip(panels) {
        let y_range = padded_range(panel.values.iter().flatten().copied(), 0.05);
        let y_span = y_range.end - y_range.start;
        let y_label = |v: &f64| tick_label(*v, y_span);
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(t_range.clone(), y_range)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc(panel.names.join(", "))
            .x_label_formatter(&t_label)
            .y_label_formatter(&y_label)
            .label_style((FONT_FAMILY, 14))
            .axis_desc_style((FONT_FAMILY, 16))
            .draw()
            .map_err(fail)?;
        for (i, (name, values)) in panel.names.iter().zip(&panel.values).enumerate() {
            let color = COLORS[i % COLORS.len()];
            let points = t
                .iter()
                .zip(values)
                .filter(|(t, v)| t.is_finite() && v.is_finite())
                .map(|(&t, &v)| (t, v));
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(fail)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT_FAMILY, 14))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(fail)?;
    }
    root.present().map_err(fail)
}

/// The range of the finite `values`, widened by `pad` of its length on each side; a single
/// value or none gives a unit-wide range around it (or around 0).
fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return -1.0..1.0;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()) || !span.is_finite() {
        let half = 0.5 * lo.abs().max(1.0);
        return lo - half..hi + half;
    }
    lo - pad * span..hi + pad * span
}

/// A tick label for `v` on an axis spanning `span`: enough decimals for ticks a tenth of the
/// span apart, no trailing zeros, and no `-0`.
fn tick_label(v: f64, span: f64) -> String {
    let decimals = (2.0 - span.log10().floor()).clamp(0.0, 15.0) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text.parse::<f64>() == Ok(0.0) {
        "0".into()
    } else {
        text.into()
    }
}

#[cfg(test)]
mod tests {
    use super::tick_label;

    #[test]
    fn tick_labels_are_short_and_never_negative_zero() {
        assert_eq!(tick_label(0.30000000000000004, 4.0), "0.3");
        assert_eq!(tick_label(-1e-17, 2.0), "0");
        assert_eq!(tick_label(2.0, 4.0), "2");
        assert_eq!(tick_label(-0.0005, 0.004), "-0.0005");
        assert_eq!(tick_label(1234567.0, 5e6), "1234567");
    }
}
