//! The schedule of a set of roots, shared by every printer (Rust, Markdown, LaTeX): which
//! nodes become temporaries (shared ones, and those nested deeper than an inlining depth), and
//! each temporary's and root's expression as a [`Term`] tree over constants, variables and
//! earlier temporaries, with its signs folded (`expr::signs`). A printer only writes a
//! scheduled term in its syntax.

use super::count::OpCount;
use super::graph::{Binary, Graph, Id, Node, Unary};
use super::signs::fold_signs;

/// Inline nesting beyond this depth becomes a temporary, to keep lines and formulas short
/// enough to read (every printer uses it).
pub const MAX_INLINE_DEPTH: usize = 6;

/// A scheduled expression: a tree whose leaves are numbers, variables and temporaries.
#[derive(Debug, Clone, PartialEq)]
pub enum Term {
    /// A number.
    Num(f64),
    /// Variable `v` of the graph.
    Var(u32),
    /// Temporary `k` of the schedule.
    Temp(usize),
    /// `a + b`
    Add(Box<Term>, Box<Term>),
    /// `a - b`
    Sub(Box<Term>, Box<Term>),
    /// `a * b`
    Mul(Box<Term>, Box<Term>),
    /// `a / b`
    Div(Box<Term>, Box<Term>),
    /// `-a`
    Neg(Box<Term>),
    /// `a^n`
    Powi(Box<Term>, i32),
    /// `f(a)`
    Unary(Unary, Box<Term>),
    /// `f(a, b)`
    Binary(Binary, Box<Term>, Box<Term>),
}

impl Term {
    /// The operands, in order.
    pub fn operands(&self) -> Vec<&Term> {
        match self {
            Term::Num(_) | Term::Var(_) | Term::Temp(_) => vec![],
            Term::Neg(a) | Term::Powi(a, _) | Term::Unary(_, a) => vec![a],
            Term::Add(a, b)
            | Term::Sub(a, b)
            | Term::Mul(a, b)
            | Term::Div(a, b)
            | Term::Binary(_, a, b) => vec![a, b],
        }
    }

    /// A product with a number factor: the number and the position of the other operand.
    pub fn scaled(&self) -> Option<(f64, usize)> {
        match self {
            Term::Mul(_, b) if matches!(**b, Term::Num(_)) => match **b {
                Term::Num(k) => Some((k, 0)),
                _ => None,
            },
            Term::Mul(a, _) => match **a {
                Term::Num(k) => Some((k, 1)),
                _ => None,
            },
            _ => None,
        }
    }

    /// Adds the operations of the term to `c` (a negative number is a literal, not a negation).
    pub fn count(&self, c: &mut OpCount) {
        match *self {
            Term::Num(_) | Term::Var(_) | Term::Temp(_) => {}
            Term::Add(..) | Term::Sub(..) => c.add += 1,
            Term::Mul(..) => c.mul += 1,
            Term::Div(..) => c.div += 1,
            Term::Neg(_) => c.neg += 1,
            Term::Powi(_, n) => c.powi(n),
            Term::Unary(..) | Term::Binary(..) => c.call += 1,
        }
        for o in self.operands() {
            o.count(c);
        }
    }

    /// Adds the variables the term reads to `out` (`out[v]` set for variable `v`).
    pub fn mark_vars(&self, out: &mut Vec<bool>) {
        if let Term::Var(v) = *self {
            let v = v as usize;
            if out.len() <= v {
                out.resize(v + 1, false);
            }
            out[v] = true;
        }
        for o in self.operands() {
            o.mark_vars(out);
        }
    }
}

/// The computation of a set of roots: temporaries in evaluation order (later ones refer to
/// earlier ones) and one term per root.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Temporary `k`'s expression.
    pub temps: Vec<Term>,
    /// The value of each root.
    pub values: Vec<Term>,
}

impl Schedule {
    /// Schedules `roots`: a node used more than once, or nested deeper than `max_depth` inline,
    /// becomes a temporary.
    pub fn new(graph: &Graph, roots: &[Id], max_depth: usize) -> Schedule {
        Schedule::with_temps(graph, roots, &temporaries(graph, roots, max_depth))
    }

    /// The operations the printed code performs.
    pub fn ops(&self) -> OpCount {
        let mut c = OpCount::default();
        for t in self.temps.iter().chain(&self.values) {
            t.count(&mut c);
        }
        c
    }

    /// Schedules `roots` with the temporaries `temps` (in evaluation order, as
    /// [`temporaries`] gives them).
    pub fn with_temps(graph: &Graph, roots: &[Id], temps: &[Id]) -> Schedule {
        let mut slot: Vec<Option<Term>> = vec![None; graph.len()];
        let mut temp_of: Vec<Option<usize>> = vec![None; graph.len()];
        for (k, t) in temps.iter().enumerate() {
            temp_of[t.index()] = Some(k);
        }
        let mut defs = vec![Term::Num(0.0); temps.len()];
        for id in graph.reachable(roots) {
            // An inline operation is used once: its term moves into its user.
            let mut take = |x: Id| {
                let s = &mut slot[x.index()];
                match s {
                    Some(Term::Num(_) | Term::Var(_) | Term::Temp(_)) => s.clone(),
                    _ => s.take(),
                }
                .expect("operands come first")
            };
            let b = |t: Term| Box::new(t);
            let term = match graph.node(id) {
                Node::Const(bits) => Term::Num(f64::from_bits(bits)),
                Node::Var(v) => Term::Var(v),
                Node::Add(a, c) => Term::Add(b(take(a)), b(take(c))),
                Node::Sub(a, c) => Term::Sub(b(take(a)), b(take(c))),
                Node::Mul(a, c) => Term::Mul(b(take(a)), b(take(c))),
                Node::Div(a, c) => Term::Div(b(take(a)), b(take(c))),
                Node::Neg(a) => Term::Neg(b(take(a))),
                Node::Powi(a, n) => Term::Powi(b(take(a)), n),
                Node::Unary(f, a) => Term::Unary(f, b(take(a))),
                Node::Binary(f, a, c) => Term::Binary(f, b(take(a)), b(take(c))),
            };
            slot[id.index()] = Some(match temp_of[id.index()] {
                Some(k) => {
                    defs[k] = fold_signs(term);
                    Term::Temp(k)
                }
                None => term,
            });
        }
        let values = roots
            .iter()
            .map(|r| fold_signs(slot[r.index()].clone().expect("roots are reachable")))
            .collect();
        Schedule {
            temps: defs,
            values,
        }
    }
}

/// How many times each node of `graph` is used by the nodes reachable from `roots` (a root
/// counts as one use).
pub fn use_counts(graph: &Graph, order: &[Id], roots: &[Id]) -> Vec<usize> {
    let mut uses = vec![0usize; graph.len()];
    for &id in order {
        for o in Graph::operands(graph.node(id)) {
            uses[o.index()] += 1;
        }
    }
    for r in roots {
        uses[r.index()] += 1;
    }
    uses
}

/// The nodes of `roots` that become temporaries, in evaluation order: every operation used more
/// than once, and every one whose inline nesting would exceed `max_depth`.
pub fn temporaries(graph: &Graph, roots: &[Id], max_depth: usize) -> Vec<Id> {
    let order = graph.reachable(roots);
    let uses = use_counts(graph, &order, roots);
    let mut depth = vec![0usize; graph.len()];
    let mut temps = Vec::new();
    for id in order {
        let node = graph.node(id);
        if matches!(node, Node::Const(_) | Node::Var(_)) {
            continue;
        }
        let d = 1 + Graph::operands(node)
            .map(|o| depth[o.index()])
            .max()
            .unwrap_or(0);
        if uses[id.index()] > 1 || d > max_depth {
            temps.push(id);
        } else {
            depth[id.index()] = d;
        }
    }
    temps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_nodes_become_temporaries_and_the_rest_is_inline() {
        let mut g = Graph::new();
        let (x, y) = (g.var(1), g.var(2));
        let s = g.sin(x);
        let p = g.mul(s, y);
        let r = g.add(p, s);
        let sch = Schedule::new(&g, &[r], 6);
        assert_eq!(sch.temps, [Term::Unary(Unary::Sin, Box::new(Term::Var(1)))]);
        // the sum and the product are inline, the sine named
        let text = format!("{:?}", sch.values);
        assert_eq!(text.matches("Temp(0)").count(), 2, "{text}");
        assert!(text.starts_with("[Add(") && text.contains("Mul("), "{text}");
    }

    #[test]
    fn deep_nesting_is_cut_into_temporaries() {
        let mut g = Graph::new();
        let mut e = g.var(1);
        for _ in 0..10 {
            e = g.sin(e);
        }
        assert_eq!(temporaries(&g, &[e], 3).len(), 2);
        assert!(temporaries(&g, &[e], 10).is_empty());
    }
}
