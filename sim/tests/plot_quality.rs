//! What makes a plot worth looking at, checked on the files: small PNGs even for long, fast
//! runs (with their peaks kept), anti-aliased lines, y axes titled by unit with a multiplier
//! instead of a run of zeros, the legend right of every data point, and overlays of several
//! runs that draw and name each one.
#![cfg(feature = "plot")]

use gimbalgen_runtime::Trajectory;
use gimbalgen_sim::{OutputError, PlotOptions, save_overlay, save_plot};
use std::path::PathBuf;

fn temp_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("plot-quality-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A trajectory of states `names` (unit `unit`) with values `f(k, t)` at `n` samples over
/// `0..t_end`.
fn trajectory(
    names: &[&str],
    unit: &str,
    n: usize,
    t_end: f64,
    f: impl Fn(usize, f64) -> f64,
) -> Trajectory {
    let mut traj = Trajectory {
        model: "test".into(),
        state_names: names.iter().map(|s| s.to_string()).collect(),
        state_units: vec![unit.to_string(); names.len()],
        ..Trajectory::default()
    };
    for j in 0..n {
        let t = t_end * j as f64 / (n - 1) as f64;
        let x: Vec<f64> = (0..names.len()).map(|k| f(k, t)).collect();
        traj.push(t, &x, &[], &[]);
    }
    traj
}

/// The PNG's width, height and RGB pixels.
fn decode(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let mut decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The points of every `<polyline>` drawn in `color` (e.g. `#1F77B4`).
fn polylines(svg: &str, color: &str) -> Vec<Vec<(f64, f64)>> {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&format!("stroke=\"{color}\"")))
        .map(|l| {
            let points = l
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            points
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// The x of every left-aligned `<text>` (the legend's) whose content is `text`.
fn legend_text_x(svg: &str, text: &str) -> Vec<f64> {
    let lines: Vec<&str> = svg.lines().collect();
    lines
        .windows(2)
        .filter(|w| {
            w[0].starts_with("<text") && w[0].contains("text-anchor=\"start\"") && w[1] == text
        })
        .map(|w| {
            w[0].split("x=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect()
}

#[test]
fn a_plot_of_a_long_fast_run_is_small_and_keeps_its_peaks() {
    // 200,001 samples of a 50 Hz sine with one spike, in three panels.
    let spike = 123_457;
    let traj = trajectory(&["a", "b", "c"], "rad", 200_001, 10.0, |k, t| {
        let v = (2.0 * std::f64::consts::PI * 50.0 * t + k as f64).sin();
        if (t * 20_000.0).round() as usize == spike && k == 0 {
            4.0
        } else {
            v
        }
    });
    let dir = temp_dir("long");
    let png = dir.join("long.png");
    save_plot(&traj, &[["a"], ["b"], ["c"]], &png, &PlotOptions::default()).unwrap();
    let bytes = std::fs::metadata(&png).unwrap().len();
    assert!(bytes < 100_000, "{bytes} bytes");
    let svg_path = dir.join("long.svg");
    save_plot(
        &traj,
        &[["a"], ["b"], ["c"]],
        &svg_path,
        &PlotOptions::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let lines = polylines(&svg, "#1F77B4");
    // Per panel one data line of at most two points per pixel column (and a legend sample).
    let points: usize = lines.iter().map(Vec::len).sum();
    assert!(points <= 3 * (2 * 1000 + 2), "{points} points");
    // The spike is drawn: the first panel's line reaches its top (the range is padded by 5 %).
    let first = lines.iter().max_by_key(|l| l.len()).unwrap();
    let top = first.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    let low = first.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let sine_top = low - (low - top) * 2.0 / 5.0;
    assert!(
        top < sine_top - 20.0,
        "top {top}, a plain sine would reach {sine_top}"
    );
}

#[test]
fn png_lines_are_anti_aliased() {
    // A shallow ramp (a tenth of the panel's height over its width, under a flat line at the
    // top): its upper and lower edges must blend the line colour into the white. plotters
    // fills a line wider than a pixel as a polygon, blending only the ends of each scanline,
    // so without drawing at twice the size a shallow line's edges are stairs.
    let traj = trajectory(&["x", "top"], "m", 50, 1.0, |k, t| {
        if k == 0 { 0.1 * t } else { 1.0 }
    });
    let path = temp_dir("aa").join("ramp.png");
    save_plot(&traj, &[["x", "top"]], &path, &PlotOptions::default()).unwrap();
    let (w, h, rgb) = decode(&path);
    assert_eq!((w, h), (1000, 340));
    let line = [31.0, 119.0, 180.0];
    let blends = rgb
        .chunks_exact(3)
        .filter(|p| {
            // p = s·line + (1 − s)·white for one s strictly inside (0.15, 0.85).
            let s: Vec<f64> = (0..3)
                .map(|c| (255.0 - f64::from(p[c])) / (255.0 - line[c]))
                .collect();
            s.iter().all(|v| (v - s[0]).abs() < 0.06) && s[0] > 0.15 && s[0] < 0.85
        })
        .count();
    // The ramp crosses about 800 columns: drawn at twice the size and averaged down it has
    // about 1,180 blended pixels, drawn at its size about 530.
    assert!(blends > 900, "{blends} blended pixels");
}

#[test]
fn y_axes_are_titled_by_unit_with_a_multiplier_for_tiny_values() {
    // θ₂ of the balloon disturbance: up to 1.8e-8 rad.
    let traj = trajectory(&["theta_2"], "rad", 301, 15.0, |_, t| {
        1.8e-8 * (t / 15.0 * 3.0).sin()
    });
    let path = temp_dir("tiny").join("tiny.svg");
    save_plot(&traj, &[["theta_2"]], &path, &PlotOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(
        svg.contains(">\ntheta_2 [×10⁻⁸ rad]\n</text>"),
        "no unit title"
    );
    assert!(svg.contains(">\nt [s]\n</text>"));
    let texts: Vec<&str> = svg
        .lines()
        .zip(svg.lines().skip(1))
        .filter(|(a, _)| a.starts_with("<text") && a.contains("text-anchor=\"end\""))
        .map(|(_, b)| b)
        .collect();
    assert!(texts.contains(&"1.5"), "{texts:?}");
    assert!(
        texts.iter().all(|t| t.len() <= 5 && !t.contains("000")),
        "{texts:?}"
    );
}

#[test]
fn the_legend_stands_right_of_every_data_point() {
    // Eight signals filling the whole panel, as gimbal_chain's angles do.
    let names = ["q0", "q1", "q2", "q3", "q4", "q5", "q6", "q7"];
    let traj = trajectory(&names, "rad", 400, 5.0, |k, t| {
        (t * (k + 1) as f64).sin() * 3.0
    });
    let path = temp_dir("legend").join("legend.svg");
    save_plot(&traj, &[names.to_vec()], &path, &PlotOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    // No y title of names: one unit.
    assert!(svg.contains(">\n[rad]\n</text>"));
    let legend_left = names
        .iter()
        .flat_map(|n| legend_text_x(&svg, n))
        .fold(f64::MAX, f64::min);
    assert!(legend_left < 1000.0);
    let data_right = polylines(&svg, "#1F77B4")
        .into_iter()
        .chain(polylines(&svg, "#7F7F7F"))
        .filter(|l| l.len() > 2)
        .flatten()
        .map(|p| p.0)
        .fold(f64::MIN, f64::max);
    // Between them: the legend's line samples (24 px) and gaps.
    assert!(
        data_right + 24.0 < legend_left,
        "data to {data_right}, legend from {legend_left}"
    );
}

#[test]
fn an_overlay_draws_each_run_dashed_after_the_first_and_names_them() {
    let a = trajectory(&["x"], "m", 200, 2.0, |_, t| t.sin());
    let b = trajectory(&["x"], "m", 150, 2.0, |_, t| 1.1 * t.sin());
    let path = temp_dir("overlay").join("overlay.svg");
    save_overlay(
        &[(&a, "nonlinear plant"), (&b, "linear plant")],
        &[["x"]],
        &path,
        &PlotOptions::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for label in ["nonlinear plant", "linear plant", "x"] {
        assert_eq!(legend_text_x(&svg, label).len(), 1, "legend entry {label}");
    }
    // The first run: one solid line (and its legend sample); the second: dashes of the
    // darker shade (#13476C is 0.6 × #1F77B4).
    assert_eq!(polylines(&svg, "#1F77B4").len(), 2);
    assert!(polylines(&svg, "#13476C").len() > 20);
    // Every run is checked.
    let other = trajectory(&["y"], "m", 10, 1.0, |_, t| t);
    let err = save_overlay(
        &[(&a, "a"), (&other, "b")],
        &[["x"]],
        &path,
        &PlotOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, OutputError::UnknownSignal { .. }), "{err}");
    let none: [(&Trajectory, &str); 0] = [];
    let err = save_overlay(&none, &[["x"]], &path, &PlotOptions::default()).unwrap_err();
    assert!(matches!(err, OutputError::NothingToPlot { .. }), "{err}");
}

#[test]
fn an_image_too_large_to_draw_is_refused_before_allocating() {
    let traj = trajectory(&["x"], "m", 10, 1.0, |_, t| t);
    let huge = PlotOptions {
        width: 100_000,
        panel_height: 100_000,
        ..PlotOptions::default()
    };
    let path = temp_dir("huge").join("huge.png");
    let err = save_plot(&traj, &[["x"]], &path, &huge).unwrap_err();
    assert!(matches!(err, OutputError::NothingToPlot { .. }), "{err}");
    assert!(err.to_string().contains("100000×100040 px"), "{err}");
}
