//! Dahl solid friction (Dahl 1976) on a joint: the friction torque `T` is an auxiliary state,
//! `dT/dt = σ (1 - (T/T_c) sgn q̇)^n q̇`, and acts as `-T` on the coordinate. From rest its
//! small-motion limit is the spring `T = σ q` (the balloon report's `T_fA = J_A θ_P1`), which
//! the spec's linear form lowers to [`super::spring`] instead.

use crate::expr::{Graph, Id, Unary};
use crate::mechanics::tree::{Motion, Tree};

/// Adds `-torque` on coordinate `c` and returns `dT/dt` (zero for a driven coordinate).
pub fn apply(
    g: &mut Graph,
    tree: &mut Tree,
    c: usize,
    torque: Id,
    sigma: Id,
    breakaway: Id,
    exponent: Id,
) -> Id {
    let coord = &tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return g.zero();
    };
    let qd = coord.qd;
    tree.gen_force[index] = g.sub(tree.gen_force[index], torque);
    let s = g.unary(Unary::Sign, qd);
    let ratio = g.div(torque, breakaway);
    let rs = g.mul(ratio, s);
    let one = g.one();
    let base = g.sub(one, rs);
    let shape = g.pow(base, exponent);
    let k = g.mul(sigma, shape);
    g.mul(k, qd)
}
