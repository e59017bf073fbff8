//! Function bodies from expressions: shared subexpressions become `let` temporaries, single-use
//! ones are written inline, and the roots are assigned to their destinations.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{Binary, Graph, Id, Node, Unary};

/// Inline nesting beyond this depth is bound to a temporary, to keep lines readable.
const MAX_INLINE_DEPTH: usize = 6;

/// Precedence classes for parenthesizing inline operands.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Sum,
    Product,
    Unary,
    Atom,
}

/// The computation of a set of roots: shared subexpressions as temporaries in evaluation order,
/// and one (possibly inline) expression per root.
pub struct Body {
    /// Temporary `k`'s expression, in order; later ones refer to earlier ones.
    pub temps: Vec<TokenStream>,
    /// The value of each root.
    pub values: Vec<TokenStream>,
}

/// Lowers `roots` to a [`Body`]: `var` renders a variable, `temp` a reference to temporary `k`.
pub fn body(
    graph: &Graph,
    roots: &[Id],
    var: &dyn Fn(u32) -> TokenStream,
    temp: &dyn Fn(usize) -> TokenStream,
) -> Body {
    let order = graph.reachable(roots);
    let mut uses = vec![0usize; graph.len()];
    for &id in &order {
        for o in Graph::operands(graph.node(id)) {
            uses[o.index()] += 1;
        }
    }
    for r in roots {
        uses[r.index()] += 1;
    }
    let mut rendered: Vec<Option<(TokenStream, Prec, usize)>> = vec![None; graph.len()];
    let mut temps = Vec::new();
    for &id in &order {
        let node = graph.node(id);
        let (tokens, prec, depth) = render(node, var, &rendered);
        let leaf = matches!(node, Node::Const(_) | Node::Var(_));
        if !leaf && (uses[id.index()] > 1 || depth > MAX_INLINE_DEPTH) {
            rendered[id.index()] = Some((temp(temps.len()), Prec::Atom, 0));
            temps.push(tokens);
        } else {
            rendered[id.index()] = Some((tokens, prec, depth));
        }
    }
    let values = roots
        .iter()
        .map(|r| {
            rendered[r.index()]
                .as_ref()
                .map(|x| x.0.clone())
                .unwrap_or_default()
        })
        .collect();
    Body { temps, values }
}

/// A `let`-bound temporary's name.
pub fn temp_ident(k: usize) -> proc_macro2::Ident {
    format_ident!("v{}", k)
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

fn render(
    node: Node,
    var: &dyn Fn(u32) -> TokenStream,
    done: &[Option<(TokenStream, Prec, usize)>],
) -> (TokenStream, Prec, usize) {
    let get = |id: Id| done[id.index()].clone().expect("operands come first");
    // An operand at least as tight as `min`, else parenthesized.
    let wrap = |id: Id, min: Prec| {
        let (t, p, d) = get(id);
        if p >= min {
            (t, d)
        } else {
            (quote! { (#t) }, d)
        }
    };
    match node {
        Node::Const(bits) => {
            let v = f64::from_bits(bits);
            (float(v), if v < 0.0 { Prec::Unary } else { Prec::Atom }, 0)
        }
        Node::Var(v) => (var(v), Prec::Atom, 0),
        Node::Add(a, b) | Node::Sub(a, b) => {
            let (ta, da) = wrap(a, Prec::Sum);
            // The right operand binds tighter, so the emitted code rounds exactly as the graph.
            let (tb, db) = wrap(b, Prec::Product);
            let t = if matches!(node, Node::Add(..)) {
                quote! { #ta + #tb }
            } else {
                quote! { #ta - #tb }
            };
            (t, Prec::Sum, 1 + da.max(db))
        }
        Node::Mul(a, b) | Node::Div(a, b) => {
            let (ta, da) = wrap(a, Prec::Product);
            let (tb, db) = wrap(b, Prec::Unary);
            let t = if matches!(node, Node::Mul(..)) {
                quote! { #ta * #tb }
            } else {
                quote! { #ta / #tb }
            };
            (t, Prec::Product, 1 + da.max(db))
        }
        Node::Neg(a) => {
            let (ta, da) = wrap(a, Prec::Unary);
            (quote! { -#ta }, Prec::Unary, 1 + da)
        }
        Node::Powi(a, n) => {
            let (ta, da) = wrap(a, Prec::Atom);
            let n = Literal::i32_unsuffixed(n);
            (quote! { #ta.powi(#n) }, Prec::Atom, 1 + da)
        }
        Node::Unary(f, a) => {
            let (ta, da) = wrap(a, Prec::Atom);
            let t = if f == Unary::Sign {
                // sign(0) = 0, unlike f64::signum: a helper the file emits when it is used
                let (tb, _, _) = get(a);
                quote! { sign(#tb) }
            } else {
                let m = format_ident!("{}", f.name());
                quote! { #ta.#m() }
            };
            (t, Prec::Atom, 1 + da)
        }
        Node::Binary(f, a, b) => {
            let (ta, da) = wrap(a, Prec::Atom);
            let (tb, _, db) = get(b);
            let m = match f {
                Binary::Atan2 => format_ident!("atan2"),
                Binary::Min => format_ident!("min"),
                Binary::Max => format_ident!("max"),
            };
            (quote! { #ta.#m(#tb) }, Prec::Atom, 1 + da.max(db))
        }
    }
}
