//! The evaluator: a graph compiled to a flat instruction tape over a slot array. It is the
//! second computation path that checks the emitted Rust, and it runs any spec without a rebuild.

use super::graph::{Binary, Graph, Id, Node, Unary};

/// One instruction: computes slot `dst` from earlier slots.
#[derive(Debug, Clone, Copy)]
enum Op {
    Var(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Powi(u32, i32),
    Unary(Unary, u32),
    Binary(Binary, u32, u32),
}

/// A compiled list of expressions.
#[derive(Debug, Clone)]
pub struct Tape {
    ops: Vec<(u32, Op)>,
    template: Vec<f64>,
    outputs: Vec<u32>,
}

impl Tape {
    /// Compiles the expressions `roots` of `graph`.
    pub fn compile(graph: &Graph, roots: &[Id]) -> Tape {
        let order = graph.reachable(roots);
        let mut slot = vec![u32::MAX; graph.len()];
        let mut template = Vec::with_capacity(order.len());
        let mut ops = Vec::with_capacity(order.len());
        for id in order {
            let s = template.len() as u32;
            slot[id.index()] = s;
            let at = |x: Id| slot[x.index()];
            let node = graph.node(id);
            template.push(match node {
                Node::Const(bits) => f64::from_bits(bits),
                _ => 0.0,
            });
            let op = match node {
                Node::Const(_) => continue,
                Node::Var(v) => Op::Var(v),
                Node::Add(a, b) => Op::Add(at(a), at(b)),
                Node::Sub(a, b) => Op::Sub(at(a), at(b)),
                Node::Mul(a, b) => Op::Mul(at(a), at(b)),
                Node::Div(a, b) => Op::Div(at(a), at(b)),
                Node::Neg(a) => Op::Neg(at(a)),
                Node::Powi(a, n) => Op::Powi(at(a), n),
                Node::Unary(f, a) => Op::Unary(f, at(a)),
                Node::Binary(f, a, b) => Op::Binary(f, at(a), at(b)),
            };
            ops.push((s, op));
        }
        let outputs = roots.iter().map(|r| slot[r.index()]).collect();
        Tape {
            ops,
            template,
            outputs,
        }
    }

    /// A fresh workspace for [`Tape::eval`] (allocate once, reuse across calls).
    pub fn workspace(&self) -> Vec<f64> {
        self.template.clone()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// True when the tape has no instruction.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates the tape: `vars` are the variable values, `out` receives one value per root,
    /// `work` is a workspace from [`Tape::workspace`].
    pub fn eval(&self, vars: &[f64], out: &mut [f64], work: &mut [f64]) {
        for &(dst, op) in &self.ops {
            let w = &*work;
            let v = match op {
                Op::Var(i) => vars[i as usize],
                Op::Add(a, b) => w[a as usize] + w[b as usize],
                Op::Sub(a, b) => w[a as usize] - w[b as usize],
                Op::Mul(a, b) => w[a as usize] * w[b as usize],
                Op::Div(a, b) => w[a as usize] / w[b as usize],
                Op::Neg(a) => -w[a as usize],
                Op::Powi(a, n) => w[a as usize].powi(n),
                Op::Unary(f, a) => f.apply(w[a as usize]),
                Op::Binary(f, a, b) => f.apply(w[a as usize], w[b as usize]),
            };
            work[dst as usize] = v;
        }
        for (o, &s) in out.iter_mut().zip(&self.outputs) {
            *o = work[s as usize];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tape_evaluates_shared_subexpressions() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let s = g.add(x, y);
        let p = g.mul(s, s);
        let q = g.sin(s);
        let r = g.div(p, y);
        let tape = Tape::compile(&g, &[r, q]);
        let mut out = [0.0; 2];
        let mut w = tape.workspace();
        tape.eval(&[0.5, 2.0], &mut out, &mut w);
        assert_eq!(out[0], 2.5f64.powi(2) / 2.0);
        assert_eq!(out[1], 2.5f64.sin());
    }
}
