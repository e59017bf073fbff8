//! Viscous damper on a joint coordinate: `-c q̇`.

use crate::expr::{Graph, Id};
use crate::mechanics::tree::{Motion, Tree};

/// Adds the damper on coordinate `c` (no effect on a driven coordinate).
pub fn apply(g: &mut Graph, tree: &mut Tree, c: usize, coefficient: Id) {
    let coord = &tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return;
    };
    let torque = g.mul(coefficient, coord.qd);
    tree.gen_force[index] = g.sub(tree.gen_force[index], torque);
}
