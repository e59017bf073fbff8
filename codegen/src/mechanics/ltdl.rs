//! Featherstone's LTDL factorization of a tree's mass matrix, unrolled symbolically:
//! `M = Lᵀ D L` with `L` unit lower triangular and nonzero only where a column's coordinate is
//! an ancestor of the row's, so branches cause no fill-in (RBDA §6.5), and the symmetric
//! `M⁻¹` from it. Coordinates must be numbered parents first.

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

    /// `M⁻¹ b` by the two triangular solves and the diagonal (leaves first through `Lᵀ`, roots
    /// first through `L`), which is more accurate than multiplying `b` by [`Ltdl::inverse`].
    pub fn solve(&self, g: &mut Graph, b: &[Id]) -> Vec<Id> {
        let n = self.inv_d.len();
        let mut z = b.to_vec();
        for k in (0..n).rev() {
            let mut i = self.parent[k];
            while let Some(ii) = i {
                let p = g.mul(self.l[k][ii], z[k]);
                z[ii] = g.sub(z[ii], p);
                i = self.parent[ii];
            }
        }
        let mut x: Vec<Id> = z
            .iter()
            .zip(&self.inv_d)
            .map(|(&v, &d)| g.mul(v, d))
            .collect();
        for k in 0..n {
            let mut i = self.parent[k];
            while let Some(ii) = i {
                let p = g.mul(self.l[k][ii], x[ii]);
                x[k] = g.sub(x[k], p);
                i = self.parent[ii];
            }
        }
        x
    }

    /// `M⁻¹`, symmetric, as `V D⁻¹ Vᵀ` with `V = L⁻¹`: column `b` of `Vᵀ = L⁻ᵀ` is nonzero
    /// only on `b` and its ancestors, so entry `(a, b)` sums over their common ancestors.
    pub fn inverse(&self, g: &mut Graph) -> Vec<Vec<Id>> {
        let n = self.inv_d.len();
        let zero = g.zero();
        // vt[b] = L⁻ᵀ e_b, by the leaves-first pass from b up.
        let mut vt: Vec<Vec<Id>> = Vec::with_capacity(n);
        for b in 0..n {
            let mut y = vec![zero; n];
            y[b] = g.one();
            let mut i = Some(b);
            while let Some(ii) = i {
                let mut j = self.parent[ii];
                while let Some(jj) = j {
                    let p = g.mul(self.l[ii][jj], y[ii]);
                    y[jj] = g.sub(y[jj], p);
                    j = self.parent[jj];
                }
                i = self.parent[ii];
            }
            vt.push(y);
        }
        let scaled: Vec<Vec<Id>> = vt
            .iter()
            .map(|y| {
                y.iter()
                    .zip(&self.inv_d)
                    .map(|(&v, &d)| g.mul(v, d))
                    .collect()
            })
            .collect();
        let mut inv = vec![vec![zero; n]; n];
        for a in 0..n {
            for b in a..n {
                let pairs: Vec<(Id, Id)> = (0..n).map(|k| (vt[a][k], scaled[b][k])).collect();
                let v = g.dot(&pairs);
                inv[a][b] = v;
                inv[b][a] = v;
            }
        }
        inv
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
    fn inverts_a_branched_tree_matrix() {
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
        let inv = f.inverse(&mut g);
        let inv = value(&g, &inv.concat());
        for (r, row) in m.iter().enumerate() {
            for c in 0..4 {
                let mx: f64 = (0..4).map(|k| row[k] * inv[k * 4 + c]).sum();
                let want = if r == c { 1.0 } else { 0.0 };
                assert!((mx - want).abs() < 1e-14, "(M M⁻¹)[{r}][{c}] = {mx}");
            }
        }
    }

    #[test]
    fn solves_a_branched_tree_system() {
        let parent = [None, Some(0), Some(0), Some(2)];
        let m = [
            [4.0, 1.0, 0.5, 0.25],
            [1.0, 3.0, 0.0, 0.0],
            [0.5, 0.0, 2.0, 0.3],
            [0.25, 0.0, 0.3, 1.5],
        ];
        let want = [0.3, -1.2, 0.7, 2.0];
        let b: Vec<f64> = m
            .iter()
            .map(|r| r.iter().zip(&want).map(|(a, x)| a * x).sum())
            .collect();
        let mut g = Graph::new();
        let mass: Vec<Vec<Id>> = m
            .iter()
            .map(|r| r.iter().map(|&v| g.constant(v)).collect())
            .collect();
        let rhs: Vec<Id> = b.iter().map(|&v| g.constant(v)).collect();
        let x = Ltdl::factor(&mut g, &mass, &parent)
            .unwrap()
            .solve(&mut g, &rhs);
        for (got, want) in value(&g, &x).iter().zip(want) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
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
