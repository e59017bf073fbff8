//! `gimbalgen fmu` checked by FMPy (`tests/python/fmu_check.py`): the FMUs of simple_pendulum,
//! double_pendulum, balloon_pointing and micom_mirror pass `fmpy.validation.validate_fmu` with
//! nothing reported; `fmpy.simulate_fmu` in Model Exchange (FMPy's CVode, rtol 1e-10) and in
//! Co-Simulation (the FMU's Dopri5, or Rosenbrock for the stiff MICOM mirror, at FMPy's
//! tolerance 1e-10) reproduce `gimbalgen simulate`'s trajectory of the same constant inputs
//! (Dopri5, rtol 1e-11, atol 1e-13, through the evaluator: an independent path) to 1e-6
//! relative to each signal's largest magnitude; `fmi2GetDirectionalDerivative` equals the
//! Jacobian `gimbalgen linearize` exports to 1e-12; and on the pendulum, bad calls (null
//! pointers, an unknown value reference, a wrong size, calls in the wrong state or interface,
//! a parameter the spec rejects, a wrong GUID) give fmi2Error with a logged message, no crash.
//!
//! The four models stand for the eleven shipped specs: the smallest, a two-body chain, the
//! largest smooth one (16 states) and a stiff one with prescribed base motion (27 inputs). The
//! FMUs share one cargo target folder (kept between runs in `CARGO_TARGET_TMPDIR`), so only the
//! first run compiles the runtime and the FMI layer; the hybrid micom_mirror_stick_slip is
//! refused by design (tests/fmu.rs).
//!
//! Python comes from `$GIMBALGEN_PYTHON` (`.ci/run` creates a venv with pinned FMPy and sets
//! it); without it the test prints that it is skipped and passes.

mod common;

use common::{gimbalgen, spec, temp_dir};
use serde_json::json;
use std::io::Write;
use std::process::{Command, Stdio};
use std::time::Instant;

/// One model to build and check.
struct Case {
    model: &'static str,
    /// The constant inputs of the run, `name=value`.
    inputs: &'static [&'static str],
    duration: f64,
    output_interval: f64,
    /// `gimbalgen fmu --cs-method`.
    cs_method: &'static str,
    /// The runtime reference's `simulate --method`.
    method: &'static str,
    /// Whether to feed this FMU the bad calls, and the parameter to set negative.
    bad_calls: Option<&'static str>,
}

const CASES: [Case; 4] = [
    Case {
        model: "simple_pendulum",
        inputs: &["tau=0.1"],
        duration: 3.0,
        output_interval: 0.05,
        cs_method: "dopri5",
        method: "dopri5",
        bad_calls: Some("m"),
    },
    Case {
        model: "double_pendulum",
        inputs: &[],
        duration: 2.0,
        output_interval: 0.05,
        cs_method: "dopri5",
        method: "dopri5",
        bad_calls: None,
    },
    Case {
        model: "balloon_pointing",
        inputs: &["T_E=0.01"],
        duration: 2.0,
        output_interval: 0.05,
        cs_method: "dopri5",
        method: "dopri5",
        bad_calls: None,
    },
    Case {
        model: "micom_mirror",
        inputs: &["T_mP=0.01", "phi_E=0.05"],
        duration: 0.5,
        output_interval: 0.01,
        cs_method: "rosenbrock",
        method: "rosenbrock",
        bad_calls: None,
    },
];

#[test]
fn fmus_of_shipped_models_validate_and_reproduce_the_runtime_in_fmpy() {
    let Some(python) = std::env::var_os("GIMBALGEN_PYTHON") else {
        println!("skipped: GIMBALGEN_PYTHON is not set (.ci/run sets it to a venv with FMPy)");
        return;
    };
    let dir = temp_dir("fmu-fmpy");
    let build_dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu-build");
    let mut cases = Vec::new();
    for case in CASES {
        let spec = spec(case.model).display().to_string();
        let fmu = dir.join(format!("{}.fmu", case.model));
        let started = Instant::now();
        gimbalgen(
            &dir,
            [
                "fmu",
                &spec,
                "-o",
                &fmu.display().to_string(),
                "--cs-method",
                case.cs_method,
                "--build-dir",
                &build_dir.display().to_string(),
            ],
        )
        .ok();
        println!(
            "built {}.fmu in {:.1} s",
            case.model,
            started.elapsed().as_secs_f64()
        );
        let csv = dir.join(format!("{}.csv", case.model));
        let mut args: Vec<String> = [
            "simulate",
            &spec,
            "--method",
            case.method,
            "--rtol",
            "1e-11",
            "--atol",
            "1e-13",
            "--duration",
            &case.duration.to_string(),
            "--output-interval",
            &case.output_interval.to_string(),
            "--csv",
            &csv.display().to_string(),
            "--plot",
            &dir.join(format!("{}.svg", case.model))
                .display()
                .to_string(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for input in case.inputs {
            args.extend(["--input".to_string(), input.to_string()]);
        }
        gimbalgen(&dir, &args).ok();
        let lin = dir.join(format!("{}.lin.json", case.model));
        gimbalgen(&dir, ["linearize", &spec, "-o", &lin.display().to_string()]).ok();
        let inputs: serde_json::Map<String, serde_json::Value> = case
            .inputs
            .iter()
            .map(|s| {
                let (name, value) = s.split_once('=').unwrap();
                (name.to_string(), json!(value.parse::<f64>().unwrap()))
            })
            .collect();
        cases.push(json!({
            "name": case.model,
            "fmu": fmu,
            "csv": csv,
            "linearization": lin,
            "inputs": inputs,
            "stop_time": case.duration,
            "output_interval": case.output_interval,
            "fmu_rtol": 1e-10,
            "traj_rtol": 1e-6,
            "jac_rtol": 1e-12,
            "bad_calls": case.bad_calls.is_some(),
            "negative_parameter": case.bad_calls,
        }));
    }
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/fmu_check.py");
    let mut child = Command::new(python)
        .arg(&script)
        .current_dir(&dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the Python of GIMBALGEN_PYTHON starts");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(serde_json::Value::Array(cases).to_string().as_bytes())
        .unwrap();
    let output = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    println!("{stdout}");
    assert!(
        output.status.success(),
        "fmu_check.py failed:\n{stdout}\nstderr:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains("\n0 failed checks"), "{stdout}");
    // every check ran: 4 models × (validate, 2 × 3 trajectory checks, Jacobian) + 19 bad calls
    let passed = stdout.lines().filter(|l| l.starts_with("ok ")).count();
    assert_eq!(passed, 4 * 8 + 19, "not every check ran:\n{stdout}");
}
