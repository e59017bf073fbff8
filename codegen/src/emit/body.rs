//! Rust syntax for scheduled terms ([`crate::expr::schedule`]): the [`Notation`] the Rust
//! printer writes function bodies in (plain, or with every `a * b ± c` fused into one
//! `f64::mul_add` for the FMA variant of a function), float literals, temporaries' names, and
//! the pass that leaves integer literals unsuffixed (`x[0]`, not `x[0usize]`).

use proc_macro2::{Group, Literal, TokenStream, TokenTree};
use quote::{format_ident, quote};

use super::print::{Notation, Prec, Rendered, print};
use crate::expr::{Binary, Term, Unary};

/// Rust tokens of scheduled terms: `var` writes a variable, `temp` a temporary.
pub struct RustSyntax<'a> {
    /// A variable's tokens (its binding's name, or `t`).
    pub var: &'a dyn Fn(u32) -> TokenStream,
    /// Temporary `k`'s tokens (`v3`, or `w[3]` in a split function).
    pub temp: &'a dyn Fn(usize) -> TokenStream,
    /// Write `a * b + c`, `a * b - c` and `c - a * b` as `f64::mul_add` (one rounding, one
    /// instruction where the function enables `fma`), except inside the arguments of `sign`,
    /// `abs`, `min` and `max`, whose branches then see the same value as the plain code; and
    /// `sin`, `cos` as the module's `sin_fma`, `cos_fma` ([`super::function::fma_trig_items`]).
    pub fma: bool,
}

impl RustSyntax<'_> {
    /// The same notation without fusion.
    fn unfused(&self) -> RustSyntax<'_> {
        RustSyntax {
            var: self.var,
            temp: self.temp,
            fma: false,
        }
    }
}

impl Fusing for RustSyntax<'_> {
    fn number(&self, v: f64) -> TokenStream {
        float(v)
    }

    fn mul_add(&self, [a, b, c]: [TokenStream; 3]) -> TokenStream {
        quote! { f64::mul_add(#a, #b, #c) }
    }
}

/// A notation that writes `a * b ± c` as one fused multiply–add (the scalar printer's
/// `f64::mul_add`, the lanes' `Lanes::mul_add`): which operand is the product and which sign
/// goes where is the same for every such notation, only a number's and the call's tokens
/// differ.
pub(super) trait Fusing: Notation<Text = TokenStream> {
    /// Number `v`'s tokens.
    fn number(&self, v: f64) -> TokenStream;

    /// The fused call of operands `a`, `b`, `c`.
    fn mul_add(&self, operands: [TokenStream; 3]) -> TokenStream;

    /// `term` printed at least as tight as `min` (parenthesized otherwise).
    fn tight(&self, term: &Term, min: Prec) -> TokenStream {
        let o = print(self, term);
        let t = o.text;
        if o.prec >= min {
            t
        } else {
            quote! { (#t) }
        }
    }

    /// `-term` printed as an argument: a negated number, the operand of a negation, or `-t`.
    fn negated(&self, term: &Term) -> TokenStream {
        match term {
            Term::Num(v) => self.number(-v),
            Term::Neg(a) => self.tight(a, Prec::Sum),
            _ => {
                let t = self.tight(term, Prec::Unary);
                quote! { -#t }
            }
        }
    }

    /// `term` as one fused call when it is a sum or difference with a product operand.
    fn fused(&self, term: &Term) -> Option<TokenStream> {
        let product = |t: &Term| match t {
            Term::Mul(a, b) => Some((a.clone(), b.clone())),
            _ => None,
        };
        let arg = |t: &Term| self.tight(t, Prec::Sum);
        let operands = match term {
            Term::Add(l, r) => match (product(r), product(l)) {
                (Some((a, b)), _) => [arg(&a), arg(&b), arg(l)],
                (None, Some((a, b))) => [arg(&a), arg(&b), arg(r)],
                _ => return None,
            },
            Term::Sub(l, r) => match (product(l), product(r)) {
                (Some((a, b)), _) => [arg(&a), arg(&b), self.negated(r)],
                (None, Some((a, b))) => [self.negated(&a), arg(&b), arg(l)],
                _ => return None,
            },
            _ => return None,
        };
        Some(self.mul_add(operands))
    }
}

impl Notation for RustSyntax<'_> {
    type Text = TokenStream;

    fn temp(&self, k: usize) -> TokenStream {
        (self.temp)(k)
    }

    fn node(&self, term: &Term, o: &[Rendered<TokenStream>]) -> Rendered<TokenStream> {
        // An operand at least as tight as `min`, else parenthesized.
        let at = |i: usize, min: Prec| {
            let t = &o[i].text;
            if o[i].prec >= min {
                t.clone()
            } else {
                quote! { (#t) }
            }
        };
        let r = Rendered::new;
        if self.fma {
            if let Some(t) = self.fused(term) {
                return r(t, Prec::Atom);
            }
            // The arguments of the nonsmooth functions, as the plain code computes them.
            if matches!(
                term,
                Term::Unary(Unary::Sign | Unary::Abs, _)
                    | Term::Binary(Binary::Min | Binary::Max, ..)
            ) {
                let plain = self.unfused();
                let o: Vec<_> = term
                    .operands()
                    .into_iter()
                    .map(|a| print(&plain, a))
                    .collect();
                return plain.node(term, &o);
            }
        }
        match *term {
            Term::Num(v) => r(float(v), if v < 0.0 { Prec::Unary } else { Prec::Atom }),
            Term::Var(v) => r((self.var)(v), Prec::Atom),
            Term::Temp(k) => r((self.temp)(k), Prec::Atom),
            Term::Add(..) | Term::Sub(..) => {
                let a = at(0, Prec::Sum);
                // The right operand binds tighter, so the code rounds exactly as the graph.
                let b = at(1, Prec::Product);
                let t = if matches!(term, Term::Add(..)) {
                    quote! { #a + #b }
                } else {
                    quote! { #a - #b }
                };
                r(t, Prec::Sum)
            }
            Term::Mul(..) | Term::Div(..) => {
                let (a, b) = (at(0, Prec::Product), at(1, Prec::Unary));
                let t = if matches!(term, Term::Mul(..)) {
                    quote! { #a * #b }
                } else {
                    quote! { #a / #b }
                };
                r(t, Prec::Product)
            }
            Term::Neg(_) => {
                let a = at(0, Prec::Unary);
                r(quote! { -#a }, Prec::Unary)
            }
            Term::Powi(_, n) => {
                let a = at(0, Prec::Atom);
                let n = Literal::i32_unsuffixed(n);
                r(quote! { #a.powi(#n) }, Prec::Atom)
            }
            Term::Unary(f, _) => {
                let t = if f == Unary::Sign {
                    // sign(0) = 0, unlike f64::signum: a helper the file emits when it is used
                    let a = &o[0].text;
                    quote! { sign(#a) }
                } else if self.fma && matches!(f, Unary::Sin | Unary::Cos) {
                    // the FMA variants' own sine and cosine (`fma_trig`), inlined there
                    let a = &o[0].text;
                    let m = format_ident!("{}_fma", f.name());
                    quote! { #m(#a) }
                } else {
                    let a = at(0, Prec::Atom);
                    let m = format_ident!("{}", f.name());
                    quote! { #a.#m() }
                };
                r(t, Prec::Atom)
            }
            Term::Binary(f, ref first, _) => {
                let (a, b) = (at(0, Prec::Atom), &o[1].text);
                let m = match f {
                    Binary::Atan2 => format_ident!("atan2"),
                    Binary::Min => format_ident!("min"),
                    Binary::Max => format_ident!("max"),
                };
                if matches!(**first, Term::Num(_)) {
                    // `0.5.max(x)` has no type for rustc: name it.
                    let a = &o[0].text;
                    r(quote! { f64::#m(#a, #b) }, Prec::Atom)
                } else {
                    r(quote! { #a.#m(#b) }, Prec::Atom)
                }
            }
        }
    }
}

/// A `let`-bound temporary's name.
pub fn temp_ident(k: usize) -> proc_macro2::Ident {
    format_ident!("v{}", k)
}

/// An unsuffixed integer literal (`3`, not `3usize`).
pub fn int(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// A float literal (non-finite values as `f64` constants).
pub fn float(v: f64) -> TokenStream {
    if v.is_nan() {
        quote! { f64::NAN }
    } else if v.is_infinite() {
        if v > 0.0 {
            quote! { f64::INFINITY }
        } else {
            quote! { f64::NEG_INFINITY }
        }
    } else if v < 0.0 {
        let l = Literal::f64_unsuffixed(-v);
        quote! { -#l }
    } else {
        let l = Literal::f64_unsuffixed(v);
        quote! { #l }
    }
}

/// `tokens` with every `usize`-suffixed integer literal written without its suffix, where the
/// type is inferred anyway (indices, lengths, typed constants): what `quote` writes for a
/// `usize` value.
pub fn unsuffixed(tokens: TokenStream) -> TokenStream {
    tokens
        .into_iter()
        .map(|tree| match tree {
            TokenTree::Group(g) => {
                let mut new = Group::new(g.delimiter(), unsuffixed(g.stream()));
                new.set_span(g.span());
                TokenTree::Group(new)
            }
            TokenTree::Literal(l) => {
                let text = l.to_string();
                match text
                    .strip_suffix("usize")
                    .and_then(|d| d.parse::<usize>().ok())
                {
                    Some(n) => TokenTree::Literal(int(n)),
                    None => TokenTree::Literal(l),
                }
            }
            other => other,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fma_notation_fuses_products_into_sums_but_not_under_sign() {
        let var = |v: u32| {
            let id = format_ident!("{}", ["a", "b", "c"][v as usize]);
            quote! { #id }
        };
        let temp = |k: usize| {
            let id = temp_ident(k);
            quote! { #id }
        };
        let syntax = RustSyntax {
            var: &var,
            temp: &temp,
            fma: true,
        };
        let b = |t: Term| Box::new(t);
        let (a, bb, c) = (Term::Var(0), Term::Var(1), Term::Var(2));
        let ab = || Term::Mul(b(a.clone()), b(bb.clone()));
        let text = |t: &Term| print(&syntax, t).text.to_string();
        // a * b + c, c - a * b, a * b - 2
        assert_eq!(
            text(&Term::Add(b(c.clone()), b(ab()))),
            "f64 :: mul_add (a , b , c)"
        );
        assert_eq!(
            text(&Term::Sub(b(c.clone()), b(ab()))),
            "f64 :: mul_add (- a , b , c)"
        );
        assert_eq!(
            text(&Term::Sub(b(ab()), b(Term::Num(2.0)))),
            "f64 :: mul_add (a , b , - 2.0)"
        );
        // the argument of sign as the plain code computes it; the sine is the module's own
        let under_sign = Term::Unary(Unary::Sign, b(Term::Add(b(c.clone()), b(ab()))));
        assert_eq!(text(&under_sign), "sign (c + a * b)");
        assert_eq!(text(&Term::Unary(Unary::Sin, b(a.clone()))), "sin_fma (a)");
        let plain = syntax.unfused();
        assert_eq!(
            print(&plain, &Term::Add(b(c), b(ab()))).text.to_string(),
            "c + a * b"
        );
    }

    #[test]
    fn usize_literals_lose_their_suffix() {
        let (i, n) = (3usize, 12usize);
        let t = unsuffixed(quote! { x[#i] = [0.0; #n]; f(#i, "7usize") });
        assert_eq!(t.to_string(), "x [3] = [0.0 ; 12] ; f (3 , \"7usize\")");
    }
}
