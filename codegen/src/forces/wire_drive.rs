//! A linear-elastic wire (belt) drive coupling wheels on joint coordinates (the MICOM mirror's
//! 2:1 drive, its report's eqs. 110–115, derived here from the wire's energy): wheel `i` moves
//! the wire by `x_i = s_i r_i q_i`, segment `k` from wheel `k` to `k + 1` stretches by
//! `e_k = x_k - x_(k+1)` and carries `F0 + K_k e_k`; the generalized forces are the virtual work
//! `Q_i = -Σ_k (F0 + K_k e_k) ∂e_k/∂q_i`. Around the closed loop the pretension `F0` cancels.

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

/// Adds the drive's torques and returns its elastic energy `½ Σ K_k e_k²`.
pub fn apply(
    g: &mut Graph,
    tree: &mut Tree,
    wheels: &[Wheel],
    stiffness: &[Id],
    pretension: Id,
) -> Id {
    let n = wheels.len();
    let x: Vec<Id> = wheels
        .iter()
        .map(|w| {
            let s = g.constant(w.sense);
            let sr = g.mul(s, w.radius);
            g.mul(sr, tree.coords[w.coord].q)
        })
        .collect();
    let mut energy = g.zero();
    let half = g.constant(0.5);
    for k in 0..n {
        let next = (k + 1) % n;
        let e = g.sub(x[k], x[next]);
        let ke = g.mul(stiffness[k], e);
        let tension = g.add(pretension, ke);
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
