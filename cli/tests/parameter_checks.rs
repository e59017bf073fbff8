//! Parameter values from every source meet the spec's physical requirements, and the error
//! names the source and the spec field: `--param` (eval, linearize, simulate through the
//! evaluator or compiled), a scenario's `parameters`, a sweep's draws. A model that cannot move
//! at its initial state fails `check`; `eval` never prints `null`. Unknown names suggest the
//! closest.

mod common;

use common::{gimbalgen, spec, temp_dir};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// A pendulum whose bob is a point mass at `com`, with output `y`.
fn pendulum(com: &str, output: &str) -> String {
    format!(
        r#"{{
  "name": "p",
  "gravity": ["0", "0", "-g"],
  "parameters": [ {{ "name": "m", "value": 1.0 }}, {{ "name": "l", "value": 1.0 }} ],
  "bodies": [
    {{ "name": "bob", "parent": "base",
      "joint": {{ "type": "revolute", "axis": "y", "coordinate": {{ "name": "theta", "initial": 0.5 }} }},
      "mass": "m", "com": {com} }}
  ],
  "outputs": [ {{ "name": "y", "value": "{output}" }} ]
}}"#
    )
}

#[test]
fn a_param_breaking_a_requirement_fails_every_command_naming_it() {
    let dir = temp_dir("params-requirement");
    let dp = spec("double_pendulum");
    let dp = dp.to_str().unwrap();
    for args in [
        vec!["eval", dp, "--param", "I2=-10"],
        vec!["linearize", dp, "--param", "I2=-10"],
        vec!["simulate", dp, "--param", "I2=-10", "--duration", "0.1"],
    ] {
        let err = gimbalgen(&dir, &args).failed().stderr;
        assert!(
            err.starts_with("error: --param I2 = -10: bodies[1].inertia.xx: negative moment"),
            "{args:?}: {err}"
        );
    }
    let err = gimbalgen(
        &dir,
        [
            "simulate",
            "--model",
            "double_pendulum",
            "--param",
            "I2=-10",
            "--duration",
            "0.1",
        ],
    )
    .failed()
    .stderr;
    assert!(
        err.starts_with("error: --param I2 = -10: bodies[1].inertia.xx:"),
        "{err}"
    );
    // Only the setting the rule depends on is blamed.
    let err = gimbalgen(&dir, ["eval", dp, "--param", "m1=2", "--param", "m2=-1"])
        .failed()
        .stderr;
    assert!(
        err.starts_with("error: --param m2 = -1: bodies[1].mass: a mass must be >= 0"),
        "{err}"
    );
    assert!(!dir.join("out").exists());
}

#[test]
fn a_massless_pendulum_is_an_error_in_eval_not_null_rates() {
    let dir = temp_dir("params-massless");
    let sp = spec("simple_pendulum");
    for param in ["m=0", "l=0"] {
        let run = gimbalgen(&dir, ["eval", sp.to_str().unwrap(), "--param", param]).failed();
        assert!(run.stdout.is_empty(), "{}", run.stdout);
        let (name, value) = param.split_once('=').unwrap();
        for part in [
            "simple_pendulum.json: free coordinate `theta` has no inertia about its axis",
            "prescribe or lock `theta`",
            &format!("(with --param {name} = {value})"),
        ] {
            assert!(run.stderr.contains(part), "{param}: {}", run.stderr);
        }
    }
}

#[test]
fn check_fails_on_a_point_mass_on_its_joint_axis() {
    let dir = temp_dir("params-on-axis");
    for com in [r#"["0", "0", "0"]"#, r#"["0", "l - 1", "0"]"#] {
        let file = write(&dir, "p.json", &pendulum(com, "theta"));
        for command in ["check", "eval", "linearize"] {
            let err = gimbalgen(&dir, [command, &file]).failed().stderr;
            assert!(
                err.starts_with(&format!("error: {file}: "))
                    && err.contains("free coordinate `theta` has no inertia about its axis"),
                "{command} {com}: {err}"
            );
        }
    }
    let file = write(&dir, "p.json", &pendulum(r#"["0", "0", "-l"]"#, "theta"));
    gimbalgen(&dir, ["check", &file]).ok();
}

#[test]
fn check_fails_on_an_output_not_finite_at_the_initial_state() {
    let dir = temp_dir("params-output");
    let file = write(
        &dir,
        "p.json",
        &pendulum(r#"["0", "0", "-l"]"#, "sqrt(theta - 1)"),
    );
    let err = gimbalgen(&dir, ["check", &file]).failed().stderr;
    assert!(
        err.contains(&format!(
            "{file}: output `y` is NaN at the initial state (t = 0, inputs 0)"
        )),
        "{err}"
    );
    assert!(err.contains("outputs[0].value"), "{err}");
}

#[test]
fn unknown_names_suggest_the_closest() {
    let dir = temp_dir("params-did-you-mean");
    let dp = spec("double_pendulum");
    let dp = dp.to_str().unwrap();
    for (option, setting, hint) in [
        (
            "--param",
            "i2=1",
            "unknown parameter `i2` in --param (did you mean `I2`?)",
        ),
        (
            "--state",
            "thta1=0",
            "unknown state `thta1` in --state (did you mean `theta1`?)",
        ),
        (
            "--input",
            "tau3=0",
            "unknown input `tau3` in --input (did you mean `tau1` or `tau2`?)",
        ),
    ] {
        let err = gimbalgen(&dir, ["eval", dp, option, setting])
            .failed()
            .stderr;
        assert!(err.contains(hint), "{err}");
    }
}

/// The shipped balloon step scenario with `parameters` set to `json`, written into `dir`.
fn balloon_step_with(dir: &Path, parameters: serde_json::Value) -> String {
    let text = std::fs::read_to_string(scenarios().join("balloon_step.json")).unwrap();
    let mut scenario: serde_json::Value = serde_json::from_str(&text).unwrap();
    scenario["parameters"] = parameters;
    write(dir, "bad.json", &scenario.to_string())
}

#[test]
fn scenario_parameters_breaking_a_requirement_name_the_file_and_field() {
    let dir = temp_dir("params-scenario");
    let file = balloon_step_with(&dir, serde_json::json!({ "LC": -350, "IG11": -5000 }));
    let err = gimbalgen(&dir, ["run", &file, "--no-plots"])
        .failed()
        .stderr;
    assert!(
        err.starts_with(&format!(
            "error: {file}: parameters.IG11 = -5000: bodies[2].inertia.xx: a moment of inertia \
             must be >= 0"
        )),
        "{err}"
    );
    assert!(!dir.join("out").exists());
    let file = balloon_step_with(&dir, serde_json::json!({ "KGCC": 100 }));
    let err = gimbalgen(&dir, ["run", &file]).failed().stderr;
    assert!(
        err.contains("parameters.KGCC`: model `balloon_pointing` has no parameter `KGCC` (did you mean `KGC`?)"),
        "{err}"
    );
}

#[test]
fn an_invalid_sweep_draw_is_that_runs_error() {
    let dir = temp_dir("params-sweep");
    let scenario = scenarios().join("balloon_step.json");
    let sweep = serde_json::json!({
        "scenario": scenario.to_str().unwrap(),
        "grid": { "IP11": [-100, 79] }
    });
    let file = write(&dir, "grid.json", &sweep.to_string());
    gimbalgen(&dir, ["sweep", &file, "-o", "rows.csv", "--allow-failures"]);
    let rows = std::fs::read_to_string(dir.join("rows.csv")).unwrap();
    let lines: Vec<&str> = rows.lines().collect();
    assert_eq!(lines.len(), 3, "{rows}");
    assert!(
        lines[1].starts_with("0,-100,NaN")
            && lines[1].ends_with(
                "\"run 0 of the sweep: IP11 = -100: bodies[4].inertia.xx: a moment of inertia \
                 must be >= 0 (model `balloon_pointing`)\""
            ),
        "{}",
        lines[1]
    );
    assert!(
        lines[2].starts_with("1,79,0.00307") && lines[2].ends_with(",\"\""),
        "{}",
        lines[2]
    );
}
