//! The articulated-body algorithm (Featherstone), unrolled symbolically: the explicit
//! accelerations of the free coordinates in O(n) operations. It emits the right-hand side.
//!
//! Why this rather than Kane's equations with an emitted LDLᵀ solve: for an n-link chain the
//! mass-matrix route costs O(n²) for M plus O(n³/6) for the factorization; the recursion costs
//! O(n). The benchmarks' 16-link chain needs about a third of the operations this way (see
//! `benches/` and the README for the measured counts).

use super::spatial::{Inertia6, Sv, rigid_bias_force, set_entry, sv_entry};
use super::tree::Tree;
use crate::expr::{Graph, Id};

/// The accelerations of the free coordinates, in free-coordinate order, and the spatial
/// acceleration of every link in its own axes.
// Link `i` indexes several per-link arrays at once; an index loop reads best.
#[allow(clippy::needless_range_loop)]
pub fn aba(g: &mut Graph, tree: &Tree) -> (Vec<Id>, Vec<Sv>) {
    let n = tree.links.len();
    let kin = tree.kinematics(g);

    // Articulated inertias and bias forces, initialised with each link's own.
    let mut ia: Vec<Inertia6> = (0..n).map(|i| tree.inertia(g, i)).collect();
    let mut pa: Vec<Sv> = (0..n)
        .map(|i| {
            let p = match &tree.links[i].body {
                Some(b) => rigid_bias_force(g, b.mass, b.com, &b.inertia, kin.vel[i]),
                None => Sv::zero(g),
            };
            Sv::sub(g, p, tree.wrench[i])
        })
        .collect();

    // Inward pass.
    struct Joint {
        u_vec: Sv,
        inv_d: Id,
        u: Id,
    }
    let mut joints: Vec<Option<Joint>> = (0..n).map(|_| None).collect();
    for i in (0..n).rev() {
        let (ia_child, pa_child) = match tree.free_index(i) {
            Some(f) => {
                let s = kin.axis[i];
                let u_vec = ia[i].apply(g, s);
                let d = Sv::dot(g, s, u_vec);
                let one = g.one();
                let inv_d = g.div(one, d);
                let sp = Sv::dot(g, s, pa[i]);
                let u = g.sub(tree.gen_force[f], sp);
                let ia_c = ia[i].minus_outer(g, u_vec, inv_d);
                let iac = ia_c.apply(g, kin.bias[i]);
                let ud = g.mul(u, inv_d);
                let uu = Sv::scale(g, ud, u_vec);
                let pa_c = Sv::add(g, pa[i], iac);
                let mut pa_c = Sv::add(g, pa_c, uu);
                let mut ia_c = ia_c;
                if let Some((k, sign)) = axis_entry(g, s) {
                    // Along a coordinate axis `s = ±e_k`: the projected inertia has `Ia_c s =
                    // U - U (sᵀU)/D = 0`, so its row and column `k` vanish, and `sᵀ pa_c = sᵀ pa +
                    // (sᵀU) u/D = τ`. Exact zeros and `±τ` where the recursion would round to
                    // them: the entries and everything they feed drop out of the graph.
                    ia_c.clear_axis(g, k);
                    set_entry(&mut pa_c, k, sign_of(g, sign, tree.gen_force[f]));
                }
                joints[i] = Some(Joint { u_vec, inv_d, u });
                (ia_c, pa_c)
            }
            None => {
                // Fixed, prescribed or locked: the link moves with its parent plus a known
                // relative acceleration carried in `bias`.
                let iac = ia[i].apply(g, kin.bias[i]);
                (ia[i], Sv::add(g, pa[i], iac))
            }
        };
        if let Some(p) = tree.links[i].parent {
            let x = kin.xform[i];
            let ip = x.inertia_to_parent(g, &ia_child);
            ia[p] = Inertia6::add(g, &ia[p], &ip);
            let fp = x.force_to_parent(g, pa_child);
            pa[p] = Sv::add(g, pa[p], fp);
        }
    }

    // Outward pass.
    let mut qdd = vec![g.zero(); tree.n_free()];
    let mut acc: Vec<Sv> = Vec::with_capacity(n);
    let a0 = tree.base_acceleration(g);
    for i in 0..n {
        let ap = match tree.links[i].parent {
            Some(p) => acc[p],
            None => a0,
        };
        let carried = kin.xform[i].motion(g, ap);
        let a = Sv::add(g, carried, kin.bias[i]);
        let a = match (&joints[i], tree.free_index(i)) {
            (Some(j), Some(f)) => {
                let ua = Sv::dot(g, j.u_vec, a);
                let num = g.sub(j.u, ua);
                let q = g.mul(num, j.inv_d);
                qdd[f] = q;
                let sq = Sv::scale(g, q, kin.axis[i]);
                Sv::add(g, a, sq)
            }
            _ => a,
        };
        acc.push(a);
    }
    (qdd, acc)
}

/// The entry `k` (0–5, angular first) and sign of a joint axis `s = ±e_k` (a coordinate axis,
/// as constants); `None` for any other axis.
fn axis_entry(g: &Graph, s: Sv) -> Option<(usize, f64)> {
    let mut found = None;
    for k in 0..6 {
        match g.as_const(sv_entry(s, k))? {
            0.0 => {}
            v @ (1.0 | -1.0) if found.is_none() => found = Some((k, v)),
            _ => return None,
        }
    }
    found
}

/// `x` for `sign = 1`, `-x` for `sign = -1`.
fn sign_of(g: &mut Graph, sign: f64, x: Id) -> Id {
    if sign < 0.0 { g.neg(x) } else { x }
}
