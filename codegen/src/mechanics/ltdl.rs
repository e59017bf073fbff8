//! Featherstone's LTDL factorization of a tree's mass matrix, unrolled symbolically:
//! `M = Lᵀ D L` with `L` unit lower triangular and nonzero only where a column's coordinate is
//! an ancestor of the row's, so branches cause no fill-in (RBDA §6.5), and the solve `M x = b`
//! in the same sparsity. Coordinates must be numbered parents first.

use crate::expr::{Graph, Id};

/// A factorized mass matrix.
#[derive(Debug, Clone)]
pub struct Ltdl {
    /// The parent of each coordinate in the tree (`None` at a root).
    parent: Vec<Option<usize>>,
    /// `L` below the diagonal, `l[k][i]` for `i` an ancestor of `k` (zero elsewhere).
    l: Vec<Vec<Id>>,
    /// `1 / D`.
    inv_d: Vec<Id>,
}

impl Ltdl {
    /// Factorizes the symmetric `mass` (only entries between a coordinate and its ancestors
    /// are read). `None` if a parent is not numbered before its child.
    pub fn factor(g: &mut Graph, mass: &[Vec<Id>], parent: &[Option<usize>]) -> Option<Ltdl> {
        let n = mass.len();
        if parent
            .iter()
            .enumerate()
            .any(|(k, p)| p.is_some_and(|p| p >= k))
        {
            return None;
        }
        let mut h: Vec<Vec<Id>> = mass.to_vec();
        let mut inv_d = vec![g.zero(); n];
        for k in (0..n).rev() {
            let one = g.one();
            inv_d[k] = g.div(one, h[k][k]);
            let mut i = parent[k];
            while let Some(ii) = i {
                let a = g.mul(h[k][ii], inv_d[k]);
                let mut j = Some(ii);
                while let Some(jj) = j {
                    let p = g.mul(a, h[k][jj]);
                    h[ii][jj] = g.sub(h[ii][jj], p);
                    j = parent[jj];
                }
                h[k][ii] = a;
                i = parent[ii];
            }
        }
        Some(Ltdl {
            parent: parent.to_vec(),
            l: h,
            inv_d,
        })
    }

    /// `x = M⁻¹ b`.
    pub fn solve(&self, g: &mut Graph, b: &[Id]) -> Vec<Id> {
        let n = b.len();
        let mut x = b.to_vec();
        // Lᵀ y = b, leaves first.
        for i in (0..n).rev() {
            let mut j = self.parent[i];
            while let Some(jj) = j {
                let p = g.mul(self.l[i][jj], x[i]);
                x[jj] = g.sub(x[jj], p);
                j = self.parent[jj];
            }
        }
        for (xi, &d) in x.iter_mut().zip(&self.inv_d) {
            *xi = g.mul(*xi, d);
        }
        // L x = z, roots first.
        for i in 0..n {
            let mut j = self.parent[i];
            while let Some(jj) = j {
                let p = g.mul(self.l[i][jj], x[jj]);
                x[i] = g.sub(x[i], p);
                j = self.parent[jj];
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Tape;

    fn value(g: &Graph, ids: &[Id]) -> Vec<f64> {
        let tape = Tape::compile(g, ids);
        let mut out = vec![0.0; ids.len()];
        tape.eval(&[], &mut out, &mut tape.workspace());
        out
    }

    #[test]
    fn solves_a_branched_tree_matrix() {
        // Tree 0 → {1, 2}, 2 → 3: entries between 1 and 2 or 1 and 3 are zero.
        let parent = [None, Some(0), Some(0), Some(2)];
        let m = [
            [4.0, 1.0, 0.5, 0.25],
            [1.0, 3.0, 0.0, 0.0],
            [0.5, 0.0, 2.0, 0.3],
            [0.25, 0.0, 0.3, 1.5],
        ];
        let mut g = Graph::new();
        let mass: Vec<Vec<Id>> = m
            .iter()
            .map(|r| r.iter().map(|&v| g.constant(v)).collect())
            .collect();
        let f = Ltdl::factor(&mut g, &mass, &parent).unwrap();
        let b = [1.0, -2.0, 0.5, 3.0];
        let bi: Vec<Id> = b.iter().map(|&v| g.constant(v)).collect();
        let x = f.solve(&mut g, &bi);
        let x = value(&g, &x);
        for (r, row) in m.iter().enumerate() {
            let mx: f64 = row.iter().zip(&x).map(|(a, b)| a * b).sum();
            assert!((mx - b[r]).abs() < 1e-14, "row {r}: {mx} vs {}", b[r]);
        }
    }

    #[test]
    fn refuses_children_numbered_before_parents() {
        let mut g = Graph::new();
        let one = g.one();
        let mass = vec![vec![one; 2]; 2];
        assert!(Ltdl::factor(&mut g, &mass, &[Some(1), None]).is_none());
    }
}
