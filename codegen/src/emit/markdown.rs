//! The Markdown printer of an [`EquationsReport`]: the model's symbols in tables, then each
//! section's equations in a text block, one `name = formula` per line. Formulas are in the
//! spec's own formula syntax (`+ - * / ^`, `sin(..)`, `atan2(.., ..)`; a coordinate's rate is
//! `name_dot`), so a reader can check them by eye and a program can parse them back with
//! `gimbalgen_spec::parse_formula` and evaluate them.

use super::number::{number, short_reciprocal};
use super::print::{Notation, Prec, Rendered, sum};
use super::section::render_section;
use crate::expr::{Binary, Term};
use crate::model::Signal;
use crate::report::{BodyQuantity, EquationsReport, Lhs};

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
        report,
    };
    for section in &report.sections {
        out += &format!("## {}\n\n{}\n\n", section.title, section.text);
        if section.equations.is_empty() {
            out += "None.\n\n";
            continue;
        }
        let (temps, values) = render_section(report, section, &notation);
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
fn scale(k: f64, x: &Rendered) -> String {
    let x = x.at(Prec::Power, "(", ")");
    match short_reciprocal(k) {
        Some(d) => format!("{x} / {}", number(d)),
        None => format!("{} * {x}", number(k)),
    }
}

/// The spec's formula syntax.
struct Plain<'a> {
    prefix: &'a str,
    report: &'a EquationsReport,
}

impl Notation for Plain<'_> {
    type Text = String;

    fn temp(&self, k: usize) -> String {
        format!("{}{}", self.prefix, k + 1)
    }

    fn node(&self, term: &Term, o: &[Rendered]) -> Rendered {
        let at = |i: usize, min| o[i].at(min, "(", ")");
        let r = Rendered::new;
        match *term {
            Term::Num(v) => r(number(v), if v < 0.0 { Prec::Unary } else { Prec::Atom }),
            Term::Var(v) => {
                let s = self.report.symbol(v);
                let name = if s.rate {
                    format!("{}_dot", s.name)
                } else {
                    s.name.clone()
                };
                r(name, Prec::Atom)
            }
            Term::Temp(k) => r(self.temp(k), Prec::Atom),
            Term::Add(..) => sum(o, "+", "(", ")"),
            Term::Sub(..) => sum(o, "-", "(", ")"),
            Term::Mul(..) => match term.scaled() {
                Some((k, x)) if k < 0.0 => r(format!("-{}", scale(-k, &o[x])), Prec::Unary),
                Some((k, x)) => r(scale(k, &o[x]), Prec::Product),
                None => r(
                    format!("{} * {}", at(0, Prec::Product), at(1, Prec::Power)),
                    Prec::Product,
                ),
            },
            Term::Div(..) => r(
                format!("{} / {}", at(0, Prec::Product), at(1, Prec::Power)),
                Prec::Product,
            ),
            Term::Neg(_) => r(format!("-{}", at(0, Prec::Power)), Prec::Unary),
            Term::Powi(_, n) => {
                let n = if n < 0 {
                    format!("({n})")
                } else {
                    n.to_string()
                };
                r(format!("{}^{n}", at(0, Prec::Atom)), Prec::Power)
            }
            Term::Unary(f, _) => r(format!("{}({})", f.name(), o[0].text), Prec::Atom),
            Term::Binary(f, ..) => {
                let name = match f {
                    Binary::Atan2 => "atan2",
                    Binary::Min => "min",
                    Binary::Max => "max",
                };
                r(format!("{name}({}, {})", o[0].text, o[1].text), Prec::Atom)
            }
        }
    }
}
