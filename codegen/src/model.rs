//! The derived model: variable layout, names and units, and the expressions of every generated
//! function (right-hand side, mass matrix, forcing, outputs, energy) in one shared graph.

use gimbalgen_spec::Spec;

use crate::error::CodegenError;
use crate::expr::{Entry, Graph, Id, OpCount};
use crate::lower::lower;
use crate::mechanics::{aba::aba, crba::mass_matrix, energy, rnea::forcing};

/// A named signal (state, input or output) with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Name.
    pub name: String,
    /// Unit, free text.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

/// A numeric parameter (a field of the generated `Params`).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamInfo {
    /// Name.
    pub name: String,
    /// Unit, free text.
    pub unit: String,
    /// What it is.
    pub doc: String,
    /// Default value from the spec.
    pub default: f64,
}

/// Variable layout: variable 0 is `t`, then the states, the inputs, the numeric parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// States: free coordinates, then their rates.
    pub states: Vec<Signal>,
    /// Inputs.
    pub inputs: Vec<Signal>,
    /// Numeric parameters.
    pub params: Vec<ParamInfo>,
    /// Default initial state.
    pub initial: Vec<f64>,
    /// Number of generalized speeds (free coordinates).
    pub n_speeds: usize,
}

impl Layout {
    /// Total number of variables.
    pub fn n_vars(&self) -> usize {
        1 + self.states.len() + self.inputs.len() + self.params.len()
    }

    /// Variable of state `i`.
    pub fn state_var(&self, i: usize) -> u32 {
        (1 + i) as u32
    }

    /// Variable of input `i`.
    pub fn input_var(&self, i: usize) -> u32 {
        (1 + self.states.len() + i) as u32
    }

    /// Variable of numeric parameter `i`.
    pub fn param_var(&self, i: usize) -> u32 {
        (1 + self.states.len() + self.inputs.len() + i) as u32
    }

    /// What variable `v` is.
    pub fn classify(&self, v: u32) -> VarKind {
        let v = v as usize;
        let (ns, ni) = (self.states.len(), self.inputs.len());
        if v == 0 {
            VarKind::Time
        } else if v <= ns {
            VarKind::State(v - 1)
        } else if v <= ns + ni {
            VarKind::Input(v - 1 - ns)
        } else {
            VarKind::Param(v - 1 - ns - ni)
        }
    }

    /// Packs `(t, x, u, p)` into a variable vector.
    pub fn pack(&self, t: f64, x: &[f64], u: &[f64], p: &[f64], vars: &mut Vec<f64>) {
        vars.clear();
        vars.push(t);
        vars.extend_from_slice(x);
        vars.extend_from_slice(u);
        vars.extend_from_slice(p);
    }
}

/// The kind of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    /// Time `t`.
    Time,
    /// State number.
    State(usize),
    /// Input number.
    Input(usize),
    /// Numeric parameter number.
    Param(usize),
}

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
    /// `A = ∂f/∂x`, structurally nonzero entries in row-major order.
    pub jac_a: Vec<Entry>,
    /// `B = ∂f/∂u`.
    pub jac_b: Vec<Entry>,
    /// `C = ∂h/∂x`.
    pub jac_c: Vec<Entry>,
    /// `D = ∂h/∂u`.
    pub jac_d: Vec<Entry>,
}

impl DerivedModel {
    /// Derives the equations of motion of a (validated) spec.
    pub fn derive(spec: &Spec) -> Result<DerivedModel, CodegenError> {
        let lowered = lower(spec)?;
        let mut graph = lowered.graph;
        let tree = &lowered.tree;
        let qdd = aba(&mut graph, tree);
        let nf = tree.n_free();
        let mut rhs = Vec::with_capacity(2 * nf);
        rhs.extend((0..nf).map(|i| graph.var(lowered.layout.state_var(nf + i))));
        rhs.extend(qdd);
        let mass_matrix = mass_matrix(&mut graph, tree);
        let forcing = forcing(&mut graph, tree);
        let kinetic = energy::kinetic(&mut graph, tree);
        let potential = energy::gravitational(&mut graph, tree);
        let e = graph.add(kinetic, potential);
        let energy = graph.add(e, lowered.spring_energy);
        let state_vars: Vec<u32> = (0..lowered.layout.states.len())
            .map(|i| lowered.layout.state_var(i))
            .collect();
        let input_vars: Vec<u32> = (0..lowered.layout.inputs.len())
            .map(|i| lowered.layout.input_var(i))
            .collect();
        let jac_a = graph.jacobian(&rhs, &state_vars);
        let jac_b = graph.jacobian(&rhs, &input_vars);
        let jac_c = graph.jacobian(&lowered.outputs, &state_vars);
        let jac_d = graph.jacobian(&lowered.outputs, &input_vars);
        let outputs = spec
            .outputs
            .iter()
            .map(|o| Signal {
                name: o.name.clone(),
                unit: o.unit.clone(),
                doc: o.doc.clone(),
            })
            .collect();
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
            output_exprs: lowered.outputs,
            energy,
            jac_a,
            jac_b,
            jac_c,
            jac_d,
        })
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
