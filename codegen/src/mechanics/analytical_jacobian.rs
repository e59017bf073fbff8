//! The state and input Jacobians `A = ∂f/∂x`, `B = ∂f/∂u` of the right-hand side by the
//! analytical derivatives of the recursive algorithms (Carpentier and Mansard, RSS 2018), and
//! the choice between that route and plain forward mode.
//!
//! The free accelerations satisfy the inverse-dynamics residual `R = τ(q, q̇, q̈) − Q(x, u, t) =
//! 0` ([`rnea_partials`]: `τ` is the Newton–Euler recursion, `Q` the applied generalized forces),
//! so for each state or input `x`
//!
//! `∂q̈/∂x = M⁻¹ (dQ/dx − ∂τ/∂q · ∂q/∂x − ∂τ/∂q̇ · ∂q̇/∂x)`,
//!
//! at `q̈` the articulated-body result already in the graph (shared with the right-hand side),
//! `q̇` the rates the speed states give (`∂q̇/∂x` and `dQ/dx` by forward mode over those small
//! expressions), and `M⁻¹` formed once from the [`Ltdl`] factorization (sparse columns, such as an
//! actuator's, then cost nothing). Those columns
//! then seed forward mode over the right-hand side ([`Graph::jacobian_seeded`]): the
//! acceleration nodes' derivatives are given, so every other row — coordinate rates, the
//! balloon's body-rate speeds (`ω·e` of the outward pass's accelerations), Dahl and LuGre
//! states — is differentiated exactly by the ordinary chain rule, without entering the
//! articulated-body recursion. The cost is O(n²) entries plus the dense solves, where forward
//! mode through the recursion is O(n) per state with a large constant.
//!
//! Prescribed and locked coordinates and the base's acceleration may depend on anything (the
//! azimuth–elevation gimbal's roll is an input): their columns of the partials carry the chain
//! rule. The route needs the tree's geometry and inertias (joint offsets, mass properties) to
//! be functions of time and parameters only, so that `τ` sees the states and inputs only
//! through the coordinates' motion and the base's; and each coordinate on one link, free ones
//! numbered parents first. Every shipped spec satisfies this
//! (`codegen/tests/analytical_jacobian.rs` checks that each takes the route); a spec whose,
//! say, centre of mass moves with a state falls back to forward mode.

use std::collections::HashMap;

use super::ltdl::Ltdl;
use super::rnea_derivatives::rnea_partials;
use super::tree::{Motion, Tree};
use crate::expr::{Entry, Graph, Id, Node, OpCount};
use crate::layout::{Layout, VarKind};
use crate::solve_stage::{JacobianSolve, SolveStage};

/// How the linearization's `A` and `B` are derived.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JacobianMethod {
    /// The analytical route where it covers the model, except that for a small model (forward
    /// mode over at most [`SMALL_FORWARD_MODE`] node derivatives) forward mode is tried too and
    /// the one with fewer operations kept: the route's fixed cost per joint does not pay below
    /// four or so joints. The default.
    #[default]
    Fewest,
    /// Analytical derivatives of the recursive algorithms, falling back to forward mode for a
    /// model the route does not cover.
    Analytical,
    /// Forward-mode differentiation of the right-hand side, one pass per variable.
    ForwardMode,
}

/// The size (nodes the right-hand side reaches times the variables) up to which
/// [`JacobianMethod::Fewest`] also tries forward mode.
pub const SMALL_FORWARD_MODE: usize = 100_000;

/// What the route needs of a derivation, kept by the derived model until it is linearized.
#[derive(Debug, Clone)]
pub struct Recursion {
    /// The tree and its loads.
    pub tree: Tree,
    /// The articulated-body accelerations, in the placeholder rates.
    pub qdd: Vec<Id>,
    /// Each placeholder rate variable's expression in the states.
    pub rates: HashMap<u32, Id>,
}

/// `A` and `B` of `rhs` (in terms of the states), by `method`, the method that was used
/// (`Analytical` or `ForwardMode`), and the loop stage the analytical route took when `solve`
/// asks for it ([`crate::solve_stage`]).
#[allow(clippy::too_many_arguments)]
pub fn state_input_jacobians(
    g: &mut Graph,
    recursion: &Recursion,
    layout: &Layout,
    rhs: &[Id],
    state_vars: &[u32],
    input_vars: &[u32],
    method: JacobianMethod,
    solve: JacobianSolve,
) -> (Vec<Entry>, Vec<Entry>, JacobianMethod, Option<SolveStage>) {
    let vars: Vec<u32> = state_vars.iter().chain(input_vars).copied().collect();
    let forward = |g: &mut Graph| {
        let a = g.jacobian(rhs, state_vars);
        let b = g.jacobian(rhs, input_vars);
        (a, b, JacobianMethod::ForwardMode, None)
    };
    let analytical = matches!(method, JacobianMethod::Fewest | JacobianMethod::Analytical);
    let loops = solve.loops(recursion.tree.n_free());
    let seeds = |g: &mut Graph, loops: bool| {
        analytical
            .then(|| acceleration_seeds(g, recursion, layout, &vars, loops))
            .flatten()
    };
    let Some((seeds_, mut stage)) = seeds(g, loops) else {
        return forward(g);
    };
    let mut entries = g.jacobian_seeded(rhs, &vars, &seeds_);
    if let Some(st) = &stage
        && !st.separates(g, &entries)
    {
        // a row mixes the solution into other terms: the straight-line inverse instead
        let (seeds_, _) = seeds(g, false).expect("the route applied the first time");
        entries = g.jacobian_seeded(rhs, &vars, &seeds_);
        stage = None;
    }
    let ns = state_vars.len();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (i, j, e) in entries {
        if j < ns {
            a.push((i, j, e));
        } else {
            b.push((i, j - ns, e));
        }
    }
    let small = g.reachable(rhs).len() * vars.len() <= SMALL_FORWARD_MODE;
    if method == JacobianMethod::Fewest && small {
        let ops = |g: &Graph, a: &[Entry], b: &[Entry]| {
            let roots: Vec<Id> = a.iter().chain(b).map(|e| e.2).collect();
            OpCount::of(g, &roots).total()
        };
        let (fa, fb, m, _) = forward(g);
        if ops(g, &fa, &fb) < ops(g, &a, &b) {
            return (fa, fb, m, None);
        }
    }
    (a, b, JacobianMethod::Analytical, stage)
}

/// Free acceleration nodes, each with its derivatives by the variables.
type Seeds = Vec<(Id, Vec<Id>)>;

/// Each free acceleration node of the right-hand side with its derivative by each of `vars`,
/// or `None` when the model is outside the route (see the module doc); with `loops`, the
/// derivatives are the placeholders of the returned loop stage.
fn acceleration_seeds(
    g: &mut Graph,
    recursion: &Recursion,
    layout: &Layout,
    vars: &[u32],
    loops: bool,
) -> Option<(Seeds, Option<SolveStage>)> {
    let Recursion { tree, qdd, rates } = recursion;
    let nf = tree.n_free();
    if !geometry_is_fixed(g, tree, layout) {
        return None;
    }
    // The partials at the accelerations `M⁻¹ (Q − τ(q, q̇, 0))` by the LTDL factorization's
    // solves (as accurate as the articulated-body `q̈` on a 32-link chain, where multiplying by
    // `M⁻¹` loses a digit), without recomputing that recursion in the Jacobians' code.
    let mut inverse: Vec<Vec<Id>> = Vec::new();
    let mut solve = |g: &mut Graph, mass: &[Vec<Id>], parent: &[Option<usize>], r: &[Id]| {
        let factors = Ltdl::factor(g, mass, parent)?;
        if !loops {
            inverse = factors.inverse(g);
        }
        Some(factors.solve(g, r))
    };
    let parts = rnea_partials(g, tree, &mut solve)?;
    let nc = tree.coords.len();
    // `M⁻¹ ∂τ/∂q` and `M⁻¹ ∂τ/∂q̇` over the rows above each column's joint by the outward
    // sums; over the rows at and below it, as entries the columns' `M⁻¹ b` multiplies, or by
    // the inward sums, whichever [`entries_below_pay`] estimates the fewer operations.
    // With the loop stage, the whole entries (`M⁻¹` stays out of the graph): the rows above
    // each column's joint are the outward sums of the identity.
    let (mut summed_q, mut summed_v, (dq, dv)) = if loops {
        let (zero, one) = (g.zero(), g.one());
        let identity: Vec<Vec<Id>> = (0..nf)
            .map(|r| (0..nf).map(|c| if r == c { one } else { zero }).collect())
            .collect();
        let (above_q, above_v) = parts.above_times(g, tree, &identity);
        let (mut dq, mut dv) = parts.below(g, tree);
        for (whole, above) in [(&mut dq, above_q), (&mut dv, above_v)] {
            for (row, add) in whole.iter_mut().zip(above) {
                for (e, a) in row.iter_mut().zip(add) {
                    *e = g.add(*e, a);
                }
            }
        }
        let nc = tree.coords.len();
        (vec![vec![zero; nc]; nf], vec![vec![zero; nc]; nf], (dq, dv))
    } else {
        let (q, v) = parts.above_times(g, tree, &inverse);
        (q, v, (Vec::new(), Vec::new()))
    };
    let (dq, dv) = if loops {
        (dq, dv)
    } else if entries_below_pay(tree) {
        parts.below(g, tree)
    } else {
        let (below_q, below_v) = parts.below_times(g, tree, &inverse);
        for (sum, part) in [(&mut summed_q, below_q), (&mut summed_v, below_v)] {
            for (row, add) in sum.iter_mut().zip(part) {
                for (e, a) in row.iter_mut().zip(add) {
                    *e = g.add(*e, a);
                }
            }
        }
        let zero = g.zero();
        (vec![vec![zero; nc]; nf], vec![vec![zero; nc]; nf])
    };
    let zero = g.zero();
    // What the columns' motion is, in the states and inputs: each coordinate's angle, rate and
    // (when not free) acceleration, and the base's acceleration.
    let motion: Vec<Id> = tree
        .coords
        .iter()
        .flat_map(|c| {
            let free = matches!(c.motion, Motion::Free { .. });
            [c.q, c.qd, if free { zero } else { c.qdd }]
        })
        .chain(tree.base_accel)
        .collect();
    let flat: Vec<Id> = [&dq, &dv, &parts.da, &summed_q, &summed_v, &inverse]
        .into_iter()
        .flat_map(|m| m.iter().flatten().copied())
        .chain(parts.d_base.iter().flatten().copied())
        .chain(parts.applied.iter().copied())
        .chain(qdd.iter().copied())
        .chain(motion.iter().copied())
        .collect();
    let inverse_len = inverse.len() * nf;
    let mut sub = g.substitute(&flat, rates).into_iter();
    let mut take = |k: usize| sub.by_ref().take(k).collect::<Vec<Id>>();
    let rows =
        |v: Vec<Id>, w: usize| -> Vec<Vec<Id>> { v.chunks(w.max(1)).map(<[Id]>::to_vec).collect() };
    let dq = rows(take(nf * nc), nc);
    let dv = rows(take(nf * nc), nc);
    let da = rows(take(nf * nc), nc);
    let summed_q = rows(take(nf * nc), nc);
    let summed_v = rows(take(nf * nc), nc);
    let inverse = rows(take(inverse_len), nf);
    let d_base = rows(take(nf * 3), 3);
    let applied = take(nf);
    let accel = take(nf);
    let motion = take(3 * nc + 3);

    let dense = |g: &mut Graph, fs: &[Id]| {
        let mut m = vec![vec![g.zero(); vars.len()]; fs.len()];
        for (i, j, e) in g.jacobian(fs, vars) {
            m[i][j] = e;
        }
        m
    };
    let d_applied = dense(g, &applied);
    let d_motion = dense(g, &motion);

    let mut columns: Vec<Vec<Id>> = vec![Vec::with_capacity(vars.len()); nf];
    let mut rhs_columns: Vec<Vec<Id>> = Vec::new();
    for c in 0..vars.len() {
        let b: Vec<Id> = (0..nf)
            .map(|k| {
                let mut terms: Vec<(Id, Id)> = Vec::with_capacity(3 * nc + 3);
                for j in 0..nc {
                    terms.push((dq[k][j], d_motion[3 * j][c]));
                    terms.push((dv[k][j], d_motion[3 * j + 1][c]));
                    terms.push((da[k][j], d_motion[3 * j + 2][c]));
                }
                for m in 0..3 {
                    terms.push((d_base[k][m], d_motion[3 * nc + m][c]));
                }
                let t = g.dot(&terms);
                g.sub(d_applied[k][c], t)
            })
            .collect();
        if loops {
            rhs_columns.push(b);
            continue;
        }
        for (r, (col, row)) in columns.iter_mut().zip(&inverse).enumerate() {
            let pairs: Vec<(Id, Id)> = row.iter().copied().zip(b.iter().copied()).collect();
            let below = g.dot(&pairs);
            let above: Vec<(Id, Id)> = (0..nc)
                .flat_map(|j| {
                    [
                        (summed_q[r][j], d_motion[3 * j][c]),
                        (summed_v[r][j], d_motion[3 * j + 1][c]),
                    ]
                })
                .collect();
            let above = g.dot(&above);
            col.push(g.sub(below, above));
        }
    }
    // The mass matrix: the acceleration partials on the free columns, in free order.
    let mut free_coord = vec![0; nf];
    for (c, coord) in tree.coords.iter().enumerate() {
        if let Motion::Free { index } = coord.motion {
            free_coord[index] = c;
        }
    }
    let mass: Vec<Vec<Id>> = da
        .iter()
        .map(|row| free_coord.iter().map(|&c| row[c]).collect())
        .collect();
    let stage = loops.then(|| {
        let nv = vars.len();
        let base = (layout.n_vars() + nf) as u32;
        // a column of zero right-hand sides solves to zeros: no placeholders there
        let zero_column: Vec<bool> = rhs_columns
            .iter()
            .map(|b| b.iter().all(|&e| g.is_const(e, 0.0)))
            .collect();
        for (k, col) in columns.iter_mut().enumerate() {
            *col = (0..nv)
                .map(|c| match zero_column[c] {
                    true => g.zero(),
                    false => g.var(base + (k * nv + c) as u32),
                })
                .collect();
        }
        SolveStage {
            free: nf,
            columns: nv,
            base,
            mass: (0..nf)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| mass[i][j])
                .collect(),
            rhs: (0..nf)
                .flat_map(|k| rhs_columns.iter().map(move |b| b[k]))
                .collect(),
        }
    });
    let mut seeds: Vec<(Id, Vec<Id>)> = Vec::with_capacity(nf);
    for (&node, col) in accel.iter().zip(columns) {
        let seeded = matches!(g.node(node), Node::Const(_) | Node::Var(_))
            || seeds.iter().any(|s| s.0 == node);
        if !seeded {
            seeds.push((node, col));
        }
    }
    Some((seeds, stage))
}

/// Whether forming the Newton–Euler partials' entries at and below each joint and letting the
/// dense `M⁻¹` multiply them costs fewer operations than [`below_times`](super::rnea_derivatives::RneaPartials::below_times)'s sums,
/// by a count per pair of joints (four 6-vector dots, then two multiply-adds per row of `M⁻¹`
/// and per derivative) against one per row and joint (two 6-vector updates and four dots): the
/// entries pay for short chains, the sums from about two dozen joints in a line.
fn entries_below_pay(tree: &Tree) -> bool {
    let nf = tree.n_free();
    let joints = tree.links.iter().filter(|l| l.coord.is_some()).count();
    let pairs: usize = (0..tree.links.len())
        .filter(|&d| tree.free_index(d).is_some())
        .map(|d| {
            std::iter::successors(Some(d), |&u| tree.links[u].parent)
                .filter(|&u| tree.links[u].coord.is_some())
                .count()
        })
        .sum();
    pairs * (47 + 4 * nf) <= nf * (24 * nf + 47 * joints)
}

/// True when the tree's geometry and inertias depend on time and parameters only, and each
/// coordinate turns one link.
fn geometry_is_fixed(g: &Graph, tree: &Tree, layout: &Layout) -> bool {
    let mut fixed: Vec<Id> = Vec::new();
    for link in &tree.links {
        fixed.extend(link.offset);
        if let Some(b) = &link.body {
            fixed.push(b.mass);
            fixed.extend(b.com);
            fixed.extend(b.inertia.iter().flatten());
        }
    }
    let one_link_each = tree.coords.iter().enumerate().all(|(ci, c)| {
        tree.links.iter().filter(|l| l.coord == Some(ci)).count() == 1 && c.link < tree.links.len()
    });
    one_link_each && only_time_and_params(g, layout, &fixed)
}

fn only_time_and_params(g: &Graph, layout: &Layout, ids: &[Id]) -> bool {
    g.reachable(ids).into_iter().all(|id| match g.node(id) {
        Node::Var(v) => {
            (v as usize) < layout.n_vars()
                && matches!(layout.classify(v), VarKind::Time | VarKind::Param(_))
        }
        _ => true,
    })
}
