//! A linear-elastic wire (belt) drive coupling wheels on joint coordinates (the MICOM mirror's
//! 2:1 drive, its report's eqs. 110–115, derived here from the wire's energy): wheel `i` moves
//! the wire by `x_i = s_i r_i q_i`, segment `k` from wheel `k` to `k + 1` stretches by
//! `e_k = x_k - x_(k+1)` and carries `F0 + K_k e_k + c_k ė_k` (`c_k` the wire's internal damping,
//! optional); the generalized forces are the virtual work `Q_i = -Σ_k T_k ∂e_k/∂q_i` of the
//! tensions `T_k`. Around the closed loop the pretension `F0` cancels.

use gimbalgen_spec::Scalar;

use super::LowerCx;
use crate::error::CodegenError;
use crate::expr::{Graph, Id};
use crate::mechanics::tree::{Motion, Tree};

/// One wheel: coordinate index, radius, sense (±1).
pub struct Wheel {
    /// Index of the coordinate turning the wheel.
    pub coord: usize,
    /// Radius.
    pub radius: Id,
    /// `1` or `-1`.
    pub sense: f64,
}

/// The segments: stiffness and (empty, or one per segment) damping, and the pretension.
pub struct Segments<'a> {
    /// `K_k`, one per segment.
    pub stiffness: &'a [Id],
    /// `c_k`, one per segment, or none.
    pub damping: &'a [Id],
    /// `F0`.
    pub pretension: Id,
}

/// Adds the drive's torques and returns its elastic energy `½ Σ K_k e_k²`.
pub fn apply(g: &mut Graph, tree: &mut Tree, wheels: &[Wheel], segments: &Segments) -> Id {
    let n = wheels.len();
    // wire travel at each wheel, and its rate
    let (x, xd): (Vec<Id>, Vec<Id>) = wheels
        .iter()
        .map(|w| {
            let s = g.constant(w.sense);
            let sr = g.mul(s, w.radius);
            let c = &tree.coords[w.coord];
            (g.mul(sr, c.q), g.mul(sr, c.qd))
        })
        .unzip();
    let mut energy = g.zero();
    let half = g.constant(0.5);
    for k in 0..n {
        let next = (k + 1) % n;
        let e = g.sub(x[k], x[next]);
        let ke = g.mul(segments.stiffness[k], e);
        let mut tension = g.add(segments.pretension, ke);
        if let Some(&c) = segments.damping.get(k) {
            let e_dot = g.sub(xd[k], xd[next]);
            let ce = g.mul(c, e_dot);
            tension = g.add(tension, ce);
        }
        // ∂e_k/∂q_k = s_k r_k, ∂e_k/∂q_next = -s_next r_next
        for (w, sign) in [(&wheels[k], -1.0), (&wheels[next], 1.0)] {
            let Motion::Free { index } = tree.coords[w.coord].motion else {
                continue;
            };
            let s = g.constant(sign * w.sense);
            let sr = g.mul(s, w.radius);
            let q = g.mul(sr, tension);
            tree.gen_force[index] = g.add(tree.gen_force[index], q);
        }
        let ke2 = g.mul(ke, e);
        let term = g.mul(half, ke2);
        energy = g.add(energy, term);
    }
    energy
}

/// Lowers a wire drive (at `path`) over `wheels` with its `segments`' stiffness, `damping` (one
/// per segment, or none) and `pretension`; validation has matched the counts.
pub fn lower(
    cx: &mut LowerCx,
    path: &str,
    wheels: &[gimbalgen_spec::Wheel],
    segments: &[Scalar],
    damping: &[Scalar],
    pretension: &Scalar,
) -> Result<(), CodegenError> {
    let mut ws = Vec::with_capacity(wheels.len());
    for (k, w) in wheels.iter().enumerate() {
        let wp = format!("{path}.wheels[{k}]");
        ws.push(Wheel {
            coord: cx.coord(&w.coordinate, &wp)?,
            radius: cx.scalar(&w.radius, &format!("{wp}.radius"))?,
            sense: w.sense,
        });
    }
    let mut ks = Vec::with_capacity(segments.len());
    for (k, s) in segments.iter().enumerate() {
        ks.push(cx.scalar(s, &format!("{path}.segments[{k}]"))?);
    }
    let mut cs = Vec::with_capacity(damping.len());
    for (k, c) in damping.iter().enumerate() {
        cs.push(cx.scalar(c, &format!("{path}.damping[{k}]"))?);
    }
    let f0 = cx.scalar(pretension, &format!("{path}.pretension"))?;
    let segments = Segments {
        stiffness: &ks,
        damping: &cs,
        pretension: f0,
    };
    let e = apply(&mut cx.scope.graph, &mut cx.tree, &ws, &segments);
    cx.store(e);
    Ok(())
}
