//! The schedule every printer prints from, on the shipped models: the printed code performs
//! no more operations than the graph counts (sign folding only removes negations), and its
//! terms are the graph's values bit for bit.

mod common;

use gimbalgen_codegen::DerivedModel;
use gimbalgen_codegen::expr::schedule::MAX_INLINE_DEPTH;
use gimbalgen_codegen::expr::{Id, OpCount, Schedule, Tape, Term};

/// Evaluates a schedule at variable values `vars` (temporaries in order).
fn eval(s: &Schedule, vars: &[f64]) -> Vec<f64> {
    fn term(t: &Term, vars: &[f64], temps: &[f64]) -> f64 {
        let e = |x: &Term| term(x, vars, temps);
        match t {
            Term::Num(v) => *v,
            Term::Var(v) => vars[*v as usize],
            Term::Temp(k) => temps[*k],
            Term::Add(a, b) => e(a) + e(b),
            Term::Sub(a, b) => e(a) - e(b),
            Term::Mul(a, b) => e(a) * e(b),
            Term::Div(a, b) => e(a) / e(b),
            Term::Neg(a) => -e(a),
            Term::Powi(a, n) => e(a).powi(*n),
            Term::Unary(f, a) => f.apply(e(a)),
            Term::Binary(f, a, b) => f.apply(e(a), e(b)),
        }
    }
    let mut temps = Vec::new();
    for t in &s.temps {
        let v = term(t, vars, &temps);
        temps.push(v);
    }
    s.values.iter().map(|v| term(v, vars, &temps)).collect()
}

#[test]
fn printed_code_does_no_more_operations_than_the_graph_and_computes_the_same_bits() {
    let mut rng = common::Rng::new(0x5eed);
    for path in common::shipped_specs() {
        let spec = gimbalgen_spec::load(&path).unwrap();
        let m = DerivedModel::derive(&spec).unwrap();
        let jac = |e: &[gimbalgen_codegen::expr::Entry]| e.iter().map(|x| x.2).collect::<Vec<Id>>();
        let sets: Vec<(&str, Vec<Id>)> = vec![
            ("rhs", m.rhs.clone()),
            ("mass_matrix", m.mass_matrix_flat()),
            ("forcing", m.forcing.clone()),
            ("outputs", m.output_exprs.clone()),
            ("energy", vec![m.energy]),
            ("jacobians", [jac(&m.jac_a), jac(&m.jac_b)].concat()),
        ];
        let vars: Vec<f64> = (0..m.layout.n_vars())
            .map(|_| rng.uniform(-1.0, 1.0))
            .collect();
        for (name, roots) in sets {
            let graph = OpCount::of(&m.graph, &roots);
            let s = Schedule::new(&m.graph, &roots, MAX_INLINE_DEPTH);
            let printed = s.ops();
            let what = format!("{} {name}: printed {printed}, graph {graph}", m.name);
            assert!(printed.neg <= graph.neg, "{what}");
            assert_eq!(
                (printed.add, printed.mul, printed.div, printed.call),
                (graph.add, graph.mul, graph.div, graph.call),
                "{what}"
            );
            println!("{what}");
            let tape = Tape::compile(&m.graph, &roots);
            let (mut want, mut work) = (vec![0.0; roots.len()], tape.workspace());
            tape.eval(&vars, &mut want, &mut work);
            let got = eval(&s, &vars);
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    g.to_bits() == w.to_bits() || g.is_nan() && w.is_nan(),
                    "{what}: root {i}: {g} vs {w}"
                );
            }
        }
    }
}
