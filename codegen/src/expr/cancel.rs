//! Cancellation of common factors in products and quotients, for printing: the equations
//! report writes `k` where the articulated-body recursion left `x * (k * (1 / x))`. The result
//! is equal in exact arithmetic, not in floating point, so the generated Rust does not use it.

use std::collections::HashMap;

use super::graph::{Graph, Id, Node};

/// Rebuilds `roots` with common factors of products and quotients cancelled
/// (`x * (k * (1 / x))` is `k`): the articulated-body recursion leaves products like
/// `D * (1 / D)` that the graph keeps (they are not exactly 1 in floating point), and with them
/// gone the cascading `a - a * 1` terms fold away too. The divisors are articulated inertias,
/// nonzero wherever the mass matrix is regular. A product without a common factor keeps its
/// shape, so its shared parts stay shared.
pub fn cancel(graph: &mut Graph, roots: &[Id]) -> Vec<Id> {
    let mut new: HashMap<Id, Id> = HashMap::with_capacity(roots.len());
    for id in graph.reachable(roots) {
        let out = {
            let r = |x: Id| new[&x];
            match graph.node(id) {
                Node::Const(_) | Node::Var(_) => id,
                Node::Mul(a, b) => {
                    let (a, b) = (r(a), r(b));
                    let p = graph.mul(a, b);
                    cancel_factors(graph, p)
                }
                Node::Div(a, b) => {
                    let (a, b) = (r(a), r(b));
                    let q = graph.div(a, b);
                    cancel_factors(graph, q)
                }
                Node::Add(a, b) => graph.add(r(a), r(b)),
                Node::Sub(a, b) => graph.sub(r(a), r(b)),
                Node::Neg(a) => graph.neg(r(a)),
                Node::Powi(a, n) => graph.powi(r(a), n),
                Node::Unary(f, a) => graph.unary(f, r(a)),
                Node::Binary(f, a, b) => graph.binary(f, r(a), r(b)),
            }
        };
        new.insert(id, out);
    }
    roots.iter().map(|r| new[r]).collect()
}

/// Products with more factors than this are left as they are.
const MAX_FACTORS: usize = 64;

/// The product or quotient `id` with the factors common to its numerator and denominator
/// cancelled, or `id` itself when there are none.
fn cancel_factors(graph: &mut Graph, id: Id) -> Id {
    let mut coef = 1.0;
    let mut list: Vec<(Id, i32)> = Vec::new();
    if !factors(graph, id, 1, &mut coef, &mut list) {
        return id;
    }
    let mut merged: Vec<(Id, i32, bool)> = Vec::new();
    let mut cancelled = false;
    list.sort();
    for (f, e) in list {
        match merged.last_mut() {
            Some(last) if last.0 == f => {
                cancelled |= (last.1 > 0) != (e > 0);
                last.1 += e;
                last.2 = true;
            }
            _ => merged.push((f, e, false)),
        }
    }
    if !cancelled {
        return id;
    }
    let (mut num, mut den) = (graph.constant(coef), graph.one());
    for (f, e, _) in merged {
        if e > 0 {
            let p = graph.powi(f, e);
            num = graph.mul(num, p);
        } else if e < 0 {
            let p = graph.powi(f, -e);
            den = graph.mul(den, p);
        }
    }
    graph.div(num, den)
}

/// Collects the factors of `id` raised to `exp` into `out` and its constant factor into
/// `coef`; false when there are too many to handle.
fn factors(graph: &Graph, id: Id, exp: i32, coef: &mut f64, out: &mut Vec<(Id, i32)>) -> bool {
    if out.len() > MAX_FACTORS {
        return false;
    }
    match graph.node(id) {
        Node::Mul(a, b) => factors(graph, a, exp, coef, out) && factors(graph, b, exp, coef, out),
        Node::Div(a, b) => factors(graph, a, exp, coef, out) && factors(graph, b, -exp, coef, out),
        Node::Neg(a) => {
            *coef = -*coef;
            factors(graph, a, exp, coef, out)
        }
        Node::Const(bits) => {
            *coef *= f64::from_bits(bits).powi(exp);
            true
        }
        Node::Powi(a, n) => factors(graph, a, exp * n, coef, out),
        _ => {
            out.push((id, exp));
            true
        }
    }
}
