//! The plots the commands write: every shipped scenario's PNGs stay under 100 KB; `run
//! --compare` keeps both runs' CSV files and overlays both plants in each of the scenario's
//! plots (no extra files); `sweep` draws a histogram grid of its metrics and the envelope of a
//! signal, refuses an unknown `--envelope` signal by listing the signals, and `--no-plots`
//! draws nothing.

mod common;

use common::{Csv, gimbalgen, temp_dir};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The files in `dir` ending in `ext`, sorted.
fn files(dir: &Path, ext: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(ext))
        .collect();
    names.sort();
    names
}

/// A PNG's width and height from its header.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}",
        path.display()
    );
    let word = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (word(16), word(20))
}

#[test]
fn every_shipped_scenarios_plots_are_under_100_kb() {
    let dir = temp_dir("plots-shipped");
    let scenarios = repo().join("scenarios");
    let mut checked = 0;
    for entry in std::fs::read_dir(&scenarios).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        // Sweep files name a scenario instead of a model.
        let schema = path.to_string_lossy().ends_with(".schema.json");
        if schema || path.extension().is_none_or(|e| e != "json") || !text.contains("\"model\"") {
            continue;
        }
        let out = dir.join(path.file_stem().unwrap());
        gimbalgen(
            &dir,
            [
                "run".as_ref(),
                path.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
        )
        .ok();
        for png in files(&out, ".png") {
            let size = std::fs::metadata(out.join(&png)).unwrap().len();
            assert!(size < 100_000, "{}/{png}: {size} bytes", out.display());
            checked += 1;
        }
    }
    assert!(checked >= 7, "{checked} plots");
}

#[test]
fn run_compare_keeps_both_csvs_and_overlays_both_plants_in_each_plot() {
    let dir = temp_dir("plots-compare");
    // The balloon step, 3 s of it.
    let text = std::fs::read_to_string(repo().join("scenarios/balloon_step.json")).unwrap();
    let short = text.replace("\"duration\": 15.0", "\"duration\": 3.0");
    assert_ne!(short, text);
    std::fs::write(dir.join("step.json"), short).unwrap();
    let run = gimbalgen(&dir, ["run", "step.json", "--compare", "--out", "cmp"]).ok();
    assert!(
        run.stdout.contains("wrote cmp/balloon_step.csv\n"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout
            .contains("wrote cmp/balloon_step_nonlinear.csv (the nonlinear plant)\n"),
        "{}",
        run.stdout
    );
    let linear = Csv::read(&dir.join("cmp/balloon_step.csv"));
    let nonlinear = Csv::read(&dir.join("cmp/balloon_step_nonlinear.csv"));
    assert_eq!(linear.header, nonlinear.header);
    assert_eq!(linear.rows.len(), nonlinear.rows.len());
    // Two different runs: the plants differ somewhere.
    assert_ne!(linear.rows, nonlinear.rows);
    // One file per plot of the scenario, as without --compare.
    let alone = gimbalgen(&dir, ["run", "step.json", "--out", "alone"]).ok();
    assert!(alone.stdout.contains("wrote alone/balloon_step.csv"));
    assert_eq!(
        files(&dir.join("cmp"), ".png"),
        files(&dir.join("alone"), ".png")
    );
    assert_eq!(files(&dir.join("cmp"), ".png").len(), 4);
    assert!(!dir.join("alone/balloon_step_nonlinear.csv").exists());
    // The SVG: both plants in the legend, and the second run's dashes beside the first's lines.
    let svg = std::fs::read_to_string(dir.join("cmp/balloon_step.svg")).unwrap();
    let single = std::fs::read_to_string(dir.join("alone/balloon_step.svg")).unwrap();
    for label in ["linear plant", "nonlinear plant"] {
        assert!(
            svg.contains(&format!("\n{label}\n")),
            "no legend entry {label}"
        );
        assert!(!single.contains(&format!("\n{label}\n")));
    }
    // The linear plant keeps the model's units: the y axes are titled by them.
    assert!(
        single.contains("\n[×10⁻³ rad]\n"),
        "no unit on the angles' axis"
    );
    assert!(
        single.contains("\n[ft lb]\n"),
        "no unit on the torques' axis"
    );
    let first_colour = |s: &str| s.matches("stroke=\"#1F77B4\"").count();
    assert_eq!(first_colour(&svg), first_colour(&single));
    assert!(svg.matches("stroke=\"#13476C\"").count() > 10);
    for png in files(&dir.join("cmp"), ".png") {
        assert_eq!(png_size(&dir.join("cmp").join(&png)).0, 1000);
    }
}

/// A sweep of 12 Monte Carlo runs of a short balloon step.
fn sweep_dir(test: &str) -> PathBuf {
    let dir = temp_dir(test);
    let text = std::fs::read_to_string(repo().join("scenarios/balloon_step.json")).unwrap();
    std::fs::write(
        dir.join("step.json"),
        text.replace("\"duration\": 15.0", "\"duration\": 2.0"),
    )
    .unwrap();
    std::fs::write(
        dir.join("mc.json"),
        r#"{ "scenario": "step.json", "monte_carlo": { "runs": 12, "seed": 5,
             "parameters": { "LC": { "relative_uniform": 0.1 } } } }"#,
    )
    .unwrap();
    dir
}

#[test]
fn sweep_draws_a_histogram_of_every_metric_and_an_envelope() {
    let dir = sweep_dir("plots-sweep");
    let run = gimbalgen(
        &dir,
        [
            "sweep",
            "mc.json",
            "-o",
            "out/rows.csv",
            "--envelope",
            "omega_P1",
        ],
    )
    .ok();
    for file in ["rows_envelope.png", "rows_histograms.png"] {
        assert!(
            run.stdout.contains(&format!("wrote out/{file}\n")),
            "{}",
            run.stdout
        );
        let size = std::fs::metadata(dir.join("out").join(file)).unwrap().len();
        assert!(size < 100_000, "{file}: {size} bytes");
    }
    // One chart per metric with values (a step's settling time after 2 s has none), four per
    // row, 24 per page.
    let stats = std::fs::read_to_string(dir.join("out/rows_stats.csv")).unwrap();
    let metrics = stats
        .lines()
        .filter(|l| {
            let mut cells = l.split(',');
            let metric = cells.next().is_some_and(|c| c.contains('.'));
            metric && cells.next().is_none_or(|c| c != "0")
        })
        .count();
    let rows_of_charts = |n: usize| n.div_ceil(4) as u32;
    let page = |n: usize| (350 * n.min(4) as u32, 40 + 250 * rows_of_charts(n));
    assert_eq!(
        png_size(&dir.join("out/rows_histograms.png")),
        page(metrics.min(24))
    );
    let second = dir.join("out/rows_histograms_2.png");
    if metrics > 24 {
        assert!(run.stdout.contains("wrote out/rows_histograms_2.png\n"));
        assert_eq!(png_size(&second), page(metrics - 24));
    } else {
        assert!(!second.exists(), "{metrics} metrics fit one page");
    }
    assert_eq!(png_size(&dir.join("out/rows_envelope.png")), (1000, 420));
}

#[test]
fn sweep_refuses_an_unknown_envelope_signal_and_draws_nothing_with_no_plots() {
    let dir = sweep_dir("plots-sweep-errors");
    let err = gimbalgen(
        &dir,
        [
            "sweep",
            "mc.json",
            "-o",
            "a/rows.csv",
            "--envelope",
            "omega_Q1",
        ],
    )
    .failed()
    .stderr;
    assert!(err.contains("no signal named `omega_Q1`"), "{err}");
    assert!(err.contains("omega_P1"), "{err}");
    // The rows were written before.
    assert!(dir.join("a/rows.csv").exists());
    gimbalgen(&dir, ["sweep", "mc.json", "-o", "b/rows.csv", "--no-plots"]).ok();
    assert!(files(&dir.join("b"), ".png").is_empty());
    assert_eq!(
        files(&dir.join("b"), ".csv"),
        ["rows.csv", "rows_stats.csv"]
    );
}
