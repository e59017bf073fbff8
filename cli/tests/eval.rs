//! `gimbalgen eval`: the JSON report against the simple pendulum's closed forms
//! (θ̈ = (τ − m g l sin θ) / (m l²), M = m l², E = ½ m l² θ̇² − m g l cos θ, x = −l sin θ), the
//! spec's initial state for unset states, and errors for unknown names.

mod common;

use common::{gimbalgen, spec, temp_dir};
use serde_json::Value;

const G: f64 = 9.80665;

fn eval(test: &str, args: &[&str]) -> Value {
    let dir = temp_dir(test);
    let path = spec("simple_pendulum");
    let mut all = vec!["eval", path.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = gimbalgen(&dir, all).ok().stdout;
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"))
}

fn close(a: &Value, b: f64) {
    let a = a.as_f64().unwrap_or_else(|| panic!("{a} is not a number"));
    assert!((a - b).abs() <= 1e-13 * b.abs().max(1.0), "{a} != {b}");
}

#[test]
fn eval_rhs_of_the_simple_pendulum_is_minus_g_over_l_sin_theta() {
    let (theta, l) = (0.3f64, 2.0);
    let r = eval("eval-free", &["--state", "theta=0.3", "--param", "l=2"]);
    close(&r["rhs"]["d/dt theta"], 0.0);
    close(&r["rhs"]["d/dt theta_dot"], -(G / l) * theta.sin());
}

#[test]
fn eval_reports_mass_matrix_forcing_outputs_and_energy_in_closed_form() {
    let (theta, w, tau, m, l) = (-1.2f64, 0.7, 0.4, 3.0, 0.5);
    let r = eval(
        "eval-all",
        &[
            "--state",
            "theta=-1.2",
            "--state",
            "theta_dot=0.7",
            "--input",
            "tau=0.4",
            "--param",
            "m=3",
            "--param",
            "l=0.5",
            "--t",
            "2.5",
        ],
    );
    close(&r["t"], 2.5);
    close(&r["state"]["theta"], theta);
    close(&r["input"]["tau"], tau);
    close(&r["params"]["m"], m);
    close(&r["rhs"]["d/dt theta"], w);
    close(
        &r["rhs"]["d/dt theta_dot"],
        (tau - m * G * l * theta.sin()) / (m * l * l),
    );
    close(&r["mass_matrix"][0][0], m * l * l);
    assert_eq!(r["mass_matrix"].as_array().unwrap().len(), 1);
    close(&r["forcing"]["theta"], tau - m * G * l * theta.sin());
    close(&r["outputs"]["x_bob"], -l * theta.sin());
    close(
        &r["energy"],
        0.5 * m * l * l * w * w - m * G * l * theta.cos(),
    );
}

#[test]
fn eval_takes_unset_states_from_the_spec_initial_state() {
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let spec: Value = serde_json::from_str(&text).unwrap();
    let initial = spec["bodies"][0]["joint"]["coordinate"]["initial"]
        .as_f64()
        .unwrap();
    let r = eval("eval-initial", &[]);
    close(&r["state"]["theta"], initial);
    close(&r["state"]["theta_dot"], 0.0);
    close(&r["input"]["tau"], 0.0);
    close(&r["rhs"]["d/dt theta_dot"], -G * initial.sin());
}

#[test]
fn eval_accepts_a_formula_of_constants_as_a_value() {
    let r = eval("eval-formula", &["--state", "theta=pi/6"]);
    close(&r["rhs"]["d/dt theta_dot"], -G * 0.5);
}

#[test]
fn eval_unknown_state_is_an_error_naming_it_and_the_valid_ones() {
    let dir = temp_dir("eval-unknown-state");
    let path = spec("simple_pendulum");
    let err = gimbalgen(
        &dir,
        ["eval", path.to_str().unwrap(), "--state", "thta=0.3"],
    )
    .failed()
    .stderr;
    assert_eq!(
        err.trim_end(),
        "error: unknown state `thta` in --state (did you mean `theta`?); the states of model \
         `simple_pendulum` are: theta, theta_dot"
    );
}

#[test]
fn eval_unknown_input_and_parameter_are_errors_naming_them() {
    let dir = temp_dir("eval-unknown-other");
    let path = spec("simple_pendulum");
    let path = path.to_str().unwrap();
    let err = gimbalgen(&dir, ["eval", path, "--input", "torque=1"])
        .failed()
        .stderr;
    assert!(
        err.contains("unknown input `torque`") && err.contains("tau"),
        "{err}"
    );
    let err = gimbalgen(&dir, ["eval", path, "--param", "length=1"])
        .failed()
        .stderr;
    assert!(
        err.contains("unknown parameter `length`") && err.contains("m, l"),
        "{err}"
    );
}

#[test]
fn eval_rejects_a_name_set_twice() {
    let dir = temp_dir("eval-twice");
    let path = spec("simple_pendulum");
    let err = gimbalgen(
        &dir,
        [
            "eval",
            path.to_str().unwrap(),
            "--state",
            "theta=1",
            "--state",
            "theta=2",
        ],
    )
    .failed()
    .stderr;
    assert!(err.contains("`theta` is set twice"), "{err}");
}
