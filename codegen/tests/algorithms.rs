//! The three derivations agree: the articulated-body accelerations satisfy `M q̈ = f` with the
//! composite-rigid-body mass matrix and the Newton–Euler forcing, for every shipped model.
//! Also: the mass matrix is symmetric positive definite, and generation is deterministic.

mod common;

use common::{Rng, shipped_specs};
use gimbalgen_codegen::{DerivedModel, EmitOptions, Evaluator, emit_module};

#[test]
fn articulated_body_accelerations_satisfy_the_mass_matrix_equations() {
    let mut rng = Rng::new(0x9E37_79B9_7F4A_7C15);
    for path in shipped_specs() {
        let spec = gimbalgen_spec::load(&path).unwrap();
        let eval = Evaluator::from_spec(&spec).unwrap();
        let l = &eval.model.layout;
        let (ns, ni, nq) = (l.states.len(), l.inputs.len(), l.n_speeds);
        let mut ws = eval.workspace();
        for _ in 0..50 {
            let t = rng.uniform(0.0, 3.0);
            let x: Vec<f64> = (0..ns).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let u: Vec<f64> = (0..ni).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let mut xdot = vec![0.0; ns];
            let mut m = vec![0.0; nq * nq];
            let mut f = vec![0.0; nq];
            eval.rhs(t, &x, &u, &mut xdot, &mut ws);
            eval.mass_matrix(t, &x, &u, &mut m, &mut ws);
            eval.forcing(t, &x, &u, &mut f, &mut ws);
            // q̈ from the right-hand side: the coordinates' rates q̇(x) differentiated along ẋ
            let mut a = vec![0.0; ns * ns];
            let mut b = vec![0.0; ns * ni];
            eval.jacobians(t, &x, &u, &mut a, &mut b, &mut ws);
            let udot = input_rates(&spec.name, &u);
            let qdd: Vec<f64> = (0..nq)
                .map(|i| {
                    let row = l.coordinate_states[i];
                    (0..ns).map(|j| a[row * ns + j] * xdot[j]).sum::<f64>()
                        + (0..ni).map(|j| b[row * ni + j] * udot[j]).sum::<f64>()
                })
                .collect();
            // M q̈ = f, as a backward error (well conditioned even where M is not: the balloon's
            // cable pendulum makes M's condition number about 1e8)
            for i in 0..nq {
                let terms: Vec<f64> = (0..nq).map(|j| m[i * nq + j] * qdd[j]).collect();
                let residual = terms.iter().sum::<f64>() - f[i];
                let scale = terms.iter().map(|v| v.abs()).sum::<f64>() + f[i].abs();
                assert!(
                    residual.abs() <= 1e-11 * scale.max(1e-300),
                    "{}: row {i} of M q̈ - f = {residual:e} (scale {scale:e})",
                    spec.name
                );
                for j in 0..nq {
                    assert_eq!(
                        m[i * nq + j],
                        m[j * nq + i],
                        "{}: M not symmetric",
                        spec.name
                    );
                }
                assert!(
                    m[i * nq + i] > 0.0,
                    "{}: M[{i}][{i}] not positive",
                    spec.name
                );
            }
        }
    }
}

/// The rates of the inputs where a spec makes one input the derivative of another: the
/// balloon's spin rate `Omega_B1` (input 6) has the spin acceleration `Omegadot_B1` (input 5).
fn input_rates(model: &str, u: &[f64]) -> Vec<f64> {
    let mut udot = vec![0.0; u.len()];
    if model.starts_with("balloon_pointing") {
        udot[6] = u[5];
    }
    udot
}

#[test]
fn generating_a_model_twice_yields_identical_bytes() {
    for path in shipped_specs() {
        let spec = gimbalgen_spec::load(&path).unwrap();
        let opts = EmitOptions {
            source: "x.json".into(),
            runtime_impl: true,
            ..Default::default()
        };
        let a = emit_module(&DerivedModel::derive(&spec).unwrap(), &opts).unwrap();
        let b = emit_module(&DerivedModel::derive(&spec).unwrap(), &opts).unwrap();
        assert_eq!(a, b, "{}: generation is not deterministic", spec.name);
    }
}
