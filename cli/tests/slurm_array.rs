//! The Slurm job-array scripts (`examples/slurm/sweep_array.sh`, `merge.sh`) run here as Slurm
//! would run them, without Slurm: every task of a three-task array with the variables sbatch
//! sets (`SLURM_ARRAY_TASK_ID`, `_MIN`, `_MAX`, `_COUNT`, `SLURM_CPUS_PER_TASK`), then the merge
//! job; the merged rows and statistics are byte for byte those of one `gimbalgen sweep` of the
//! same file. The scripts' `#SBATCH` lines stand before the first command (sbatch reads no
//! further), a stepped array and a missing shard are refused with a message.

mod common;

use common::temp_dir;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn top() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn script(name: &str) -> PathBuf {
    top().join("examples/slurm").join(name)
}

/// Runs `bash SCRIPT args` in `dir` with the gimbalgen under test and `env` set.
fn bash(dir: &Path, name: &str, args: &[&str], env: &[(&str, String)]) -> Output {
    let mut cmd = Command::new("bash");
    cmd.arg(script(name))
        .args(args)
        .current_dir(dir)
        .env("GIMBALGEN", env!("CARGO_BIN_EXE_gimbalgen"));
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("bash runs")
}

fn ok(output: Output, what: &str) -> Output {
    assert!(
        output.status.success(),
        "{what} failed:\nstdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// The array task `id` of ids `first..=last`, as sbatch sets its variables.
fn task(id: usize, first: usize, last: usize, count: usize) -> Vec<(&'static str, String)> {
    vec![
        ("SLURM_ARRAY_JOB_ID", "4242".to_string()),
        ("SLURM_ARRAY_TASK_ID", id.to_string()),
        ("SLURM_ARRAY_TASK_MIN", first.to_string()),
        ("SLURM_ARRAY_TASK_MAX", last.to_string()),
        ("SLURM_ARRAY_TASK_COUNT", count.to_string()),
        ("SLURM_CPUS_PER_TASK", "1".to_string()),
    ]
}

/// The shipped balloon Monte Carlo, cut to 40 runs, beside its scenario.
fn small_sweep(dir: &Path) -> PathBuf {
    let scenarios = top().join("scenarios");
    std::fs::copy(
        scenarios.join("balloon_step.json"),
        dir.join("balloon_step.json"),
    )
    .unwrap();
    let text = std::fs::read_to_string(scenarios.join("balloon_step_monte_carlo.json")).unwrap();
    assert!(text.contains("\"runs\": 1000"), "{text}");
    let path = dir.join("monte_carlo.json");
    std::fs::write(&path, text.replace("\"runs\": 1000", "\"runs\": 40")).unwrap();
    path
}

#[test]
fn the_array_tasks_and_the_merge_job_write_the_single_machine_sweep_byte_for_byte() {
    let dir = temp_dir("slurm-array");
    let sweep = small_sweep(&dir);
    let sweep = sweep.to_str().unwrap();
    for id in 1..=3 {
        ok(
            bash(
                &dir,
                "sweep_array.sh",
                &[sweep, "shards"],
                &task(id, 1, 3, 3),
            ),
            "array task",
        );
    }
    let merge = ok(bash(&dir, "merge.sh", &["shards"], &[]), "merge job");
    let stdout = String::from_utf8_lossy(&merge.stdout);
    assert!(stdout.contains("merged 40 rows from 3 files"), "{stdout}");
    let single = Command::new(env!("CARGO_BIN_EXE_gimbalgen"))
        .current_dir(&dir)
        .args(["sweep", sweep, "-o", "single.csv", "--no-plots"])
        .output()
        .unwrap();
    ok(single, "gimbalgen sweep");
    for (merged, one) in [
        ("shards/merged.csv", "single.csv"),
        ("shards/merged_stats.csv", "single_stats.csv"),
    ] {
        let (merged, one) = (
            std::fs::read(dir.join(merged)).unwrap(),
            std::fs::read(dir.join(one)).unwrap(),
        );
        assert!(merged.len() > 1000, "{} bytes", merged.len());
        assert!(
            merged == one,
            "the merged file differs from the single-machine one"
        );
    }
}

#[test]
fn a_stepped_array_and_a_missing_shard_are_refused() {
    let dir = temp_dir("slurm-refusals");
    let sweep = small_sweep(&dir);
    let sweep = sweep.to_str().unwrap();
    // --array=1-5:2 has ids 1, 3, 5: three tasks over a span of five
    let stepped = bash(
        &dir,
        "sweep_array.sh",
        &[sweep, "shards"],
        &task(3, 1, 5, 3),
    );
    assert!(!stepped.status.success());
    assert!(
        String::from_utf8_lossy(&stepped.stderr).contains("must be contiguous"),
        "{}",
        String::from_utf8_lossy(&stepped.stderr)
    );
    let outside = bash(&dir, "sweep_array.sh", &[sweep, "shards"], &[]);
    assert!(
        String::from_utf8_lossy(&outside.stderr).contains("not a task of a job array"),
        "{}",
        String::from_utf8_lossy(&outside.stderr)
    );
    // 0-based ids (--array=0-3) are shards 1..4; task 2 of 4 never ran
    for id in [0, 2, 3] {
        ok(
            bash(
                &dir,
                "sweep_array.sh",
                &[sweep, "shards"],
                &task(id, 0, 3, 4),
            ),
            "array task",
        );
    }
    let names: Vec<String> = std::fs::read_dir(dir.join("shards"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"shard_1of4.csv".to_string()), "{names:?}");
    let merge = bash(&dir, "merge.sh", &["shards"], &[]);
    assert!(!merge.status.success());
    let stderr = String::from_utf8_lossy(&merge.stderr);
    assert!(
        stderr.contains("shard_2of4.csv is missing: task 2 of 4"),
        "{stderr}"
    );
    assert!(!dir.join("shards/merged.csv").exists());
}

#[test]
fn the_sbatch_lines_stand_before_the_first_command() {
    for name in ["sweep_array.sh", "merge.sh"] {
        let text = std::fs::read_to_string(script(name)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("#!"), "{name}: no shebang");
        let first_command = lines
            .iter()
            .position(|l| !l.trim().is_empty() && !l.starts_with('#'))
            .unwrap();
        let sbatch: Vec<usize> = (0..lines.len())
            .filter(|&k| lines[k].starts_with("#SBATCH"))
            .collect();
        assert!(!sbatch.is_empty(), "{name}: no #SBATCH line");
        assert!(
            sbatch.iter().all(|&k| k < first_command),
            "{name}: an #SBATCH line after the first command (line {})",
            first_command + 1
        );
    }
    let array = std::fs::read_to_string(script("sweep_array.sh")).unwrap();
    assert!(array.contains("#SBATCH --array="), "{array}");
    assert!(array.contains("--shard \"$shard/$shards\""), "{array}");
}
