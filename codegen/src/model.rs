//! The derived model: variable layout, names and units, the expressions of every generated
//! function (right-hand side, mass matrix, forcing, outputs, energy, Jacobians, descriptor
//! form) in one shared graph, and the bodies' kinematics the equations report shows.

use std::collections::HashMap;

use gimbalgen_spec::Spec;

use crate::error::CodegenError;
use crate::expr::{Entry, Graph, Id, OpCount, Tape};
pub use crate::layout::{Layout, ParamInfo, Signal, VarKind};
use crate::lower::{Lowered, SpeedDef, lower};
pub use crate::mechanics::analytical_jacobian::JacobianMethod;
use crate::mechanics::analytical_jacobian::{Recursion, state_input_jacobians};
use crate::mechanics::spatial::{V3, v_add, v_const, v_cross, v_dot};
use crate::mechanics::tree::Motion;
use crate::mechanics::{aba::aba, crba::mass_matrix, energy, rnea::forcing};
use crate::requirements::ParamRequirement;
use crate::solve_stage::{JacobianSolve, SolveStage};

/// A model with its equations derived.
#[derive(Debug, Clone)]
pub struct DerivedModel {
    /// Model name (the generated module's name).
    pub name: String,
    /// Model documentation from the spec.
    pub doc: String,
    /// Unit names (length, mass, force, time).
    pub units: (&'static str, &'static str, &'static str, &'static str),
    /// Variables and names.
    pub layout: Layout,
    /// Output signals.
    pub outputs: Vec<Signal>,
    /// The shared expression graph.
    pub graph: Graph,
    /// `xdot = f(t, x, u, p)`.
    pub rhs: Vec<Id>,
    /// `M(q)`, row-major over the speeds.
    pub mass_matrix: Vec<Vec<Id>>,
    /// `f(q, q̇, u, t)` with `M q̈ = f`.
    pub forcing: Vec<Id>,
    /// `y = h(t, x, u, p)`.
    pub output_exprs: Vec<Id>,
    /// Total energy: kinetic + gravitational + springs.
    pub energy: Id,
    /// `A = ∂f/∂x`, structurally nonzero entries in row-major order (empty until
    /// [`DerivedModel::linearize`], as are the other Jacobians and the descriptor form).
    pub jac_a: Vec<Entry>,
    /// `B = ∂f/∂u`.
    pub jac_b: Vec<Entry>,
    /// How `A` and `B` were derived (forward mode when the analytical route does not apply).
    pub jacobian_method: JacobianMethod,
    /// The loop stage of the analytical route ([`crate::solve_stage`]), when it took one: the
    /// speeds' rows of `A` and `B` are then its placeholders.
    pub solve_stage: Option<SolveStage>,
    /// `C = ∂h/∂x`.
    pub jac_c: Vec<Entry>,
    /// `D = ∂h/∂u`.
    pub jac_d: Vec<Entry>,
    /// Descriptor form `M_d ẋ = K x + C u` of the linearization: `M_d`, with Kane's mass matrix
    /// `Wᵀ M W` (`W = ∂q̇/∂w`) in the speed rows and identity elsewhere (`K = M_d A` and
    /// `C = M_d B` are numeric products of it with the Jacobians).
    pub desc_m: Vec<Entry>,
    /// Terms not differentiable everywhere (Coulomb and Dahl `sgn(q̇)`, LuGre `|q̇|`): the
    /// linearization takes their derivative as zero, valid away from the switching surface
    /// `q̇ = 0`.
    pub nonsmooth: Vec<String>,
    /// Each body's velocities, in the coordinates and the placeholder variables of their rates
    /// (variable `layout.n_vars() + k` is the rate of free coordinate `k`).
    pub kinematics: Vec<BodyKinematics>,
    /// The physical requirements on parameter values (from the spec's validation), checked by
    /// [`Evaluator::check_params`](crate::Evaluator::check_params) and by the generated
    /// `check_parameters`.
    pub requirements: Vec<ParamRequirement>,
    /// What the analytical Jacobians need of the derivation, until [`DerivedModel::linearize`]
    /// takes it (so `None` once the Jacobians and the descriptor form are there).
    recursion: Option<Recursion>,
}

/// A body's velocities relative to the base frame, in its axes.
#[derive(Debug, Clone)]
pub struct BodyKinematics {
    /// The body's name.
    pub body: String,
    /// Its angular velocity.
    pub angular_velocity: V3,
    /// The velocity of its centre of mass, when it has mass.
    pub com_velocity: Option<V3>,
}

impl DerivedModel {
    /// Validates a spec and derives its equations of motion and their linearization, with the
    /// Jacobians by the analytical derivatives of the recursive algorithms where the model
    /// allows it.
    pub fn derive(spec: &Spec) -> Result<DerivedModel, CodegenError> {
        DerivedModel::derive_with(spec, JacobianMethod::default())
    }

    /// [`DerivedModel::derive`] with the Jacobians `A`, `B` by `method`.
    pub fn derive_with(spec: &Spec, method: JacobianMethod) -> Result<DerivedModel, CodegenError> {
        let mut model = DerivedModel::derive_equations(spec)?;
        model.linearize_with(method);
        Ok(model)
    }

    /// Validates a spec and derives its equations of motion, without the linearization (the
    /// Jacobians are empty until [`DerivedModel::linearize`]): of a long chain the Jacobians
    /// are most of the work and most of the graph.
    pub fn derive_equations(spec: &Spec) -> Result<DerivedModel, CodegenError> {
        let resolved = gimbalgen_spec::validate(spec, "")?;
        let mut lowered = lower(&resolved)?;
        let mut graph = std::mem::take(&mut lowered.graph);
        let tree = &lowered.tree;
        let layout = &lowered.layout;
        let nf = tree.n_free();

        // Everything below is in the free coordinates' rates (placeholder variables) first.
        let (qdd, acc) = aba(&mut graph, tree);
        let kin = tree.kinematics(&mut graph);
        let mut speed_expr = Vec::with_capacity(nf);
        let mut speed_rate = Vec::with_capacity(nf);
        for sp in &lowered.speeds {
            match sp.def {
                SpeedDef::RateOf(k) => {
                    speed_expr.push(graph.var(lowered.qd_vars[k]));
                    speed_rate.push(qdd[k]);
                }
                SpeedDef::BodyRate { link, axis } => {
                    let a = v_const(&mut graph, axis);
                    speed_expr.push(v_dot(&mut graph, kin.vel[link].ang, a));
                    speed_rate.push(v_dot(&mut graph, acc[link].ang, a));
                }
            }
        }
        let speed_vars: Vec<Id> = layout
            .speed_states
            .iter()
            .map(|&i| graph.var(layout.state_var(i)))
            .collect();
        let rates = solve_rates(&mut graph, &lowered, &speed_expr, &speed_vars)?;

        let mass = mass_matrix(&mut graph, tree);
        let forcing = forcing(&mut graph, tree);
        let kinetic = energy::kinetic(&mut graph, tree);
        let potential = energy::gravitational(&mut graph, tree);
        let e = graph.add(kinetic, potential);
        let energy = graph.add(e, lowered.spring_energy);

        // Replace the placeholder rates by what the speeds give, in every expression at once.
        let map: HashMap<u32, Id> = lowered
            .qd_vars
            .iter()
            .copied()
            .zip(rates.iter().copied())
            .collect();
        let mut roots: Vec<Id> = Vec::new();
        roots.extend(&rates);
        roots.extend(&speed_rate);
        roots.extend(lowered.aux.iter().map(|a| a.1));
        roots.extend(&lowered.outputs);
        roots.extend(mass.iter().flatten());
        roots.extend(&forcing);
        roots.push(energy);
        let sub = graph.substitute(&roots, &map);
        let mut it = sub.into_iter();
        let mut take = |n: usize| it.by_ref().take(n).collect::<Vec<Id>>();
        let rates = take(nf);
        let speed_rate = take(nf);
        let aux_rate = take(lowered.aux.len());
        let output_exprs = take(lowered.outputs.len());
        let mass_flat = take(nf * nf);
        let forcing = take(nf);
        let energy = take(1)[0];

        let zero = graph.zero();
        let mut rhs = vec![zero; layout.states.len()];
        for k in 0..nf {
            rhs[lowered.layout.coordinate_states[k]] = rates[k];
            rhs[lowered.layout.speed_states[k]] = speed_rate[k];
        }
        for (k, &(i, _)) in lowered.aux.iter().enumerate() {
            rhs[i] = aux_rate[k];
        }
        let mass_matrix: Vec<Vec<Id>> = mass_flat
            .chunks(nf.max(1))
            .map(|r| r.to_vec())
            .take(nf)
            .collect();

        let outputs = spec
            .outputs
            .iter()
            .map(|o| Signal {
                name: o.name.clone(),
                unit: o.unit.clone(),
                doc: o.doc.clone(),
            })
            .chain(lowered.element_outputs.iter().cloned())
            .collect();
        let mut kinematics = Vec::with_capacity(spec.bodies.len());
        for (bi, body) in spec.bodies.iter().enumerate() {
            let Some(link) = tree.links.iter().rposition(|l| l.spec_body == bi) else {
                continue;
            };
            let vel = kin.vel[link];
            let mut com_velocity = None;
            if let Some(mp) = tree.links[link].body.as_ref()
                && !graph.is_const(mp.mass, 0.0)
            {
                let turn = v_cross(&mut graph, vel.ang, mp.com);
                com_velocity = Some(v_add(&mut graph, vel.lin, turn));
            }
            kinematics.push(BodyKinematics {
                body: body.name.clone(),
                angular_velocity: vel.ang,
                com_velocity,
            });
        }
        Ok(DerivedModel {
            name: spec.name.clone(),
            doc: spec.doc.clone(),
            units: spec.units.names(),
            layout: lowered.layout,
            outputs,
            graph,
            rhs,
            mass_matrix,
            forcing,
            output_exprs,
            energy,
            jac_a: Vec::new(),
            jac_b: Vec::new(),
            jacobian_method: JacobianMethod::default(),
            solve_stage: None,
            jac_c: Vec::new(),
            jac_d: Vec::new(),
            desc_m: Vec::new(),
            nonsmooth: lowered.nonsmooth.clone(),
            kinematics,
            requirements: lowered.requirements,
            recursion: Some(Recursion {
                tree: lowered.tree,
                qdd,
                rates: map,
            }),
        })
    }

    /// Adds the linearization, once, by the default [`JacobianMethod`].
    pub fn linearize(&mut self) {
        self.linearize_with(JacobianMethod::default());
    }

    /// Adds the linearization, once: the Jacobians `A, B` by `method`, `C, D` by
    /// differentiating the outputs, and the descriptor form.
    pub fn linearize_with(&mut self, method: JacobianMethod) {
        self.linearize_solving(method, JacobianSolve::default());
    }

    /// [`DerivedModel::linearize_with`], the analytical route solving `M⁻¹` as `solve` says.
    pub fn linearize_solving(&mut self, method: JacobianMethod, solve: JacobianSolve) {
        let Some(recursion) = self.recursion.take() else {
            return;
        };
        let graph = &mut self.graph;
        let layout = &self.layout;
        let state_vars: Vec<u32> = (0..layout.states.len())
            .map(|i| layout.state_var(i))
            .collect();
        let input_vars: Vec<u32> = (0..layout.inputs.len())
            .map(|i| layout.input_var(i))
            .collect();
        (
            self.jac_a,
            self.jac_b,
            self.jacobian_method,
            self.solve_stage,
        ) = state_input_jacobians(
            graph,
            &recursion,
            layout,
            &self.rhs,
            &state_vars,
            &input_vars,
            method,
            solve,
        );
        self.jac_c = graph.jacobian(&self.output_exprs, &state_vars);
        self.jac_d = graph.jacobian(&self.output_exprs, &input_vars);
        self.desc_m = descriptor_mass(graph, layout, &self.rhs, &self.mass_matrix);
    }

    /// Whether the Jacobians and the descriptor form are derived ([`DerivedModel::linearize`]).
    pub fn is_linearized(&self) -> bool {
        self.recursion.is_none()
    }

    /// Operation count of the right-hand side.
    pub fn rhs_ops(&self) -> OpCount {
        OpCount::of(&self.graph, &self.rhs)
    }

    /// The expressions of a Jacobian's nonzero entries.
    pub fn entry_exprs(entries: &[Entry]) -> Vec<Id> {
        entries.iter().map(|e| e.2).collect()
    }

    /// The mass matrix entries, row-major.
    pub fn mass_matrix_flat(&self) -> Vec<Id> {
        self.mass_matrix.iter().flatten().copied().collect()
    }
}

/// The free coordinates' rates in terms of the speed states: solves `Y(q) q̇ = w - z(q, t)`,
/// where `w_j = Y_j· q̇ + z_j` are the speeds' definitions, by Gaussian elimination over the
/// graph with pivots chosen where the spec's initial state makes them largest.
// Row operations index two rows of `a` at once.
#[allow(clippy::needless_range_loop)]
fn solve_rates(
    graph: &mut Graph,
    lowered: &Lowered,
    speed_expr: &[Id],
    speed_vars: &[Id],
) -> Result<Vec<Id>, CodegenError> {
    let n = speed_expr.len();
    let qd = &lowered.qd_vars;
    // The common case: each speed is one coordinate's rate.
    let direct: Option<Vec<Id>> = (0..n)
        .map(|k| {
            lowered
                .speeds
                .iter()
                .position(|s| s.def == SpeedDef::RateOf(k))
                .map(|j| speed_vars[j])
        })
        .collect();
    if let Some(rates) = direct {
        return Ok(rates);
    }
    let zeros: HashMap<u32, Id> = qd.iter().map(|&v| (v, graph.zero())).collect();
    let z = graph.substitute(speed_expr, &zeros);
    let mut a: Vec<Vec<Id>> = speed_expr
        .iter()
        .map(|&w| qd.iter().map(|&v| graph.diff(w, v)).collect())
        .collect();
    let mut b: Vec<Id> = (0..n).map(|j| graph.sub(speed_vars[j], z[j])).collect();

    let layout = &lowered.layout;
    let mut reference = vec![0.0; layout.n_vars() + n];
    for (i, &v) in layout.initial.iter().enumerate() {
        reference[layout.state_var(i) as usize] = v;
    }
    for (i, p) in layout.params.iter().enumerate() {
        reference[layout.param_var(i) as usize] = p.default;
    }
    let value = |graph: &Graph, id: Id| {
        let tape = Tape::compile(graph, &[id]);
        let mut out = [0.0];
        tape.eval(&reference, &mut out, &mut tape.workspace());
        out[0]
    };
    for col in 0..n {
        let (best, size) = (col..n)
            .map(|r| (r, value(graph, a[r][col]).abs()))
            .fold((col, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if size.is_nan() || size <= 1e-9 {
            return Err(CodegenError::field(
                "speeds".into(),
                format!(
                    "the speeds do not determine the rate of `{}` at the initial state (the map from \
                     coordinate rates to speeds is singular there); choose speeds that are independent",
                    lowered
                        .tree
                        .coords
                        .iter()
                        .find(|c| c.motion == Motion::Free { index: col })
                        .map_or("?", |c| c.name.as_str())
                ),
            ));
        }
        a.swap(col, best);
        b.swap(col, best);
        for r in col + 1..n {
            if graph.is_const(a[r][col], 0.0) {
                continue;
            }
            let f = graph.div(a[r][col], a[col][col]);
            for j in col + 1..n {
                let p = graph.mul(f, a[col][j]);
                a[r][j] = graph.sub(a[r][j], p);
            }
            let p = graph.mul(f, b[col]);
            b[r] = graph.sub(b[r], p);
        }
    }
    let mut x = vec![graph.zero(); n];
    for i in (0..n).rev() {
        let mut acc = b[i];
        for j in i + 1..n {
            let p = graph.mul(a[i][j], x[j]);
            acc = graph.sub(acc, p);
        }
        x[i] = graph.div(acc, a[i][i]);
    }
    Ok(x)
}

/// The mass matrix `M_d` of the descriptor form of the linearization: Kane's `Wᵀ M W` on the
/// speed rows and columns, identity on the others. (`K = M_d A` and `C = M_d B` are products
/// taken numerically, by the emitted code and the evaluator alike: as expressions they were
/// `n³` nodes that only repeat the Jacobians.)
fn descriptor_mass(graph: &mut Graph, layout: &Layout, rhs: &[Id], mass: &[Vec<Id>]) -> Vec<Entry> {
    let ns = layout.states.len();
    let rates: Vec<Id> = layout.coordinate_states.iter().map(|&i| rhs[i]).collect();
    let speed_vars: Vec<u32> = layout
        .speed_states
        .iter()
        .map(|&i| layout.state_var(i))
        .collect();
    let nf = rates.len();
    let zero = graph.zero();
    let w: Vec<Vec<Id>> = rates
        .iter()
        .map(|&r| speed_vars.iter().map(|&v| graph.diff(r, v)).collect())
        .collect();
    // M W, then Wᵀ (M W)
    let mw: Vec<Vec<Id>> = (0..nf)
        .map(|i| {
            (0..nf)
                .map(|j| {
                    let pairs: Vec<(Id, Id)> = (0..nf).map(|k| (mass[i][k], w[k][j])).collect();
                    graph.dot(&pairs)
                })
                .collect()
        })
        .collect();
    let mut md = vec![vec![zero; ns]; ns];
    for (i, row) in md.iter_mut().enumerate() {
        row[i] = graph.one();
    }
    for a in 0..nf {
        for b in 0..nf {
            let pairs: Vec<(Id, Id)> = (0..nf).map(|k| (w[k][a], mw[k][b])).collect();
            md[layout.speed_states[a]][layout.speed_states[b]] = graph.dot(&pairs);
        }
    }
    md.iter()
        .enumerate()
        .flat_map(|(i, row)| row.iter().enumerate().map(move |(j, &v)| (i, j, v)))
        .filter(|e| !graph.is_const(e.2, 0.0))
        .collect()
}
