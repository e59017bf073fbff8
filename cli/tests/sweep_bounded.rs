//! Sweeps stay bounded: 1e15 Monte Carlo runs or a grid of 8 parameters × 100 values run
//! within a memory limit, writing rows as they go; 0 runs and an empty shard are errors; a
//! failed run makes the sweep fail unless `--allow-failures`; empty statistics are blank; a
//! run that would burn steps stops at the default step budget, naming it; `run` and `sweep`
//! take `--max-steps`.

mod common;

use common::{gimbalgen, temp_dir};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// An open-loop scenario of the compiled balloon model, short enough for many runs.
const OPEN: &str =
    r#"{ "name": "open", "model": "balloon_pointing", "duration": 0.2, "sample_time": 0.05 }"#;

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

/// Starts `gimbalgen sweep FILE` under a 1 GB address-space limit, waits until its rows file
/// has grown past 100 rows twice (it is alive and progressing), checks its resident memory,
/// and kills it.
fn runs_bounded(test: &str, sweep: &str) {
    let dir = temp_dir(test);
    write(&dir, "open.json", OPEN);
    write(&dir, "sweep.json", sweep);
    let script = format!(
        "ulimit -v 1000000 && exec {} sweep sweep.json -o rows.csv",
        env!("CARGO_BIN_EXE_gimbalgen")
    );
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(&script)
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let rows = || std::fs::read_to_string(dir.join("rows.csv")).map_or(0, |t| t.lines().count());
    let started = Instant::now();
    let mut seen = Vec::new();
    while seen.len() < 2 && started.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(1000));
        if let Some(status) = child.try_wait().unwrap() {
            let mut e = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut e).unwrap();
            panic!("the sweep ended with {status}: {e}");
        }
        let n = rows();
        if n > 100 && seen.last().is_none_or(|&last| n > last) {
            seen.push(n);
        }
    }
    assert_eq!(seen.len(), 2, "no progress: {seen:?}");
    let status = std::fs::read_to_string(format!("/proc/{}/status", child.id())).unwrap();
    let rss_kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(rss_kb < 200_000, "resident memory {rss_kb} kB");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_monte_carlo_sweep_of_1e15_runs_runs_in_bounded_memory() {
    runs_bounded(
        "sweep-bounded-monte-carlo",
        r#"{ "scenario": "open.json", "monte_carlo": { "runs": 1000000000000000, "seed": 1,
             "parameters": { "LC": { "relative_uniform": 0.1 } } } }"#,
    );
}

#[test]
fn a_grid_of_8_parameters_of_100_values_runs_in_bounded_memory() {
    let values: Vec<String> = (0..100)
        .map(|i| format!("{}", 1.0 + 0.001 * i as f64))
        .collect();
    let values = values.join(", ");
    let grid: Vec<String> = ["IP11", "IP22", "IP33", "IG11", "IG22", "IG33", "LC", "KGC"]
        .iter()
        .map(|p| format!("\"{p}\": [{values}]"))
        .collect();
    runs_bounded(
        "sweep-bounded-grid",
        &format!(
            r#"{{ "scenario": "open.json", "grid": {{ {} }} }}"#,
            grid.join(", ")
        ),
    );
}

#[test]
fn a_grid_of_more_runs_than_can_be_counted_is_an_error_giving_the_count() {
    let dir = temp_dir("sweep-bounded-overflow");
    write(&dir, "open.json", OPEN);
    let values: Vec<String> = (0..1000).map(|i| i.to_string()).collect();
    let names = ["IP11", "IP22", "IP33", "IG11", "IG22", "IG33", "LC"];
    let grid: Vec<String> = names
        .iter()
        .map(|p| format!("\"{p}\": [{}]", values.join(",")))
        .collect();
    write(
        &dir,
        "sweep.json",
        &format!(
            r#"{{ "scenario": "open.json", "grid": {{ {} }} }}"#,
            grid.join(",")
        ),
    );
    let run = gimbalgen(&dir, ["sweep", "sweep.json"]).failed();
    assert!(
        run.stderr.contains("grid")
            && run
                .stderr
                .contains("1000 × 1000 × 1000 × 1000 × 1000 × 1000 × 1000"),
        "{}",
        run.stderr
    );
}

#[test]
fn zero_runs_and_an_empty_shard_are_errors() {
    let dir = temp_dir("sweep-bounded-empty");
    write(&dir, "open.json", OPEN);
    write(
        &dir,
        "none.json",
        r#"{ "scenario": "open.json", "monte_carlo": { "runs": 0, "seed": 1, "parameters": {} } }"#,
    );
    let run = gimbalgen(&dir, ["sweep", "none.json"]).failed();
    assert!(
        run.stderr.contains("monte_carlo.runs") && run.stderr.contains("at least one run"),
        "{}",
        run.stderr
    );
    write(
        &dir,
        "three.json",
        r#"{ "scenario": "open.json", "grid": { "LC": [300, 350, 400] } }"#,
    );
    let run = gimbalgen(&dir, ["sweep", "three.json", "--shard", "4/5"]).failed();
    assert!(
        run.stderr.contains("shard 4/5 has no runs") && run.stderr.contains("3 run(s)"),
        "{}",
        run.stderr
    );
    assert!(!dir.join("out").exists(), "nothing is written");
}

#[test]
fn a_sweep_with_failed_runs_fails_unless_allowed_and_leaves_empty_statistics_blank() {
    let dir = temp_dir("sweep-bounded-failures");
    write(&dir, "open.json", OPEN);
    // One step per run: every run fails at its budget.
    write(
        &dir,
        "starved.json",
        r#"{ "scenario": "open.json", "max_steps": 1, "grid": { "LC": [300, 350] } }"#,
    );
    let run = gimbalgen(&dir, ["sweep", "starved.json", "-o", "rows.csv"]).failed();
    let e = &run.stderr;
    assert!(
        e.contains("2 of 2 runs failed; the first: run 0 of the sweep: "),
        "{e}"
    );
    assert!(
        e.contains("maximum of 1 steps") && e.contains("max_steps"),
        "{e}"
    );
    assert!(e.contains("--allow-failures"), "{e}");
    assert!(run.stdout.contains("no successful runs"), "{}", run.stdout);
    let stats = std::fs::read_to_string(dir.join("rows_stats.csv")).unwrap();
    assert!(stats.contains("\nLC,0,,,,,,,,,,exact\n"), "{stats}");
    for bad in ["NaN", "inf"] {
        assert!(!stats.contains(bad), "{stats}");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("rows.csv"))
            .unwrap()
            .lines()
            .count(),
        3
    );
    gimbalgen(
        &dir,
        [
            "sweep",
            "starved.json",
            "-o",
            "rows.csv",
            "--allow-failures",
        ],
    )
    .ok();
    // The command line's budget overrides the file's: the runs succeed.
    let run = gimbalgen(
        &dir,
        [
            "sweep",
            "starved.json",
            "-o",
            "rows.csv",
            "--max-steps",
            "100000",
        ],
    )
    .ok();
    assert!(run.stdout.contains("2 runs in") && run.stdout.contains("(0 failed)"));
}

#[test]
fn a_run_that_would_burn_steps_stops_quickly_at_the_default_budget_naming_it() {
    let dir = temp_dir("sweep-bounded-default-budget");
    // A 1e-10 m pendulum swings at 3e5 rad/s: Dormand–Prince needs ~1e6 steps per sample,
    // where the default budget allows 10,000 + 100 per sample for the run.
    write(
        &dir,
        "fast.json",
        r#"{ "name": "fast", "model": "simple_pendulum", "parameters": { "l": 1e-10 },
             "duration": 1, "sample_time": 0.05 }"#,
    );
    let started = Instant::now();
    let run = gimbalgen(&dir, ["run", "fast.json"]).failed();
    let seconds = started.elapsed().as_secs_f64();
    let e = &run.stderr;
    assert!(e.contains("maximum of 12000 steps"), "{e}");
    assert!(
        e.contains("--max-steps") && e.contains("max_steps in the scenario"),
        "{e}"
    );
    assert!(seconds < 30.0, "took {seconds} s");
    // The command line raises or lowers it.
    let run = gimbalgen(&dir, ["run", "fast.json", "--max-steps", "50"]).failed();
    assert!(run.stderr.contains("maximum of 50 steps"), "{}", run.stderr);
    let run = gimbalgen(
        &dir,
        [
            "run",
            "fast.json",
            "--max-wall-s",
            "0.01",
            "--max-steps",
            "100000000",
        ],
    )
    .failed();
    assert!(
        run.stderr.contains("longer than max_wall_s = 0.01 s")
            && run.stderr.contains("--max-wall-s"),
        "{}",
        run.stderr
    );
}

#[test]
fn an_unwritable_sweep_output_is_reported_before_the_runs_naming_the_path() {
    let dir = temp_dir("sweep-bounded-unwritable");
    write(&dir, "open.json", OPEN);
    write(
        &dir,
        "mc.json",
        r#"{ "scenario": "open.json", "monte_carlo": { "runs": 1000000, "seed": 1,
             "parameters": { "LC": { "relative_uniform": 0.1 } } } }"#,
    );
    let started = Instant::now();
    let run = gimbalgen(&dir, ["sweep", "mc.json", "-o", "/proc/self/rows.csv"]).failed();
    assert!(started.elapsed() < Duration::from_secs(20));
    assert!(
        run.stderr
            .starts_with("error: cannot write `/proc/self/rows.csv`: "),
        "{}",
        run.stderr
    );
}

#[test]
fn a_scenario_whose_trajectory_would_not_fit_in_memory_is_refused_before_it_runs() {
    let dir = temp_dir("run-too-long");
    // 1e7 samples of the 16-state balloon: several GiB, where `run` keeps its trajectory
    let long =
        r#"{ "name": "long", "model": "balloon_pointing", "duration": 1e4, "sample_time": 1e-3 }"#;
    write(&dir, "long.json", long);
    let started = Instant::now();
    let run = gimbalgen(&dir, ["run", "long.json"]).failed();
    assert!(started.elapsed() < Duration::from_secs(30));
    assert!(
        run.stderr.contains("samples of `balloon_pointing`")
            && run
                .stderr
                .contains("GiB kept for the summary and plots (at most 1 GiB)"),
        "{}",
        run.stderr
    );
    assert!(!dir.join("out/long").join("long.csv").exists());
}
