//! Exact symbolic differentiation over the DAG, memoized so that shared subexpressions are
//! differentiated once, and Jacobians of whole vectors that share that work.

use super::graph::{Binary, Graph, Id, Node, Unary};

/// A structurally nonzero Jacobian entry: `(row, column, expression)`.
pub type Entry = (usize, usize, Id);

/// The nodes a set of expressions reaches, in topological order, with each node's position in
/// that order: the derivative passes index their memo by position, not by hashing ids.
struct Pass {
    order: Vec<Id>,
    /// Position by id; empty for a small pass, which searches `order` (sorted) instead.
    pos: Vec<u32>,
}

impl Pass {
    fn new(graph: &Graph, fs: &[Id]) -> Pass {
        let order = graph.reachable(fs);
        let mut pos = Vec::new();
        if order.len() > 64 {
            pos = vec![u32::MAX; order.last().map_or(0, |l| l.index() + 1)];
            for (k, id) in order.iter().enumerate() {
                pos[id.index()] = k as u32;
            }
        }
        Pass { order, pos }
    }

    fn at(&self, id: Id) -> usize {
        match self.pos.get(id.index()) {
            Some(&k) => k as usize,
            None => self.order.binary_search(&id).expect("a node of the pass"),
        }
    }
}

impl Graph {
    /// `d f / d var` for variable number `var`.
    pub fn diff(&mut self, f: Id, var: u32) -> Id {
        let pass = Pass::new(self, &[f]);
        let mut memo = Vec::new();
        self.derivatives(&pass, var, &mut memo);
        memo[pass.at(f)]
    }

    /// The derivative of every node of `pass` with respect to `var`, into `memo` (by position).
    // Iterative over the reachable set in topological order: no recursion depth limit.
    fn derivatives(&mut self, pass: &Pass, var: u32, memo: &mut Vec<Id>) {
        let zero = self.zero();
        memo.clear();
        memo.resize(pass.order.len(), zero);
        for (k, &id) in pass.order.iter().enumerate() {
            let node = self.node(id);
            // A node none of whose operands depends on `var` has derivative zero: skip the
            // constructors, which would fold to the zero node without building any (see
            // `plain_operands`). A quotient's rule builds `(a / b) / b` before it folds: it
            // keeps its rule, so the graph's numbering, and the emitted code, stay the same.
            let constant = match node {
                Node::Const(_) => true,
                Node::Var(v) => v != var,
                Node::Div(..) => false,
                _ => {
                    Graph::operands(node).all(|o| memo[pass.at(o)] == zero)
                        && self.plain_operands(node)
                }
            };
            if !constant {
                memo[k] = self.diff_node(id, var, &|x| memo[pass.at(x)]);
            }
        }
    }

    /// True when no operand of `node` is a zero or non-finite constant: then, with every operand's
    /// derivative zero, the derivative rules fold to the zero node (with such a constant they
    /// may not: `0 * inf` is NaN).
    fn plain_operands(&self, node: Node) -> bool {
        Graph::operands(node).all(|o| self.as_const(o).is_none_or(|c| c.is_finite() && c != 0.0))
    }

    fn diff_node(&mut self, id: Id, var: u32, d: &dyn Fn(Id) -> Id) -> Id {
        match self.node(id) {
            Node::Const(_) => self.zero(),
            Node::Var(v) => {
                if v == var {
                    self.one()
                } else {
                    self.zero()
                }
            }
            Node::Add(a, b) => self.add(d(a), d(b)),
            Node::Sub(a, b) => self.sub(d(a), d(b)),
            Node::Mul(a, b) => {
                let l = self.mul(d(a), b);
                let r = self.mul(a, d(b));
                self.add(l, r)
            }
            Node::Div(a, b) => {
                // (a'b - ab') / b^2 = a'/b - (a/b) b'/b
                let (da, db) = (d(a), d(b));
                let t1 = self.div(da, b);
                let q = self.div(id, b);
                let t2 = self.mul(q, db);
                self.sub(t1, t2)
            }
            Node::Neg(a) => self.neg(d(a)),
            Node::Powi(a, n) => {
                let da = d(a);
                if self.is_const(da, 0.0) {
                    return da;
                }
                let p = self.powi(a, n - 1);
                let k = self.constant(n as f64);
                let kp = self.mul(k, p);
                self.mul(kp, da)
            }
            Node::Unary(f, a) => {
                let da = d(a);
                if self.is_const(da, 0.0) {
                    return da;
                }
                let outer = self.unary_derivative(f, a, id);
                self.mul(outer, da)
            }
            Node::Binary(f, a, b) => {
                let (da, db) = (d(a), d(b));
                if self.is_const(da, 0.0) && self.is_const(db, 0.0) {
                    return da;
                }
                match f {
                    Binary::Atan2 => {
                        // d atan2(a, b) = (b da - a db) / (a^2 + b^2)
                        let a2 = self.powi(a, 2);
                        let b2 = self.powi(b, 2);
                        let r2 = self.add(a2, b2);
                        let num1 = self.mul(b, da);
                        let num2 = self.mul(a, db);
                        let num = self.sub(num1, num2);
                        self.div(num, r2)
                    }
                    // Piecewise: the derivative of the branch taken (a tie takes `a`).
                    Binary::Min | Binary::Max => {
                        let diff = self.sub(a, b);
                        let s = self.unary(Unary::Sign, diff);
                        let s = if f == Binary::Min { self.neg(s) } else { s };
                        // weight of a = (1 + s)/2 with s = sign(a - b) for max, = -sign for min,
                        // and 1/2 each at a tie.
                        let one = self.one();
                        let half = self.constant(0.5);
                        let wa0 = self.add(one, s);
                        let wa = self.mul(half, wa0);
                        let wb = self.sub(one, wa);
                        let ta = self.mul(wa, da);
                        let tb = self.mul(wb, db);
                        self.add(ta, tb)
                    }
                }
            }
        }
    }

    /// `f'(a)` for a unary function whose node `fa = f(a)` exists.
    fn unary_derivative(&mut self, f: Unary, a: Id, fa: Id) -> Id {
        match f {
            Unary::Sin => self.cos(a),
            Unary::Cos => {
                let s = self.sin(a);
                self.neg(s)
            }
            Unary::Tan => {
                // 1 + tan^2
                let t2 = self.powi(fa, 2);
                let one = self.one();
                self.add(one, t2)
            }
            Unary::Asin | Unary::Acos => {
                let a2 = self.powi(a, 2);
                let one = self.one();
                let r = self.sub(one, a2);
                let s = self.unary(Unary::Sqrt, r);
                let inv = self.div(one, s);
                if f == Unary::Asin { inv } else { self.neg(inv) }
            }
            Unary::Atan => {
                let a2 = self.powi(a, 2);
                let one = self.one();
                let r = self.add(one, a2);
                self.div(one, r)
            }
            Unary::Sqrt => {
                let half = self.constant(0.5);
                self.div(half, fa)
            }
            Unary::Exp => fa,
            Unary::Ln => {
                let one = self.one();
                self.div(one, a)
            }
            Unary::Abs => self.unary(Unary::Sign, a),
            // Zero almost everywhere; the jump is not differentiable (callers flag it).
            Unary::Sign => self.zero(),
            Unary::Tanh => {
                let t2 = self.powi(fa, 2);
                let one = self.one();
                self.sub(one, t2)
            }
        }
    }

    /// The Jacobian of `fs` with respect to the variables `vars`, as its structurally nonzero
    /// entries in row-major order. Work is shared across rows through one memo per variable.
    pub fn jacobian(&mut self, fs: &[Id], vars: &[u32]) -> Vec<Entry> {
        // One topological pass over everything the rows need, per variable.
        let pass = Pass::new(self, fs);
        let mut memo = Vec::new();
        let mut cols: Vec<Vec<Id>> = Vec::with_capacity(vars.len());
        for &v in vars {
            self.derivatives(&pass, v, &mut memo);
            cols.push(fs.iter().map(|&f| memo[pass.at(f)]).collect());
        }
        self.nonzero_entries(fs.len(), &cols)
    }
}

impl Graph {
    /// [`Graph::jacobian`] with the derivatives of some nodes given: `seeds` pairs a node with
    /// its derivative with respect to each of `vars`. The pass takes those as known and does not
    /// descend into them, so what they depend on is not differentiated again; the chain rule
    /// through everything else is the forward-mode one.
    pub fn jacobian_seeded(
        &mut self,
        fs: &[Id],
        vars: &[u32],
        seeds: &[(Id, Vec<Id>)],
    ) -> Vec<Entry> {
        // Each seeded node's seed number, by id.
        let mut cut: Vec<Option<usize>> = vec![None; self.len()];
        for (k, seed) in seeds.iter().enumerate() {
            cut[seed.0.index()] = Some(k);
        }
        // Reachable from `fs` without passing through a seeded node, in id (topological) order.
        let mut seen = vec![false; self.len()];
        let mut order: Vec<Id> = Vec::new();
        let mut stack: Vec<Id> = fs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            order.push(id);
            if cut[id.index()].is_none() {
                stack.extend(Graph::operands(self.node(id)));
            }
        }
        order.sort_unstable();
        let mut pos = vec![u32::MAX; self.len()];
        for (k, id) in order.iter().enumerate() {
            pos[id.index()] = k as u32;
        }
        let zero = self.zero();
        let mut memo = vec![zero; order.len()];
        let mut cols: Vec<Vec<Id>> = Vec::with_capacity(vars.len());
        for (c, &v) in vars.iter().enumerate() {
            for (k, &id) in order.iter().enumerate() {
                memo[k] = match cut[id.index()] {
                    Some(s) => seeds[s].1[c],
                    None => self.diff_node(id, v, &|x| memo[pos[x.index()] as usize]),
                };
            }
            cols.push(fs.iter().map(|f| memo[pos[f.index()] as usize]).collect());
        }
        self.nonzero_entries(fs.len(), &cols)
    }
}

impl Graph {
    /// The structurally nonzero entries of the Jacobian whose column `j` is `cols[j]` (one
    /// derivative per row), in row-major order.
    fn nonzero_entries(&self, rows: usize, cols: &[Vec<Id>]) -> Vec<Entry> {
        let mut out = Vec::new();
        for i in 0..rows {
            for (j, col) in cols.iter().enumerate() {
                if !self.is_const(col[i], 0.0) {
                    out.push((i, j, col[i]));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Tape;

    fn value(g: &Graph, f: Id, vars: &[f64]) -> f64 {
        let tape = Tape::compile(g, &[f]);
        let mut out = [0.0];
        tape.eval(vars, &mut out, &mut tape.workspace());
        out[0]
    }

    /// Central finite difference of order 4, the independent path for derivative checks.
    fn fd(g: &Graph, f: Id, vars: &[f64], k: usize) -> f64 {
        let h = 1e-3;
        let at = |s: f64| {
            let mut v = vars.to_vec();
            v[k] += s * h;
            value(g, f, &v)
        };
        (-at(2.0) + 8.0 * at(1.0) - 8.0 * at(-1.0) + at(-2.0)) / (12.0 * h)
    }

    #[test]
    fn derivatives_of_every_function_match_finite_differences() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let mut fs = Vec::new();
        for f in [
            Unary::Sin,
            Unary::Cos,
            Unary::Tan,
            Unary::Asin,
            Unary::Acos,
            Unary::Atan,
            Unary::Sqrt,
            Unary::Exp,
            Unary::Ln,
            Unary::Abs,
            Unary::Tanh,
        ] {
            let xy = g.mul(x, y);
            fs.push(g.unary(f, xy));
        }
        for f in [Binary::Atan2, Binary::Min, Binary::Max] {
            fs.push(g.binary(f, x, y));
        }
        let q = g.div(x, y);
        fs.push(q);
        fs.push(g.powi(q, -3));
        let vals = [0.3, 0.7];
        for &f in &fs {
            for k in 0..2 {
                let d = g.diff(f, k as u32);
                let exact = value(&g, d, &vals);
                let approx = fd(&g, f, &vals, k);
                assert!(
                    (exact - approx).abs() < 1e-8 * (1.0 + exact.abs()),
                    "{:?}: {exact} vs {approx}",
                    g.node(f)
                );
            }
        }
    }

    #[test]
    fn jacobian_lists_only_structural_nonzeros() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let f0 = g.sin(x);
        let f1 = g.mul(x, y);
        let jac = g.jacobian(&[f0, f1], &[0, 1]);
        let pattern: Vec<(usize, usize)> = jac.iter().map(|&(i, j, _)| (i, j)).collect();
        assert_eq!(pattern, vec![(0, 0), (1, 0), (1, 1)]);
    }
}
