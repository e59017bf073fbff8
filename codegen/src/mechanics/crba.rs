//! The composite-rigid-body algorithm, unrolled symbolically: the mass matrix `M(q)` of the
//! free coordinates.

use super::spatial::{Inertia6, Sv};
use super::tree::Tree;
use crate::expr::{Graph, Id};

/// The symmetric mass matrix, row-major, `n_free × n_free`.
// Link `i` indexes several per-link arrays at once; an index loop reads best.
#[allow(clippy::needless_range_loop)]
pub fn mass_matrix(g: &mut Graph, tree: &Tree) -> Vec<Vec<Id>> {
    let n = tree.links.len();
    let nf = tree.n_free();
    let xform: Vec<_> = (0..n).map(|i| tree.xform(g, i)).collect();
    let mut composite: Vec<Inertia6> = (0..n).map(|i| tree.inertia(g, i)).collect();
    for i in (0..n).rev() {
        if let Some(p) = tree.links[i].parent {
            let ip = xform[i].inertia_to_parent(g, &composite[i]);
            composite[p] = Inertia6::add(g, &composite[p], &ip);
        }
    }
    let mut m = vec![vec![g.zero(); nf]; nf];
    for i in 0..n {
        let Some(fi) = tree.free_index(i) else {
            continue;
        };
        let axis = |g: &mut Graph, j: usize| Sv {
            ang: tree.links[j].axis.map(|a| g.constant(a)),
            lin: [g.zero(); 3],
        };
        let s = axis(g, i);
        let mut f = composite[i].apply(g, s);
        m[fi][fi] = Sv::dot(g, s, f);
        let mut j = i;
        while let Some(p) = tree.links[j].parent {
            f = xform[j].force_to_parent(g, f);
            j = p;
            if let Some(fj) = tree.free_index(j) {
                let sj = axis(g, j);
                let v = Sv::dot(g, sj, f);
                m[fi][fj] = v;
                m[fj][fi] = v;
            }
        }
    }
    m
}
