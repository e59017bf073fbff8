//! The equations report: a derived model's equations laid out for a reviewer — the kinematics
//! of each body, the mass matrix, the forcing, the right-hand side, the outputs, and the
//! linearized matrices at an operating point as formulas of the parameters — in sections of
//! equations over one expression graph, with the subexpressions each section uses more than
//! once named (by the schedule of [`crate::expr::schedule`], after cancelling common factors
//! with [`crate::expr::cancel`]). The printers in [`crate::emit::markdown`] and
//! [`crate::emit::latex`] write it out through [`crate::emit::section`]. Everything comes from
//! the [`DerivedModel`] (its kinematics too): the spec is not lowered again. The kinematics
//! section is built in `report/kinematics.rs`, the linearized ones in `report/linearized.rs`.
//!
//! ```
//! use gimbalgen_codegen::report::{EquationsReport, OperatingPoint};
//! use gimbalgen_codegen::{DerivedModel, emit};
//!
//! let spec = gimbalgen_spec::from_str(r#"{
//!     "name": "pendulum",
//!     "parameters": [{"name": "l", "value": 2.0}, {"name": "m", "value": 1.0}],
//!     "gravity": [0, 0, "-g"],
//!     "bodies": [{"name": "bob", "parent": "base", "mass": "m", "com": [0, 0, "-l"],
//!                 "joint": {"type": "revolute", "axis": "y", "coordinate": "theta"}}]
//! }"#, "pendulum.json").unwrap();
//! let model = DerivedModel::derive(&spec).unwrap();
//! let report = EquationsReport::new(&model, &OperatingPoint::zero(&model)).unwrap();
//! let text = emit::markdown::render(&report);
//! // The linearized pendulum: d/dt theta_dot = -(g / l) theta.
//! assert!(text.contains("A[theta_dot, theta] = -9.80665 / l"), "{text}");
//! ```

use crate::error::CodegenError;
use crate::expr::cancel::cancel;
use crate::expr::schedule::{MAX_INLINE_DEPTH, temporaries};
use crate::expr::{Graph, Id};
use crate::model::{DerivedModel, ParamInfo, Signal, VarKind};

mod kinematics;
mod linearized;

pub use kinematics::BodyQuantity;
use kinematics::kinematics;
pub use linearized::OperatingPoint;
use linearized::linearized;

/// What a variable of the graph stands for in print.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Symbol {
    /// The spec's name: a state, input, parameter or coordinate, or `t`.
    pub name: String,
    /// True when the symbol is the time derivative of the coordinate `name` (written
    /// `name_dot` in the spec's formulas).
    pub rate: bool,
}

/// The left-hand side of an equation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Lhs {
    /// An output.
    Output(String),
    /// The time derivative of a state.
    Rate(String),
    /// Entry `(row, col)` of a matrix (`M`, `A`, `B`, `C`, `D`), rows and columns named.
    Entry {
        /// The matrix.
        matrix: String,
        /// Row name.
        row: String,
        /// Column name.
        col: String,
    },
    /// Element `row` of a vector (`f`, the forcing).
    Element {
        /// The vector.
        vector: String,
        /// Row name.
        row: String,
    },
    /// Component `axis` (0, 1, 2 for x, y, z) of a body quantity.
    Body {
        /// Which quantity.
        quantity: BodyQuantity,
        /// The body's name.
        body: String,
        /// Axis index.
        axis: usize,
    },
}

/// One equation `lhs = value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    /// What it defines.
    pub lhs: Lhs,
    /// The expression.
    pub value: Id,
}

/// A group of equations with its named common subexpressions.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// What the section shows, as plain prose (no markup).
    pub text: String,
    /// The named subexpressions in evaluation order: temporary `k` is `temps[k]`, and later
    /// ones may use earlier ones. Names are local to the section.
    pub temps: Vec<Id>,
    /// The equations.
    pub equations: Vec<Equation>,
}

/// The equations of a model, ready to print.
#[derive(Debug, Clone)]
pub struct EquationsReport {
    /// Model name.
    pub model: String,
    /// Model documentation from the spec.
    pub doc: String,
    /// Unit names (length, mass, force, time).
    pub units: (&'static str, &'static str, &'static str, &'static str),
    /// States.
    pub states: Vec<Signal>,
    /// Inputs.
    pub inputs: Vec<Signal>,
    /// Outputs.
    pub outputs: Vec<Signal>,
    /// Numeric parameters (the symbols the linearized formulas are written in).
    pub params: Vec<ParamInfo>,
    /// Free coordinates, in mass-matrix order.
    pub coordinates: Vec<String>,
    /// The operating point of the linearized sections.
    pub operating_point: OperatingPoint,
    /// Terms whose derivative the linearization takes as zero.
    pub nonsmooth: Vec<String>,
    /// Temporaries are `prefix1`, `prefix2`, ... (`w` unless a model name looks like that).
    pub temp_prefix: String,
    /// The graph every section's expressions live in.
    pub graph: Graph,
    /// The sections, in reading order.
    pub sections: Vec<Section>,
    symbols: Vec<Symbol>,
}

impl EquationsReport {
    /// Lays out the equations of `model`, with the linearized matrices at `op`.
    pub fn new(model: &DerivedModel, op: &OperatingPoint) -> Result<EquationsReport, CodegenError> {
        let l = &model.layout;
        let (ns, ni) = (l.states.len(), l.inputs.len());
        if op.x.len() != ns || op.u.len() != ni {
            return Err(CodegenError::field(
                "operating point".into(),
                format!(
                    "expected {ns} states and {ni} inputs, got {} and {}",
                    op.x.len(),
                    op.u.len()
                ),
            ));
        }
        let mut graph = model.graph.clone();
        let coordinates: Vec<String> = l
            .coordinate_states
            .iter()
            .map(|&s| l.states[s].name.clone())
            .collect();
        let mut symbols: Vec<Symbol> = (0..l.n_vars() as u32)
            .map(|v| {
                let name = match l.classify(v) {
                    VarKind::Time => "t".to_string(),
                    VarKind::State(i) => l.states[i].name.clone(),
                    VarKind::Input(i) => l.inputs[i].name.clone(),
                    VarKind::Param(i) => l.params[i].name.clone(),
                };
                Symbol { name, rate: false }
            })
            .collect();
        // The coordinate rates the kinematics is written in follow the layout's variables.
        symbols.extend(coordinates.iter().map(|c| Symbol {
            name: c.clone(),
            rate: true,
        }));
        // The loop stage's placeholders ([`crate::solve_stage`]): entry (k, c) of M⁻¹ R.
        if let Some(stage) = &model.solve_stage {
            symbols.resize_with(stage.base as usize, || Symbol {
                name: "?".into(),
                rate: false,
            });
            symbols.extend((0..stage.free * stage.columns).map(|e| Symbol {
                name: format!("Minv_R_{}_{}", e / stage.columns, e % stage.columns),
                rate: false,
            }));
        }

        let mut sections = vec![kinematics(model, &mut graph)];
        let names = |list: &[Signal]| list.iter().map(|s| s.name.clone()).collect::<Vec<_>>();
        let (state_names, input_names) = (names(&l.states), names(&l.inputs));
        let output_names = names(&model.outputs);
        let coords_list = coordinates.join(", ");

        let mut mass = Vec::new();
        for (i, row) in model.mass_matrix.iter().enumerate() {
            for (j, &v) in row.iter().enumerate().skip(i) {
                if !graph.is_const(v, 0.0) {
                    let (r, c) = (coordinates[i].clone(), coordinates[j].clone());
                    mass.push((entry("M", r, c), v));
                }
            }
        }
        sections.push(section(
            &mut graph,
            "Mass matrix",
            format!(
                "M(q) of M(q) q'' = f over the free coordinates ({coords_list}). It is symmetric: \
                 the entries on and above the diagonal are shown, those not listed are zero."
            ),
            mass,
        ));
        let forcing = model
            .forcing
            .iter()
            .zip(&coordinates)
            .map(|(&v, c)| {
                let lhs = Lhs::Element {
                    vector: "f".into(),
                    row: c.clone(),
                };
                (lhs, v)
            })
            .collect();
        sections.push(section(
            &mut graph,
            "Forcing",
            "The generalized forcing f of M(q) q'' = f, one element per free coordinate: the \
             applied forces minus the velocity, gravity and base-motion terms."
                .into(),
            forcing,
        ));
        let rhs = model
            .rhs
            .iter()
            .zip(&state_names)
            .map(|(&v, s)| (Lhs::Rate(s.clone()), v))
            .collect();
        sections.push(section(
            &mut graph,
            "Right-hand side",
            "The state equations d/dt x = f(t, x, u, p) that the generated rhs computes (the \
             accelerations by the articulated-body recursion)."
                .into(),
            rhs,
        ));
        if !model.outputs.is_empty() {
            let outputs = model
                .output_exprs
                .iter()
                .zip(&output_names)
                .map(|(&v, n)| (Lhs::Output(n.clone()), v))
                .collect();
            sections.push(section(
                &mut graph,
                "Outputs",
                "The outputs y = h(t, x, u, p).".into(),
                outputs,
            ));
        }

        sections.extend(linearized(
            &mut graph,
            model,
            op,
            [&state_names, &input_names, &output_names],
        ));

        let temp_prefix = temp_prefix(&symbols, &output_names);
        Ok(EquationsReport {
            model: model.name.clone(),
            doc: model.doc.clone(),
            units: model.units,
            states: l.states.clone(),
            inputs: l.inputs.clone(),
            outputs: model.outputs.clone(),
            params: l.params.clone(),
            coordinates,
            operating_point: op.clone(),
            nonsmooth: model.nonsmooth.clone(),
            temp_prefix,
            graph,
            sections,
            symbols,
        })
    }

    /// What variable `v` stands for.
    pub fn symbol(&self, v: u32) -> &Symbol {
        &self.symbols[v as usize]
    }

    /// The section titled `title`, if any.
    pub fn section(&self, title: &str) -> Option<&Section> {
        self.sections.iter().find(|s| s.title == title)
    }
}

/// An entry of a named matrix.
fn entry(matrix: &str, row: String, col: String) -> Lhs {
    Lhs::Entry {
        matrix: matrix.into(),
        row,
        col,
    }
}

/// The prefix of temporaries: `w`, with underscores added until no model name is `prefix<k>`.
fn temp_prefix(symbols: &[Symbol], outputs: &[String]) -> String {
    let taken = |p: &str| {
        let clash = |n: &str| {
            n.strip_prefix(p)
                .is_some_and(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
        };
        symbols.iter().any(|s| clash(&s.name)) || outputs.iter().any(|o| clash(o))
    };
    let mut prefix = String::from("w");
    while taken(&prefix) {
        prefix.push('_');
    }
    prefix
}

/// A section of `equations`, naming each subexpression used more than once (or nested too
/// deep to read inline).
fn section(graph: &mut Graph, title: &str, text: String, equations: Vec<(Lhs, Id)>) -> Section {
    let roots: Vec<Id> = equations.iter().map(|e| e.1).collect();
    let roots = cancel(graph, &roots);
    let equations: Vec<(Lhs, Id)> = equations
        .into_iter()
        .zip(&roots)
        .map(|((lhs, _), &v)| (lhs, v))
        .collect();
    let temps = temporaries(graph, &roots, MAX_INLINE_DEPTH);
    Section {
        title: title.into(),
        text,
        temps,
        equations: equations
            .into_iter()
            .map(|(lhs, value)| Equation { lhs, value })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporaries_avoid_model_names() {
        let s = |n: &str| Symbol {
            name: n.into(),
            rate: false,
        };
        assert_eq!(temp_prefix(&[s("x"), s("w")], &[]), "w");
        assert_eq!(temp_prefix(&[s("w1")], &[]), "w_");
        assert_eq!(temp_prefix(&[s("x")], &["w2".into()]), "w_");
    }
}
