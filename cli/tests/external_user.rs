//! The example crate outside the workspace (`examples/external-user/`), built the way a user
//! builds theirs: `cargo build` in its folder, its `build.rs` calling the codegen `Builder`.
//!
//! * It builds, and the final state its binary prints equals the same spec simulated by
//!   `gimbalgen simulate` (the tape evaluator and the runtime, no generated code), and the
//!   closed form of the pan rate's steady state, `tau_pan / b_pan`.
//! * A copy with a changed parameter rebuilds and prints the changed result.
//! * Three kinds of spec mistakes — a JSON syntax error, an unknown name in a formula, a
//!   negative mass — fail `cargo build` with the validator's message as cargo prints it,
//!   naming the line and column or the field path.
//!
//! The nested builds share one target folder (the dependencies compile once, unoptimized) and
//! run one at a time; they use `--offline`, so the dependencies must be in cargo's cache (the
//! workspace's own build puts them there).

mod common;

use common::{Csv, gimbalgen, temp_dir};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;

/// One nested cargo build (and run of its binary) at a time: they share a target folder.
static NESTED: Mutex<()> = Mutex::new(());

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/external-user")
}

fn target_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("external-user-target")
}

/// `cargo build --offline` in `dir`.
fn cargo_build(dir: &Path) -> Output {
    Command::new(env!("CARGO"))
        .args(["build", "--offline"])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target_dir())
        .output()
        .expect("cargo runs")
}

/// Builds the crate in `dir` and runs its binary `bin`; returns what it printed, as JSON.
fn build_and_run(dir: &Path, bin: &str) -> Value {
    let _one = NESTED.lock().unwrap_or_else(|e| e.into_inner());
    let built = cargo_build(dir);
    assert!(
        built.status.success(),
        "cargo build failed in {}:\n{}",
        dir.display(),
        String::from_utf8_lossy(&built.stderr)
    );
    let run = Command::new(target_dir().join("debug").join(bin))
        .output()
        .expect("the example's binary runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = String::from_utf8(run.stdout).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

/// A copy of the example in a fresh folder, its path dependencies made absolute, its package
/// (and binary) renamed `test`: copies share the target folder, and cargo does not copy a
/// binary that is up to date back to `target/debug`, so each needs its own name.
fn copy_example(test: &str) -> PathBuf {
    let dir = temp_dir(test);
    let src = example();
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let workspace = workspace.canonicalize().unwrap();
    let manifest = std::fs::read_to_string(src.join("Cargo.toml")).unwrap();
    let manifest = manifest
        .replace("\"../../", &format!("\"{}/", workspace.display()))
        .replacen("name = \"pan-tilt-demo\"", &format!("name = \"{test}\""), 1);
    assert!(manifest.contains(&format!("name = \"{test}\"")));
    std::fs::write(dir.join("Cargo.toml"), manifest).unwrap();
    for file in [
        "Cargo.lock",
        "build.rs",
        "src/main.rs",
        "models/pan_tilt.json",
    ] {
        let to = dir.join(file);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(src.join(file), to).unwrap();
    }
    dir
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// The steady pan rate: the motor torque balances the bearing's viscous torque.
fn steady_pan_rate(printed: &Value, b_pan: f64) -> f64 {
    number(&printed["input"]["tau_pan"]) / b_pan
}

#[test]
fn external_example_builds_and_its_result_equals_the_workspace_evaluator() {
    let printed = build_and_run(&example(), "pan-tilt-demo");
    assert_eq!(printed["model"], "pan_tilt");
    let state = printed["final_state"].as_object().unwrap();
    let pan_dot = number(&state["pan_dot"]);
    assert!(
        (pan_dot - steady_pan_rate(&printed, 0.05)).abs() < 1e-6,
        "{pan_dot}"
    );

    // The same spec, integrator and inputs through the evaluator.
    let dir = temp_dir("external-evaluator");
    let spec = example().join("models/pan_tilt.json");
    let mut args: Vec<String> = [
        "simulate",
        spec.to_str().unwrap(),
        "--method",
        "rk4",
        "--step",
        "0.001",
        "--duration",
        "5",
        "--output-interval",
        "0.01",
        "--csv",
        "run.csv",
        "--plot",
        "run.svg",
    ]
    .map(String::from)
    .into();
    for (name, value) in printed["input"].as_object().unwrap() {
        args.push("--input".into());
        args.push(format!("{name}={:?}", number(value)));
    }
    gimbalgen(&dir, &args).ok();
    let csv = Csv::read(&dir.join("run.csv"));
    assert!(
        (csv.rows.last().unwrap()[0] - 5.0).abs() < 1e-12,
        "the run ends at 5 s"
    );
    for (name, value) in state {
        let (ours, theirs) = (number(value), csv.last(name));
        assert!(
            (ours - theirs).abs() <= 1e-9 * theirs.abs().max(1.0),
            "{name}: example {ours}, evaluator {theirs}"
        );
    }
}

#[test]
fn editing_the_example_spec_and_rebuilding_changes_the_result() {
    let dir = copy_example("external-edit");
    let path = dir.join("models/pan_tilt.json");
    let mut spec: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let params = spec["parameters"].as_array_mut().unwrap();
    let b_pan = params.iter_mut().find(|p| p["name"] == "b_pan").unwrap();
    assert_eq!(b_pan["value"], 0.05);
    b_pan["value"] = 0.1.into();
    std::fs::write(&path, serde_json::to_string_pretty(&spec).unwrap()).unwrap();

    let printed = build_and_run(&dir, "external-edit");
    let pan_dot = number(&printed["final_state"]["pan_dot"]);
    // Twice the damping: half the steady pan rate.
    assert!(
        (pan_dot - steady_pan_rate(&printed, 0.1)).abs() < 1e-6,
        "{pan_dot}"
    );
    assert!((pan_dot - steady_pan_rate(&printed, 0.05)).abs() > 0.1);
}

#[test]
fn spec_mistakes_fail_the_build_with_the_line_or_field_as_cargo_prints_it() {
    let dir = copy_example("external-mistakes");
    let path = dir.join("models/pan_tilt.json");
    let good = std::fs::read_to_string(&path).unwrap();
    // The example's package is `pan-tilt-demo`; this copy's is named after the test.
    let prefix = "error: external-mistakes@0.1.0: models/pan_tilt.json";

    // A missing comma: the message gives the line and column of the token after it.
    let (line, text) = good
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains("\"m_yoke\""))
        .unwrap();
    let broken_line = text.replacen("1.2, ", "1.2 ", 1);
    let column = broken_line.find("\"unit\"").unwrap() + 1;
    let mistakes = [
        (
            good.replacen(text, &broken_line, 1),
            vec![format!(
                "{prefix}:{}:{column}: expected `,` or `}}`",
                line + 1
            )],
        ),
        (
            good.replacen("\"com\": [\"c_fwd\"", "\"com\": [\"c_fwdd\"", 1),
            vec![
                format!("{prefix}: bodies[1].com[0]: unknown name `c_fwdd`"),
                "did you mean `c_fwd`?".to_string(),
            ],
        ),
        (
            good.replacen("\"value\": 0.8,", "\"value\": -0.8,", 1),
            vec![format!(
                "{prefix}: bodies[1].mass: a mass must be >= 0 (0 makes a massless link), got -0.8"
            )],
        ),
    ];
    let _one = NESTED.lock().unwrap_or_else(|e| e.into_inner());
    for (spec, expected) in mistakes {
        assert_ne!(spec, good, "the mistake was made");
        std::fs::write(&path, &spec).unwrap();
        let built = cargo_build(&dir);
        let stderr = String::from_utf8_lossy(&built.stderr);
        assert!(!built.status.success(), "the build succeeded:\n{stderr}");
        for e in expected {
            assert!(stderr.contains(&e), "expected `{e}` in:\n{stderr}");
        }
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}
