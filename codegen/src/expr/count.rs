//! Operation counts of expression sets: what the generated code's doc comments and the
//! benchmarks report.

use std::fmt;

use super::graph::{Graph, Id, Node};

/// Arithmetic operations needed to evaluate a set of expressions once, shared
/// subexpressions counted once.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications (an integer power `x^n` counts as its multiplications).
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Calls of elementary functions (`sin`, `sqrt`, ...).
    pub call: usize,
}

impl OpCount {
    /// Counts the operations of `roots`.
    pub fn of(graph: &Graph, roots: &[Id]) -> OpCount {
        let mut c = OpCount::default();
        for id in graph.reachable(roots) {
            match graph.node(id) {
                Node::Const(_) | Node::Var(_) => {}
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(_) => c.neg += 1,
                Node::Powi(_, n) => c.powi(n),
                Node::Unary(..) | Node::Binary(..) => c.call += 1,
            }
        }
        c
    }

    /// Adds the operations of `x^n`: square-and-multiply; a negative power adds one division.
    pub fn powi(&mut self, n: i32) {
        let m = n.unsigned_abs();
        self.mul += (u32::BITS - m.leading_zeros() - 1 + m.count_ones() - 1) as usize;
        if n < 0 {
            self.div += 1;
        }
    }

    /// All operations together.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.call
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ops ({} add/sub, {} mul, {} div, {} neg, {} calls)",
            self.total(),
            self.add,
            self.mul,
            self.div,
            self.neg,
            self.call
        )
    }
}
