//! The multibody tree as the derivation sees it: links (one revolute or fixed step each, a body
//! on the last step of its joint), coordinates with their motion, and the loads acting. Also the
//! outward kinematic pass every algorithm starts from.

use super::spatial::{AxisRotation, Inertia6, M3, Sv, V3, Xform, m_transpose, rotation, v_scale};
use crate::expr::{Graph, Id};

/// Mass properties of a body, in the frame of the link that carries it.
#[derive(Debug, Clone, Copy)]
pub struct MassProps {
    /// Mass.
    pub mass: Id,
    /// Centre of mass from the link origin.
    pub com: V3,
    /// Inertia tensor about the centre of mass (symmetric).
    pub inertia: M3,
}

/// One step of the tree: a rotation about `axis` (or none) after a fixed `offset` from the
/// parent link's origin.
#[derive(Debug, Clone)]
pub struct Link {
    /// Parent link, `None` for the base.
    pub parent: Option<usize>,
    /// Joint centre in the parent link's axes.
    pub offset: V3,
    /// Unit rotation axis in the joint frame (unused when `coord` is `None`).
    pub axis: [f64; 3],
    /// The coordinate that turns this link (an index into [`Tree::coords`]), `None` if fixed.
    pub coord: Option<usize>,
    /// The body this link carries, if any.
    pub body: Option<MassProps>,
    /// Index of the spec body this link belongs to.
    pub spec_body: usize,
}

/// How a coordinate moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// A degree of freedom; `index` is its position among the free coordinates.
    Free {
        /// Position among the free coordinates (the generalized speeds' order).
        index: usize,
    },
    /// Position, rate and acceleration given as expressions.
    Prescribed,
    /// Held at a fixed angle.
    Locked,
}

/// A joint coordinate with its position, rate and acceleration as expressions.
#[derive(Debug, Clone)]
pub struct Coord {
    /// Name from the spec.
    pub name: String,
    /// How it moves.
    pub motion: Motion,
    /// Position (a state variable when free).
    pub q: Id,
    /// Rate (a state variable when free).
    pub qd: Id,
    /// Acceleration when prescribed or locked; zero (unused) when free.
    pub qdd: Id,
    /// The link it turns.
    pub link: usize,
}

/// The tree and everything acting on it.
#[derive(Debug, Clone)]
pub struct Tree {
    /// Links in tree order (a parent before its children).
    pub links: Vec<Link>,
    /// Coordinates in tree order.
    pub coords: Vec<Coord>,
    /// Generalized force on each free coordinate (springs, dampers, actuators, free forms).
    pub gen_force: Vec<Id>,
    /// External wrench on each link about its origin, in its axes.
    pub wrench: Vec<Sv>,
    /// Spatial acceleration of the base: prescribed acceleration of its origin minus gravity.
    pub base_accel: V3,
    /// Gravity vector in base axes.
    pub gravity: V3,
}

/// Per-link kinematics from the outward pass.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// Parent → link transform.
    pub xform: Vec<Xform>,
    /// Spatial velocity of each link in its axes.
    pub vel: Vec<Sv>,
    /// Velocity-product (bias) acceleration of each link, plus the prescribed joint acceleration.
    pub bias: Vec<Sv>,
    /// Joint motion subspace `S` of each link (zero when fixed).
    pub axis: Vec<Sv>,
}

impl Tree {
    /// Number of free coordinates (generalized speeds).
    pub fn n_free(&self) -> usize {
        self.coords
            .iter()
            .filter(|c| matches!(c.motion, Motion::Free { .. }))
            .count()
    }

    /// The free coordinate index of link `i`, if its coordinate is free.
    pub fn free_index(&self, i: usize) -> Option<usize> {
        let c = self.links[i].coord?;
        match self.coords[c].motion {
            Motion::Free { index } => Some(index),
            _ => None,
        }
    }

    /// The parent → link transform of link `i`.
    pub fn xform(&self, g: &mut Graph, i: usize) -> Xform {
        let link = &self.links[i];
        let (e, about) = match link.coord {
            Some(c) => {
                let q = self.coords[c].q;
                let (cq, sq) = (g.cos(q), g.sin(q));
                let e = m_transpose(&rotation(g, link.axis, cq, sq));
                let k = link.axis.iter().position(|a| a.abs() == 1.0);
                let about = k.map(|k| AxisRotation::new(g, k, link.axis[k], cq, sq));
                (e, about)
            }
            None => {
                let (z, o) = (g.zero(), g.one());
                ([[o, z, z], [z, o, z], [z, z, o]], None)
            }
        };
        Xform {
            e,
            r: link.offset,
            about,
        }
    }

    /// The rigid-body spatial inertia of link `i` about its origin (zero if it carries no body).
    pub fn inertia(&self, g: &mut Graph, i: usize) -> Inertia6 {
        match &self.links[i].body {
            Some(b) => Inertia6::rigid(g, b.mass, b.com, &b.inertia),
            None => Inertia6::zero(g),
        }
    }

    /// The outward pass: transforms, velocities, bias accelerations.
    pub fn kinematics(&self, g: &mut Graph) -> Kinematics {
        let n = self.links.len();
        let mut k = Kinematics {
            xform: Vec::with_capacity(n),
            vel: Vec::with_capacity(n),
            bias: Vec::with_capacity(n),
            axis: Vec::with_capacity(n),
        };
        for i in 0..n {
            let x = self.xform(g, i);
            let parent_vel = match self.links[i].parent {
                Some(p) => k.vel[p],
                None => Sv::zero(g),
            };
            let carried = x.motion(g, parent_vel);
            let link = &self.links[i];
            let zero = Sv::zero(g);
            let s = match link.coord {
                Some(_) => Sv {
                    ang: link.axis.map(|a| g.constant(a)),
                    lin: zero.lin,
                },
                None => zero,
            };
            let (vel, bias) = match link.coord {
                Some(c) => {
                    let coord = &self.coords[c];
                    let vj = Sv {
                        ang: v_scale(g, coord.qd, s.ang),
                        lin: zero.lin,
                    };
                    let vel = Sv::add(g, carried, vj);
                    let mut bias = Sv::cross_motion(g, vel, vj);
                    if !matches!(coord.motion, Motion::Free { .. }) {
                        let aj = Sv::scale(g, coord.qdd, s);
                        bias = Sv::add(g, bias, aj);
                    }
                    (vel, bias)
                }
                None => (carried, zero),
            };
            k.xform.push(x);
            k.vel.push(vel);
            k.bias.push(bias);
            k.axis.push(s);
        }
        k
    }

    /// The spatial acceleration of the base frame.
    pub fn base_acceleration(&self, g: &mut Graph) -> Sv {
        let z = g.zero();
        Sv {
            ang: [z; 3],
            lin: self.base_accel,
        }
    }
}
