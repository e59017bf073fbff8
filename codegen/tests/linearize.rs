//! Numeric linearization: the JSON carries the same matrices as the evaluator, and operating
//! points where the model cannot be linearized are errors that say why.

use gimbalgen_codegen::{Evaluator, linearize};

/// A body on a z-y-x gimbal: at θ_y = 90° the first and last axes align (gimbal lock).
const GIMBAL: &str = r#"{
    "name": "gimbal_lock",
    "bodies": [{
        "name": "payload", "parent": "base", "mass": 2.0, "com": [0.1, 0.0, 0.0],
        "inertia": {"xx": 0.3, "yy": 0.2, "zz": 0.1},
        "joint": {"type": "gimbal", "axes": ["z", "y", "x"], "coordinates": ["yaw", "pitch", "roll"]}
    }],
    "inputs": [{"name": "tau"}],
    "forces": [{"type": "actuator", "coordinate": "yaw", "torque": "tau"}],
    "outputs": [{"name": "pitch_out", "value": "pitch"}]
}"#;

fn evaluator() -> Evaluator {
    let spec = gimbalgen_spec::from_str(GIMBAL, "gimbal_lock.json").unwrap();
    Evaluator::from_spec(&spec).unwrap()
}

#[test]
fn json_holds_the_evaluators_matrices_with_names() {
    let eval = evaluator();
    let x = [0.1, 0.2, 0.3, 0.4, -0.5, 0.6];
    let lin = linearize(&eval, 0.0, &x, &[0.7]).unwrap();
    let v: serde_json::Value = serde_json::from_str(&lin.to_json()).unwrap();
    assert_eq!(v["states"][1], "pitch");
    assert_eq!(v["inputs"][0], "tau");
    let mut a = vec![0.0; 36];
    let mut b = vec![0.0; 6];
    eval.jacobians(0.0, &x, &[0.7], &mut a, &mut b, &mut eval.workspace());
    // serde_json's default parser may round the last bit
    let same = |x: f64, y: f64| (x - y).abs() <= 1e-15 * x.abs().max(y.abs());
    for i in 0..6 {
        for j in 0..6 {
            assert!(same(v["A"][i][j].as_f64().unwrap(), a[i * 6 + j]));
        }
        assert!(same(v["B"][i][0].as_f64().unwrap(), b[i]));
    }
    assert_eq!(v["C"][0][1], 1.0);
    // the descriptor form reproduces A: K = M A
    let (m, k) = (&lin.m, &lin.k);
    for (i, k_row) in k.iter().enumerate() {
        for (j, &kij) in k_row.iter().enumerate() {
            let ma: f64 = (0..6).map(|q| m[i][q] * lin.a[q][j]).sum();
            assert!((ma - kij).abs() <= 1e-12 * (1.0 + kij.abs()));
        }
    }
}

#[test]
fn gimbal_lock_is_an_error_that_names_the_singular_mass_matrix() {
    let eval = evaluator();
    let x = [0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];
    let e = linearize(&eval, 0.0, &x, &[0.0]).unwrap_err().to_string();
    assert!(e.contains("mass matrix is singular"), "{e}");
    assert!(e.contains("operating point"), "{e}");
}

#[test]
fn a_non_finite_state_is_an_error_that_names_it() {
    let eval = evaluator();
    let x = [0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0];
    let e = linearize(&eval, 0.0, &x, &[0.0]).unwrap_err().to_string();
    assert!(e.contains("state `pitch` is NaN"), "{e}");
}
