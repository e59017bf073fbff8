//! The loop stage of the analytical Jacobians of a long chain: instead of `M⁻¹` unrolled into
//! the graph and applied to every column (`n³` nodes: 8.9 million at 100 links, 146 MB of
//! Rust), the graph computes the mass matrix's lower triangle and the right-hand sides
//! `dQ/dx − ∂τ/∂q · ∂q/∂x − ∂τ/∂q̇ · ∂q̇/∂x` (`n²` entries), and a dense `L D Lᵀ` loop
//! ([`ldlt_solve`]) solves them at run time. The free accelerations' Jacobian rows are then
//! placeholder variables standing for the solution's entries.
//!
//! The route takes the stage for models of at least [`LOOP_STAGE_FREE`] free coordinates
//! ([`JacobianSolve::Auto`]), when every Jacobian entry either is one placeholder or does not
//! read any (so the emitted code scatters the solution and computes the rest straight-line);
//! otherwise it keeps the straight-line `M⁻¹`.

use crate::expr::{Entry, Graph, Id, Node};
pub use crate::ldlt_solve::ldlt_solve;

/// The free coordinates from which [`JacobianSolve::Auto`] takes the loop stage: below it the
/// straight-line inverse compiles fast enough and runs faster (measured on the benchmark chain;
/// see the module doc).
pub const LOOP_STAGE_FREE: usize = 24;

/// Whether the analytical Jacobians solve `M⁻¹` straight-line or in a loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JacobianSolve {
    /// The loop stage from [`LOOP_STAGE_FREE`] free coordinates on. The default.
    #[default]
    Auto,
    /// Always straight-line.
    StraightLine,
    /// The loop stage wherever the route allows it.
    Loop,
}

impl JacobianSolve {
    /// Whether a model of `free` free coordinates takes the loop stage.
    pub fn loops(self, free: usize) -> bool {
        match self {
            JacobianSolve::Auto => free >= LOOP_STAGE_FREE,
            JacobianSolve::StraightLine => false,
            JacobianSolve::Loop => true,
        }
    }
}

/// What the loop stage computes: `M⁻¹ R` for `R` the `free × columns` right-hand sides.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveStage {
    /// Free coordinates (rows of `M` and `R`).
    pub free: usize,
    /// Columns of `R`: the states, then the inputs.
    pub columns: usize,
    /// Variable number of the solution's entry `(0, 0)`; entry `(k, c)` is variable
    /// `base + k * columns + c`.
    pub base: u32,
    /// `M`'s lower triangle, row by row (`free (free + 1) / 2` entries).
    pub mass: Vec<Id>,
    /// `R`, row-major.
    pub rhs: Vec<Id>,
}

impl SolveStage {
    /// The solution's entry a variable stands for, as its index into the row-major solution.
    pub fn entry_of(&self, v: u32) -> Option<usize> {
        let k = v.checked_sub(self.base)? as usize;
        (k < self.free * self.columns).then_some(k)
    }

    /// The placeholder an entry's expression is (`None` for an ordinary expression).
    pub fn placeholder(&self, g: &Graph, e: Id) -> Option<usize> {
        match g.node(e) {
            Node::Var(v) => self.entry_of(v),
            _ => None,
        }
    }

    /// Whether every entry of `entries` is a placeholder or reads none.
    pub fn separates(&self, g: &Graph, entries: &[Entry]) -> bool {
        entries.iter().all(|&(_, _, e)| {
            self.placeholder(g, e).is_some()
                || g.reachable(&[e]).iter().all(|&id| match g.node(id) {
                    Node::Var(v) => self.entry_of(v).is_none(),
                    _ => true,
                })
        })
    }

    /// The graph roots the stage reads: `M`'s lower triangle, then `R`.
    pub fn roots(&self) -> Vec<Id> {
        self.mass.iter().chain(&self.rhs).copied().collect()
    }

    /// `M⁻¹ R` from the values of [`SolveStage::roots`] (in that order), row-major.
    pub fn solve(&self, values: &[f64]) -> Vec<f64> {
        let n = self.free;
        let mut m = vec![0.0; n * n];
        let mut at = 0;
        for i in 0..n {
            for j in 0..=i {
                m[i * n + j] = values[at];
                at += 1;
            }
        }
        let mut b = values[at..].to_vec();
        ldlt_solve(n, &mut m, self.columns, &mut b);
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_loop_solve_inverts_a_symmetric_positive_definite_matrix() {
        // M = A Aᵀ + I for a fixed A; check M (M⁻¹ B) = B
        let n = 5;
        let a: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7 + 3) % 11) as f64 / 5.0 - 1.0)
            .collect();
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                m[i * n + j] = (0..n).map(|q| a[i * n + q] * a[j * n + q]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let k = 3;
        let b: Vec<f64> = (0..n * k).map(|q| (q as f64).sin()).collect();
        let mut lower = m.clone();
        for i in 0..n {
            for j in i + 1..n {
                lower[i * n + j] = f64::NAN; // not read
            }
        }
        let mut x = b.clone();
        ldlt_solve(n, &mut lower, k, &mut x);
        for i in 0..n {
            for c in 0..k {
                let mx: f64 = (0..n).map(|q| m[i * n + q] * x[q * k + c]).sum();
                assert!(
                    (mx - b[i * k + c]).abs() < 1e-12,
                    "({i}, {c}): {mx} vs {}",
                    b[i * k + c]
                );
            }
        }
    }
}
