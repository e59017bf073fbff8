//! Viscous damper on a joint coordinate: `-c q̇`.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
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

/// Lowers a damper on `coordinate` (at `path`).
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    coefficient: &Scalar,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let k = cx.scalar(coefficient, &format!("{path}.coefficient"))?;
    apply(&mut cx.scope.graph, &mut cx.tree, c, k);
    Ok(())
}
