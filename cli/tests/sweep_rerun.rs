//! The worst run of a sweep reruns by its index: `run --from-sweep SWEEP --run K` runs exactly
//! run K (the shipped balloon Monte Carlo, a shard of it) and its row equals the sweep's row K
//! to 1e-12; the statistics print percentiles, `-` for what a column lacks and the run of each
//! column's largest value; progress in a log is a line per interval; bad `--run` values are
//! errors.

mod common;

use common::{gimbalgen, temp_dir};
use std::path::{Path, PathBuf};

fn shipped_sweep() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/balloon_step_monte_carlo.json")
}

/// A sweep CSV: its header and rows (the numbers; the error column dropped).
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let n = header.len() - 1;
    let rows = lines
        .map(|l| l.split(',').take(n).map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn the_worst_run_of_the_balloon_monte_carlo_reruns_to_its_row() {
    let dir = temp_dir("sweep-rerun");
    let sweep = shipped_sweep();
    let sweep = sweep.to_str().unwrap();
    let run = gimbalgen(&dir, ["sweep", sweep, "--shard", "1/50", "-o", "rows.csv"]).ok();
    let (header, table) = rows(&dir.join("rows.csv"));
    assert_eq!(table.len(), 20);
    let column = header
        .iter()
        .position(|h| h == "theta_2.overshoot_pct")
        .unwrap();
    let worst = table
        .iter()
        .max_by(|a, b| a[column].total_cmp(&b[column]))
        .unwrap();
    let k = worst[0] as usize;
    // The statistics name the run of the largest value.
    let line = run
        .stdout
        .lines()
        .find(|l| l.starts_with("theta_2.overshoot_pct "))
        .unwrap();
    assert!(line.ends_with(&format!(" {k}")), "{line}");
    assert!(run.stdout.contains("--from-sweep"), "{}", run.stdout);
    let k = k.to_string();
    let rerun = gimbalgen(
        &dir,
        [
            "run",
            "--from-sweep",
            sweep,
            "--run",
            &k,
            "-o",
            "rerun",
            "--no-plots",
        ],
    )
    .ok();
    assert!(
        rerun.stdout.contains(&format!("run {k} of ")),
        "{}",
        rerun.stdout
    );
    let (rerun_header, rerun_rows) = rows(&dir.join("rerun/sweep_row.csv"));
    assert_eq!(rerun_header, header);
    assert_eq!(rerun_rows.len(), 1);
    for ((a, b), name) in rerun_rows[0].iter().zip(worst).zip(&header) {
        let ok = (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert!(ok, "{name}: rerun {a} vs sweep {b}");
    }
    assert!(dir.join("rerun/balloon_step.csv").exists());
}

#[test]
fn statistics_print_percentiles_and_a_dash_for_what_a_column_lacks() {
    let dir = temp_dir("sweep-rerun-stats");
    std::fs::write(
        dir.join("open.json"),
        r#"{ "name": "open", "model": "balloon_pointing", "duration": 0.1, "sample_time": 0.05,
              "summary": { "signals": [{ "signal": "theta_1", "metrics": ["peak", "overshoot"] }] } }"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("sweep.json"),
        r#"{ "scenario": "open.json", "grid": { "LC": [300, 350, 400, 450] } }"#,
    )
    .unwrap();
    let run = gimbalgen(&dir, ["sweep", "sweep.json", "-o", "rows.csv"]).ok();
    let out = &run.stdout;
    assert!(
        out.contains("p5") && out.contains("median") && out.contains("p95"),
        "{out}"
    );
    for bad in ["NaN", "inf"] {
        assert!(!out.contains(bad), "{out}");
    }
    // numpy.percentile([300, 350, 400, 450], [5, 50, 95]) == [307.5, 375, 442.5]
    let lc = out.lines().find(|l| l.starts_with("LC ")).unwrap();
    let cells: Vec<&str> = lc.split_whitespace().collect();
    assert_eq!(
        cells,
        [
            "LC", "4", "3.7500e2", "6.4550e1", "3.0000e2", "3.0750e2", "3.7500e2", "4.4250e2",
            "4.5000e2", "3"
        ]
    );
    // The overshoot of a signal at rest (no step to overshoot): no finite values.
    let empty = out
        .lines()
        .find(|l| l.split_whitespace().nth(1) == Some("0"))
        .unwrap_or_else(|| panic!("no empty column in\n{out}"));
    assert!(
        empty.split_whitespace().skip(2).all(|c| c == "-"),
        "{empty}"
    );
}

#[test]
fn progress_in_a_log_is_a_line_per_interval() {
    let dir = temp_dir("sweep-rerun-progress");
    std::fs::write(
        dir.join("open.json"),
        r#"{ "name": "open", "model": "balloon_pointing", "duration": 0.1, "sample_time": 0.05,
              "summary": { "signals": [{ "signal": "theta_1", "metrics": ["peak", "overshoot"] }] } }"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("sweep.json"),
        r#"{ "scenario": "open.json", "grid": { "LC": [300, 350, 400, 450, 500] } }"#,
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gimbalgen"))
        .current_dir(&dir)
        .args(["sweep", "sweep.json", "-o", "rows.csv"])
        .env("GIMBALGEN_PROGRESS_S", "0")
        .output()
        .unwrap();
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 5, "{stderr}");
    for (k, line) in lines.iter().enumerate() {
        let prefix = format!("sweep: {}/5 runs ({:.1}%), ", k + 1, 20.0 * (k + 1) as f64);
        let rest = line
            .strip_prefix(&prefix)
            .unwrap_or_else(|| panic!("{line}"));
        let (rate, eta) = rest.split_once(" runs/s, ETA ").unwrap();
        assert!(rate.parse::<f64>().unwrap() > 0.0, "{line}");
        assert!(
            eta.strip_suffix(" s").unwrap().parse::<u64>().is_ok(),
            "{line}"
        );
    }
}

#[test]
fn a_run_index_past_the_sweep_or_without_a_sweep_is_an_error() {
    let dir = temp_dir("sweep-rerun-errors");
    let sweep = shipped_sweep();
    let e = gimbalgen(
        &dir,
        [
            "run",
            "--from-sweep",
            sweep.to_str().unwrap(),
            "--run",
            "1000",
        ],
    )
    .failed()
    .stderr;
    assert!(
        e.contains("--run 1000") && e.contains("runs 0 to 999"),
        "{e}"
    );
    let e = gimbalgen(&dir, ["run", "--run", "3"]).stderr;
    assert!(e.contains("--from-sweep"), "{e}");
}
