//! A free-form torque on a body, in its own axes or the base's, optionally with the opposite
//! torque on another body (or the base, which absorbs it).

use gimbalgen_spec::{Scalar, TorqueFrame};

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::Graph;
use crate::mechanics::energy::poses;
use crate::mechanics::spatial::{V3, m_vec, mt_vec, v_add, v_neg};
use crate::mechanics::tree::Tree;

/// Adds `torque` to link `on`. `in_base`: the vector is in base axes. `reaction`: `None` for
/// no reaction, `Some(None)` for the base, `Some(Some(link))` for another body.
pub fn apply(
    g: &mut Graph,
    tree: &mut Tree,
    on: usize,
    torque: V3,
    in_base: bool,
    reaction: Option<Option<usize>>,
) {
    let needs_poses = in_base || matches!(reaction, Some(Some(_)));
    let poses = if needs_poses {
        poses(g, tree)
    } else {
        Vec::new()
    };
    let local = if in_base {
        mt_vec(g, &poses[on].0, torque)
    } else {
        torque
    };
    tree.wrench[on].ang = v_add(g, tree.wrench[on].ang, local);
    if let Some(Some(other)) = reaction {
        let base = m_vec(g, &poses[on].0, local);
        let there = mt_vec(g, &poses[other].0, base);
        let opposite = v_neg(g, there);
        tree.wrench[other].ang = v_add(g, tree.wrench[other].ang, opposite);
    }
}

/// Lowers a torque on `body` (at `path`) in `frame` axes, with the opposite torque on
/// `reaction` (a body or `base`) when given.
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    body: &str,
    torque: &[Scalar; 3],
    frame: TorqueFrame,
    reaction: Option<&str>,
) -> Result<(), CodegenError> {
    let on = cx.body(body, &format!("{path}.body"))?;
    let react = match reaction {
        None => None,
        Some("base") => Some(None),
        Some(r) => Some(Some(cx.body(r, &format!("{path}.reaction"))?)),
    };
    let v = cx.vec3(torque, &format!("{path}.torque"))?;
    let in_base = frame == TorqueFrame::Base;
    apply(&mut cx.scope.graph, &mut cx.tree, on, v, in_base, react);
    Ok(())
}
