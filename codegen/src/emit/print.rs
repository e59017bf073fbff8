//! What every printer shares: the precedence of printed text, and the walk that prints a
//! scheduled [`Term`] bottom-up, asking a [`Notation`] for each node's syntax. The Rust printer
//! writes tokens, the Markdown and LaTeX printers strings.

use crate::expr::Term;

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
pub struct Rendered<T = String> {
    /// The text.
    pub text: T,
    /// How tightly it binds.
    pub prec: Prec,
}

impl<T> Rendered<T> {
    /// Text with its precedence.
    pub fn new(text: T, prec: Prec) -> Rendered<T> {
        Rendered { text, prec }
    }
}

impl Rendered<String> {
    /// The text, parenthesized by `open`/`close` unless it binds at least as tightly as
    /// `min`.
    pub fn at(&self, min: Prec, open: &str, close: &str) -> String {
        if self.prec >= min {
            self.text.clone()
        } else {
            format!("{open}{}{close}", self.text)
        }
    }
}

/// `a + b` or `a - b` (`op` between the operands `o`) as the text printers write it: the right
/// operand parenthesized by `open`/`close` unless it is a product or binds tighter.
pub fn sum(o: &[Rendered], op: &str, open: &str, close: &str) -> Rendered {
    let (a, b) = (
        o[0].at(Prec::Sum, open, close),
        o[1].at(Prec::Product, open, close),
    );
    Rendered::new(format!("{a} {op} {b}"), Prec::Sum)
}

/// A target notation: how temporaries and the nodes of a scheduled term are written.
pub trait Notation {
    /// What the printer writes.
    type Text: Clone;
    /// Temporary number `k` (0-based).
    fn temp(&self, k: usize) -> Self::Text;
    /// A node that is not a temporary (a number, a variable or an operation), its operands
    /// ([`Term::operands`]) already printed.
    fn node(&self, term: &Term, operands: &[Rendered<Self::Text>]) -> Rendered<Self::Text>;
}

/// Prints `term` in `notation`.
pub fn print<N: Notation + ?Sized>(notation: &N, term: &Term) -> Rendered<N::Text> {
    match term {
        Term::Temp(k) => Rendered::new(notation.temp(*k), Prec::Atom),
        _ => {
            let operands: Vec<Rendered<N::Text>> = term
                .operands()
                .into_iter()
                .map(|o| print(notation, o))
                .collect();
            notation.node(term, &operands)
        }
    }
}
