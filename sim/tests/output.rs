//! CSV and plot output: the CSV header and exact round trip of every number, files written
//! into new folders, PNG and SVG plots with the bundled font, and the errors for bad requests.

use gimbalgen_runtime::{Method, SimOptions, Trajectory, simulate};
use gimbalgen_sim::{OutputError, save_csv, write_csv};
use gimbalgen_test_support::models::Forced;
use std::path::PathBuf;

/// A fresh folder for one test under Cargo's temporary folder for integration tests.
fn temp_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("runtime-output-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn forced_trajectory() -> Trajectory {
    let model = Forced { a: 0.8 };
    let input = |t: f64, _x: &[f64], u: &mut [f64]| u[0] = (2.0 * t).cos() / 3.0;
    let opts = SimOptions::new(0.0, 2.0, Method::dopri5(1e-9, 1e-12)).with_output_interval(0.1);
    simulate(&model, &[1.0 / 7.0], &input, &opts).unwrap()
}

#[test]
fn csv_has_a_named_header_and_round_trips_every_number_exactly() {
    let traj = forced_trajectory();
    let mut bytes = Vec::new();
    write_csv(&traj, &mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t [s],x,force,x_plus_force"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), traj.len());
    for (j, row) in rows.iter().enumerate() {
        let expected = [traj.t[j], traj.x[j][0], traj.u[j][0], traj.y[j][0]];
        // Bit-for-bit: the shortest round-trip form loses nothing.
        assert_eq!(
            row.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            expected.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn csv_quotes_names_that_need_it_and_spells_non_finite_values() {
    let traj = Trajectory {
        model: "m".into(),
        state_names: vec!["a,b".into(), "say \"hi\"".into()],
        t: vec![0.0],
        x: vec![vec![f64::NAN, f64::NEG_INFINITY]],
        u: vec![vec![]],
        y: vec![vec![]],
        ..Trajectory::default()
    };
    let mut bytes = Vec::new();
    write_csv(&traj, &mut bytes).unwrap();
    assert_eq!(
        String::from_utf8(bytes).unwrap(),
        "t [s],\"a,b\",\"say \"\"hi\"\"\"\n0,NaN,-inf\n"
    );
}

#[test]
fn save_csv_creates_the_folder_and_writes_the_file() {
    let dir = temp_dir("csv");
    let path = dir.join("nested/run.csv");
    let traj = forced_trajectory();
    save_csv(&traj, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), traj.len() + 1);
}

#[test]
fn save_csv_into_an_unwritable_place_names_the_path() {
    let dir = temp_dir("csv-blocked");
    std::fs::create_dir_all(&dir).unwrap();
    // A file where the folder should be.
    let blocker = dir.join("blocker");
    std::fs::write(&blocker, "").unwrap();
    let err = save_csv(&forced_trajectory(), blocker.join("run.csv")).unwrap_err();
    assert!(matches!(err, OutputError::Io { .. }), "{err}");
    assert!(err.to_string().contains("blocker"), "{err}");
}

#[cfg(feature = "plot")]
mod plot {
    use super::*;
    use gimbalgen_runtime::zero_input;
    use gimbalgen_sim::{PlotOptions, save_plot};
    use gimbalgen_test_support::models::Oscillator;

    fn oscillator_trajectory() -> Trajectory {
        let model = Oscillator { omega: 2.0 };
        let opts =
            SimOptions::new(0.0, 5.0, Method::dopri5(1e-8, 1e-10)).with_output_interval(0.02);
        simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap()
    }

    #[test]
    fn png_plot_is_written_with_the_png_signature() {
        let path = temp_dir("png").join("oscillator.png");
        let traj = oscillator_trajectory();
        save_plot(
            &traj,
            &[vec!["x", "v"], vec!["position"]],
            &path,
            &PlotOptions::default(),
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        // IHDR: width and height, big-endian, after the signature, length and tag.
        let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((width, height), (1000, 2 * 300 + 40));
        assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
    }

    #[test]
    fn svg_plot_carries_the_title_legend_and_axis_labels() {
        let path = temp_dir("svg").join("forced.SVG");
        let traj = forced_trajectory();
        let opts = PlotOptions {
            title: Some("Forced response".into()),
            ..PlotOptions::default()
        };
        save_plot(&traj, &[["x"], ["force"]], &path, &opts).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
        // plotters writes each text element's content on a line of its own.
        for text in ["Forced response", "x", "force", "t [s]"] {
            assert!(
                svg.contains(&format!(">\n{text}\n</text>")),
                "missing text {text}"
            );
        }
        // Each panel: its one signal in the first colour, as a line and as a legend mark.
        assert_eq!(
            svg.matches(r##"<polyline fill="none" opacity="1" stroke="#1F77B4""##)
                .count(),
            4
        );
    }

    #[test]
    fn plot_of_an_unknown_signal_lists_the_available_ones() {
        let path = temp_dir("unknown").join("p.png");
        let err = save_plot(
            &forced_trajectory(),
            &[["x", "theta"]],
            &path,
            &PlotOptions::default(),
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "no signal named `theta` in the trajectory; available: t, x, force, x_plus_force"
        );
        assert!(!path.exists());
    }

    #[test]
    fn plot_format_comes_from_the_extension() {
        let path = temp_dir("format").join("p.jpg");
        let err = save_plot(
            &forced_trajectory(),
            &[["x"]],
            &path,
            &PlotOptions::default(),
        )
        .unwrap_err();
        assert!(
            matches!(err, OutputError::UnsupportedFormat { .. }),
            "{err}"
        );
        assert!(err.to_string().contains(".png or .svg"), "{err}");
    }

    #[test]
    fn plot_with_nothing_to_draw_is_an_error() {
        let path = temp_dir("nothing").join("p.svg");
        let traj = forced_trajectory();
        let none: [[&str; 1]; 0] = [];
        let empty_panel: [[&str; 0]; 1] = [[]];
        let tiny = PlotOptions {
            width: 0,
            ..PlotOptions::default()
        };
        let errors = [
            save_plot(&traj, &none, &path, &PlotOptions::default()),
            save_plot(&traj, &empty_panel, &path, &PlotOptions::default()),
            save_plot(
                &Trajectory::default(),
                &[["t"]],
                &path,
                &PlotOptions::default(),
            ),
            save_plot(&traj, &[["x"]], &path, &tiny),
        ];
        for err in errors {
            assert!(
                matches!(err, Err(OutputError::NothingToPlot { .. })),
                "{err:?}"
            );
        }
    }

    #[test]
    fn plot_skips_non_finite_values_and_flat_signals() {
        let mut traj = forced_trajectory();
        traj.x[3][0] = f64::NAN;
        for y in &mut traj.y {
            y[0] = 2.5;
        }
        let path = temp_dir("gaps").join("p.png");
        save_plot(
            &traj,
            &[["x"], ["x_plus_force"]],
            &path,
            &PlotOptions::default(),
        )
        .unwrap();
        assert!(std::fs::read(&path).unwrap().starts_with(b"\x89PNG"));
    }
}
