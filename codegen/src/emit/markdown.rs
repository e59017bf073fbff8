//! The Markdown printer of an [`EquationsReport`]: the model's symbols in tables, then each
//! section's equations in a text block, one `name = formula` per line. Formulas are in the
//! spec's own formula syntax (`+ - * / ^`, `sin(..)`, `atan2(.., ..)`; a coordinate's rate is
//! `name_dot`), so a reader can check them by eye and a program can parse them back with
//! `gimbalgen_spec::parse_formula` and evaluate them.

use crate::expr::{Binary, Id, Node, Unary};
use crate::model::Signal;
use crate::report::{
    BodyQuantity, EquationsReport, Lhs, Notation, Operands, Prec, Rendered, number,
    short_reciprocal,
};

/// The report as a Markdown document.
pub fn render(report: &EquationsReport) -> String {
    let mut out = format!("# Equations of `{}`\n\n", report.model);
    if !report.doc.is_empty() {
        out += &format!("{}\n\n", report.doc.trim());
    }
    let (len, mass, force, time) = report.units;
    let p = &report.temp_prefix;
    out += &format!(
        "Units: length {len}, mass {mass}, force {force}, time {time}. Formulas are in the spec's \
         formula syntax: `name_dot` is the rate of the coordinate `name` and `d/dt x` the time \
         derivative of the state `x`. In each block `{p}1`, `{p}2`, ... name the subexpressions \
         it uses more than once (or nests deeply); the names are local to their block.\n\n"
    );
    out += "## Symbols\n\n";
    signals(&mut out, "States", &report.states);
    signals(&mut out, "Inputs", &report.inputs);
    signals(&mut out, "Outputs", &report.outputs);
    out += "### Parameters\n\n";
    if report.params.is_empty() {
        out += "None.\n\n";
    } else {
        out += "| name | default | unit | meaning |\n|---|---|---|---|\n";
        for p in &report.params {
            out += &format!(
                "| `{}` | {} | {} | {} |\n",
                p.name,
                number(p.default),
                cell(&p.unit),
                cell(&p.doc)
            );
        }
        out += "\nThe spec's formula parameters appear expanded into these.\n\n";
    }
    let notation = Plain {
        prefix: &report.temp_prefix,
    };
    for section in &report.sections {
        out += &format!("## {}\n\n{}\n\n", section.title, section.text);
        if section.equations.is_empty() {
            out += "None.\n\n";
            continue;
        }
        let (temps, values) = report.render_section(section, &notation);
        out += "```text\n";
        for (k, t) in temps.iter().enumerate() {
            out += &format!("{} = {t}\n", notation.temp(k));
        }
        for (eq, v) in section.equations.iter().zip(&values) {
            out += &format!("{} = {v}\n", lhs(&eq.lhs));
        }
        out += "```\n\n";
    }
    out
}

/// A table of states, inputs or outputs.
fn signals(out: &mut String, title: &str, list: &[Signal]) {
    *out += &format!("### {title}\n\n");
    if list.is_empty() {
        *out += "None.\n\n";
        return;
    }
    *out += "| # | name | unit | meaning |\n|---|---|---|---|\n";
    for (i, s) in list.iter().enumerate() {
        *out += &format!(
            "| {i} | `{}` | {} | {} |\n",
            s.name,
            cell(&s.unit),
            cell(&s.doc)
        );
    }
    *out += "\n";
}

/// Text for a table cell (`|` escaped, one line).
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The left-hand side as text.
fn lhs(l: &Lhs) -> String {
    match l {
        Lhs::Output(n) => n.clone(),
        Lhs::Rate(s) => format!("d/dt {s}"),
        Lhs::Entry { matrix, row, col } => format!("{matrix}[{row}, {col}]"),
        Lhs::Element { vector, row } => format!("{vector}[{row}]"),
        Lhs::Body {
            quantity,
            body,
            axis,
        } => {
            let q = match quantity {
                BodyQuantity::AngularVelocity => "omega",
                BodyQuantity::ComVelocity => "v",
            };
            format!("{q}_{body}[{}]", AXES[*axis])
        }
    }
}

/// `k x` for a positive `k`: `x / d` when `k` is the reciprocal of a shorter number `d`.
fn scale(k: f64, x: Id, c: &Operands<'_>) -> String {
    let x = c.at(x, Prec::Power, "(", ")");
    match short_reciprocal(k) {
        Some(d) => format!("{x} / {}", number(d)),
        None => format!("{} * {x}", number(k)),
    }
}

/// The magnitude of an operand that is a negative number or a product with a negative
/// factor, as a term after `+` or `-`.
fn negative_term(c: &Operands<'_>, id: Id) -> Option<String> {
    match c.node(id) {
        Node::Const(bits) if f64::from_bits(bits) < 0.0 => Some(number(-f64::from_bits(bits))),
        Node::Mul(a, b) => match c.scaled(a, b) {
            Some((k, x)) if k < 0.0 => Some(scale(-k, x, c)),
            _ => None,
        },
        _ => None,
    }
}

/// The spec's formula syntax.
struct Plain<'a> {
    prefix: &'a str,
}

impl Notation for Plain<'_> {
    fn temp(&self, k: usize) -> String {
        format!("{}{}", self.prefix, k + 1)
    }

    fn node(&self, node: Node, c: &Operands<'_>) -> Rendered {
        let at = |id, min| c.at(id, min, "(", ")");
        let r = Rendered::new;
        match node {
            Node::Const(bits) => {
                let v = f64::from_bits(bits);
                r(number(v), if v < 0.0 { Prec::Unary } else { Prec::Atom })
            }
            Node::Var(v) => {
                let s = c.symbol(v);
                let name = if s.rate {
                    format!("{}_dot", s.name)
                } else {
                    s.name.clone()
                };
                r(name, Prec::Atom)
            }
            Node::Add(a, b) | Node::Sub(a, b) => {
                c.sum(matches!(node, Node::Add(..)), (a, b), ("(", ")"), |id| {
                    negative_term(c, id)
                })
            }
            Node::Mul(a, b) => match c.scaled(a, b) {
                Some((k, x)) if k < 0.0 => r(format!("-{}", scale(-k, x, c)), Prec::Unary),
                Some((k, x)) => r(scale(k, x, c), Prec::Product),
                None => r(
                    format!("{} * {}", at(a, Prec::Product), at(b, Prec::Power)),
                    Prec::Product,
                ),
            },
            Node::Div(a, b) => r(
                format!("{} / {}", at(a, Prec::Product), at(b, Prec::Power)),
                Prec::Product,
            ),
            Node::Neg(a) => r(format!("-{}", at(a, Prec::Power)), Prec::Unary),
            Node::Powi(a, n) => {
                let n = if n < 0 {
                    format!("({n})")
                } else {
                    n.to_string()
                };
                r(format!("{}^{n}", at(a, Prec::Atom)), Prec::Power)
            }
            Node::Unary(f, a) => r(format!("{}({})", Unary::name(f), c.get(a).text), Prec::Atom),
            Node::Binary(f, a, b) => {
                let name = match f {
                    Binary::Atan2 => "atan2",
                    Binary::Min => "min",
                    Binary::Max => "max",
                };
                r(
                    format!("{name}({}, {})", c.get(a).text, c.get(b).text),
                    Prec::Atom,
                )
            }
        }
    }
}
