//! The Jacobians `A`, `B` by the analytical derivatives of the recursive algorithms equal the
//! forward-mode ones and central finite differences of the right-hand side, for every shipped
//! model and the benchmarks' chains; every one of them takes the analytical route; and from 8
//! links on the chains need fewer operations that way (the default keeps the fewer).

mod common;

#[path = "../../benches/src/chain.rs"]
mod chain;

use gimbalgen_codegen::expr::OpCount;
use gimbalgen_codegen::{DerivedModel, Evaluator, JacobianMethod, JacobianSolve};
use gimbalgen_spec::Spec;

use common::{Rng, shipped_specs};

/// The specs checked: every shipped model and the chains of 2, 4, 8 and 16 links.
fn specs() -> Vec<(String, Spec)> {
    let mut out: Vec<(String, Spec)> = shipped_specs()
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            let name = p.display().to_string();
            let spec = gimbalgen_spec::from_str(&text, &name).unwrap();
            (name, spec)
        })
        .collect();
    for n in chain::CHAIN_SIZES {
        let spec =
            gimbalgen_spec::from_str(&chain::chain_spec_json(n), &chain::chain_name(n)).unwrap();
        out.push((chain::chain_name(n), spec));
    }
    out
}

struct Dense {
    a: Vec<f64>,
    b: Vec<f64>,
}

fn dense(eval: &Evaluator, t: f64, x: &[f64], u: &[f64]) -> Dense {
    let (ns, ni) = (x.len(), u.len());
    let mut d = Dense {
        a: vec![0.0; ns * ns],
        b: vec![0.0; ns * ni],
    };
    let mut ws = eval.workspace();
    eval.jacobians(t, x, u, &mut d.a, &mut d.b, &mut ws);
    d
}

/// Central finite differences of order 8 of the evaluator's `rhs` (an independent path: the
/// rhs tape, no symbolic derivative). Each column takes the step, among 1e-2 … 1e-4, where two
/// neighbouring steps agree best: the stiff models (LuGre bristles, the balloon's light cable)
/// need small steps, the others large ones against round-off.
fn finite_differences(eval: &Evaluator, t: f64, x: &[f64], u: &[f64]) -> Dense {
    let (ns, ni) = (x.len(), u.len());
    let mut ws = eval.workspace();
    let mut f = vec![0.0; ns];
    let mut at_step = |x: &[f64], u: &[f64], which: usize, k: usize, step: f64| -> Vec<f64> {
        let base = if which == 0 { x[k] } else { u[k] };
        let h = step * base.abs().max(1.0);
        let weights = [(1.0, 672.0), (2.0, -168.0), (3.0, 32.0), (4.0, -3.0)];
        let mut acc = vec![0.0; ns];
        for (m, w) in weights {
            for sign in [1.0, -1.0] {
                let (mut xs, mut us) = (x.to_vec(), u.to_vec());
                let v = if which == 0 { &mut xs[k] } else { &mut us[k] };
                *v = base + sign * m * h;
                eval.rhs(t, &xs, &us, &mut f, &mut ws);
                for (a, fi) in acc.iter_mut().zip(&f) {
                    *a += sign * w * fi;
                }
            }
        }
        acc.iter().map(|a| a / (840.0 * h)).collect()
    };
    let mut column = |x: &[f64], u: &[f64], which: usize, k: usize| -> Vec<f64> {
        let steps = [1e-2, 3e-3, 1e-3, 3e-4, 1e-4];
        let d: Vec<Vec<f64>> = steps.iter().map(|&h| at_step(x, u, which, k, h)).collect();
        let spread = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
        };
        let best = (0..steps.len() - 1)
            .min_by(|&i, &j| spread(&d[i], &d[i + 1]).total_cmp(&spread(&d[j], &d[j + 1])))
            .unwrap();
        d[best + 1].clone()
    };
    let mut d = Dense {
        a: vec![0.0; ns * ns],
        b: vec![0.0; ns * ni],
    };
    for k in 0..ns {
        for (i, v) in column(x, u, 0, k).into_iter().enumerate() {
            d.a[i * ns + k] = v;
        }
    }
    for k in 0..ni {
        for (i, v) in column(x, u, 1, k).into_iter().enumerate() {
            d.b[i * ni + k] = v;
        }
    }
    d
}

/// The largest difference relative to `max(1, largest entry of [A B])` (norm-wise: an entry
/// that cancels to zero carries the round-off of the large terms it cancels, and a finite
/// difference that of the right-hand side's size), and where.
fn worst(got: &[f64], want: &[f64], scale: f64) -> (f64, usize) {
    got.iter()
        .zip(want)
        .enumerate()
        .map(|(k, (g, w))| ((g - w).abs() / scale, k))
        .fold((0.0, 0), |m, x| if x.0 > m.0 { x } else { m })
}

#[test]
fn analytical_jacobians_equal_forward_mode_and_finite_differences() {
    let mut rng = Rng::new(11);
    for (name, spec) in specs() {
        check(&name, &spec, JacobianSolve::Auto, &mut rng);
    }
}

/// A 32-link chain: long enough that the route sums `M⁻¹` times the partials below each joint
/// over the tree instead of forming the entries (the short chains above form them).
#[test]
fn long_chain_jacobians_by_the_tree_sums_equal_forward_mode_and_finite_differences() {
    let spec =
        gimbalgen_spec::from_str(&chain::chain_spec_json(32), &chain::chain_name(32)).unwrap();
    // straight-line (the inward tree sums pay at 32 links) and with the loop stage (the
    // default there)
    for solve in [JacobianSolve::StraightLine, JacobianSolve::Auto] {
        check(&chain::chain_name(32), &spec, solve, &mut Rng::new(32));
    }
}

/// The analytical `A`, `B` of `spec` (its `M⁻¹` applied as `solve` says) against forward mode
/// and finite differences at three random points.
fn check(name: &str, spec: &Spec, solve: JacobianSolve, rng: &mut Rng) {
    {
        let mut analytical = DerivedModel::derive_equations(spec).unwrap();
        analytical.linearize_solving(JacobianMethod::Analytical, solve);
        assert_eq!(
            analytical.jacobian_method,
            JacobianMethod::Analytical,
            "{name} fell back to forward mode"
        );
        let forward = DerivedModel::derive_with(spec, JacobianMethod::ForwardMode).unwrap();
        assert_eq!(forward.jacobian_method, JacobianMethod::ForwardMode);
        let (ea, ef) = (Evaluator::new(analytical), Evaluator::new(forward));
        let layout = &ea.model.layout;
        for _ in 0..3 {
            let t = rng.uniform(0.0, 5.0);
            let x: Vec<f64> = layout
                .initial
                .iter()
                .map(|v| v + rng.uniform(-0.4, 0.4))
                .collect();
            let u: Vec<f64> = layout
                .inputs
                .iter()
                .map(|_| rng.uniform(-1.0, 1.0))
                .collect();
            let got = dense(&ea, t, &x, &u);
            let fwd = dense(&ef, t, &x, &u);
            let fd = finite_differences(&ef, t, &x, &u);
            let scale = fwd.a.iter().chain(&fwd.b).fold(1f64, |m, v| m.max(v.abs()));
            for (what, g, w) in [
                ("A vs forward mode", &got.a, &fwd.a),
                ("B vs forward mode", &got.b, &fwd.b),
            ] {
                let (e, k) = worst(g, w, scale);
                assert!(
                    e < 1e-10,
                    "{name}: {what}: entry {k}: {} vs {} (rel {e:e}) at x = {x:?}",
                    g[k],
                    w[k]
                );
            }
            for (what, g, w) in [
                ("A vs finite differences", &got.a, &fd.a),
                ("B vs finite differences", &got.b, &fd.b),
            ] {
                let (e, k) = worst(g, w, scale);
                assert!(
                    e < 1e-10,
                    "{name}: {what}: entry {k}: {} vs {} (rel {e:e}) at x = {x:?}",
                    g[k],
                    w[k]
                );
            }
        }
    }
}

/// Operations of the full `A`, `B` (everything the `jacobians` function evaluates).
/// The operations of `A`, `B`, with a loop stage's straight-line part (its mass matrix and
/// right-hand sides; the solve loop's flops, about n³/3 + 2n³, are not counted).
fn jacobian_ops(model: &DerivedModel) -> usize {
    let mut roots: Vec<_> = model
        .jac_a
        .iter()
        .chain(&model.jac_b)
        .map(|e| e.2)
        .collect();
    if let Some(stage) = &model.solve_stage {
        roots.extend(stage.roots());
    }
    OpCount::of(&model.graph, &roots).total()
}

#[test]
fn analytical_chain_jacobians_take_fewer_operations_from_8_links_and_the_default_keeps_the_fewer() {
    let mut rows = Vec::new();
    for n in [2, 4, 8, 16, 32] {
        let spec =
            gimbalgen_spec::from_str(&chain::chain_spec_json(n), &chain::chain_name(n)).unwrap();
        let chosen = DerivedModel::derive(&spec).unwrap();
        let analytical =
            jacobian_ops(&DerivedModel::derive_with(&spec, JacobianMethod::Analytical).unwrap());
        let forward =
            jacobian_ops(&DerivedModel::derive_with(&spec, JacobianMethod::ForwardMode).unwrap());
        println!(
            "chain_{n}: A, B analytical {analytical} ops, forward mode {forward} ops; the default takes {:?}",
            chosen.jacobian_method
        );
        let want = if analytical < forward {
            JacobianMethod::Analytical
        } else {
            JacobianMethod::ForwardMode
        };
        if n >= 8 {
            assert_eq!(want, JacobianMethod::Analytical, "chain_{n}");
        }
        assert_eq!(
            chosen.jacobian_method, want,
            "chain_{n}: the default keeps the fewer"
        );
        assert_eq!(jacobian_ops(&chosen), analytical.min(forward), "chain_{n}");
        rows.push((n, analytical, forward));
    }
    let exponent = |k: usize| {
        let (a, b) = (rows[rows.len() - 2], rows[rows.len() - 1]);
        let (x, y) = if k == 1 { (a.1, b.1) } else { (a.2, b.2) };
        (y as f64 / x as f64).log2()
    };
    let (_, a16, f16) = rows[3];
    // Forward mode differentiates the articulated-body rhs, so it shrinks with it (about 75,000
    // ops at 16 links once the rhs took 3,490): the analytical route stays under 3/5 of it.
    assert!(
        5 * a16 < 3 * f16,
        "chain_16: analytical {a16} ops is not under 3/5 of forward mode's {f16}"
    );
    println!(
        "growth exponent 16 → 32: analytical {:.2}, forward mode {:.2}",
        exponent(1),
        exponent(2)
    );
}
