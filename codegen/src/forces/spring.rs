//! Torsional spring on a joint coordinate: `-k (q - rest)`, energy `½ k (q - rest)²`.

use crate::expr::{Graph, Id};
use crate::mechanics::tree::{Motion, Tree};

/// Adds the spring on coordinate `c` and returns its potential energy (zero when the
/// coordinate is not free: a driven joint absorbs the spring torque).
pub fn apply(g: &mut Graph, tree: &mut Tree, c: usize, k: Id, rest: Id) -> Id {
    let coord = &tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return g.zero();
    };
    let stretch = g.sub(coord.q, rest);
    let torque = g.mul(k, stretch);
    tree.gen_force[index] = g.sub(tree.gen_force[index], torque);
    let s2 = g.powi(stretch, 2);
    let ks2 = g.mul(k, s2);
    let half = g.constant(0.5);
    g.mul(half, ks2)
}
