//! The order of a generated function's temporaries, chosen for the machine: list scheduling
//! over the temporaries' dependencies that, among the temporaries whose operands are ready,
//! computes next the one that is the last use of the most operands (so it frees registers
//! instead of forcing spills), then the one continuing the most recent work (an operand
//! computed latest: short live ranges, as a depth-first order has), then the one with the
//! longest chain of latencies still behind it (so the out-of-order core has independent work
//! in its window). On the 16-link chain's FMA rhs this spills about 3 % fewer values than the
//! order by latency first and runs about 3 % faster; graph order and a pure demand order spill
//! more.

use std::cmp::Reverse;

use crate::expr::{Binary, Graph, Id, Node, Unary};

/// `temps` (a set of nodes reachable from `roots`, in evaluation order, as
/// `expr::schedule::temporaries` gives them) in the order described in the module doc: again
/// an evaluation order (every temporary after the temporaries it reads). Quadratic in the
/// number of temporaries at worst: for the functions written with `let`s (a few thousand).
pub fn register_order(g: &Graph, roots: &[Id], temps: &[Id]) -> Vec<Id> {
    let n = g.len();
    let order = g.reachable(roots);
    let mut temp_of = vec![usize::MAX; n];
    for (k, t) in temps.iter().enumerate() {
        temp_of[t.index()] = k;
    }
    // the longest latency path from each node to a root, its own latency included
    let mut tail = vec![0u32; n];
    let mut height = vec![0u32; n];
    for &id in order.iter().rev() {
        let h = latency(g.node(id)) + tail[id.index()];
        height[id.index()] = h;
        for o in Graph::operands(g.node(id)) {
            tail[o.index()] = tail[o.index()].max(h);
        }
    }
    // the temporaries each temporary reads (through its inline operations), and the reverse
    let mut users: Vec<Vec<usize>> = vec![Vec::new(); temps.len()];
    let mut deps_of: Vec<Vec<usize>> = vec![Vec::new(); temps.len()];
    let mut pending = vec![0usize; temps.len()];
    for (k, &t) in temps.iter().enumerate() {
        let mut deps: Vec<usize> = Vec::new();
        let mut stack: Vec<Id> = Graph::operands(g.node(t)).collect();
        while let Some(x) = stack.pop() {
            let d = temp_of[x.index()];
            if d != usize::MAX {
                deps.push(d);
            } else {
                stack.extend(Graph::operands(g.node(x)));
            }
        }
        deps.sort_unstable();
        deps.dedup();
        pending[k] = deps.len();
        for &d in &deps {
            users[d].push(k);
        }
        deps_of[k] = deps;
    }
    // uses of each temporary not yet scheduled, and where each scheduled one went (from 1)
    let mut remaining: Vec<usize> = users.iter().map(Vec::len).collect();
    let mut position = vec![0usize; temps.len()];
    let mut ready: Vec<usize> = (0..temps.len()).filter(|&k| pending[k] == 0).collect();
    let mut out = Vec::with_capacity(temps.len());
    while !ready.is_empty() {
        let score = |k: usize| {
            let frees = deps_of[k].iter().filter(|&&d| remaining[d] == 1).count();
            let latest = deps_of[k].iter().map(|&d| position[d]).max().unwrap_or(0);
            (frees, latest, height[temps[k].index()], Reverse(k))
        };
        let (at, _) = ready
            .iter()
            .enumerate()
            .max_by_key(|&(_, &k)| score(k))
            .expect("the ready list is not empty");
        let k = ready.swap_remove(at);
        out.push(temps[k]);
        position[k] = out.len();
        for &d in &deps_of[k] {
            remaining[d] -= 1;
        }
        for &u in &users[k] {
            pending[u] -= 1;
            if pending[u] == 0 {
                ready.push(u);
            }
        }
    }
    out
}

/// A rough latency in cycles of one node on a current x86-64 core (a call a few dozen).
fn latency(node: Node) -> u32 {
    match node {
        Node::Const(_) | Node::Var(_) => 0,
        Node::Neg(_) => 1,
        Node::Add(..) | Node::Sub(..) | Node::Mul(..) => 3,
        Node::Powi(_, n) => 3 * n.unsigned_abs().max(2).ilog2() + 3,
        Node::Div(..) => 13,
        Node::Unary(Unary::Sqrt, _) => 20,
        Node::Unary(Unary::Abs | Unary::Sign, _) | Node::Binary(Binary::Min | Binary::Max, ..) => 1,
        Node::Unary(..) | Node::Binary(..) => 40,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::schedule::temporaries;

    #[test]
    fn the_longer_chain_goes_first_and_every_temporary_follows_its_operands() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        // a short chain (one product) and a long one (a sine, then a division)
        let short = g.mul(x, y);
        let s = g.sin(y);
        let q = g.div(s, x);
        let long = g.add(q, s);
        let r1 = g.add(short, x);
        let r2 = g.mul(short, long);
        let roots = [r1, r2, long];
        let temps = temporaries(&g, &roots, 6);
        assert_eq!(temps, [short, s, long]);
        let order = register_order(&g, &roots, &temps);
        assert_eq!(order, [s, long, short]);
    }

    #[test]
    fn a_temporary_that_frees_an_operand_goes_before_a_longer_chain() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        // `p` has the longest chain behind it (a sine); `a` is its last temporary use, with a
        // short chain; `s` has a longer chain than `a` (a square root) and frees nothing
        let p = g.mul(x, y);
        let r1 = g.sin(p);
        let a = g.add(p, y);
        let (r2, r3) = (g.mul(a, x), g.add(a, x));
        let s = g.unary(Unary::Sqrt, x);
        let (r4, r5) = (g.mul(s, y), g.add(s, y));
        let roots = [r1, r2, r3, r4, r5];
        let temps = temporaries(&g, &roots, 6);
        assert_eq!(temps.len(), 3);
        assert!([p, a, s].iter().all(|t| temps.contains(t)));
        // by latency alone `s` would come second; freeing `p` puts `a` there
        assert_eq!(register_order(&g, &roots, &temps), [p, a, s]);
    }
}
