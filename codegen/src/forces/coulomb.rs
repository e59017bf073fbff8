//! Coulomb friction on a joint: `-C sgn(q̇)` (`sgn(0) = 0`), or `-C tanh(q̇/ε)` smoothed. In
//! joint space it reacts on the parent body as every joint torque does.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::{Graph, Id, Unary};
use crate::mechanics::tree::{Motion, Tree};

/// Adds the friction on coordinate `c` (no effect on a driven coordinate).
pub fn apply(g: &mut Graph, tree: &mut Tree, c: usize, torque: Id, smoothing: Option<Id>) {
    let coord = &tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return;
    };
    let law = match smoothing {
        Some(eps) => {
            let r = g.div(coord.qd, eps);
            g.unary(Unary::Tanh, r)
        }
        None => g.unary(Unary::Sign, coord.qd),
    };
    let f = g.mul(torque, law);
    tree.gen_force[index] = g.sub(tree.gen_force[index], f);
}

/// Lowers a Coulomb friction on `coordinate` (at `path`); the exact sign law is listed as
/// non-smooth.
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    torque: &Scalar,
    smoothing: Option<&Scalar>,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let k = cx.scalar(torque, &format!("{path}.torque"))?;
    let eps = match smoothing {
        Some(e) => Some(cx.scalar(e, &format!("{path}.smoothing"))?),
        None => {
            cx.nonsmooth.push(format!(
                "Coulomb friction on `{coordinate}` ({path}): sgn(q̇) at q̇ = 0"
            ));
            None
        }
    };
    apply(&mut cx.scope.graph, &mut cx.tree, c, k, eps);
    Ok(())
}
