//! Exact stick–slip friction on a joint, the generated half of a hybrid element: the torque
//! `h − s·(F_k + (F_s − F_k)·exp(−(q̇/v_s)²)) − b q̇` with the internal inputs `s`
//! (`<coordinate>_slip`, the sliding direction, 0 while stuck) and `h`
//! (`<coordinate>_stick_torque`, the holding torque), and the output `<coordinate>_breakaway`
//! (`F_s`). The runtime's `StickSlip` adapter sets the inputs from each bearing's mode; the
//! right-hand side is affine in `h`, which is how it finds the torque that holds a stuck bearing.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::Unary;
use crate::layout::Signal;
use crate::mechanics::tree::Motion;

/// The element's internal inputs on `coordinate`, with the torque unit `torque`.
pub fn inputs(coordinate: &str, torque: &str) -> [Signal; 2] {
    [
        Signal {
            name: format!("{coordinate}_slip"),
            unit: String::new(),
            doc: format!(
                "stick–slip friction on `{coordinate}`: sliding direction (+1, -1; 0 stuck), set \
                 by the StickSlip adapter"
            ),
        },
        Signal {
            name: format!("{coordinate}_stick_torque"),
            unit: torque.to_string(),
            doc: format!(
                "stick–slip friction on `{coordinate}`: the torque holding it while stuck, set by \
                 the StickSlip adapter"
            ),
        },
    ]
}

/// The numbers of a stick–slip friction: static, kinetic and viscous torques and the optional
/// Stribeck velocity.
pub struct Law<'s> {
    /// Breakaway torque.
    pub static_torque: &'s Scalar,
    /// Kinetic torque.
    pub kinetic: &'s Scalar,
    /// Viscous coefficient.
    pub viscous: &'s Scalar,
    /// Stribeck velocity.
    pub stribeck_velocity: Option<&'s Scalar>,
}

/// Lowers a stick–slip friction on `coordinate` (at `path`).
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    law: Law<'_>,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let fs = cx.scalar(law.static_torque, &format!("{path}.static"))?;
    let fk = cx.scalar(law.kinetic, &format!("{path}.kinetic"))?;
    let b = cx.scalar(law.viscous, &format!("{path}.viscous"))?;
    let vs = match law.stribeck_velocity {
        Some(v) => Some(cx.scalar(v, &format!("{path}.stribeck_velocity"))?),
        None => None,
    };
    let [slip, hold] = inputs(coordinate, "").map(|s| cx.scope.get(&s.name));
    let (Some(slip), Some(hold)) = (slip, hold) else {
        return Err(CodegenError::field(
            format!("{path}.coordinate"),
            format!("the inputs of the stick–slip friction on `{coordinate}` are missing"),
        ));
    };
    let coord = &cx.tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return Ok(());
    };
    let qd = coord.qd;
    let g = &mut cx.scope.graph;
    let level = match vs {
        Some(vs) => {
            let r = g.div(qd, vs);
            let r2 = g.mul(r, r);
            let e = g.neg(r2);
            let drop = g.unary(Unary::Exp, e);
            let excess = g.sub(fs, fk);
            let stribeck = g.mul(excess, drop);
            g.add(fk, stribeck)
        }
        None => fk,
    };
    let sliding = g.mul(slip, level);
    let viscous = g.mul(b, qd);
    let friction = g.sub(hold, sliding);
    let friction = g.sub(friction, viscous);
    cx.tree.gen_force[index] = cx.scope.graph.add(cx.tree.gen_force[index], friction);
    cx.outputs.push((
        Signal {
            name: format!("{coordinate}_breakaway"),
            unit: cx.torque_unit.clone(),
            doc: format!("stick–slip friction on `{coordinate}`: the breakaway (static) torque"),
        },
        fs,
    ));
    Ok(())
}
