//! A torque along a joint axis, acting on the child and reacting on the parent: an actuator,
//! or a free-form generalized force. In joint space it adds to the coordinate's generalized force.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::{Graph, Id};
use crate::mechanics::tree::{Motion, Tree};

/// Adds `value` to the generalized force of coordinate `c` (no effect on a driven coordinate).
pub fn apply(g: &mut Graph, tree: &mut Tree, c: usize, value: Id) {
    let Motion::Free { index } = tree.coords[c].motion else {
        return;
    };
    tree.gen_force[index] = g.add(tree.gen_force[index], value);
}

/// Lowers an actuator or generalized force on `coordinate` (at `path`): `value` and the name of
/// its field (`torque`, `value`).
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    (value, field): (&Scalar, &str),
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let v = cx.scalar(value, &format!("{path}.{field}"))?;
    apply(&mut cx.scope.graph, &mut cx.tree, c, v);
    Ok(())
}
