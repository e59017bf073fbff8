//! The equations report's linearized sections: `A`, `B` (and, with outputs, `C`, `D`) at an
//! operating point, as formulas of the parameters.

use std::collections::HashMap;

use super::{Section, entry, section};
use crate::expr::{Entry, Graph, Id};
use crate::model::DerivedModel;

/// Where the linearized section evaluates the Jacobians: time, state and input values. The
/// parameters stay symbols.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// Time.
    pub t: f64,
    /// State, in the model's state order.
    pub x: Vec<f64>,
    /// Input, in the model's input order.
    pub u: Vec<f64>,
}

impl OperatingPoint {
    /// `t = 0`, every state and input 0: where the small-angle equations hold.
    pub fn zero(model: &DerivedModel) -> OperatingPoint {
        OperatingPoint {
            t: 0.0,
            x: vec![0.0; model.layout.states.len()],
            u: vec![0.0; model.layout.inputs.len()],
        }
    }
}

/// A Jacobian to print: its name, its nonzero entries, its row and column names.
type Jacobian<'a> = (&'a str, &'a [Entry], &'a [String], &'a [String]);

/// The linearized sections at `op`, rows and columns named by `[states, inputs, outputs]`.
pub(super) fn linearized(
    graph: &mut Graph,
    model: &DerivedModel,
    op: &OperatingPoint,
    [state_names, input_names, output_names]: [&[String]; 3],
) -> Vec<Section> {
    let l = &model.layout;
    let mut sections = Vec::new();
    // The linearization at the operating point, symbolic in the parameters.
    let mut at: HashMap<u32, Id> = HashMap::new();
    at.insert(0, graph.constant(op.t));
    for (i, &v) in op.x.iter().enumerate() {
        at.insert(l.state_var(i), graph.constant(v));
    }
    for (i, &v) in op.u.iter().enumerate() {
        at.insert(l.input_var(i), graph.constant(v));
    }
    let place = describe_point(op, state_names, input_names);
    let linear = |graph: &mut Graph, sets: &[Jacobian<'_>]| {
        let mut eqs = Vec::new();
        for &(matrix, entries, rows, cols) in sets {
            let ids: Vec<Id> = entries.iter().map(|e| e.2).collect();
            let values = graph.substitute(&ids, &at);
            for (&(i, j, _), v) in entries.iter().zip(values) {
                if !graph.is_const(v, 0.0) {
                    eqs.push((entry(matrix, rows[i].clone(), cols[j].clone()), v));
                }
            }
        }
        eqs
    };
    let ab = linear(
        graph,
        &[
            ("A", &model.jac_a, state_names, state_names),
            ("B", &model.jac_b, state_names, input_names),
        ],
    );
    let mut text = format!(
        "The small-motion equations d/dt dx = A dx + B du about {place}, with A = df/dx and \
         B = df/du as formulas of the parameters: A[r, c] is the derivative of d/dt r with \
         respect to c. Entries not listed are zero."
    );
    if !model.nonsmooth.is_empty() {
        text += &format!(
            " The derivatives of the non-smooth terms ({}) are taken as zero, which holds away \
             from their switching surface.",
            model.nonsmooth.join(", ")
        );
    }
    sections.push(section(graph, "Linearized state equations", text, ab));
    if !model.outputs.is_empty() {
        let cd = linear(
            graph,
            &[
                ("C", &model.jac_c, output_names, state_names),
                ("D", &model.jac_d, output_names, input_names),
            ],
        );
        sections.push(section(
            graph,
            "Linearized outputs",
            "dy = C dx + D du about the same point, with C = dh/dx and D = dh/du. Entries \
             not listed are zero."
                .into(),
            cd,
        ));
    }
    sections
}

/// The operating point in words: `t = 0, every state 0, every input 0`, listing nonzero values.
fn describe_point(op: &OperatingPoint, states: &[String], inputs: &[String]) -> String {
    let list = |what: &str, names: &[String], values: &[f64]| {
        let set: Vec<String> = names
            .iter()
            .zip(values)
            .filter(|(_, v)| **v != 0.0)
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        match (set.is_empty(), names.is_empty()) {
            (_, true) => format!("no {what}s"),
            (true, false) => format!("every {what} 0"),
            (false, false) => format!("{} (other {what}s 0)", set.join(", ")),
        }
    };
    format!(
        "the operating point t = {}, {}, {}",
        op.t,
        list("state", states, &op.x),
        list("input", inputs, &op.u)
    )
}
