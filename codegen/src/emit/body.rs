//! Rust syntax for scheduled terms ([`crate::expr::schedule`]): the [`Notation`] the Rust
//! printer writes function bodies in, float literals, temporaries' names, and the pass that
//! leaves integer literals unsuffixed (`x[0]`, not `x[0usize]`).

use proc_macro2::{Group, Literal, TokenStream, TokenTree};
use quote::{format_ident, quote};

use super::print::{Notation, Prec, Rendered};
use crate::expr::{Binary, Term, Unary};

/// Rust tokens of scheduled terms: `var` writes a variable, `temp` a temporary.
pub struct RustSyntax<'a> {
    /// A variable's tokens (its binding's name, or `t`).
    pub var: &'a dyn Fn(u32) -> TokenStream,
    /// Temporary `k`'s tokens (`v3`, or `w[3]` in a split function).
    pub temp: &'a dyn Fn(usize) -> TokenStream,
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
    fn usize_literals_lose_their_suffix() {
        let (i, n) = (3usize, 12usize);
        let t = unsuffixed(quote! { x[#i] = [0.0; #n]; f(#i, "7usize") });
        assert_eq!(t.to_string(), "x [3] = [0.0 ; 12] ; f (3 , \"7usize\")");
    }
}
