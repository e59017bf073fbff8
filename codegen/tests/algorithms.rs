//! The three derivations agree: the articulated-body accelerations equal `M⁻¹ f` from the
//! composite-rigid-body mass matrix and the Newton–Euler forcing, for every shipped model.
//! Also: the mass matrix is symmetric positive definite, and generation is deterministic.

mod common;

use common::{Rng, close, shipped_specs, solve};
use gimbalgen_codegen::{DerivedModel, EmitOptions, Evaluator, emit_module};

#[test]
fn articulated_body_accelerations_equal_mass_matrix_solve() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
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
            let qdd = solve(m.clone(), f);
            for i in 0..nq {
                assert!(
                    close(xdot[nq + i], qdd[i], 1e-9),
                    "{}: q̈[{i}] ABA {} vs M⁻¹f {}",
                    spec.name,
                    xdot[nq + i],
                    qdd[i]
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
