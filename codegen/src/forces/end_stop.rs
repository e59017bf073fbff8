//! End stops at `[lower, upper]` on a joint. The contact model is a stiff spring–damper on the
//! penetration `δ` (`k δ + c δ̇` pushing back while `δ > 0`, energy `½ k δ²`). The impact model
//! is the generated half of a hybrid element: the internal input `<coordinate>_stop_torque`
//! (the torque that holds the coordinate at rest against a stop, set by the runtime's
//! `EndStops` adapter) and the constant outputs `<coordinate>_stop_lower`,
//! `<coordinate>_stop_upper` and `<coordinate>_restitution` it reads the element from.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::{Graph, Id, Unary};
use crate::layout::Signal;
use crate::mechanics::tree::Motion;

/// The impact model's internal input on `coordinate`, with the torque unit `torque`.
pub fn input(coordinate: &str, torque: &str) -> Signal {
    Signal {
        name: format!("{coordinate}_stop_torque"),
        unit: torque.to_string(),
        doc: format!(
            "end stop of `{coordinate}`: the torque holding it at rest against a stop, set by \
             the EndStops adapter"
        ),
    }
}

/// `max(0, x) = (x + |x|)/2`.
fn positive_part(g: &mut Graph, x: Id) -> Id {
    let a = g.unary(Unary::Abs, x);
    let s = g.add(x, a);
    let half = g.constant(0.5);
    g.mul(half, s)
}

/// `1` where `x > 0`, `0` where `x < 0`: `(1 + sgn x)/2`.
fn step(g: &mut Graph, x: Id) -> Id {
    let s = g.unary(Unary::Sign, x);
    let one = g.one();
    let s = g.add(one, s);
    let half = g.constant(0.5);
    g.mul(half, s)
}

/// Lowers end stops on `coordinate` (at `path`): the contact model with `stiffness`, else the
/// impact model with `restitution`.
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    [lo, hi]: [f64; 2],
    restitution: Option<f64>,
    contact: Option<(&Scalar, Option<&Scalar>)>,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let Motion::Free { index } = cx.tree.coords[c].motion else {
        return Ok(());
    };
    let (q, qd) = (cx.tree.coords[c].q, cx.tree.coords[c].qd);
    let Some((stiffness, damping)) = contact else {
        let Some(hold) = cx.scope.get(&input(coordinate, "").name) else {
            return Err(CodegenError::field(
                format!("{path}.coordinate"),
                format!("the input of the end stop on `{coordinate}` is missing"),
            ));
        };
        cx.tree.gen_force[index] = cx.scope.graph.add(cx.tree.gen_force[index], hold);
        let e = restitution.unwrap_or(0.0);
        for (name, unit, doc, v) in [
            ("stop_lower", "rad", "lower end stop", lo),
            ("stop_upper", "rad", "upper end stop", hi),
            (
                "restitution",
                "",
                "coefficient of restitution of its end stops",
                e,
            ),
        ] {
            let value = cx.scope.graph.constant(v);
            let signal = Signal {
                name: format!("{coordinate}_{name}"),
                unit: unit.to_string(),
                doc: format!("`{coordinate}`: {doc}"),
            };
            cx.outputs.push((signal, value));
        }
        return Ok(());
    };
    let k = cx.scalar(stiffness, &format!("{path}.stiffness"))?;
    let damping = match damping {
        Some(d) => cx.scalar(d, &format!("{path}.damping"))?,
        None => cx.scope.graph.zero(),
    };
    cx.nonsmooth.push(format!(
        "end stops of `{coordinate}` ({path}): the contact starts at q = {lo} and q = {hi}"
    ));
    let g = &mut cx.scope.graph;
    let (lo, hi) = (g.constant(lo), g.constant(hi));
    let below = g.sub(lo, q);
    let above = g.sub(q, hi);
    let mut torque = g.zero();
    let mut energy = g.zero();
    // The lower stop pushes up (+), the upper down (−); each damps the rate while in contact.
    for (depth, sign) in [(below, 1.0), (above, -1.0)] {
        let d = positive_part(g, depth);
        let spring = g.mul(k, d);
        let sign = g.constant(sign);
        let push = g.mul(sign, spring);
        let contact = step(g, depth);
        let rate = g.mul(contact, qd);
        let damp = g.mul(damping, rate);
        let t = g.sub(push, damp);
        torque = g.add(torque, t);
        let d2 = g.mul(d, d);
        let half = g.constant(0.5);
        let half_k = g.mul(half, k);
        let e = g.mul(half_k, d2);
        energy = g.add(energy, e);
    }
    cx.tree.gen_force[index] = g.add(cx.tree.gen_force[index], torque);
    cx.store(energy);
    Ok(())
}
