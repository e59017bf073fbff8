//! Trim on the shipped compiled models: the pendulums' equilibria against their closed forms,
//! the MICOM mirror under a held base elevation (gravity tilted in its frame) checked by a
//! simulation that stays put, and "no equilibrium" where there is none.

use gimbalgen_models::{double_pendulum, micom_mirror, simple_pendulum};
use gimbalgen_runtime::{Method, Model, SimOptions, simulate};
use gimbalgen_sim::analysis::trim::{TrimFailure, TrimProblem, trim};
use std::f64::consts::PI;

const G: f64 = 9.80665;

#[test]
fn the_simple_pendulum_trims_hanging_and_inverted() {
    let model = simple_pendulum::System::default();
    let hanging = trim(&model, &TrimProblem::new(0.0, vec![0.4, -0.3], vec![0.0])).unwrap();
    assert!(
        hanging.x[0].abs() < 1e-12 && hanging.x[1].abs() < 1e-12,
        "{hanging:?}"
    );
    let inverted = trim(&model, &TrimProblem::new(0.0, vec![3.0, 0.2], vec![0.0])).unwrap();
    assert!((inverted.x[0] - PI).abs() < 1e-12, "{inverted:?}");
    assert!(inverted.x[1].abs() < 1e-12);
}

#[test]
fn a_fixed_angle_with_a_free_torque_trims_to_the_holding_torque() {
    let model = simple_pendulum::System::default();
    let p = simple_pendulum::Params::default();
    let mut problem = TrimProblem::new(0.0, vec![0.5, 0.0], vec![0.0]);
    problem.free_states = vec![false, true];
    problem.free_inputs = vec![true];
    let point = trim(&model, &problem).unwrap();
    // m l² θ'' = τ − m g l sin θ: τ = m g l sin θ holds it.
    let want = p.m * G * p.l * 0.5f64.sin();
    assert!(
        (point.u[0] - want).abs() < 1e-10 * want,
        "{point:?} vs {want}"
    );
    assert_eq!(point.x[0], 0.5);
}

#[test]
fn the_double_pendulum_trims_to_each_of_its_four_equilibria() {
    let model = double_pendulum::System::default();
    for (start, want) in [
        ([0.3, -0.2], [0.0, 0.0]),
        ([2.9, 0.2], [PI, 0.0]),
        ([0.2, 3.0], [0.0, PI]),
        ([3.0, -2.9], [PI, -PI]),
    ] {
        let x = vec![start[0], start[1], 0.1, -0.1];
        let point = trim(&model, &TrimProblem::new(0.0, x, vec![0.0, 0.0])).unwrap();
        for (k, w) in want.iter().enumerate() {
            assert!((point.x[k] - w).abs() < 1e-10, "{start:?}: {point:?}");
            assert!(point.x[k + 2].abs() < 1e-10);
        }
    }
}

#[test]
fn a_torque_beyond_the_weight_has_no_equilibrium() {
    // |τ| > m g l: sin θ = τ / (m g l) has no solution.
    let model = simple_pendulum::System::default();
    let p = simple_pendulum::Params::default();
    let tau = 1.5 * p.m * G * p.l;
    let failure = trim(&model, &TrimProblem::new(0.0, vec![0.2, 0.0], vec![tau])).unwrap_err();
    let TrimFailure::NoEquilibrium { best, nonzero } = failure else {
        panic!("{failure:?}")
    };
    // The best point is where the gravity torque is largest, θ = π/2: the residual is
    // (τ − m g l) / (m l²) on the rate's equation, which does not vanish.
    assert_eq!(nonzero, vec![1]);
    assert!((best.x[0] - PI / 2.0).abs() < 1e-4, "{best:?}");
    let want = (tau - p.m * G * p.l) / (p.m * p.l * p.l);
    assert!((best.residual[1] - want).abs() < 1e-6 * want, "{best:?}");
}

#[test]
fn the_micom_mirror_under_a_held_base_elevation_trims_to_a_point_it_stays_at() {
    let model = micom_mirror::System::default();
    let n_inputs = model.n_inputs();
    let mut u = vec![0.0; n_inputs];
    let elevation = (0..n_inputs)
        .position(|i| model.input_name(i) == "phi_E")
        .unwrap();
    u[elevation] = 0.3;
    let start = model.initial_state();
    let point = trim(&model, &TrimProblem::new(0.0, start.clone(), u.clone())).unwrap();
    assert!(point.residual.iter().all(|r| r.abs() <= 1e-10));
    // The tilt moves the unbalanced platform: the equilibrium is not the untilted start.
    let moved = point
        .x
        .iter()
        .zip(&start)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-6, "{point:?}");
    // Independent of the Newton iteration: integrating from the point, it stays there.
    let input = |_t: f64, _x: &[f64], out: &mut [f64]| out.copy_from_slice(&u);
    let opts = SimOptions {
        t_end: 1.0,
        method: Method::rosenbrock(1e-9, 1e-12),
        ..Default::default()
    };
    let traj = simulate(&model, &point.x, &input, &opts).unwrap();
    let last = traj.final_state().unwrap();
    for (a, b) in last.iter().zip(&point.x) {
        assert!((a - b).abs() < 1e-8, "{last:?} vs {:?}", point.x);
    }
}
