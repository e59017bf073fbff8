//! Runs a model without compiling it: the derived expressions compiled to tapes. The CLI's
//! `eval` and `simulate` use it, and tests hold the emitted Rust against it.

use gimbalgen_spec::Spec;

use crate::error::CodegenError;
use crate::expr::{Entry, Id, Tape};
use crate::model::DerivedModel;

/// A model's functions as tapes, with parameter values.
#[derive(Debug, Clone)]
pub struct Evaluator {
    /// The derived model (names, layout, expressions).
    pub model: DerivedModel,
    /// Numeric parameter values, in the layout's order (defaults from the spec).
    pub params: Vec<f64>,
    rhs: Tape,
    outputs: Tape,
    mass_matrix: Tape,
    forcing: Tape,
    energy: Tape,
    jacobians: Tape,
    output_jacobians: Tape,
    descriptor: Tape,
    /// The loop stage's mass matrix and right-hand sides ([`crate::solve_stage`]).
    stage: Tape,
}

/// Scratch memory for evaluator calls: one slot array per function. Make one per thread with
/// [`Evaluator::workspace`] and reuse it; calls then do not allocate.
#[derive(Debug, Clone)]
pub struct Workspace {
    vars: Vec<f64>,
    work: [Vec<f64>; 8],
    entries: Vec<f64>,
    /// `A` and `B` for the descriptor form's products.
    jacobians: (Vec<f64>, Vec<f64>),
    /// The loop stage's work slots and values.
    stage: (Vec<f64>, Vec<f64>),
}

#[derive(Clone, Copy)]
enum Func {
    Rhs = 0,
    Outputs = 1,
    MassMatrix = 2,
    Forcing = 3,
    Energy = 4,
    Jacobians = 5,
    OutputJacobians = 6,
    Descriptor = 7,
}

impl Evaluator {
    /// Derives a (validated) spec and compiles its tapes.
    pub fn from_spec(spec: &Spec) -> Result<Evaluator, CodegenError> {
        Ok(Evaluator::new(DerivedModel::derive(spec)?))
    }

    /// Compiles the tapes of a derived model, linearizing it first if it is not
    /// ([`DerivedModel::linearize`]).
    pub fn new(mut model: DerivedModel) -> Evaluator {
        model.linearize();
        Evaluator::equations(model)
    }

    /// Compiles the tapes of a derived model as it is: when it is not linearized (from
    /// [`DerivedModel::derive_equations`]), the Jacobian calls panic, and compiling costs only
    /// the equations.
    pub fn equations(model: DerivedModel) -> Evaluator {
        let g = &model.graph;
        Evaluator {
            params: model.layout.params.iter().map(|p| p.default).collect(),
            rhs: Tape::compile(g, &model.rhs),
            outputs: Tape::compile(g, &model.output_exprs),
            mass_matrix: Tape::compile(g, &model.mass_matrix_flat()),
            forcing: Tape::compile(g, &model.forcing),
            energy: Tape::compile(g, &[model.energy]),
            jacobians: Tape::compile(g, &entries(&[&model.jac_a, &model.jac_b])),
            output_jacobians: Tape::compile(g, &entries(&[&model.jac_c, &model.jac_d])),
            descriptor: Tape::compile(g, &entries(&[&model.desc_m])),
            stage: Tape::compile(
                g,
                &model
                    .solve_stage
                    .as_ref()
                    .map(|s| s.roots())
                    .unwrap_or_default(),
            ),
            model,
        }
    }

    /// Sets a numeric parameter by name; `false` if there is none.
    pub fn set_param(&mut self, name: &str, value: f64) -> bool {
        match self.model.layout.params.iter().position(|p| p.name == name) {
            Some(i) => {
                self.params[i] = value;
                true
            }
            None => false,
        }
    }

    fn tapes(&self) -> [&Tape; 8] {
        [
            &self.rhs,
            &self.outputs,
            &self.mass_matrix,
            &self.forcing,
            &self.energy,
            &self.jacobians,
            &self.output_jacobians,
            &self.descriptor,
        ]
    }

    /// A workspace for this evaluator's calls.
    pub fn workspace(&self) -> Workspace {
        Workspace {
            vars: Vec::with_capacity(self.model.layout.n_vars()),
            work: self.tapes().map(|t| t.workspace()),
            entries: Vec::new(),
            jacobians: (Vec::new(), Vec::new()),
            stage: (self.stage.workspace(), Vec::new()),
        }
    }

    fn run(&self, f: Func, t: f64, x: &[f64], u: &[f64], out: &mut [f64], ws: &mut Workspace) {
        let tape = self.tapes()[f as usize];
        self.model.layout.pack(t, x, u, &self.params, &mut ws.vars);
        if let (Func::Jacobians, Some(stage)) = (f, &self.model.solve_stage) {
            // the placeholders of the loop stage: its solution, after the layout's variables
            let (work, values) = &mut ws.stage;
            values.resize(stage.mass.len() + stage.rhs.len(), 0.0);
            self.stage.eval(&ws.vars, values, work);
            let solution = stage.solve(values);
            ws.vars.resize(stage.base as usize, 0.0);
            ws.vars.extend(solution);
        }
        tape.eval(&ws.vars, out, &mut ws.work[f as usize]);
    }

    /// `xdot = f(t, x, u)`.
    pub fn rhs(&self, t: f64, x: &[f64], u: &[f64], xdot: &mut [f64], ws: &mut Workspace) {
        self.run(Func::Rhs, t, x, u, xdot, ws);
    }

    /// `y = h(t, x, u)`.
    pub fn outputs(&self, t: f64, x: &[f64], u: &[f64], y: &mut [f64], ws: &mut Workspace) {
        self.run(Func::Outputs, t, x, u, y, ws);
    }

    /// The mass matrix, row-major (`n_speeds²` values).
    pub fn mass_matrix(&self, t: f64, x: &[f64], u: &[f64], m: &mut [f64], ws: &mut Workspace) {
        self.run(Func::MassMatrix, t, x, u, m, ws);
    }

    /// The forcing of `M q̈ = f`.
    pub fn forcing(&self, t: f64, x: &[f64], u: &[f64], f: &mut [f64], ws: &mut Workspace) {
        self.run(Func::Forcing, t, x, u, f, ws);
    }

    /// Total energy.
    pub fn energy(&self, t: f64, x: &[f64], u: &[f64], ws: &mut Workspace) -> f64 {
        let mut e = [0.0];
        self.run(Func::Energy, t, x, u, &mut e, ws);
        e[0]
    }
}

fn entries(sets: &[&Vec<Entry>]) -> Vec<Id> {
    sets.iter().flat_map(|s| s.iter().map(|e| e.2)).collect()
}

impl Evaluator {
    /// `A = ∂f/∂x` (row-major `n_states²`) and `B = ∂f/∂u` (row-major `n_states × n_inputs`).
    ///
    /// # Panics
    ///
    /// When the model is not linearized (an evaluator from [`Evaluator::equations`] of a model
    /// from [`DerivedModel::derive_equations`]); so do the other Jacobian calls.
    pub fn jacobians(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        a: &mut [f64],
        b: &mut [f64],
        ws: &mut Workspace,
    ) {
        let m = &self.model;
        self.dense(
            Func::Jacobians,
            t,
            x,
            u,
            &mut [
                (&m.jac_a, a, m.layout.states.len()),
                (&m.jac_b, b, m.layout.inputs.len()),
            ],
            ws,
        );
    }

    /// `C = ∂h/∂x` (row-major `n_outputs × n_states`) and `D = ∂h/∂u`.
    pub fn output_jacobians(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        c: &mut [f64],
        d: &mut [f64],
        ws: &mut Workspace,
    ) {
        let m = &self.model;
        let (ns, ni) = (m.layout.states.len(), m.layout.inputs.len());
        self.dense(
            Func::OutputJacobians,
            t,
            x,
            u,
            &mut [(&m.jac_c, c, ns), (&m.jac_d, d, ni)],
            ws,
        );
    }

    /// The descriptor form `M ẋ = K x + C u` of the linearization: `M`, `K` (row-major
    /// `n_states²`) and `C` (`n_states × n_inputs`).
    #[allow(clippy::too_many_arguments)]
    pub fn descriptor(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        m: &mut [f64],
        k: &mut [f64],
        c: &mut [f64],
        ws: &mut Workspace,
    ) {
        let d = &self.model;
        let (ns, ni) = (d.layout.states.len(), d.layout.inputs.len());
        self.dense(Func::Descriptor, t, x, u, &mut [(&d.desc_m, m, ns)], ws);
        // K = M A and C = M B, summed as the emitted `descriptor` sums them.
        let (mut a, mut b) = std::mem::take(&mut ws.jacobians);
        a.resize(ns * ns, 0.0);
        b.resize(ns * ni, 0.0);
        self.jacobians(t, x, u, &mut a, &mut b, ws);
        for i in 0..ns {
            let row = &m[i * ns..(i + 1) * ns];
            for j in 0..ns {
                k[i * ns + j] = (0..ns).map(|q| row[q] * a[q * ns + j]).sum();
            }
            for j in 0..ni {
                c[i * ni + j] = (0..ns).map(|q| row[q] * b[q * ni + j]).sum();
            }
        }
        ws.jacobians = (a, b);
    }

    fn dense(
        &self,
        f: Func,
        t: f64,
        x: &[f64],
        u: &[f64],
        mats: &mut [(&Vec<Entry>, &mut [f64], usize)],
        ws: &mut Workspace,
    ) {
        assert!(
            self.model.is_linearized(),
            "the Jacobians of `{}` are not derived: build the evaluator with Evaluator::new",
            self.model.name
        );
        let n: usize = mats.iter().map(|m| m.0.len()).sum();
        let mut vals = std::mem::take(&mut ws.entries);
        vals.resize(n, 0.0);
        self.run(f, t, x, u, &mut vals, ws);
        let mut k = 0;
        for (entries, out, cols) in mats.iter_mut() {
            out.fill(0.0);
            let cols = *cols;
            for &(i, j, _) in entries.iter() {
                out[i * cols + j] = vals[k];
                k += 1;
            }
        }
        ws.entries = vals;
    }
}
