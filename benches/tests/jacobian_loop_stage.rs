//! The analytical Jacobians' loop stage (`JacobianSolve::Loop`: the graph computes the mass
//! matrix and the right-hand sides, a dense `L D Lᵀ` loop solves `M⁻¹ R`) gives the 8-link
//! chain the same `A` and `B` as the straight-line `M⁻¹` (`chain_8_analytical`) to 1e-10, and
//! as central finite differences of `rhs`; the evaluator with the stage agrees with both.

use gimbalgen_benches::chain::chain_spec_json;
use gimbalgen_benches::{chain_8_analytical as straight, chain_8_loop as looped};
use gimbalgen_codegen::{DerivedModel, Evaluator, JacobianMethod, JacobianSolve};
use gimbalgen_test_support::Rng;

const NS: usize = straight::N_STATES;
const NI: usize = straight::N_INPUTS;

/// `A` and `B` of one module as flat row-major vectors.
fn flat(a: &[[f64; NS]; NS], b: &[[f64; NI]; NS]) -> Vec<f64> {
    a.iter()
        .flatten()
        .chain(b.iter().flatten())
        .copied()
        .collect()
}

fn largest(v: &[f64]) -> f64 {
    v.iter().fold(1.0f64, |m, x| m.max(x.abs()))
}

/// Central finite differences of the straight-line module's `rhs`, as `flat` orders them.
fn finite_differences(t: f64, x: &[f64; NS], u: &[f64; NI], p: &straight::Params) -> Vec<f64> {
    let h = 1e-6;
    let mut a = [[0.0; NS]; NS];
    let mut b = [[0.0; NI]; NS];
    let column = |xp: &[f64; NS], up: &[f64; NI], xm: &[f64; NS], um: &[f64; NI]| {
        let (mut fp, mut fm) = ([0.0; NS], [0.0; NS]);
        straight::rhs(t, xp, up, p, &mut fp);
        straight::rhs(t, xm, um, p, &mut fm);
        std::array::from_fn::<f64, NS, _>(|i| (fp[i] - fm[i]) / (2.0 * h))
    };
    for j in 0..NS {
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        let c = column(&xp, u, &xm, u);
        for i in 0..NS {
            a[i][j] = c[i];
        }
    }
    for j in 0..NI {
        let (mut up, mut um) = (*u, *u);
        up[j] += h;
        um[j] -= h;
        let c = column(x, &up, x, &um);
        for i in 0..NS {
            b[i][j] = c[i];
        }
    }
    flat(&a, &b)
}

#[test]
fn the_loop_stage_gives_the_straight_line_jacobians_of_the_8_link_chain() {
    // the stage is really there: each of the 8 accelerations' rows comes from the solve
    assert_eq!(looped::JACOBIAN_SOLVED_ROWS.len(), 8);
    let spec = gimbalgen_spec::from_str(&chain_spec_json(8), "chain_8.json")
        .unwrap_or_else(|e| panic!("{e}"));
    let mut model = DerivedModel::derive_equations(&spec).unwrap_or_else(|e| panic!("{e}"));
    model.linearize_solving(JacobianMethod::Analytical, JacobianSolve::Loop);
    assert!(model.solve_stage.is_some());
    let eval = Evaluator::equations(model);
    let mut ws = eval.workspace();

    let mut rng = Rng::new(11);
    let p = straight::Params::DEFAULT;
    let lp = looped::Params::DEFAULT;
    for _ in 0..6 {
        let x: [f64; NS] = rng.state();
        let u: [f64; NI] = rng.input();
        let t = 0.25;
        let (mut a, mut b) = ([[0.0; NS]; NS], [[0.0; NI]; NS]);
        straight::jacobians(t, &x, &u, &p, &mut a, &mut b);
        let want = flat(&a, &b);
        looped::jacobians(t, &x, &u, &lp, &mut a, &mut b);
        let got = flat(&a, &b);
        let (mut ea, mut eb) = (vec![0.0; NS * NS], vec![0.0; NS * NI]);
        eval.jacobians(t, &x, &u, &mut ea, &mut eb, &mut ws);
        let tape: Vec<f64> = ea.into_iter().chain(eb).collect();
        let fd = finite_differences(t, &x, &u, &p);
        let scale = largest(&want);
        for k in 0..want.len() {
            let at = if k < NS * NS {
                format!("A[{}][{}]", k / NS, k % NS)
            } else {
                let k = k - NS * NS;
                format!("B[{}][{}]", k / NI, k % NI)
            };
            assert!(
                (got[k] - want[k]).abs() <= 1e-10 * scale,
                "{at}: loop {} vs straight-line {}",
                got[k],
                want[k]
            );
            assert!(
                (tape[k] - want[k]).abs() <= 1e-10 * scale,
                "{at}: evaluator with the stage {} vs straight-line {}",
                tape[k],
                want[k]
            );
            assert!(
                (got[k] - fd[k]).abs() <= 1e-6 * scale,
                "{at}: loop {} vs finite differences {}",
                got[k],
                fd[k]
            );
        }
    }
}
