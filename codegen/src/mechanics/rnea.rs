//! Recursive Newton–Euler inverse dynamics, unrolled symbolically: the joint forces that
//! produce given free accelerations. With zero accelerations it gives the velocity, gravity,
//! base-motion and load terms, from which [`forcing`] forms the right side of `M q̈ = f`.

use super::spatial::Sv;
use super::tree::Tree;
use crate::expr::{Graph, Id};

/// Joint forces `τ = M(q) q̈ + bias(q, q̇, t)` needed for the free accelerations `qdd`.
pub fn inverse_dynamics(g: &mut Graph, tree: &Tree, qdd: &[Id]) -> Vec<Id> {
    let n = tree.links.len();
    let kin = tree.kinematics(g);
    let a0 = tree.base_acceleration(g);
    let mut force: Vec<Sv> = Vec::with_capacity(n);
    let mut acc: Vec<Sv> = Vec::with_capacity(n);
    for i in 0..n {
        let ap = match tree.links[i].parent {
            Some(p) => acc[p],
            None => a0,
        };
        let carried = kin.xform[i].motion(g, ap);
        let mut a = Sv::add(g, carried, kin.bias[i]);
        if let Some(f) = tree.free_index(i) {
            let sq = Sv::scale(g, qdd[f], kin.axis[i]);
            a = Sv::add(g, a, sq);
        }
        let inertia = tree.inertia(g, i);
        let ia = inertia.apply(g, a);
        let h = inertia.apply(g, kin.vel[i]);
        let vh = Sv::cross_force(g, kin.vel[i], h);
        let f = Sv::add(g, ia, vh);
        force.push(Sv::sub(g, f, tree.wrench[i]));
        acc.push(a);
    }
    let mut tau = vec![g.zero(); tree.n_free()];
    for i in (0..n).rev() {
        if let Some(f) = tree.free_index(i) {
            tau[f] = Sv::dot(g, kin.axis[i], force[i]);
        }
        if let Some(p) = tree.links[i].parent {
            let fp = kin.xform[i].force_to_parent(g, force[i]);
            force[p] = Sv::add(g, force[p], fp);
        }
    }
    tau
}

/// The generalized forcing `f(q, q̇, u, t)` of `M(q) q̈ = f`: applied generalized forces minus
/// the inverse dynamics at zero free acceleration.
pub fn forcing(g: &mut Graph, tree: &Tree) -> Vec<Id> {
    let zero = vec![g.zero(); tree.n_free()];
    let bias = inverse_dynamics(g, tree, &zero);
    bias.iter()
        .zip(&tree.gen_force)
        .map(|(&b, &q)| g.sub(q, b))
        .collect()
}
