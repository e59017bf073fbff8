//! The equations report: a derived model's equations laid out for a reviewer — the kinematics
//! of each body, the mass matrix, the forcing, the right-hand side, the outputs, and the
//! linearized matrices at an operating point as formulas of the parameters — in sections of
//! equations over one expression graph, with the subexpressions each section uses more than
//! once named. The printers in [`crate::emit::markdown`] and [`crate::emit::latex`] write it
//! out; [`Notation`] and [`EquationsReport::render_section`] are what they share. Everything
//! comes from the [`DerivedModel`] (its kinematics too): the spec is not lowered again. The
//! kinematics section is built in `report/kinematics.rs`, the linearized ones in
//! `report/linearized.rs`.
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

use std::collections::HashMap;

use crate::error::CodegenError;
use crate::expr::{Graph, Id, Node};
use crate::model::{DerivedModel, ParamInfo, Signal, VarKind};

mod kinematics;
mod linearized;

pub use kinematics::BodyQuantity;
use kinematics::kinematics;
pub use linearized::OperatingPoint;
use linearized::linearized;

/// Inline nesting beyond this depth is named, so that each formula stays short enough to read.
const MAX_INLINE_DEPTH: usize = 6;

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

/// How tightly a printed subexpression binds, loosest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Prec {
    /// `a + b`, `a - b`
    Sum,
    /// `a * b`, `a / b`
    Product,
    /// `-a`, a negative number
    Unary,
    /// `a^n` (and a LaTeX fraction)
    Power,
    /// names, numbers, calls, parenthesized text
    Atom,
}

/// A printed subexpression.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rendered {
    /// The text.
    pub text: String,
    /// How tightly it binds.
    pub prec: Prec,
}

impl Rendered {
    /// Text with its precedence.
    pub fn new(text: String, prec: Prec) -> Rendered {
        Rendered { text, prec }
    }
}

/// A target notation: how names, temporaries and operations are written.
pub trait Notation {
    /// Temporary number `k` (0-based).
    fn temp(&self, k: usize) -> String;
    /// A node (a constant, a variable or an operation), its operands already rendered.
    fn node(&self, node: Node, ctx: &Operands<'_>) -> Rendered;
}

/// What a [`Notation`] sees while rendering one node: its operands' text, the symbols of
/// variables, and which operands are constants.
pub struct Operands<'a> {
    report: &'a EquationsReport,
    done: &'a HashMap<Id, Rendered>,
}

impl Operands<'_> {
    /// The rendered operand `id` (a temporary's name when it is one).
    pub fn get(&self, id: Id) -> Rendered {
        self.done[&id].clone()
    }

    /// The operand as text, parenthesized by `open`/`close` unless it binds at least as
    /// tightly as `min`.
    pub fn at(&self, id: Id, min: Prec, open: &str, close: &str) -> String {
        let r = self.get(id);
        if r.prec >= min {
            r.text
        } else {
            format!("{open}{}{close}", r.text)
        }
    }

    /// What variable `v` stands for.
    pub fn symbol(&self, v: u32) -> &Symbol {
        self.report.symbol(v)
    }

    /// The value of operand `id` if it is a constant.
    pub fn constant(&self, id: Id) -> Option<f64> {
        self.report.graph.as_const(id)
    }

    /// The node behind operand `id`.
    pub fn node(&self, id: Id) -> Node {
        self.report.graph.node(id)
    }

    /// A product `a · b` with a constant factor: the factor and the other operand.
    pub fn scaled(&self, a: Id, b: Id) -> Option<(f64, Id)> {
        match (self.constant(a), self.constant(b)) {
            (_, Some(k)) => Some((k, a)),
            (Some(k), _) => Some((k, b)),
            _ => None,
        }
    }

    /// `a + b` (when `add`) or `a - b`, with a negative operand written as its magnitude
    /// after the other sign: `x + -2 y` reads as `x - 2 y` (the same number, negation is
    /// exact). `negative_term` is the notation's magnitude of an operand that is negative;
    /// `open`/`close` parenthesize.
    pub fn sum(
        &self,
        add: bool,
        (a, b): (Id, Id),
        (open, close): (&str, &str),
        negative_term: impl Fn(Id) -> Option<String>,
    ) -> Rendered {
        let at = |id, min| self.at(id, min, open, close);
        let left = at(a, Prec::Sum);
        let text = match (add, negative_term(b), negative_term(a)) {
            (true, Some(mb), _) => format!("{left} - {mb}"),
            (true, None, Some(ma)) => format!("{} - {ma}", at(b, Prec::Sum)),
            (true, None, None) => format!("{left} + {}", at(b, Prec::Product)),
            (false, Some(mb), _) => format!("{left} + {mb}"),
            (false, None, _) => format!("{left} - {}", at(b, Prec::Product)),
        };
        Rendered::new(text, Prec::Sum)
    }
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

    /// Renders a section in `notation`: the definition of each temporary, then the value of
    /// each equation.
    pub fn render_section(
        &self,
        section: &Section,
        notation: &dyn Notation,
    ) -> (Vec<String>, Vec<String>) {
        let g = &self.graph;
        let mut temp_of: HashMap<Id, usize> = HashMap::new();
        for (k, &id) in section.temps.iter().enumerate() {
            temp_of.insert(id, k);
        }
        let roots: Vec<Id> = section.equations.iter().map(|e| e.value).collect();
        let mut done: HashMap<Id, Rendered> = HashMap::new();
        // The expression of each node; a temporary's operands are names or inline text.
        let mut defs: HashMap<Id, Rendered> = HashMap::new();
        for id in g.reachable(&roots) {
            let ctx = Operands {
                report: self,
                done: &done,
            };
            let text = notation.node(g.node(id), &ctx);
            match temp_of.get(&id) {
                Some(&k) => {
                    defs.insert(id, text);
                    done.insert(id, Rendered::new(notation.temp(k), Prec::Atom));
                }
                None => {
                    done.insert(id, text);
                }
            }
        }
        let temps = section.temps.iter().map(|t| defs[t].text.clone()).collect();
        let values = roots.iter().map(|r| done[r].text.clone()).collect();
        (temps, values)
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
    let order = graph.reachable(&roots);
    let mut uses: HashMap<Id, usize> = HashMap::new();
    for &id in &order {
        for o in Graph::operands(graph.node(id)) {
            *uses.entry(o).or_default() += 1;
        }
    }
    for &r in &roots {
        *uses.entry(r).or_default() += 1;
    }
    let mut depth: HashMap<Id, usize> = HashMap::new();
    let mut temps = Vec::new();
    for id in order {
        let node = graph.node(id);
        if matches!(node, Node::Const(_) | Node::Var(_)) {
            depth.insert(id, 0);
            continue;
        }
        let d = 1 + Graph::operands(node).map(|o| depth[&o]).max().unwrap_or(0);
        let shared = uses.get(&id).copied().unwrap_or(0) > 1;
        if shared || d > MAX_INLINE_DEPTH {
            temps.push(id);
            depth.insert(id, 0);
        } else {
            depth.insert(id, d);
        }
    }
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

/// Rebuilds `roots` with common factors of products and quotients cancelled
/// (`x * (k * (1 / x))` is `k`): the articulated-body recursion leaves products like
/// `D * (1 / D)` that the graph keeps (they are not exactly 1 in floating point), and with them
/// gone the cascading `a - a * 1` terms fold away too. The divisors are articulated inertias,
/// nonzero wherever the mass matrix is regular. A product without a common factor keeps its
/// shape, so its shared parts stay shared.
fn cancel(graph: &mut Graph, roots: &[Id]) -> Vec<Id> {
    let mut new: HashMap<Id, Id> = HashMap::with_capacity(roots.len());
    for id in graph.reachable(roots) {
        let out = {
            let r = |x: Id| new[&x];
            match graph.node(id) {
                Node::Const(_) | Node::Var(_) => id,
                Node::Mul(a, b) => {
                    let (a, b) = (r(a), r(b));
                    let p = graph.mul(a, b);
                    cancel_factors(graph, p)
                }
                Node::Div(a, b) => {
                    let (a, b) = (r(a), r(b));
                    let q = graph.div(a, b);
                    cancel_factors(graph, q)
                }
                Node::Add(a, b) => graph.add(r(a), r(b)),
                Node::Sub(a, b) => graph.sub(r(a), r(b)),
                Node::Neg(a) => graph.neg(r(a)),
                Node::Powi(a, n) => graph.powi(r(a), n),
                Node::Unary(f, a) => graph.unary(f, r(a)),
                Node::Binary(f, a, b) => graph.binary(f, r(a), r(b)),
            }
        };
        new.insert(id, out);
    }
    roots.iter().map(|r| new[r]).collect()
}

/// Products with more factors than this are left as they are.
const MAX_FACTORS: usize = 64;

/// The product or quotient `id` with the factors common to its numerator and denominator
/// cancelled, or `id` itself when there are none.
fn cancel_factors(graph: &mut Graph, id: Id) -> Id {
    let mut coef = 1.0;
    let mut list: Vec<(Id, i32)> = Vec::new();
    if !factors(graph, id, 1, &mut coef, &mut list) {
        return id;
    }
    let mut merged: Vec<(Id, i32, bool)> = Vec::new();
    let mut cancelled = false;
    list.sort();
    for (f, e) in list {
        match merged.last_mut() {
            Some(last) if last.0 == f => {
                cancelled |= (last.1 > 0) != (e > 0);
                last.1 += e;
                last.2 = true;
            }
            _ => merged.push((f, e, false)),
        }
    }
    if !cancelled {
        return id;
    }
    let (mut num, mut den) = (graph.constant(coef), graph.one());
    for (f, e, _) in merged {
        if e > 0 {
            let p = graph.powi(f, e);
            num = graph.mul(num, p);
        } else if e < 0 {
            let p = graph.powi(f, -e);
            den = graph.mul(den, p);
        }
    }
    graph.div(num, den)
}

/// Collects the factors of `id` raised to `exp` into `out` and its constant factor into
/// `coef`; false when there are too many to handle.
fn factors(graph: &Graph, id: Id, exp: i32, coef: &mut f64, out: &mut Vec<(Id, i32)>) -> bool {
    if out.len() > MAX_FACTORS {
        return false;
    }
    match graph.node(id) {
        Node::Mul(a, b) => factors(graph, a, exp, coef, out) && factors(graph, b, exp, coef, out),
        Node::Div(a, b) => factors(graph, a, exp, coef, out) && factors(graph, b, -exp, coef, out),
        Node::Neg(a) => {
            *coef = -*coef;
            factors(graph, a, exp, coef, out)
        }
        Node::Const(bits) => {
            *coef *= f64::from_bits(bits).powi(exp);
            true
        }
        Node::Powi(a, n) => factors(graph, a, exp * n, coef, out),
        _ => {
            out.push((id, exp));
            true
        }
    }
}

/// A number as text: integers without a fraction, others in Rust's shortest round-trip form
/// (`0.5`, `1e-7`), so that reading the text back gives the same value.
pub fn number(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// For a positive multiplier `c` whose reciprocal `k` is a short number written much shorter
/// (`1/32.2` is `0.031055900621118012`), `k`: printers write `x / 32.2` for `c * x`, which reads
/// as the spec wrote it.
pub fn short_reciprocal(c: f64) -> Option<f64> {
    if c <= 0.0 || !c.is_finite() {
        return None;
    }
    let text = number(1.0 / c);
    let back: f64 = text.parse().ok()?;
    (text.len() <= 8 && text.len() + 2 < number(c).len() && 1.0 / back == c).then_some(back)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_so_that_they_read_back_exactly() {
        for v in [2.0, -3.0, 0.5, 1e-7, 32.2, 1.0 / 32.2, 1e300] {
            assert_eq!(number(v).parse::<f64>().unwrap(), v, "{}", number(v));
        }
        assert_eq!(number(2.0), "2");
        assert_eq!(number(-0.25), "-0.25");
    }

    #[test]
    fn a_reciprocal_of_a_short_number_is_recognized() {
        assert_eq!(short_reciprocal(1.0 / 32.2), Some(32.2));
        assert_eq!(short_reciprocal(1.0 / 1.2e-5), Some(1.2e-5));
        // `0.5 * x` is as short as `x / 2`.
        assert_eq!(short_reciprocal(0.5), None);
        assert_eq!(short_reciprocal(0.123456789), None);
        assert_eq!(short_reciprocal(3.0), None);
    }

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
