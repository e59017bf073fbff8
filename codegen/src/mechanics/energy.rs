//! Kinetic and gravitational potential energy of the tree (spring energy comes from the force
//! elements), for conservation checks.

use super::spatial::{M3, Sv, V3, m_mul, m_transpose, m_vec, v_add, v_dot};
use crate::expr::{Graph, Id};

use super::tree::Tree;

/// Absolute pose of every link: rotation (link axes in base coordinates) and origin position.
pub fn poses(g: &mut Graph, tree: &Tree) -> Vec<(M3, V3)> {
    let mut out: Vec<(M3, V3)> = Vec::with_capacity(tree.links.len());
    for i in 0..tree.links.len() {
        let x = tree.xform(g, i);
        let c_rel = m_transpose(&x.e);
        let pose = match tree.links[i].parent {
            Some(p) => {
                let (cp, pp) = out[p];
                let off = m_vec(g, &cp, x.r);
                (m_mul(g, &cp, &c_rel), v_add(g, pp, off))
            }
            None => (c_rel, x.r),
        };
        out.push(pose);
    }
    out
}

/// Kinetic energy `Σ ½ vᵀ I v` relative to the base frame.
pub fn kinetic(g: &mut Graph, tree: &Tree) -> Id {
    let kin = tree.kinematics(g);
    let mut terms = Vec::new();
    for i in 0..tree.links.len() {
        if tree.links[i].body.is_none() {
            continue;
        }
        let inertia = tree.inertia(g, i);
        let h = inertia.apply(g, kin.vel[i]);
        terms.push(Sv::dot(g, kin.vel[i], h));
    }
    let s = g.sum(&terms);
    let half = g.constant(0.5);
    g.mul(half, s)
}

/// Gravitational potential energy `-Σ m g · r_com`.
pub fn gravitational(g: &mut Graph, tree: &Tree) -> Id {
    let poses = poses(g, tree);
    let mut terms = Vec::new();
    for (i, link) in tree.links.iter().enumerate() {
        let Some(b) = &link.body else { continue };
        let (c, p) = poses[i];
        let off = m_vec(g, &c, b.com);
        let r = v_add(g, p, off);
        let gr = v_dot(g, tree.gravity, r);
        let mgr = g.mul(b.mass, gr);
        terms.push(g.neg(mgr));
    }
    g.sum(&terms)
}
