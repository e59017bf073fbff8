//! The LaTeX printer of an [`EquationsReport`]: a standalone `article` (amsmath only) with the
//! model's symbols in tables and each section's equations in an `align*` environment. Names
//! become math symbols the way a report would write them: `theta_C2` is `\theta_{C2}`, the rate
//! `theta_C2_dot` is `\dot{\theta}_{C2}`, `LC` is `\mathrm{LC}`; entries of the linearized
//! matrices are written as the partial derivatives they are.

use super::number::{number, short_reciprocal};
use super::print::{Notation, Prec, Rendered, sum};
use super::section::render_section;
use crate::expr::{Binary, Term, Unary};
use crate::model::Signal;
use crate::report::{BodyQuantity, EquationsReport, Lhs};

/// The report as a LaTeX document.
pub fn render(report: &EquationsReport) -> String {
    let mut out = String::from(
        "\\documentclass{article}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n\\begin{document}\n\n",
    );
    out += &format!("\\section*{{Equations of {}}}\n\n", escape(&report.model));
    if !report.doc.is_empty() {
        out += &format!("{}\n\n", escape(report.doc.trim()));
    }
    let (len, mass, force, time) = report.units;
    out += &format!(
        "Units: length {}, mass {}, force {}, time {}. A dot marks a time derivative. In each \
         group of equations $w_{{1}}, w_{{2}}, \\dots$ name the subexpressions it uses more than \
         once (or nests deeply); the names are local to their group.\n\n",
        escape(len),
        escape(mass),
        escape(force),
        escape(time)
    );
    out += "\\subsection*{Symbols}\n\n";
    signals(&mut out, "States", &report.states);
    signals(&mut out, "Inputs", &report.inputs);
    signals(&mut out, "Outputs", &report.outputs);
    if !report.params.is_empty() {
        out += "\\paragraph{Parameters}\n\n\\begin{tabular}{llll}\nsymbol & default & unit & meaning \\\\\n\\hline\n";
        for p in &report.params {
            out += &format!(
                "${}$ & {} & {} & {} \\\\\n",
                name(&p.name),
                number(p.default),
                escape(&p.unit),
                escape(&p.doc)
            );
        }
        out += "\\end{tabular}\n\n";
    }
    let notation = Math {
        bar: report.temp_prefix != "w",
        report,
    };
    for section in &report.sections {
        out += &format!(
            "\\subsection*{{{}}}\n\n{}\n\n",
            escape(&section.title),
            escape(&section.text)
        );
        if section.equations.is_empty() {
            out += "None.\n\n";
            continue;
        }
        let (temps, values) = render_section(report, section, &notation);
        out += "\\begin{align*}\n";
        let mut lines: Vec<String> = temps
            .iter()
            .enumerate()
            .map(|(k, t)| format!("{} &= {t}", notation.temp(k)))
            .collect();
        lines.extend(
            section
                .equations
                .iter()
                .zip(&values)
                .map(|(eq, v)| format!("{} &= {v}", lhs(&eq.lhs))),
        );
        out += &lines.join(" \\\\\n");
        out += "\n\\end{align*}\n\n";
    }
    out += "\\end{document}\n";
    out
}

/// A table of states, inputs or outputs.
fn signals(out: &mut String, title: &str, list: &[Signal]) {
    if list.is_empty() {
        return;
    }
    *out += &format!(
        "\\paragraph{{{title}}}\n\n\\begin{{tabular}}{{rlll}}\n\\# & symbol & unit & meaning \\\\\n\\hline\n"
    );
    for (i, s) in list.iter().enumerate() {
        *out += &format!(
            "{i} & ${}$ & {} & {} \\\\\n",
            name(&s.name),
            escape(&s.unit),
            escape(&s.doc)
        );
    }
    *out += "\\end{tabular}\n\n";
}

/// Prose with LaTeX's special characters escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '\\' => out += "\\textbackslash{}",
            '{' | '}' | '_' | '&' | '%' | '$' | '#' => {
                out.push('\\');
                out.push(ch);
            }
            '^' => out += "\\textasciicircum{}",
            '~' => out += "\\textasciitilde{}",
            '<' => out += "\\textless{}",
            '>' => out += "\\textgreater{}",
            _ => out.push(ch),
        }
    }
    out
}

const GREEK: [&str; 35] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi",
    "Omega", "varphi",
];

/// The base of a name (before its first `_`) as a math symbol: a Greek letter, a single
/// letter, or upright text.
fn base(b: &str) -> String {
    if GREEK.contains(&b) {
        format!("\\{b}")
    } else if b.chars().count() == 1 {
        b.to_string()
    } else {
        format!("\\mathrm{{{}}}", escape(b))
    }
}

/// A spec name as a math symbol, `dot` marking its time derivative: `theta_C2` is
/// `\theta_{C2}`.
fn symbol(n: &str, dot: bool) -> String {
    // A name ending in `_dot` is a rate (`theta_dot`, the default speed names).
    if let Some(stem) = n.strip_suffix("_dot").filter(|s| !s.is_empty() && !dot) {
        return symbol(stem, true);
    }
    let (b, sub) = match n.split_once('_') {
        Some((b, sub)) if !b.is_empty() && !sub.is_empty() => (b, Some(sub)),
        _ => (n, None),
    };
    let mut s = base(b);
    if dot {
        s = format!("\\dot{{{s}}}");
    }
    if let Some(sub) = sub {
        s += &format!("_{{\\mathrm{{{}}}}}", escape(sub));
    }
    s
}

/// A spec name as a math symbol.
fn name(n: &str) -> String {
    symbol(n, false)
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The left-hand side in math.
fn lhs(l: &Lhs) -> String {
    let partial = |f: String, v: &str| format!("\\frac{{\\partial {f}}}{{\\partial {}}}", name(v));
    match l {
        Lhs::Output(n) => name(n),
        Lhs::Rate(s) => format!("\\frac{{d}}{{dt}} {}", name(s)),
        Lhs::Entry { matrix, row, col } => match matrix.as_str() {
            "A" | "B" => partial(format!("\\dot{{x}}_{{{}}}", name(row)), col),
            "C" | "D" => partial(name(row), col),
            _ => format!("{}_{{{}, {}}}", base(matrix), name(row), name(col)),
        },
        Lhs::Element { vector, row } => format!("{}_{{{}}}", base(vector), name(row)),
        Lhs::Body {
            quantity,
            body,
            axis,
        } => {
            let q = match quantity {
                BodyQuantity::AngularVelocity => "\\omega",
                BodyQuantity::ComVelocity => "v",
            };
            format!("{q}^{{({})}}_{{{}}}", name(body), AXES[*axis])
        }
    }
}

/// A number in math: `2.5e-7` as `2.5 \times 10^{-7}`, `1e-7` as `10^{-7}`.
fn math_number(v: f64) -> String {
    let text = number(v);
    match text.split_once('e') {
        Some(("1", e)) => format!("10^{{{e}}}"),
        Some((m, e)) => format!("{m} \\times 10^{{{e}}}"),
        None => text,
    }
}

/// `k x` for a positive `k` (a fraction `x / d` when `k` is the reciprocal of a shorter number
/// `d`), with its precedence.
fn scale(k: f64, x: &Rendered) -> (String, Prec) {
    match short_reciprocal(k) {
        Some(d) => (
            format!("\\frac{{{}}}{{{}}}", x.text, math_number(d)),
            Prec::Power,
        ),
        None => (
            format!(
                "{} \\, {}",
                math_number(k),
                x.at(Prec::Power, "\\left(", "\\right)")
            ),
            Prec::Product,
        ),
    }
}

/// Math notation; temporaries are `w_k`, or `\bar{w}_k` when a model name is of that form.
struct Math<'a> {
    bar: bool,
    report: &'a EquationsReport,
}

impl Notation for Math<'_> {
    type Text = String;

    fn temp(&self, k: usize) -> String {
        let w = if self.bar { "\\bar{w}" } else { "w" };
        format!("{w}_{{{}}}", k + 1)
    }

    fn node(&self, term: &Term, o: &[Rendered]) -> Rendered {
        let at = |i: usize, min| o[i].at(min, "\\left(", "\\right)");
        let r = Rendered::new;
        let call = |f: &str| r(format!("{f}\\left({}\\right)", o[0].text), Prec::Atom);
        match *term {
            Term::Num(v) => r(
                math_number(v),
                if v < 0.0 { Prec::Unary } else { Prec::Atom },
            ),
            Term::Var(v) => {
                let s = self.report.symbol(v);
                r(symbol(&s.name, s.rate), Prec::Atom)
            }
            Term::Temp(k) => r(self.temp(k), Prec::Atom),
            Term::Add(..) => sum(o, "+", "\\left(", "\\right)"),
            Term::Sub(..) => sum(o, "-", "\\left(", "\\right)"),
            Term::Mul(..) => match term.scaled() {
                Some((k, x)) if k < 0.0 => {
                    let (t, _) = scale(-k, &o[x]);
                    r(format!("-{t}"), Prec::Unary)
                }
                Some((k, x)) => {
                    let (t, p) = scale(k, &o[x]);
                    r(t, p)
                }
                None => r(
                    format!("{} \\, {}", at(0, Prec::Product), at(1, Prec::Power)),
                    Prec::Product,
                ),
            },
            Term::Div(..) => r(
                format!("\\frac{{{}}}{{{}}}", o[0].text, o[1].text),
                Prec::Power,
            ),
            Term::Neg(_) => r(format!("-{}", at(0, Prec::Power)), Prec::Unary),
            Term::Powi(_, n) => r(format!("{}^{{{n}}}", at(0, Prec::Atom)), Prec::Power),
            Term::Unary(f, _) => match f {
                Unary::Sqrt => r(format!("\\sqrt{{{}}}", o[0].text), Prec::Atom),
                Unary::Abs => r(format!("\\left|{}\\right|", o[0].text), Prec::Atom),
                Unary::Sin => call("\\sin"),
                Unary::Cos => call("\\cos"),
                Unary::Tan => call("\\tan"),
                Unary::Asin => call("\\arcsin"),
                Unary::Acos => call("\\arccos"),
                Unary::Atan => call("\\arctan"),
                Unary::Exp => call("\\exp"),
                Unary::Ln => call("\\ln"),
                Unary::Sign => call("\\operatorname{sgn}"),
                Unary::Tanh => call("\\tanh"),
            },
            Term::Binary(f, ..) => {
                let name = match f {
                    Binary::Atan2 => "\\operatorname{atan2}",
                    Binary::Min => "\\min",
                    Binary::Max => "\\max",
                };
                r(
                    format!("{name}\\left({}, {}\\right)", o[0].text, o[1].text),
                    Prec::Atom,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_math_symbols() {
        assert_eq!(name("theta_C2"), "\\theta_{\\mathrm{C2}}");
        assert_eq!(symbol("theta_C2", true), "\\dot{\\theta}_{\\mathrm{C2}}");
        assert_eq!(name("LC"), "\\mathrm{LC}");
        assert_eq!(name("m"), "m");
        assert_eq!(name("P_gimbal_ring"), "P_{\\mathrm{gimbal\\_ring}}");
        assert_eq!(name("theta_dot"), "\\dot{\\theta}");
        assert_eq!(name("theta_C2_dot"), "\\dot{\\theta}_{\\mathrm{C2}}");
    }

    #[test]
    fn prose_escapes_special_characters() {
        assert_eq!(escape("a_b & 50% {x}"), "a\\_b \\& 50\\% \\{x\\}");
    }

    #[test]
    fn small_numbers_use_powers_of_ten() {
        assert_eq!(math_number(1e-7), "10^{-7}");
        assert_eq!(math_number(2.5e-7), "2.5 \\times 10^{-7}");
        assert_eq!(math_number(2.0), "2");
    }
}
