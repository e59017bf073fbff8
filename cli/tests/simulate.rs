//! `gimbalgen simulate`: the files it writes (CSV header and rows, PNG and SVG plots, the
//! default `out/` paths), the evaluator and the compiled model agreeing, a closed-form
//! equilibrium reached through a constant input, and errors caught before the run.

mod common;

use common::{Csv, gimbalgen, shipped_models, spec, temp_dir};

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

#[test]
fn simulate_writes_csv_and_png_under_out_by_default() {
    let dir = temp_dir("simulate-defaults");
    let path = spec("simple_pendulum");
    let out = gimbalgen(&dir, ["simulate", path.to_str().unwrap()])
        .ok()
        .stdout;
    let csv = Csv::read(&dir.join("out/simple_pendulum.csv"));
    // simple_pendulum.json: tau in N m, x_bob in m; coordinates are in rad, their rates in rad/s.
    assert_eq!(
        csv.header,
        [
            "t [s]",
            "theta [rad]",
            "theta_dot [rad/s]",
            "tau [N m]",
            "x_bob [m]"
        ]
    );
    // 10 s sampled every 0.01 s, both ends included.
    assert_eq!(csv.rows.len(), 1001);
    assert_eq!(csv.rows[0][0], 0.0);
    assert_eq!(csv.last("t"), 10.0);
    let png = std::fs::read(dir.join("out/simple_pendulum.png")).unwrap();
    assert!(png.starts_with(PNG_SIGNATURE));
    assert!(out.contains("wrote out/simple_pendulum.csv"), "{out}");
    assert!(out.contains("final state at t = 10 s:"), "{out}");
    assert!(out.contains("energy (inputs zero)"), "{out}");
}

#[test]
fn simulate_writes_the_files_named_and_an_svg_plot() {
    let dir = temp_dir("simulate-named");
    let path = spec("double_pendulum");
    gimbalgen(
        &dir,
        [
            "simulate",
            path.to_str().unwrap(),
            "--duration",
            "1",
            "--output-interval",
            "0.1",
            "--csv",
            "a/b/run.csv",
            "--plot",
            "plots/run.svg",
            "--signals",
            "theta1,theta2",
            "--signals",
            "tau1",
        ],
    )
    .ok();
    let csv = Csv::read(&dir.join("a/b/run.csv"));
    assert_eq!(
        csv.header,
        [
            "t [s]",
            "theta1 [rad]",
            "theta2 [rad]",
            "theta1_dot [rad/s]",
            "theta2_dot [rad/s]",
            "tau1 [N m]",
            "tau2 [N m]",
            "x_tip [m]",
            "z_tip [m]"
        ]
    );
    assert_eq!(csv.rows.len(), 11);
    let svg = std::fs::read_to_string(dir.join("plots/run.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("theta2") && svg.contains("tau1"));
}

/// The last CSV row of a run of `args` in `dir`, written to `file`.
fn final_row(dir: &std::path::Path, file: &str, args: &[&str]) -> Vec<f64> {
    let mut all = args.to_vec();
    let plot = format!("{file}.png");
    all.extend_from_slice(&["--csv", file, "--plot", &plot]);
    gimbalgen(dir, all).ok();
    Csv::read(&dir.join(file)).rows.pop().unwrap()
}

fn assert_same_state(model: &str, evaluated: &[f64], compiled: &[f64]) {
    assert_eq!(evaluated.len(), compiled.len());
    for (a, b) in evaluated.iter().zip(compiled) {
        assert!(
            (a - b).abs() <= 1e-9 * a.abs().max(1.0),
            "{model}: {evaluated:?} vs {compiled:?}"
        );
    }
}

#[test]
fn evaluator_and_compiled_model_reach_the_same_final_state_for_every_shipped_spec() {
    let dir = temp_dir("simulate-evaluator-vs-compiled");
    let models = shipped_models();
    assert!(models.len() >= 5);
    for model in models {
        let name = model.name.as_str();
        let path = spec(name);
        // Every input a small constant, so that prescribed motions and torques take part. 2 s:
        // the chain is chaotic, and rounding differences between the tape and the compiled
        // code grow about fivefold per second.
        let inputs: Vec<String> = model.inputs.iter().map(|i| format!("{i}=0.01")).collect();
        let mut args = vec!["simulate", path.to_str().unwrap(), "--duration", "2"];
        for input in &inputs {
            args.extend_from_slice(&["--input", input]);
        }
        let evaluated = final_row(&dir, &format!("{name}-eval.csv"), &args);
        args.extend_from_slice(&["--model", name]);
        let compiled = final_row(&dir, &format!("{name}-compiled.csv"), &args);
        assert_same_state(name, &evaluated, &compiled);
    }
}

#[test]
fn evaluator_and_compiled_pendulum_agree_over_the_default_10_s() {
    let dir = temp_dir("simulate-evaluator-vs-compiled-10s");
    let path = spec("double_pendulum");
    let mut args = vec![
        "simulate",
        path.to_str().unwrap(),
        "--input",
        "tau1=0.2",
        "--state",
        "theta2=1",
    ];
    let evaluated = final_row(&dir, "eval.csv", &args);
    args.extend_from_slice(&["--model", "double_pendulum"]);
    let compiled = final_row(&dir, "compiled.csv", &args);
    assert_eq!(evaluated[0], 10.0);
    assert_same_state("double_pendulum", &evaluated, &compiled);
}

#[test]
fn compiled_model_runs_without_a_spec() {
    let dir = temp_dir("simulate-model-only");
    let out = gimbalgen(
        &dir,
        ["simulate", "--model", "rate_gyro", "--duration", "0.5"],
    )
    .ok()
    .stdout;
    assert!(out.contains("simulated `rate_gyro` (compiled)"), "{out}");
    assert!(dir.join("out/rate_gyro.csv").exists() && dir.join("out/rate_gyro.png").exists());
}

#[test]
fn a_constant_pivot_acceleration_settles_the_pendulum_at_atan_a_over_g() {
    let dir = temp_dir("simulate-pivot-equilibrium");
    let path = spec("pivot_accel_pendulum");
    // Damping c = 0.5 on m l² = 1 decays as exp(-t/4): e^-50 after 200 s.
    let row = final_row(
        &dir,
        "pivot.csv",
        &[
            "simulate",
            path.to_str().unwrap(),
            "--input",
            "a_x=2",
            "--duration",
            "200",
            "--output-interval",
            "1",
            "--rtol",
            "1e-11",
            "--atol",
            "1e-13",
        ],
    );
    let theta = row[1];
    assert!(
        (theta - (2.0f64 / 9.80665).atan()).abs() < 1e-9,
        "theta = {theta}"
    );
}

#[test]
fn rk4_and_dopri5_agree_on_the_pendulum() {
    let dir = temp_dir("simulate-rk4");
    let path = spec("simple_pendulum");
    let path = path.to_str().unwrap();
    let rk4 = final_row(
        &dir,
        "rk4.csv",
        &["simulate", path, "--method", "rk4", "--step", "1e-3"],
    );
    let dp = final_row(
        &dir,
        "dp.csv",
        &["simulate", path, "--rtol", "1e-11", "--atol", "1e-13"],
    );
    for (a, b) in rk4.iter().zip(&dp) {
        assert!((a - b).abs() < 1e-9, "{rk4:?} vs {dp:?}");
    }
}

#[test]
fn unknown_names_and_bad_options_fail_before_the_run() {
    let dir = temp_dir("simulate-errors");
    let path = spec("simple_pendulum");
    let path = path.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (
            &["--state", "phi=1"],
            "unknown state `phi` in --state; the states of model `simple_pendulum` are: theta, theta_dot",
        ),
        (
            &["--signals", "theta,foo"],
            "unknown signal `foo` in --signals",
        ),
        (&["--plot", "run.jpg"], "name a .png or .svg file"),
        (
            &["--method", "rk4", "--rtol", "1e-6"],
            "rk4 takes a fixed --step",
        ),
        (
            &["--duration", "-1"],
            "--duration -1: give a positive number of seconds",
        ),
        (
            &["--model", "nope"],
            "no compiled model `nope`; the compiled models are: ",
        ),
        (
            &["--model", "rate_gyro"],
            "is the spec of model `simple_pendulum`, not of the compiled `rate_gyro`",
        ),
    ];
    for (extra, message) in cases {
        let mut args = vec!["simulate", path];
        args.extend_from_slice(extra);
        let err = gimbalgen(&dir, args).failed().stderr;
        assert!(err.contains(message), "{extra:?}: {err}");
    }
    assert!(!dir.join("out").exists(), "a failed run wrote files");
}

#[test]
fn every_shipped_spec_is_a_compiled_model() {
    let dir = temp_dir("simulate-compiled-list");
    let err = gimbalgen(&dir, ["simulate", "--model", "nope"])
        .failed()
        .stderr;
    let listed = err.trim_end().rsplit(": ").next().unwrap();
    let listed: Vec<&str> = listed.split(", ").collect();
    let shipped: Vec<String> = shipped_models().into_iter().map(|m| m.name).collect();
    assert_eq!(listed, shipped);
}

#[test]
fn rate_gyro_settles_at_h_omega_over_k_with_the_stiff_method_and_the_evaluator_jacobian() {
    let dir = temp_dir("simulate-rate-gyro-rosenbrock");
    let path = spec("rate_gyro");
    let text = std::fs::read_to_string(&path).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rotor = json["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"] == "rotor")
        .unwrap();
    let iyy = rotor["inertia"]["yy"].as_f64().unwrap();
    let (spin, k, omega) = (2000.0, 0.5, 0.01);
    // Damping C = 0.01 on the gimbal's inertia settles it within a few seconds.
    let row = final_row(
        &dir,
        "gyro.csv",
        &[
            "simulate",
            path.to_str().unwrap(),
            "--method",
            "rosenbrock",
            "--rtol",
            "1e-10",
            "--atol",
            "1e-13",
            "--duration",
            "30",
            "--input",
            "Omega=0.01",
            "--param",
            "spin=2000",
            "--param",
            "K=0.5",
        ],
    );
    let beta = row[1];
    let expected = iyy * spin * omega / k;
    assert!(
        ((beta - expected) / expected).abs() < 1e-5,
        "beta = {beta}, H Ω / K = {expected}"
    );
}

#[test]
fn a_spec_edited_since_the_build_makes_its_compiled_model_stale() {
    let dir = temp_dir("simulate-stale");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let copy = dir.join("simple_pendulum.json");
    // the same text elsewhere is the same spec
    std::fs::write(&copy, &text).unwrap();
    let same = [
        "simulate",
        copy.to_str().unwrap(),
        "--model",
        "simple_pendulum",
    ];
    gimbalgen(&dir, same).ok();
    // any edit, even one that leaves the equations as they are, asks for a rebuild
    std::fs::write(&copy, format!("{text}\n")).unwrap();
    let err = gimbalgen(&dir, same).failed().stderr;
    assert!(
        err.contains("compiled model `simple_pendulum` is stale")
            && err.contains("rebuild (cargo build)"),
        "{err}"
    );
}
