//! Plots of chosen signals against time, one panel per group of signals, as PNG or SVG (chosen
//! by the file extension), through plotters: [`save_plot`] for one run, [`save_overlay`] for
//! several runs of the same signals in one figure (each signal in its colour, the first run
//! solid, the others dashed and darker).
//!
//! Each panel's y axis is titled with its signals' units (the signal's name too when it is
//! alone), its ticks are labelled by [`super::ticks::AxisLabels`] (a multiplier
//! such as `×10⁻⁸` instead of a run of zeros) in a label area as wide as the widest label, and
//! its legend stands right of the plotting area ([`legend`](super::legend)). Lines are cut to
//! at most two points per pixel column ([`decimate_line`]) and drawn anti-aliased (a PNG at
//! twice its size, averaged down).

use super::OutputError;
use super::decimate::decimate_line;
use super::figure::{FONT_FAMILY, Figure, format_of, save_figure};
use super::legend::{GAP, LegendLayout, SAMPLE, legend_layout};
use super::ticks::AxisLabels;
use gimbalgen_runtime::Trajectory;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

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

/// Height of the title band (px).
pub(crate) const TITLE_HEIGHT: u32 = 40;
/// Margin around each panel's chart (px).
pub(crate) const MARGIN: u32 = 10;
/// Height of the x tick labels and the axis title below a chart (px).
const X_LABEL_AREA: u32 = 42;
/// At most this many labelled ticks per axis.
const X_LABELS: usize = 10;
const Y_LABELS: usize = 8;
/// Font sizes (px): title, tick labels, axis titles.
pub(crate) const TITLE_FONT: u32 = 22;
pub(crate) const LABEL_FONT: u32 = 14;
pub(crate) const DESC_FONT: u32 = 16;
/// Height of one legend row (px).
const LEGEND_ROW: u32 = 18;
/// Dash and gap lengths (px) of the second, third, ... run of an overlay.
const DASHES: [(u32, u32); 3] = [(8, 5), (2, 3), (14, 4)];

/// Plots signals of `traj` against time into `path` (`.png` or `.svg`), creating its folder if
/// needed.
///
/// `panels` lists the panels from top to bottom, each a list of signal names (states, inputs,
/// outputs or `t`), drawn in one panel with a legend; the y axis is titled with the signals'
/// units. Non-finite values break the lines. Fails on an unknown signal, an empty panel list
/// or panel, an empty trajectory, an unknown extension, an image without area or too large,
/// or a write error.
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
    save_overlay(&[(traj, "")], panels, path, opts)
}

/// Plots the same signals of several runs (`(trajectory, label)`, e.g. the nonlinear and the
/// linear plant) in one figure: each signal in one colour, the first run solid, the others
/// dashed and darker, and the legend says which run is which. The title defaults to the first run's model
/// name. Fails as [`save_plot`] does, on any run, and without runs.
pub fn save_overlay<G, S>(
    runs: &[(&Trajectory, &str)],
    panels: &[G],
    path: impl AsRef<Path>,
    opts: &PlotOptions,
) -> Result<(), OutputError>
where
    G: AsRef<[S]>,
    S: AsRef<str>,
{
    let path = path.as_ref();
    format_of(path)?;
    let Some((first, _)) = runs.first() else {
        return Err(OutputError::NothingToPlot {
            reason: "no runs were given".into(),
        });
    };
    let columns = opts.width.max(1) as usize;
    let t_range = padded_range(
        runs.iter().flat_map(|(traj, _)| traj.t.iter().copied()),
        0.0,
    );
    let panels = collect_panels(runs, panels, (t_range.start, t_range.end), columns)?;
    if opts.width == 0 || opts.panel_height == 0 {
        return Err(OutputError::NothingToPlot {
            reason: format!(
                "the image size {}×{} px per panel has no area",
                opts.width, opts.panel_height
            ),
        });
    }
    let figure = TimePlot {
        title: opts.title.clone().unwrap_or_else(|| first.model.clone()),
        width: opts.width,
        panel_height: opts.panel_height,
        runs: if runs.len() > 1 {
            runs.iter().map(|(_, label)| label.to_string()).collect()
        } else {
            Vec::new()
        },
        t_range,
        panels,
    };
    save_figure(&figure, path)
}

/// A time plot ready to draw.
struct TimePlot {
    title: String,
    width: u32,
    panel_height: u32,
    /// The runs' labels when there are several (legend entries for the line styles).
    runs: Vec<String>,
    t_range: Range<f64>,
    panels: Vec<Panel>,
}

/// A line cut into segments at non-finite values.
type Segments = Vec<Vec<(f64, f64)>>;

/// One panel: its signals' names and units, and per signal and run the line's segments.
struct Panel {
    names: Vec<String>,
    units: Vec<String>,
    lines: Vec<Vec<Segments>>,
    y_range: Range<f64>,
}

/// Looks up every panel's signals in every run; fails on an unknown name, an empty panel or
/// an empty trajectory.
fn collect_panels<G, S>(
    runs: &[(&Trajectory, &str)],
    panels: &[G],
    t_range: (f64, f64),
    columns: usize,
) -> Result<Vec<Panel>, OutputError>
where
    G: AsRef<[S]>,
    S: AsRef<str>,
{
    if runs.iter().any(|(traj, _)| traj.is_empty()) {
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
            let mut lines = Vec::new();
            let mut units = Vec::new();
            for name in &names {
                let mut per_run = Vec::new();
                for (traj, _) in runs {
                    let values = traj
                        .column(name)
                        .ok_or_else(|| OutputError::UnknownSignal {
                            name: name.clone(),
                            available: traj.signal_names().collect::<Vec<_>>().join(", "),
                        })?;
                    per_run.push(decimate_line(&traj.t, &values, t_range, columns));
                }
                units.push(runs[0].0.unit(name).unwrap_or("").to_string());
                lines.push(per_run);
            }
            let y_range = padded_range(
                lines.iter().flatten().flatten().flatten().map(|p| p.1),
                0.05,
            );
            Ok(Panel {
                names,
                units,
                lines,
                y_range,
            })
        })
        .collect()
}

/// The title of a panel's y axis: the signal's name when it is alone, and in brackets the
/// multiplier or offset of the labels and the distinct units (`–` for a signal without one
/// among signals with units). Never the list of all names: those are in the legend.
pub(crate) fn y_title(names: &[String], units: &[String], annotation: Option<&str>) -> String {
    let mut distinct: Vec<&str> = Vec::new();
    let any_unit = units.iter().any(|u| !u.is_empty());
    for u in units {
        let u = if u.is_empty() {
            if !any_unit {
                continue;
            }
            "–"
        } else {
            u.as_str()
        };
        if !distinct.contains(&u) {
            distinct.push(u);
        }
    }
    let inner: Vec<String> = annotation
        .map(str::to_string)
        .into_iter()
        .chain((!distinct.is_empty()).then(|| distinct.join(", ")))
        .collect();
    let bracket = (!inner.is_empty()).then(|| format!("[{}]", inner.join(" ")));
    let name = (names.len() == 1).then(|| names[0].clone());
    name.into_iter()
        .chain(bracket)
        .collect::<Vec<_>>()
        .join(" ")
}

/// The labels plotters will draw on `range` with at most `n` ticks.
pub(crate) fn axis_labels(range: &Range<f64>, n: usize) -> AxisLabels {
    let ticks = RangedCoordf64::from(range.clone()).key_points(n);
    AxisLabels::for_ticks(&ticks, (range.start, range.end))
}

/// Width (px, at scale `s`) of the widest of `texts` in `font`.
pub(crate) fn widest<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    texts: impl Iterator<Item = String>,
    font: &TextStyle,
) -> Result<u32, String> {
    let mut w = 0;
    for text in texts {
        w = w.max(
            area.estimate_text_size(&text, font)
                .map_err(|e| e.to_string())?
                .0,
        );
    }
    Ok(w)
}

/// The y label area (px at scale `s`) that holds tick labels `label_width` wide and the axis
/// title beside them.
pub(crate) fn y_label_area(label_width: u32, s: u32) -> u32 {
    label_width + (DESC_FONT + 22) * s
}

/// Fills `root` white and draws `title` centred in its top [`TITLE_HEIGHT`] (times the
/// supersampling `s`); returns the area below, for the figure's body.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    s: u32,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(fail)?;
    let (top, body) = root.split_vertically(TITLE_HEIGHT * s);
    let (tw, th) = top.dim_in_pixel();
    top.draw_text(
        title,
        &(FONT_FAMILY, TITLE_FONT * s)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center)),
        (tw as i32 / 2, th as i32 / 2),
    )
    .map_err(fail)?;
    Ok(body)
}

/// One axis of a chart: how many ticks, its title and how a tick is labelled.
pub(crate) struct Axis<'a> {
    ticks: usize,
    title: String,
    label: &'a dyn Fn(&f64) -> String,
}

impl<'a> Axis<'a> {
    /// An axis of about `ticks` ticks titled `title`, tick values written by `label`.
    pub(crate) fn new(ticks: usize, title: String, label: &'a dyn Fn(&f64) -> String) -> Self {
        Axis {
            ticks,
            title,
            label,
        }
    }
}

/// Draws the `[x, y]` axes of `chart` in the style of every plot of the crate: tick labels in
/// `font`, titles `desc_size` px, a light grid at the major ticks only, grey axis lines and
/// 4 px ticks, every length times `s`.
pub(crate) fn draw_axes<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    [x, y]: [Axis<'_>; 2],
    font: &TextStyle,
    desc_size: u32,
    s: u32,
) -> Result<(), String> {
    chart
        .configure_mesh()
        .x_labels(x.ticks)
        .y_labels(y.ticks)
        .x_desc(x.title)
        .y_desc(y.title)
        .x_label_formatter(x.label)
        .y_label_formatter(y.label)
        .label_style(font.clone())
        .axis_desc_style((FONT_FAMILY, desc_size))
        .bold_line_style(BLACK.mix(0.12).stroke_width(s))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.mix(0.8).stroke_width(s))
        .set_all_tick_mark_size(4 * s)
        .draw()
        .map_err(fail)
}

/// The title of a time axis, with the tick labels' common annotation (a factor or offset) in
/// front of the unit when they have one.
pub(crate) fn time_title(annotation: Option<&str>) -> String {
    match annotation {
        Some(a) => format!("t [{a} s]"),
        None => "t [s]".to_string(),
    }
}

/// The drawing error as text.
pub(crate) fn fail<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

impl Figure for TimePlot {
    fn size(&self) -> (u32, u32) {
        let height = self
            .panel_height
            .saturating_mul(self.panels.len() as u32)
            .saturating_add(TITLE_HEIGHT);
        (self.width, height)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        s: u32,
    ) -> Result<(), String> {
        let body = titled(root, &self.title, s)?;
        let label_font: TextStyle = (FONT_FAMILY, LABEL_FONT * s).into_font().into();
        let x_labels = axis_labels(&self.t_range, X_LABELS);
        let y_labels: Vec<AxisLabels> = self
            .panels
            .iter()
            .map(|p| axis_labels(&p.y_range, Y_LABELS))
            .collect();
        // One label area and one legend width for all panels, so that their axes line up.
        let mut label_width = 0;
        for (panel, labels) in self.panels.iter().zip(&y_labels) {
            let ticks = RangedCoordf64::from(panel.y_range.clone()).key_points(Y_LABELS);
            label_width = label_width.max(widest(
                root,
                ticks.iter().map(|&v| labels.label(v)),
                &label_font,
            )?);
        }
        let plot_height = self.panel_height.saturating_sub(2 * MARGIN + X_LABEL_AREA);
        let mut legend_width = 0;
        let mut layouts = Vec::new();
        for panel in &self.panels {
            let texts = panel.names.iter().chain(&self.runs).cloned();
            let widths: Vec<u32> = texts
                .map(|t| widest(root, std::iter::once(t), &label_font).map(|w| w.div_ceil(s)))
                .collect::<Result<_, _>>()?;
            let layout = legend_layout(&widths, LEGEND_ROW, plot_height);
            legend_width = legend_width.max(layout.width);
            layouts.push(layout);
        }
        let areas = body.split_evenly((self.panels.len(), 1));
        for (((area, panel), labels), layout) in
            areas.iter().zip(&self.panels).zip(&y_labels).zip(&layouts)
        {
            let (w, _) = area.dim_in_pixel();
            let (chart_area, legend_area) =
                area.split_horizontally(w.saturating_sub((legend_width + MARGIN) * s));
            let x_fmt = |v: &f64| x_labels.label(*v);
            let y_fmt = |v: &f64| labels.label(*v);
            let annotation = labels.annotation();
            let title = y_title(&panel.names, &panel.units, annotation.as_deref());
            let x_title = time_title(x_labels.annotation().as_deref());
            let mut chart = ChartBuilder::on(&chart_area)
                .margin(MARGIN * s)
                .x_label_area_size(X_LABEL_AREA * s)
                .y_label_area_size(y_label_area(label_width, s))
                .build_cartesian_2d(self.t_range.clone(), panel.y_range.clone())
                .map_err(fail)?;
            draw_axes(
                &mut chart,
                [
                    Axis::new(X_LABELS, x_title, &x_fmt),
                    Axis::new(Y_LABELS, title, &y_fmt),
                ],
                &label_font,
                DESC_FONT * s,
                s,
            )?;
            for (i, per_run) in panel.lines.iter().enumerate() {
                let color = COLORS[i % COLORS.len()];
                for (r, segments) in per_run.iter().enumerate() {
                    let style = shade(color, r).stroke_width(line_width(s));
                    for segment in segments {
                        if r == 0 {
                            chart
                                .draw_series(LineSeries::new(segment.iter().copied(), style))
                                .map_err(fail)?;
                        } else {
                            let (dash, gap) = DASHES[(r - 1) % DASHES.len()];
                            chart
                                .draw_series(DashedLineSeries::new(
                                    segment.iter().copied(),
                                    (dash * s) as i32,
                                    (gap * s) as i32,
                                    style,
                                ))
                                .map_err(fail)?;
                        }
                    }
                }
            }
            draw_legend(&legend_area, panel, &self.runs, layout, &label_font, s)?;
        }
        Ok(())
    }
}

/// The colour of run `r` of a signal drawn in `color`: the first as it is, the others (dashed)
/// darker, so that a dashed line stays visible where it lies on the solid one.
fn shade(color: RGBColor, r: usize) -> RGBColor {
    if r == 0 {
        color
    } else {
        let dark = |c: u8| (f64::from(c) * 0.6).round() as u8;
        RGBColor(dark(color.0), dark(color.1), dark(color.2))
    }
}

/// Stroke width of the data lines at scale `s`: 1.5 px once averaged down, 2 px in SVG.
pub(crate) fn line_width(s: u32) -> u32 {
    if s == 1 { 2 } else { (3 * s).div_ceil(2) }
}

/// Draws the legend of `panel` (its signals, then the runs' line styles) at the top of
/// `area`.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    runs: &[String],
    layout: &LegendLayout,
    font: &TextStyle,
    s: u32,
) -> Result<(), String> {
    let top = (MARGIN * s) as i32;
    let frame = (
        (0, top),
        (
            (layout.width * s) as i32 - 1,
            top + (layout.height * s) as i32,
        ),
    );
    area.draw(&Rectangle::new(
        [frame.0, frame.1],
        BLACK.mix(0.25).stroke_width(s),
    ))
    .map_err(fail)?;
    let entries = panel
        .names
        .iter()
        .enumerate()
        .map(|(i, n)| (n, COLORS[i % COLORS.len()], 0))
        .chain(runs.iter().enumerate().map(|(r, n)| (n, BLACK, r)));
    for (k, (text, color, style)) in entries.enumerate() {
        let (x, y) = layout.entry(k, LEGEND_ROW);
        let (x, y) = ((x * s) as i32, top + (y * s) as i32);
        let mid = y + (LEGEND_ROW * s / 2) as i32;
        let line = color.stroke_width(line_width(s));
        let len = (SAMPLE * s) as i32;
        if style == 0 {
            area.draw(&PathElement::new(vec![(x, mid), (x + len, mid)], line))
                .map_err(fail)?;
        } else {
            let (dash, gap) = DASHES[(style - 1) % DASHES.len()];
            let (dash, gap) = ((dash * s) as i32, (gap * s) as i32);
            let mut a = x;
            while a < x + len {
                let b = (a + dash).min(x + len);
                area.draw(&PathElement::new(vec![(a, mid), (b, mid)], line))
                    .map_err(fail)?;
                a = b + gap;
            }
        }
        area.draw_text(
            text,
            &font.pos(Pos::new(HPos::Left, VPos::Center)),
            (x + ((SAMPLE + GAP) * s) as i32, mid),
        )
        .map_err(fail)?;
    }
    Ok(())
}

/// The range of the finite `values`, widened by `pad` of its length on each side; a single
/// value or none gives a unit-wide range around it (or around 0).
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> Range<f64> {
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

#[cfg(test)]
mod tests {
    use super::y_title;

    fn strings(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn y_titles_come_from_units_never_from_a_list_of_names() {
        let title = |names: &[&str], units: &[&str], a: Option<&str>| {
            y_title(&strings(names), &strings(units), a)
        };
        assert_eq!(
            title(&["theta_2"], &["rad"], Some("×10⁻⁸")),
            "theta_2 [×10⁻⁸ rad]"
        );
        let eight: Vec<String> = (0..8).map(|k| format!("q{k}")).collect();
        let eight: Vec<&str> = eight.iter().map(String::as_str).collect();
        assert_eq!(title(&eight, &["rad"; 8], None), "[rad]");
        assert_eq!(title(&["a", "w"], &["rad", "rad/s"], None), "[rad, rad/s]");
        assert_eq!(title(&["a", "k"], &["rad", ""], None), "[rad, –]");
        assert_eq!(title(&["a", "k"], &["", ""], None), "");
        assert_eq!(title(&["k"], &[""], None), "k");
    }
}
