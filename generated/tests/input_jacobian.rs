//! The emitted `Model::input_jacobian` (`∂f/∂u`, row-major) against fourth-order central
//! differences of `Model::rhs` in `u`: the balloon model, whose inputs enter both linearly
//! (gimbal torques) and nonlinearly (the balloon's rotation rate `Omega_B1`), and a model
//! without inputs.

use gimbalgen_models::{balloon_pointing, gimbal_chain};
use gimbalgen_runtime::Model;

/// `∂f/∂u_k` by fourth-order central differences of the model's `rhs`, at step `h`.
fn central_column(model: &dyn Model, t: f64, x: &[f64], u: &[f64], k: usize, h: f64) -> Vec<f64> {
    let n = model.n_states();
    let at = |s: f64| {
        let mut v = u.to_vec();
        v[k] += s * h;
        let mut f = vec![0.0; n];
        model.rhs(t, x, &v, &mut f);
        f
    };
    let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
    (0..n)
        .map(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h))
        .collect()
}

#[test]
fn balloon_input_jacobian_equals_central_differences_of_rhs_in_u() {
    let model = balloon_pointing::System::default();
    let (n, m) = (model.n_states(), model.n_inputs());
    assert!(m > 0);
    let x0 = model.initial_state();
    // the initial state, and two states moved off it (angles and rates of a few tenths)
    let states: Vec<Vec<f64>> = [0.0, 0.2, -0.35]
        .iter()
        .map(|&s| {
            x0.iter()
                .enumerate()
                .map(|(i, v)| v + s * (1.0 + 0.1 * i as f64))
                .collect()
        })
        .collect();
    for (case, x) in states.iter().enumerate() {
        let t = 0.7 * case as f64;
        let u: Vec<f64> = (0..m).map(|j| 0.3 * (j as f64 + 1.0) - 1.0).collect();
        let mut b = vec![f64::NAN; n * m];
        assert!(model.input_jacobian(t, x, &u, &mut b));
        // the one-pass `jacobians` gives the same two matrices
        let (mut a, mut a2, mut b2) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * m]);
        assert!(model.jacobian(t, x, &u, &mut a));
        assert!(model.jacobians(t, x, &u, &mut a2, &mut b2));
        assert_eq!((&a, &b), (&a2, &b2));
        let mut rhs0 = vec![0.0; n];
        model.rhs(t, x, &u, &mut rhs0);
        let scale = rhs0.iter().fold(1f64, |s, v| s.max(v.abs()));
        for k in 0..m {
            let fd = central_column(&model, t, x, &u, k, 1e-3 * 1f64.max(u[k].abs()));
            for i in 0..n {
                let exact = b[i * m + k];
                let tol = 1e-7 * exact.abs().max(1e-3 * scale).max(1.0);
                assert!(
                    (exact - fd[i]).abs() <= tol,
                    "case {case}: d(d/dt {})/d{} = {exact}, central differences {}",
                    model.state_name(i),
                    model.input_name(k),
                    fd[i]
                );
            }
        }
    }
}

#[test]
fn model_without_inputs_reports_an_empty_exact_input_jacobian() {
    let model = gimbal_chain::System::default();
    assert_eq!(model.n_inputs(), 0);
    let x = model.initial_state();
    assert!(model.input_jacobian(0.0, &x, &[], &mut []));
    let n = model.n_states();
    let (mut a, mut a2) = (vec![0.0; n * n], vec![0.0; n * n]);
    assert!(model.jacobian(0.0, &x, &[], &mut a));
    assert!(model.jacobians(0.0, &x, &[], &mut a2, &mut []));
    assert_eq!(a, a2);
}
