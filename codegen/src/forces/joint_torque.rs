//! A torque along a joint axis, acting on the child and reacting on the parent: an actuator,
//! or a free-form generalized force. In joint space it adds to the coordinate's generalized force.

use crate::expr::{Graph, Id};
use crate::mechanics::tree::{Motion, Tree};

/// Adds `value` to the generalized force of coordinate `c` (no effect on a driven coordinate).
pub fn apply(g: &mut Graph, tree: &mut Tree, c: usize, value: Id) {
    let Motion::Free { index } = tree.coords[c].motion else {
        return;
    };
    tree.gen_force[index] = g.add(tree.gen_force[index], value);
}
