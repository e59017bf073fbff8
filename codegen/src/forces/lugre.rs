//! LuGre friction (Canudas de Wit, Olsson, Åström and Lischinsky 1995) on a joint: the mean
//! bristle deflection `z` is an auxiliary state with
//! `ż = v - σ0 |v| z / g(v)`, `g(v) = F_c + (F_s - F_c) exp(-|v/v_s|^δ)`, `v = q̇`, and the
//! friction `F = σ0 z + σ1 ż + σ2 v` acts as `-F` on the coordinate; in joint space it reacts on
//! the parent body as every joint torque does.
//!
//! `|v|` is not differentiable at `v = 0`; its derivative there is `sgn(0) = 0`, so the
//! Jacobian at rest is `∂ż/∂v = 1`, `∂ż/∂z = 0` (the mean of the two one-sided slopes
//! `1 ∓ σ0 z / F_s`, exact when `z = 0`): the presliding spring σ0 with damping σ1 + σ2.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::{Graph, Id, Unary};
use crate::mechanics::tree::{Motion, Tree};

/// The numbers of a LuGre friction as expressions, and its Stribeck exponent.
pub struct Lugre {
    /// Bristle stiffness σ0.
    pub sigma0: Id,
    /// Bristle damping σ1.
    pub sigma1: Id,
    /// Viscous coefficient σ2.
    pub sigma2: Id,
    /// Coulomb torque `F_c`.
    pub coulomb: Id,
    /// Static torque `F_s`.
    pub static_friction: Id,
    /// Stribeck rate `v_s`.
    pub stribeck: Id,
    /// Stribeck exponent δ (a whole number, validated).
    pub exponent: i32,
}

/// Adds `-F` on coordinate `c` for the deflection state `z` and returns `ż` (zero for a driven
/// coordinate).
pub fn apply(g: &mut Graph, tree: &mut Tree, c: usize, z: Id, p: &Lugre) -> Id {
    let coord = &tree.coords[c];
    let Motion::Free { index } = coord.motion else {
        return g.zero();
    };
    let v = coord.qd;
    // |v/v_s|^δ: an even power needs no absolute value (and stays smooth at 0)
    let ratio = g.div(v, p.stribeck);
    let base = if p.exponent % 2 == 0 {
        ratio
    } else {
        g.unary(Unary::Abs, ratio)
    };
    let power = g.powi(base, p.exponent);
    let decay = g.neg(power);
    let decay = g.unary(Unary::Exp, decay);
    let drop = g.sub(p.static_friction, p.coulomb);
    let stribeck = g.mul(drop, decay);
    let curve = g.add(p.coulomb, stribeck);
    // ż = v - σ0 |v| z / g(v)
    let speed = g.unary(Unary::Abs, v);
    let sz = g.mul(p.sigma0, z);
    let pull = g.mul(speed, sz);
    let pull = g.div(pull, curve);
    let zdot = g.sub(v, pull);
    // F = σ0 z + σ1 ż + σ2 v
    let damping = g.mul(p.sigma1, zdot);
    let viscous = g.mul(p.sigma2, v);
    let f = g.add(sz, damping);
    let f = g.add(f, viscous);
    tree.gen_force[index] = g.sub(tree.gen_force[index], f);
    zdot
}

/// Lowers a LuGre friction on `coordinate` (at `path`) with its `state` and its numbers
/// `[stiffness, micro_damping, viscous, coulomb, static, stribeck]`: the next auxiliary state's
/// rate, listed as non-smooth.
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    coordinate: &str,
    state: &str,
    numbers: [&Scalar; 6],
    exponent: f64,
) -> Result<(), CodegenError> {
    let c = cx.coord(coordinate, path)?;
    let fields = [
        "stiffness",
        "micro_damping",
        "viscous",
        "coulomb",
        "static",
        "stribeck",
    ];
    let mut ids = [cx.scope.graph.zero(); 6];
    for ((id, s), field) in ids.iter_mut().zip(numbers).zip(fields) {
        *id = cx.scalar(s, &format!("{path}.{field}"))?;
    }
    let [sigma0, sigma1, sigma2, coulomb, static_friction, stribeck] = ids;
    let p = Lugre {
        sigma0,
        sigma1,
        sigma2,
        coulomb,
        static_friction,
        stribeck,
        // a whole number from 1 to 16 (validated), so the cast is exact
        exponent: exponent as i32,
    };
    cx.nonsmooth.push(format!(
        "LuGre friction on `{coordinate}` ({path}): |q̇| at q̇ = 0 (taken with slope 0)"
    ));
    let k = cx.aux.len();
    let z = cx.scope.get(state).ok_or_else(|| {
        CodegenError::field(format!("{path}.state"), format!("no state `{state}`"))
    })?;
    let rate = apply(&mut cx.scope.graph, &mut cx.tree, c, z, &p);
    cx.aux.push((cx.aux_states[k], rate));
    Ok(())
}
