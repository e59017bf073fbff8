//! `gimbalgen fmu` checked by FMPy (`tests/python/fmu_check.py`): the FMUs of every shipped
//! spec but the hybrid one (micom_mirror_stick_slip, refused by design: tests/fmu.rs) pass
//! `fmpy.validation.validate_fmu` with nothing reported; `fmpy.simulate_fmu` in Model Exchange
//! (FMPy's CVode, rtol 1e-10, 1e-12 for LuGre) and in Co-Simulation (the FMU's Dopri5, or Rosenbrock for the
//! stiff ones — LuGre and Dahl friction, the MICOM mirror's smoothed Coulomb friction — at
//! FMPy's tolerance 1e-10) reproduce `gimbalgen simulate`'s trajectory of the same constant
//! inputs (the same method, rtol 1e-11, atol 1e-13, through the evaluator: an independent
//! path) to 1e-6 relative to each signal's largest magnitude (at least 1);
//! `fmi2GetDirectionalDerivative` equals the Jacobian `gimbalgen linearize` exports to 1e-12;
//! and on the pendulum, bad calls (null pointers, an unknown value reference, a wrong size,
//! calls in the wrong state or interface, a parameter the spec rejects, a wrong GUID) give
//! fmi2Error with a logged message, no crash.
//!
//! The ten FMUs are built by two `gimbalgen fmu` runs (one per Co-Simulation method), each one
//! cargo run over a workspace of the models' crates, into one target folder kept between test
//! runs in `CARGO_TARGET_TMPDIR`: the runtime and the FMI layer compile once, the models' crates
//! side by side. The test prints the build time.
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
    /// `gimbalgen fmu --cs-method`, and the runtime reference's `simulate --method`.
    method: &'static str,
    /// FMPy's `relative_tolerance` (its CVode's absolute tolerance is this times the states'
    /// nominal values, 1; the FMU's own integrator takes 1/100 of it).
    fmu_rtol: f64,
    /// Whether to feed this FMU the bad calls, and the parameter to set negative.
    bad_calls: Option<&'static str>,
}

/// Every shipped spec but the hybrid one, with inputs that move it: the stiff ones (LuGre and
/// Dahl friction, the smoothed Coulomb friction of the MICOM mirror) on Rosenbrock. LuGre's
/// bristle deflection z is about 1e-5 rad and its friction sigma0 z with sigma0 = 1e5, so an
/// absolute error of 1e-10 in z (CVode's at rtol 1e-10) is 1e-5 in the friction output: that
/// FMU runs at rtol 1e-12.
const CASES: [Case; 10] = [
    Case {
        model: "simple_pendulum",
        inputs: &["tau=0.1"],
        duration: 3.0,
        output_interval: 0.05,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: Some("m"),
    },
    Case {
        model: "double_pendulum",
        inputs: &[],
        duration: 2.0,
        output_interval: 0.05,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "azel_gimbal",
        inputs: &["phi_R_dot=0.1", "T_az=0.05", "T_el=0.02"],
        duration: 2.0,
        output_interval: 0.05,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "gimbal_chain",
        inputs: &[],
        duration: 1.0,
        output_interval: 0.02,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "pivot_accel_pendulum",
        inputs: &["a_x=1.0"],
        duration: 3.0,
        output_interval: 0.05,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "rate_gyro",
        inputs: &["Omega=0.5"],
        duration: 2.0,
        output_interval: 0.05,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "balloon_pointing",
        inputs: &["T_E=0.01"],
        duration: 2.0,
        output_interval: 0.05,
        method: "dopri5",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "balloon_pointing_dahl",
        inputs: &["T_A=0.02", "T_E=0.01"],
        duration: 2.0,
        output_interval: 0.05,
        method: "rosenbrock",
        fmu_rtol: 1e-10,
        bad_calls: None,
    },
    Case {
        model: "lugre_wheel",
        inputs: &["tau=2.0"],
        duration: 1.0,
        output_interval: 0.01,
        method: "rosenbrock",
        fmu_rtol: 1e-12,
        bad_calls: None,
    },
    Case {
        model: "micom_mirror",
        inputs: &["T_mP=0.01", "phi_E=0.05"],
        duration: 0.5,
        output_interval: 0.01,
        method: "rosenbrock",
        fmu_rtol: 1e-10,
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
    // One `gimbalgen fmu` (so one cargo run) per Co-Simulation method, all in one build folder.
    let started = Instant::now();
    for method in ["dopri5", "rosenbrock"] {
        let mut args = vec!["fmu".to_string()];
        args.extend(
            CASES
                .iter()
                .filter(|c| c.method == method)
                .map(|c| spec(c.model).display().to_string()),
        );
        args.extend([
            "--out-dir".to_string(),
            dir.display().to_string(),
            "--cs-method".to_string(),
            method.to_string(),
            "--build-dir".to_string(),
            build_dir.display().to_string(),
        ]);
        let run = gimbalgen(&dir, &args).ok();
        print!("{}", run.stdout);
    }
    println!(
        "built {} FMUs in {:.1} s",
        CASES.len(),
        started.elapsed().as_secs_f64()
    );
    let mut cases = Vec::new();
    for case in CASES {
        let spec = spec(case.model).display().to_string();
        let fmu = dir.join(format!("{}.fmu", case.model));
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
            "fmu_rtol": case.fmu_rtol,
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
    // every check ran: 10 models × (validate, 2 × 3 trajectory checks, Jacobian) + 19 bad calls
    let passed = stdout.lines().filter(|l| l.starts_with("ok ")).count();
    assert_eq!(
        passed,
        CASES.len() * 8 + 19,
        "not every check ran:\n{stdout}"
    );
}
