//! Dahl solid friction (Dahl 1976) on a joint: the friction torque `T` is an auxiliary state,
//! `dT/dt = σ (1 - (T/T_c) sgn q̇)^n q̇`, and acts as `-T` on the coordinate. From rest its
//! small-motion limit is the spring `T = σ q` (the balloon report's `T_fA = J_A θ_P1`), which
//! the spec's linear form lowers to [`super::spring`] instead.

use gimbalgen_spec::{DahlForm, Scalar};

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::{Graph, Id, Unary};
use crate::mechanics::tree::{Motion, Tree};

/// Adds `-torque` on coordinate `c` and returns `dT/dt` (zero for a driven coordinate).
pub fn apply(
    g: &mut Graph,
    tree: &mut Tree,
    c: usize,
    torque: Id,
    sigma: Id,
    breakaway: Id,
    exponent: Id,
) -> Id {
    let coord = &tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return g.zero();
    };
    let qd = coord.qd;
    tree.gen_force[index] = g.sub(tree.gen_force[index], torque);
    let s = g.unary(Unary::Sign, qd);
    let ratio = g.div(torque, breakaway);
    let rs = g.mul(ratio, s);
    let one = g.one();
    let base = g.sub(one, rs);
    let shape = g.pow(base, exponent);
    let k = g.mul(sigma, shape);
    g.mul(k, qd)
}

/// Lowers a Dahl friction on `coordinate` (at `path`) with its `state` and its numbers
/// `[stiffness, breakaway, exponent]`: the linear form as a spring of the rest stiffness, the
/// nonlinear one as the next auxiliary state's rate (listed as non-smooth).
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    state: &str,
    [stiffness, breakaway, exponent]: [&Scalar; 3],
    form: DahlForm,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let sigma = cx.scalar(stiffness, &format!("{path}.stiffness"))?;
    match form {
        DahlForm::Linear => {
            let zero = cx.scope.graph.zero();
            let e = super::spring::apply(&mut cx.scope.graph, &mut cx.tree, c, sigma, zero);
            cx.store(e);
        }
        DahlForm::Nonlinear => {
            cx.nonsmooth.push(format!(
                "Dahl friction on `{coordinate}` ({path}): sgn(q̇) at q̇ = 0"
            ));
            let tc = cx.scalar(breakaway, &format!("{path}.breakaway"))?;
            let n = cx.scalar(exponent, &format!("{path}.exponent"))?;
            let k = cx.aux.len();
            let torque = cx.scope.get(state).ok_or_else(|| {
                CodegenError::field(format!("{path}.state"), format!("no state `{state}`"))
            })?;
            let rate = apply(&mut cx.scope.graph, &mut cx.tree, c, torque, sigma, tc, n);
            cx.aux.push((cx.aux_states[k], rate));
        }
    }
    Ok(())
}
