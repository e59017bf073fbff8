//! Torsional spring on a joint coordinate: `-k (q - rest)`, energy `½ k (q - rest)²`.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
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

/// Lowers a spring on `coordinate` (at `path`).
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    stiffness: &Scalar,
    rest: &Scalar,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let k = cx.scalar(stiffness, &format!("{path}.stiffness"))?;
    let r = cx.scalar(rest, &format!("{path}.rest"))?;
    let e = apply(&mut cx.scope.graph, &mut cx.tree, c, k, r);
    cx.store(e);
    Ok(())
}
