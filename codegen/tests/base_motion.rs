//! Base motion given in a vehicle's axes (`base.frame`, `base.velocity`): the right-hand side
//! equals that of the same mechanism with the base origin's acceleration written out by hand
//! in base axes, `R (V̇ + ω × V)`.

use gimbalgen_codegen::Evaluator;

/// A pendulum (x-axis hinge, bob 0.3 m down) on a vehicle whose base motion is `base`, and whose
/// three prescribed angles turn about `y`, `z`, `x` (the MICOM report's roll, azimuth,
/// elevation order).
fn spec(base: &str, angles: [&str; 3], rates: [&str; 3]) -> Evaluator {
    let coordinate = |name: &str, k: usize| {
        format!(
            r#"{{"name": "{name}", "prescribed": {{"position": "{}", "rate": "{}", "acceleration": "0"}}}}"#,
            angles[k], rates[k]
        )
    };
    let text = format!(
        r#"{{
        "name": "vehicle_pendulum",
        "parameters": [{{"name": "W", "value": 0.7}}, {{"name": "V0", "value": 12.0}}, {{"name": "A", "value": 1.5}}],
        "inputs": [{{"name": "a1"}}, {{"name": "a2"}}, {{"name": "a3"}}],
        "gravity": ["0", "0", "-g"],
        "base": {base},
        "bodies": [
            {{"name": "vehicle", "parent": "base",
              "joint": {{"type": "gimbal", "axes": ["y", "z", "x"],
                         "coordinates": [{}, {}, {}]}}}},
            {{"name": "bob", "parent": "vehicle",
              "joint": {{"type": "gimbal", "axes": ["x", "y", "z"], "coordinates": ["q1", "q2", "q3"],
                         "offset": [0.05, -0.02, 0.1]}},
              "mass": 2.0, "com": [0.01, 0.02, -0.3],
              "inertia": {{"xx": 0.02, "yy": 0.025, "zz": 0.015, "xy": 0.001}}}}
        ]
    }}"#,
        coordinate("roll", 0),
        coordinate("azimuth", 1),
        coordinate("elevation", 2)
    );
    let spec = gimbalgen_spec::from_str(&text, "vehicle_pendulum.json").unwrap();
    Evaluator::from_spec(&spec).unwrap()
}

fn rhs(eval: &Evaluator, t: f64, x: &[f64], u: &[f64]) -> Vec<f64> {
    let mut xdot = vec![0.0; 6];
    eval.rhs(t, x, u, &mut xdot, &mut eval.workspace());
    xdot
}

fn assert_close(a: &[f64], b: &[f64]) {
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < 1e-11 * (1.0 + y.abs()), "{a:?}\nvs\n{b:?}");
    }
}

const STATES: [[f64; 6]; 3] = [
    [0.1, -0.2, 0.3, 0.5, -0.4, 0.2],
    [-0.7, 0.4, 1.1, -1.5, 2.0, 0.3],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
];

#[test]
fn accelerations_in_vehicle_axes_are_turned_into_base_axes_through_the_whole_chain() {
    let (roll, az, el) = (0.3, -1.1, 0.45);
    let angles = ["0.3", "-1.1", "0.45"];
    let framed = spec(
        r#"{"acceleration": ["a1", "a2", "a3"], "frame": "vehicle"}"#,
        angles,
        ["0", "0", "0"],
    );
    let by_hand = spec(
        r#"{"acceleration": ["a1", "a2", "a3"]}"#,
        angles,
        ["0", "0", "0"],
    );
    let a_vehicle = [0.8, -2.5, 4.0];
    // Components in the vehicle's axes to base axes: R_y(roll) R_z(az) R_x(el) a.
    let a_base = rot(1, roll, rot(2, az, rot(0, el, a_vehicle)));
    for x in STATES {
        assert_close(
            &rhs(&framed, 0.2, &x, &a_vehicle),
            &rhs(&by_hand, 0.2, &x, &a_base),
        );
    }
}

#[test]
fn a_velocity_in_turning_axes_adds_the_transport_acceleration() {
    // The vehicle yaws at W and flies at V = V0 + A t along its own x axis: in base axes its
    // acceleration is R_z(W t) (A, W V, 0).
    let framed = spec(
        r#"{"velocity": ["V0 + A * t", "0", "0"], "acceleration": ["A", "0", "0"], "frame": "vehicle"}"#,
        ["0", "W * t", "0"],
        ["0", "W", "0"],
    );
    let by_hand = spec(
        r#"{"acceleration": ["cos(W*t) * A - sin(W*t) * W * (V0 + A*t)",
                             "sin(W*t) * A + cos(W*t) * W * (V0 + A*t)", "0"]}"#,
        ["0", "W * t", "0"],
        ["0", "W", "0"],
    );
    for (k, x) in STATES.iter().enumerate() {
        let t = 0.4 + 1.7 * k as f64;
        assert_close(
            &rhs(&framed, t, x, &[0.0; 3]),
            &rhs(&by_hand, t, x, &[0.0; 3]),
        );
    }
    // The transport term is not negligible here: without it the answer differs.
    let no_transport = spec(
        r#"{"acceleration": ["A", "0", "0"], "frame": "vehicle"}"#,
        ["0", "W * t", "0"],
        ["0", "W", "0"],
    );
    let (a, b) = (
        rhs(&framed, 1.0, &STATES[0], &[0.0; 3]),
        rhs(&no_transport, 1.0, &STATES[0], &[0.0; 3]),
    );
    assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-2));
}

/// `v` rotated by `angle` about coordinate axis `k` (components after the rotation, as seen
/// in the axes before it).
fn rot(k: usize, angle: f64, v: [f64; 3]) -> [f64; 3] {
    let (c, s) = (angle.cos(), angle.sin());
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let mut out = v;
    out[i] = c * v[i] - s * v[j];
    out[j] = s * v[i] + c * v[j];
    out
}
