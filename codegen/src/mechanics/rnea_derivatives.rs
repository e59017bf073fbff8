//! The analytical partial derivatives of recursive Newton–Euler inverse dynamics (Carpentier and
//! Mansard, RSS 2018), unrolled symbolically: `∂τ/∂q`, `∂τ/∂q̇` and the mass matrix `∂τ/∂q̈` of
//! the free coordinates: O(n) per-joint vectors, whose dots are the entries, and products of a
//! matrix with the entries in O(rows × n) by sums over the tree instead of forming them.
//!
//! Everything is in the base (world) frame, where moving a joint `j` turns the whole subtree
//! beyond it rigidly: a motion vector `m` carried by that subtree changes by `S_j × m`, an
//! inertia `I` by `S_j ×* I − I S_j ×`, so no transform needs differentiating. With the
//! velocities `v`, accelerations `a` (at the `q̈` the caller solves for from the mass matrix
//! and the residual at zero free accelerations), body forces `f = I a + v ×* I v`, and over
//! each subtree the composite inertia `Iᶜ`, force `F`, momentum `H` and inertia rate `İᶜ = Σ
//! (v ×* I − I v ×)`, and per joint `Ψ̇ = v_λ × S`, `Ψ̈ = a_λ × S + v_λ × Ψ̇`:
//!
//! * for `i` in the subtree of `j`: `∂τ_i/∂q_j = αᵢ·Ψ̈_j + βᵢ·Ψ̇_j`, `∂τ_i/∂q̇_j = 2 αᵢ·Ψ̇_j +
//!   βᵢ·S_j`, `M_ij = αᵢ·S_j`, with `αᵢ = Iᶜᵢ Sᵢ`, `βᵢ = İᶜᵢ Sᵢ − Sᵢ ×* Hᵢ`;
//! * for `i` an ancestor of `j`: `∂τ_i/∂q_j = Sᵢ·(S_j ×* F_j + Iᶜ_j Ψ̈_j + İᶜ_j Ψ̇_j + Ψ̇_j ×*
//!   H_j)`, `∂τ_i/∂q̇_j = Sᵢ·(2 Iᶜ_j Ψ̇_j + İᶜ_j S_j + S_j ×* H_j)`;
//! * zero between joints on different branches.
//!
//! The same holds for prescribed and locked joints, whose columns carry the chain rule through
//! their given motion, with `∂τ_i/∂q̈_j = αᵢ·S_j` (or `Sᵢ·α_j` above), and `∂τᵢ/∂a₀ = αᵢ`
//! for the base's acceleration. The applied generalized forces (the tree's `gen_force` and the
//! links' wrenches projected on the joints, in world axes) are returned as expressions for the
//! caller to differentiate by forward mode: they are small and may depend on anything (inputs,
//! auxiliary states, time).

use super::spatial::{Inertia6, M3, Sv, V3, m_add, m_mul, m_scale, m_transpose, m_vec, skew};
use super::spatial::{v_add, v_cross, v_dot};
use super::tree::Tree;
use crate::expr::{Graph, Id};

/// The partial derivatives of `τ = RNEA(q, q̇, q̈)`: rows are the free coordinates' joint
/// forces, columns every coordinate of the tree (free, prescribed or locked, in
/// [`Tree::coords`] order), each at the others fixed.
#[derive(Debug, Clone)]
pub struct RneaPartials {
    /// `∂τ/∂q̈`: on the free columns, the mass matrix (zero between branches).
    pub da: Vec<Vec<Id>>,
    /// `∂τ/∂a₀` for the base's linear acceleration `a₀` (the tree's `base_accel`).
    pub d_base: Vec<[Id; 3]>,
    /// The applied generalized forces `Q` (with `τ(q̈) = Q` the equations of motion).
    pub applied: Vec<Id>,
    /// Per link with a coordinate, the vectors `∂τ/∂q` and `∂τ/∂q̇` are dots of.
    joints: Vec<Option<Joint>>,
}

/// One joint's world-frame vectors (see the module doc).
#[derive(Debug, Clone, Copy)]
struct Joint {
    s: Sv,
    alpha: Sv,
    beta: Sv,
    psi_d: Sv,
    psi_dd: Sv,
    g_q: Sv,
    g_v: Sv,
}

impl RneaPartials {
    /// `∂τ/∂q` and `∂τ/∂q̇` on the rows at and below each column's joint, zero on the rows
    /// above it (whose products with a matrix [`RneaPartials::above_times`] forms): rows are
    /// the free coordinates, columns every coordinate.
    pub fn below(&self, g: &mut Graph, tree: &Tree) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
        let zero = g.zero();
        let (nf, nc) = (tree.n_free(), tree.coords.len());
        let mut dq = vec![vec![zero; nc]; nf];
        let mut dv = vec![vec![zero; nc]; nf];
        // Each pair of a joint `d` and a joint `u` at or above it.
        for (d, jd) in self.joints.iter().enumerate() {
            let (Some(jd), Some(f)) = (jd, tree.free_index(d)) else {
                continue;
            };
            let mut up = Some(d);
            while let Some(u) = up {
                up = tree.links[u].parent;
                let (Some(ju), Some(cu)) = (&self.joints[u], tree.links[u].coord) else {
                    continue;
                };
                let x = Sv::dot(g, jd.alpha, ju.psi_dd);
                let y = Sv::dot(g, jd.beta, ju.psi_d);
                dq[f][cu] = g.add(x, y);
                let x = Sv::dot(g, jd.alpha, ju.psi_d);
                let x2 = g.add(x, x);
                let y = Sv::dot(g, jd.beta, ju.s);
                dv[f][cu] = g.add(x2, y);
            }
        }
        (dq, dv)
    }

    /// `X` times [`RneaPartials::below`]'s `∂τ/∂q` and `∂τ/∂q̇`, for `x` with one column per
    /// free coordinate, without forming those entries: row `r`, column `j` is `Zαᵣ·Ψ̈_j +
    /// Zβᵣ·Ψ̇_j` (and `2 Zαᵣ·Ψ̇_j + Zβᵣ·S_j`) with `Zαᵣ = Σ xᵣᵢ αᵢ`, `Zβᵣ = Σ xᵣᵢ βᵢ` over
    /// the free joints `i` at and below `j`, sums the tree accumulates inward: O(rows × links)
    /// where forming the entries and multiplying is O(rows × links²).
    pub fn below_times(
        &self,
        g: &mut Graph,
        tree: &Tree,
        x: &[Vec<Id>],
    ) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
        let nc = tree.coords.len();
        let zero = g.zero();
        let mut xq = vec![vec![zero; nc]; x.len()];
        let mut xv = vec![vec![zero; nc]; x.len()];
        for (r, row) in x.iter().enumerate() {
            let mut za: Vec<Sv> = (0..tree.links.len()).map(|_| Sv::zero(g)).collect();
            let mut zb = za.clone();
            for (l, link) in tree.links.iter().enumerate().rev() {
                if let (Some(f), Some(j)) = (tree.free_index(l), &self.joints[l]) {
                    let xa = Sv::scale(g, row[f], j.alpha);
                    za[l] = Sv::add(g, za[l], xa);
                    let xb = Sv::scale(g, row[f], j.beta);
                    zb[l] = Sv::add(g, zb[l], xb);
                }
                if let (Some(c), Some(j)) = (link.coord, &self.joints[l]) {
                    let a = Sv::dot(g, za[l], j.psi_dd);
                    let b = Sv::dot(g, zb[l], j.psi_d);
                    xq[r][c] = g.add(a, b);
                    let a = Sv::dot(g, za[l], j.psi_d);
                    let a2 = g.add(a, a);
                    let b = Sv::dot(g, zb[l], j.s);
                    xv[r][c] = g.add(a2, b);
                }
                if let Some(p) = link.parent {
                    za[p] = Sv::add(g, za[p], za[l]);
                    zb[p] = Sv::add(g, zb[p], zb[l]);
                }
            }
        }
        (xq, xv)
    }

    /// `X ∂τ/∂q` and `X ∂τ/∂q̇` over the rows above each column's joint only (the part `dq`
    /// and `dv` leave out), for `x` with one column per free coordinate: row `r`, column `j`
    /// is `Wᵣ·G_j` with `Wᵣ = Σ xᵣᵢ Sᵢ` over the free joints `i` above `j`, a sum the tree
    /// accumulates outward, so the products cost O(rows × links) rather than a dense
    /// product's O(rows × links²).
    pub fn above_times(
        &self,
        g: &mut Graph,
        tree: &Tree,
        x: &[Vec<Id>],
    ) -> (Vec<Vec<Id>>, Vec<Vec<Id>>) {
        let nc = tree.coords.len();
        let zero = g.zero();
        let mut xq = vec![vec![zero; nc]; x.len()];
        let mut xv = vec![vec![zero; nc]; x.len()];
        for (r, row) in x.iter().enumerate() {
            // `w[l]`: the sum over the free joints at and above link `l`.
            let mut w: Vec<Sv> = Vec::with_capacity(tree.links.len());
            for (l, link) in tree.links.iter().enumerate() {
                let above = match link.parent {
                    Some(p) => w[p],
                    None => Sv::zero(g),
                };
                let Some(j) = &self.joints[l] else {
                    w.push(above);
                    continue;
                };
                if let Some(c) = link.coord {
                    xq[r][c] = Sv::dot(g, above, j.g_q);
                    xv[r][c] = Sv::dot(g, above, j.g_v);
                }
                let here = match tree.free_index(l) {
                    Some(f) => {
                        let xs = Sv::scale(g, row[f], j.s);
                        Sv::add(g, above, xs)
                    }
                    None => above,
                };
                w.push(here);
            }
        }
        (xq, xv)
    }
}

/// Per-link world-frame quantities of the forward pass.
struct WorldLink {
    s: Sv,
    v: Sv,
    /// The acceleration with the free coordinates' accelerations zero.
    a0: Sv,
    /// The body's own spatial inertia.
    body: Inertia6,
}

/// The free accelerations from the mass matrix: given the free coordinates' mass matrix (free
/// order, zero between branches), each free coordinate's free parent and the residual
/// `Q − τ(q, q̇, 0)`, returns `q̈ = M⁻¹ (Q − τ(q, q̇, 0))`.
pub type Solve<'a> =
    dyn FnMut(&mut Graph, &[Vec<Id>], &[Option<usize>], &[Id]) -> Option<Vec<Id>> + 'a;

/// The partials at the free accelerations that `solve` gives (the equations of motion's, so
/// the Jacobian routine needs no articulated-body recursion of its own); `None` when `solve`
/// gives none.
// Link `i` indexes several per-link arrays at once; an index loop reads best.
#[allow(clippy::needless_range_loop)]
pub fn rnea_partials(g: &mut Graph, tree: &Tree, solve: &mut Solve) -> Option<RneaPartials> {
    let n = tree.links.len();
    let nf = tree.n_free();
    let kin = tree.kinematics(g);
    let zero = g.zero();
    let identity: M3 = {
        let o = g.one();
        [[o, zero, zero], [zero, o, zero], [zero, zero, o]]
    };
    let base_acc = tree.base_acceleration(g);

    // Outward: poses, joint axes, velocities, accelerations at zero free accelerations,
    // inertias, forces (world frame).
    let mut rot: Vec<M3> = Vec::with_capacity(n);
    let mut pos: Vec<V3> = Vec::with_capacity(n);
    let mut world: Vec<WorldLink> = Vec::with_capacity(n);
    let mut inertia: Vec<Inertia6> = Vec::with_capacity(n);
    let mut rate: Vec<Inertia6> = Vec::with_capacity(n);
    let mut force: Vec<Sv> = Vec::with_capacity(n);
    let mut momentum: Vec<Sv> = Vec::with_capacity(n);
    let mut load: Vec<Sv> = Vec::with_capacity(n);
    for i in 0..n {
        let link = &tree.links[i];
        let (rp, pp, vp, ap) = match link.parent {
            Some(p) => (rot[p], pos[p], world[p].v, world[p].a0),
            None => (identity, [zero; 3], Sv::zero(g), base_acc),
        };
        let x = &kin.xform[i];
        let r = m_mul(g, &rp, &m_transpose(&x.e));
        let off = m_vec(g, &rp, x.r);
        let p = v_add(g, pp, off);
        let (s, v, a0) = match link.coord {
            Some(c) => {
                let coord = &tree.coords[c];
                let axis = link.axis.map(|k| g.constant(k));
                let w = m_vec(g, &r, axis);
                let s = Sv {
                    ang: w,
                    lin: v_cross(g, p, w),
                };
                let vj = Sv::scale(g, coord.qd, s);
                let v = Sv::add(g, vp, vj);
                // `v × q̇ S = q̇ (v_λ × S) = q̇ Ψ̇`, as `S × S = 0`.
                let psi_d = Sv::cross_motion(g, vp, s);
                let c = Sv::scale(g, coord.qd, psi_d);
                let mut a = Sv::add(g, ap, c);
                if tree.free_index(i).is_none() {
                    let aj = Sv::scale(g, coord.qdd, s);
                    a = Sv::add(g, a, aj);
                }
                (s, v, a)
            }
            None => (Sv::zero(g), vp, ap),
        };
        let (body, dot) = match &link.body {
            Some(b) => world_inertia(g, &r, p, v, b.mass, b.com, &b.inertia),
            None => (Inertia6::zero(g), Inertia6::zero(g)),
        };
        let h = body.apply(g, v);
        let ia = body.apply(g, a0);
        let vh = Sv::cross_force(g, v, h);
        force.push(Sv::add(g, ia, vh));
        momentum.push(h);
        // The link's wrench, about its origin in its axes, to the world origin in world axes.
        let wl = tree.wrench[i];
        let f = m_vec(g, &r, wl.lin);
        let nr = m_vec(g, &r, wl.ang);
        let pf = v_cross(g, p, f);
        load.push(Sv {
            ang: v_add(g, nr, pf),
            lin: f,
        });
        rot.push(r);
        pos.push(p);
        world.push(WorldLink { s, v, a0, body });
        inertia.push(body);
        rate.push(dot);
    }

    // Inward: composites over each subtree.
    for i in (0..n).rev() {
        if let Some(p) = tree.links[i].parent {
            inertia[p] = Inertia6::add(g, &inertia[p], &inertia[i]);
            rate[p] = Inertia6::add(g, &rate[p], &rate[i]);
            force[p] = Sv::add(g, force[p], force[i]);
            momentum[p] = Sv::add(g, momentum[p], momentum[i]);
            load[p] = Sv::add(g, load[p], load[i]);
        }
    }

    // The mass matrix `∂τ/∂q̈` (every column), the applied forces and the residual at zero
    // free accelerations.
    let nc = tree.coords.len();
    let alpha: Vec<Sv> = (0..n).map(|i| inertia[i].apply(g, world[i].s)).collect();
    let mut applied = vec![zero; nf];
    let mut residual = vec![zero; nf];
    let mut d_base = vec![[zero; 3]; nf];
    let mut da = vec![vec![zero; nc]; nf];
    let mut free_parent = vec![None; nf];
    let mut free_coord = vec![0; nf];
    for d in 0..n {
        let Some(cd) = tree.links[d].coord else {
            continue;
        };
        let fd = tree.free_index(d);
        if let Some(f) = fd {
            let s = world[d].s;
            let projected = Sv::dot(g, s, load[d]);
            applied[f] = g.add(tree.gen_force[f], projected);
            let bias = Sv::dot(g, s, force[d]);
            residual[f] = g.sub(applied[f], bias);
            // The base's acceleration moves every body of the subtree alike.
            d_base[f] = alpha[d].lin;
            free_coord[f] = cd;
        }
        let mut up = Some(d);
        while let Some(u) = up {
            up = tree.links[u].parent;
            let Some(cu) = tree.links[u].coord else {
                continue;
            };
            let fu = tree.free_index(u);
            if let Some(f) = fd {
                da[f][cu] = Sv::dot(g, alpha[d], world[u].s);
                if let (Some(p), true) = (fu, u != d && free_parent[f].is_none()) {
                    free_parent[f] = Some(p);
                }
            }
            if let (Some(f), true) = (fu, u != d) {
                da[f][cd] = Sv::dot(g, world[u].s, alpha[d]);
            }
        }
    }
    let mass: Vec<Vec<Id>> = da
        .iter()
        .map(|row| free_coord.iter().map(|&c| row[c]).collect())
        .collect();
    let qdd = solve(g, &mass, &free_parent, &residual)?;

    // The accelerations and forces at those free accelerations: each body's acceleration
    // gains what the free joints at and above it add, `Σ S q̈`, and its force `I` times that.
    let mut extra: Vec<Sv> = Vec::with_capacity(n);
    let mut accel: Vec<Sv> = Vec::with_capacity(n);
    let mut gained: Vec<Sv> = Vec::with_capacity(n);
    for i in 0..n {
        let above = match tree.links[i].parent {
            Some(p) => extra[p],
            None => Sv::zero(g),
        };
        let e = match tree.free_index(i) {
            Some(f) => {
                let sq = Sv::scale(g, qdd[f], world[i].s);
                Sv::add(g, above, sq)
            }
            None => above,
        };
        accel.push(Sv::add(g, world[i].a0, e));
        gained.push(world[i].body.apply(g, e));
        extra.push(e);
    }
    for i in (0..n).rev() {
        if let Some(p) = tree.links[i].parent {
            gained[p] = Sv::add(g, gained[p], gained[i]);
        }
    }

    // Per joint (every link with a coordinate): the vectors the pair terms dot.
    let mut joints: Vec<Option<Joint>> = (0..n).map(|_| None).collect();
    for i in 0..n {
        if tree.links[i].coord.is_none() {
            continue;
        }
        let (vp, ap) = match tree.links[i].parent {
            Some(p) => (world[p].v, accel[p]),
            None => (Sv::zero(g), base_acc),
        };
        let s = world[i].s;
        let fc = Sv::add(g, force[i], gained[i]);
        let (ic, id, hc) = (&inertia[i], &rate[i], momentum[i]);
        let alpha = alpha[i];
        let ids = id.apply(g, s);
        let sh = Sv::cross_force(g, s, hc);
        let beta = Sv::sub(g, ids, sh);
        let psi_d = Sv::cross_motion(g, vp, s);
        let t1 = Sv::cross_motion(g, ap, s);
        let t2 = Sv::cross_motion(g, vp, psi_d);
        let psi_dd = Sv::add(g, t1, t2);
        let sf = Sv::cross_force(g, s, fc);
        let ip = ic.apply(g, psi_dd);
        let dp = id.apply(g, psi_d);
        let ph = Sv::cross_force(g, psi_d, hc);
        let g_q = [ip, dp, ph]
            .into_iter()
            .fold(sf, |acc, x| Sv::add(g, acc, x));
        let ipd = ic.apply(g, psi_d);
        let ipd2 = Sv::add(g, ipd, ipd);
        let g_v = Sv::add(g, ipd2, ids);
        let g_v = Sv::add(g, g_v, sh);
        joints[i] = Some(Joint {
            s,
            alpha,
            beta,
            psi_d,
            psi_dd,
            g_q,
            g_v,
        });
    }

    Some(RneaPartials {
        da,
        d_base,
        applied,
        joints,
    })
}

/// A body's spatial inertia about the world origin in world axes, and its rate of change
/// `v ×* I − I v ×` as the body moves with spatial velocity `v`: for the centre of mass `c`
/// moving at `ċ = v_O + ω × c` and the rotational inertia `J = R Jₗ Rᵀ` turning at
/// `J̇ = ω× J − J ω×`, the blocks' rates `J̇ + m (2 (c·ċ) 1 − ċ cᵀ − c ċᵀ)` and `m [ċ]×`.
fn world_inertia(
    g: &mut Graph,
    r: &M3,
    p: V3,
    v: Sv,
    mass: Id,
    com: V3,
    local: &M3,
) -> (Inertia6, Inertia6) {
    let rc = m_vec(g, r, com);
    let c = v_add(g, p, rc);
    // J = R Jₗ Rᵀ, symmetric: six entries.
    let rj = m_mul(g, r, local);
    let mut j = [[g.zero(); 3]; 3];
    for row in 0..3 {
        for col in row..3 {
            let e = g.dot(&[
                (rj[row][0], r[col][0]),
                (rj[row][1], r[col][1]),
                (rj[row][2], r[col][2]),
            ]);
            j[row][col] = e;
            j[col][row] = e;
        }
    }
    let inertia = Inertia6::rigid(g, mass, c, &j);
    let turn = v_cross(g, v.ang, c);
    let cd = v_add(g, v.lin, turn);
    let w = skew(g, v.ang);
    let wj = m_mul(g, &w, &j);
    let jd = m_add(g, &wj, &m_transpose(&wj));
    let ccd = v_dot(g, c, cd);
    let zero = g.zero();
    let mut a = [[zero; 3]; 3];
    for row in 0..3 {
        for col in row..3 {
            let x = g.mul(cd[row], c[col]);
            let y = g.mul(c[row], cd[col]);
            let mut s = g.add(x, y);
            if row == col {
                let d = g.add(ccd, ccd);
                s = g.sub(s, d);
            }
            let ms = g.mul(mass, s);
            let e = g.sub(jd[row][col], ms);
            a[row][col] = e;
            a[col][row] = e;
        }
    }
    let cdx = skew(g, cd);
    let b = m_scale(g, mass, &cdx);
    let rate = Inertia6 {
        a,
        b,
        c: [[zero; 3]; 3],
    };
    (inertia, rate)
}
