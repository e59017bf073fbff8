//! The base's prescribed motion as the tree sees it: the spatial acceleration of the base, its
//! origin's acceleration (given in base axes, or in the turning axes of a prescribed frame
//! body) minus gravity.

use super::spatial::{V3, mt_vec, v_add, v_cross, v_sub};
use super::tree::Tree;
use crate::expr::Graph;

/// Sets `tree.base_accel` from the base origin's acceleration: `acceleration` in base axes when
/// `frame` is `None`; else in the axes of link `frame` (a body on prescribed, locked or fixed
/// joints), `R_F a_F` with `a_F = V̇ + ω_F × V` when a `velocity` `V` is given (the transport
/// term of components in turning axes; `acceleration` is then `V̇`). Call it once the tree's
/// links and coordinates are complete.
pub fn prescribe(
    g: &mut Graph,
    tree: &mut Tree,
    frame: Option<usize>,
    acceleration: V3,
    velocity: Option<V3>,
) {
    let mut a = acceleration;
    if let Some(frame) = frame {
        let kin = tree.kinematics(g);
        if let Some(v) = velocity {
            let transport = v_cross(g, kin.vel[frame].ang, v);
            a = v_add(g, a, transport);
        }
        // Link axes to base axes: each joint's `E` maps parent components to the link's.
        let mut link = Some(frame);
        while let Some(i) = link {
            a = mt_vec(g, &kin.xform[i].e, a);
            link = tree.links[i].parent;
        }
    }
    tree.base_accel = v_sub(g, a, tree.gravity);
}
