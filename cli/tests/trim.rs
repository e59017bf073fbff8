//! `gimbalgen trim`: the shipped pendulums' equilibria against their closed forms, the MICOM
//! mirror under a held base elevation, "no equilibrium" for a free wheel under a constant
//! torque, the option errors; and `linearize`'s warning off equilibrium, `--trim` and `f0` in
//! every export.

mod common;

use common::{gimbalgen, spec, temp_dir};
use std::f64::consts::PI;

const G: f64 = 9.80665;

/// The value printed for `name` in a trim report (`  name  value unit`).
fn value(report: &str, name: &str) -> f64 {
    report
        .lines()
        .find_map(|l| {
            let mut words = l.split_whitespace();
            (words.next() == Some(name)).then(|| words.next().unwrap().parse().unwrap())
        })
        .unwrap_or_else(|| panic!("no `{name}` in\n{report}"))
}

/// The largest |residual| of a trim report.
fn largest_residual(report: &str) -> f64 {
    report
        .lines()
        .filter_map(|l| l.trim().strip_prefix("d/dt "))
        .map(|l| {
            l.split_whitespace()
                .nth(1)
                .unwrap()
                .parse::<f64>()
                .unwrap()
                .abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_pendulum_trims_hanging_down_and_inverted() {
    let dir = temp_dir("trim-pendulum");
    let pendulum = spec("simple_pendulum");
    let down = gimbalgen(&dir, ["trim".as_ref(), pendulum.as_os_str()]).ok();
    assert!(
        value(&down.stdout, "theta").abs() < 1e-12,
        "{}",
        down.stdout
    );
    assert!(
        down.stdout.contains("tau        0 N m  (held)"),
        "{}",
        down.stdout
    );
    let up = gimbalgen(
        &dir,
        [
            "trim".as_ref(),
            pendulum.as_os_str(),
            "--at".as_ref(),
            "theta=3".as_ref(),
        ],
    )
    .ok();
    assert!(
        (value(&up.stdout, "theta") - PI).abs() < 1e-10,
        "{}",
        up.stdout
    );
    assert!(value(&up.stdout, "theta_dot").abs() < 1e-10);
    assert!(largest_residual(&up.stdout) <= 1e-10);
}

#[test]
fn a_held_angle_with_a_free_torque_gives_the_holding_torque() {
    let dir = temp_dir("trim-holding-torque");
    let run = gimbalgen(
        &dir,
        [
            "trim",
            spec("simple_pendulum").to_str().unwrap(),
            "--at",
            "theta=0.5",
            "--fix",
            "theta",
            "--free-input",
            "tau",
        ],
    )
    .ok();
    // m = l = 1 in the spec: τ = m g l sin θ.
    assert!(
        (value(&run.stdout, "tau") - G * 0.5f64.sin()).abs() < 1e-10,
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("theta      0.5 rad  (held)"),
        "{}",
        run.stdout
    );
}

#[test]
fn the_double_pendulum_trims_fully_inverted() {
    let dir = temp_dir("trim-double-pendulum");
    let run = gimbalgen(
        &dir,
        [
            "trim",
            spec("double_pendulum").to_str().unwrap(),
            "--at",
            "theta1=3",
            "--at",
            "theta2=0.2",
        ],
    )
    .ok();
    assert!(
        (value(&run.stdout, "theta1") - PI).abs() < 1e-10,
        "{}",
        run.stdout
    );
    assert!(value(&run.stdout, "theta2").abs() < 1e-10, "{}", run.stdout);
}

#[test]
fn the_micom_mirror_trims_under_a_held_base_elevation() {
    let dir = temp_dir("trim-micom");
    let run = gimbalgen(
        &dir,
        [
            "trim",
            spec("micom_mirror").to_str().unwrap(),
            "--input",
            "phi_E=0.3",
        ],
    )
    .ok();
    assert!(largest_residual(&run.stdout) <= 1e-10, "{}", run.stdout);
    assert!(run.stdout.contains("phi_E "), "{}", run.stdout);
    // The tilt turns the unbalanced platform away from its untilted rest.
    assert!(value(&run.stdout, "theta_P").abs() > 1e-6, "{}", run.stdout);
}

#[test]
fn the_balloon_under_a_vertical_and_a_lateral_acceleration_hangs_along_the_apparent_gravity() {
    // With the balloon accelerating up at a_B1 and sideways at a_B2, the cable and gondola
    // (a pendulum from the attach point) come to rest along the apparent gravity
    // (-a_B2, g + a_B1): tilted about axis 3 by atan(a_B2 / (g + a_B1)), g = 32.2 ft/s^2 as
    // the listing, the gondola straight on the cable and the instrument at its rest. Newton
    // starts from the spec's rest state, perturbed on several angles.
    let dir = temp_dir("trim-balloon");
    for a_b1 in [2.0, -5.0] {
        let run = gimbalgen(
            &dir,
            [
                "trim",
                spec("balloon_pointing").to_str().unwrap(),
                "--input",
                &format!("a_B1={a_b1}"),
                "--input",
                "a_B2=0.5",
                "--at",
                "theta_G2=0.05",
                "--at",
                "theta_P2=0.02",
            ],
        )
        .ok();
        assert!(largest_residual(&run.stdout) <= 1e-10, "{}", run.stdout);
        let tilt = (0.5f64 / (32.2 + a_b1)).atan();
        assert!(
            (value(&run.stdout, "theta_C3") - tilt).abs() < 1e-10,
            "a_B1 = {a_b1}: theta_C3 should be {tilt}\n{}",
            run.stdout
        );
        for rest in ["theta_C2", "theta_G2", "theta_G3", "theta_P2", "theta_P3"] {
            assert!(
                value(&run.stdout, rest).abs() < 1e-10,
                "{rest}\n{}",
                run.stdout
            );
        }
    }
}

#[test]
fn a_free_wheel_under_a_constant_torque_has_no_equilibrium() {
    let dir = temp_dir("trim-free-wheel");
    std::fs::write(
        dir.join("wheel.json"),
        r#"{
  "name": "wheel",
  "inputs": [{"name": "tau", "unit": "N m"}],
  "bodies": [{"name": "wheel", "parent": "base", "mass": 1.0, "inertia": [0.1, 0.1, 0.2],
              "joint": {"type": "revolute", "axis": "z", "coordinate": "theta"}}],
  "forces": [{"type": "actuator", "coordinate": "theta", "torque": "tau"}]
}"#,
    )
    .unwrap();
    let run = gimbalgen(&dir, ["trim", "wheel.json", "--input", "tau=1"]).failed();
    assert!(
        run.stderr.contains("trim: no equilibrium of `wheel`"),
        "{}",
        run.stderr
    );
    // θ'' = τ / I_zz = 5 rad/s² whatever the state.
    assert!(
        run.stderr.contains("d/dt theta_dot = 5 rad/s^2"),
        "{}",
        run.stderr
    );
    // Without the torque, every angle at rest is one.
    gimbalgen(&dir, ["trim", "wheel.json"]).ok();
}

#[test]
fn trim_option_errors_name_the_option() {
    let dir = temp_dir("trim-errors");
    let pendulum = spec("simple_pendulum");
    let p = pendulum.to_str().unwrap();
    let run = gimbalgen(&dir, ["trim", p, "--free", "thta"]).failed();
    assert!(
        run.stderr
            .contains("unknown state `thta` in --free (did you mean `theta`?)"),
        "{}",
        run.stderr
    );
    let run = gimbalgen(&dir, ["trim", p, "--free-input", "torque"]).failed();
    assert!(
        run.stderr
            .contains("unknown input `torque` in --free-input"),
        "{}",
        run.stderr
    );
    let run = gimbalgen(&dir, ["trim", p, "--fix", "theta,theta_dot"]).failed();
    assert!(run.stderr.contains("nothing is free"), "{}", run.stderr);
    let run = gimbalgen(&dir, ["trim", p, "--free", "theta", "--fix", "theta_dot"]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("--free"), "{}", run.stderr);
}

#[test]
fn linearize_warns_off_equilibrium_and_trims_on_request() {
    let dir = temp_dir("linearize-f0");
    let pendulum = spec("simple_pendulum");
    let p = pendulum.to_str().unwrap();
    // The spec starts at θ = 0.5: θ'' = −g sin 0.5.
    let run = gimbalgen(&dir, ["linearize", p]).ok();
    let warning = format!(
        "warning: the point is not an equilibrium: f(x0, u0) is largest at d/dt theta_dot = {:.5}",
        -G * 0.5f64.sin()
    );
    assert!(
        run.stderr.contains(&warning[..warning.len() - 1]),
        "{}",
        run.stderr
    );
    assert_eq!(run.stderr.lines().count(), 1, "{}", run.stderr);
    assert!(
        run.stdout
            .contains("f0 = f(x0, u0): d/dt theta_dot = -4.70156"),
        "{}",
        run.stdout
    );
    let run = gimbalgen(
        &dir,
        ["linearize", p, "--trim", "--at", "theta=3", "-o", "up.json"],
    )
    .ok();
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    let lin: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("up.json")).unwrap()).unwrap();
    assert!((lin["operating_point"]["x"][0].as_f64().unwrap() - PI).abs() < 1e-10);
    assert!(
        lin["f0"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v.as_f64().unwrap().abs() < 1e-10)
    );
    // Inverted: A[1][0] = +g/l.
    assert!((lin["A"][1][0].as_f64().unwrap() - G).abs() < 1e-9);
    for (file, marker) in [
        ("lin.csv", "f0,theta,theta_dot\nvalue,0.0,-4.70155845815"),
        ("lin.m", "f0 = [0.0, -4.70155845815"),
        ("lin.py", "f0 = np.array([0.0, -4.70155845815"),
        ("lin.json", "\"f0\": [0.0,-4.70155845815"),
    ] {
        gimbalgen(&dir, ["linearize", p, "-o", file]).ok();
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(text.contains(marker), "{file}:\n{text}");
    }
}
