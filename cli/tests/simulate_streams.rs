//! `gimbalgen simulate` streams its samples to the CSV file: a run of millions of samples stays
//! within a memory limit and is exact; an unwritable CSV is reported before the run; a failed
//! run leaves its samples and says where; a non-finite output stops the run; `--max-steps`
//! bounds it; a plot that cannot be written is a sentence naming the path.

mod common;

use common::{gimbalgen, spec, temp_dir};
use std::io::{BufRead, BufReader};
use std::process::Command;

#[test]
fn a_two_million_sample_run_streams_under_a_one_gigabyte_limit_and_is_exact() {
    let dir = temp_dir("simulate-streams-long");
    // theta0 = 1e-3 rad: the small-amplitude pendulum with its first amplitude correction,
    // theta = theta0 cos(w (1 - theta0^2/16) t), w = sqrt(g/l), holds to ~1e-8 of theta0 here.
    let script = format!(
        "ulimit -v 1000000 && exec {} simulate {} --method rk4 --duration 2000 \
         --output-interval 0.001 --state theta=1e-3 --csv long.csv --plot long.png",
        env!("CARGO_BIN_EXE_gimbalgen"),
        spec("simple_pendulum").display()
    );
    let output = Command::new("sh")
        .arg("-c")
        .arg(&script)
        .current_dir(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains(": 2000001 samples,"), "{stdout}");

    let file = std::fs::File::open(dir.join("long.csv")).unwrap();
    let mut rows = 0usize;
    let omega = (9.80665f64).sqrt() * (1.0 - 1e-6 / 16.0);
    let mut worst = 0.0f64;
    for (i, line) in BufReader::new(file).lines().enumerate() {
        let line = line.unwrap();
        if i == 0 {
            assert_eq!(
                line,
                "t [s],theta [rad],theta_dot [rad/s],tau [N m],x_bob [m]"
            );
            continue;
        }
        rows += 1;
        if i % 1000 == 1 {
            let mut fields = line.split(',').map(|v| v.parse::<f64>().unwrap());
            let (t, theta) = (fields.next().unwrap(), fields.next().unwrap());
            assert_eq!(t, (i - 1) as f64 * 0.001, "row {i}");
            worst = worst.max((theta - 1e-3 * (omega * t).cos()).abs());
        }
    }
    assert_eq!(rows, 2_000_001);
    assert!(worst < 1e-3 * 1e-6, "largest deviation {worst:e}");
    assert!(dir.join("long.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_csv_is_reported_before_the_run() {
    let dir = temp_dir("simulate-streams-unwritable");
    let pendulum = spec("simple_pendulum");
    // A day at 1 kHz would take minutes; the error comes at once.
    let started = std::time::Instant::now();
    let run = gimbalgen(
        &dir,
        [
            "simulate",
            pendulum.to_str().unwrap(),
            "--method",
            "rk4",
            "--duration",
            "86400",
            "--output-interval",
            "0.001",
            "--csv",
            "/proc/no/such/dir/x.csv",
        ],
    )
    .failed();
    assert!(started.elapsed().as_secs_f64() < 20.0);
    assert!(
        run.stderr.contains("cannot write `/proc/no/such/dir"),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty(), "{}", run.stdout);
}

#[test]
fn a_run_stopped_by_max_steps_names_the_option_and_keeps_its_samples() {
    let dir = temp_dir("simulate-streams-max-steps");
    let pendulum = spec("simple_pendulum");
    let run = gimbalgen(
        &dir,
        [
            "simulate",
            pendulum.to_str().unwrap(),
            "--method",
            "rk4",
            "--output-interval",
            "0.01",
            "--max-steps",
            "100",
            "--csv",
            "partial.csv",
        ],
    )
    .failed();
    let e = &run.stderr;
    assert!(
        e.contains("maximum of 100 steps") && e.contains("--max-steps"),
        "{e}"
    );
    // RK4's 1 ms steps, 10 per sample: the budget ends at t = 0.1 s, sample 11.
    assert!(e.contains("stopped at t = 0.1 s"), "{e}");
    assert!(
        e.contains("the 11 samples up to t = 0.1 s are in partial.csv"),
        "{e}"
    );
    let text = std::fs::read_to_string(dir.join("partial.csv")).unwrap();
    assert_eq!(text.lines().count(), 12);
    assert!(text.lines().last().unwrap().starts_with("0.1,"));
}

#[test]
fn a_non_finite_output_stops_the_run_naming_the_output_and_the_time() {
    let dir = temp_dir("simulate-streams-nan-output");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let text = text.replace("\"-l*sin(theta)\"", "\"sqrt(theta - 1)\"");
    std::fs::write(
        dir.join("root.json"),
        text.replace("\"initial\": 0.5", "\"initial\": 0"),
    )
    .unwrap();
    let run = gimbalgen(&dir, ["simulate", "root.json", "--csv", "root.csv"]).failed();
    assert!(
        run.stderr.contains("output `x_bob` became NaN at t = 0 s"),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("root.csv holds no samples"),
        "{}",
        run.stderr
    );
}

#[test]
fn an_unwritable_plot_is_a_sentence_naming_the_path() {
    let dir = temp_dir("simulate-streams-plot");
    let pendulum = spec("simple_pendulum");
    let run = gimbalgen(
        &dir,
        [
            "simulate",
            pendulum.to_str().unwrap(),
            "--duration",
            "1",
            "--plot",
            "/proc/self/x.png",
        ],
    )
    .failed();
    assert!(
        run.stderr
            .starts_with("error: cannot write `/proc/self/x.png`: "),
        "{}",
        run.stderr
    );
    assert!(!run.stderr.contains("Error("), "{}", run.stderr);
}
