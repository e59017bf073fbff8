//! A long function's body in parts (unless [`Emission::Baseline`](super::emission::Emission::Baseline)):
//! each part is a module of its own (rustc gives it a codegen unit of its own, so LLVM
//! optimizes the parts on parallel threads), computes its temporaries as `let`s, and passes
//! through the work array `w` only the values that cross parts: it reads the earlier parts'
//! values it needs (`let v17 = w[3];`) and stores its own that later parts or the outputs read
//! (`w[9] = v612;`). Plain `let`s keep rustc's type and borrow checking fast (a part that reads
//! and writes the array in every statement costs them several times more), and the array holds
//! only the crossing values.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::body::{RustSyntax, int, temp_ident};
use super::print::print;
use crate::expr::Term;

/// What the caller writes for a body split into parts.
pub struct Parts {
    /// The part modules.
    pub items: Vec<TokenStream>,
    /// The calls that fill the work array, in order.
    pub calls: Vec<TokenStream>,
    /// The work array's length.
    pub slots: usize,
    /// Slot of temporary `k` in the work array (`usize::MAX` for one that never leaves its
    /// part).
    pub slot: Vec<usize>,
}

/// Temporaries that `term` reads, added to `out`.
fn temps_read(term: &Term, out: &mut Vec<usize>) {
    if let Term::Temp(k) = *term {
        out.push(k);
    }
    for o in term.operands() {
        temps_read(o, out);
    }
}

/// Splits `temps` (a schedule's temporaries, in order) into parts of `per_part`, for the
/// function `name` whose outputs are `values`. `var` writes a variable, and `head(terms)` gives
/// the lint allowances and the bindings of the variables a part's terms read.
pub fn split(
    name: &str,
    temps: &[Term],
    values: &[Term],
    per_part: usize,
    var: &dyn Fn(u32) -> TokenStream,
    head: &dyn Fn(&[Term]) -> (TokenStream, TokenStream),
) -> Parts {
    let part_of = |k: usize| k / per_part;
    // which temporaries leave their part
    let mut leaves = vec![false; temps.len()];
    let mut reads = Vec::new();
    for (k, t) in temps.iter().enumerate() {
        reads.clear();
        temps_read(t, &mut reads);
        for &r in &reads {
            if part_of(r) != part_of(k) {
                leaves[r] = true;
            }
        }
    }
    for v in values {
        reads.clear();
        temps_read(v, &mut reads);
        for &r in &reads {
            leaves[r] = true;
        }
    }
    let mut slot = vec![usize::MAX; temps.len()];
    let mut slots = 0;
    for (k, &l) in leaves.iter().enumerate() {
        if l {
            slot[k] = slots;
            slots += 1;
        }
    }
    let n = int(slots);
    let syntax = RustSyntax {
        var,
        temp: &|k| {
            let id = temp_ident(k);
            quote! { #id }
        },
        fma: false,
    };
    let (mut items, mut calls) = (Vec::new(), Vec::new());
    for (pi, chunk) in temps.chunks(per_part).enumerate() {
        let base = pi * per_part;
        let module = format_ident!("{}_part{}", name, pi);
        let mut earlier = Vec::new();
        for t in chunk {
            temps_read(t, &mut earlier);
        }
        earlier.retain(|&r| r < base);
        earlier.sort_unstable();
        earlier.dedup();
        let loads = earlier.iter().map(|&r| {
            let (id, s) = (temp_ident(r), int(slot[r]));
            quote! { let #id = w[#s]; }
        });
        let lets = chunk.iter().enumerate().map(|(k, e)| {
            let id = temp_ident(base + k);
            let e = print(&syntax, e).text;
            quote! { let #id = #e; }
        });
        let stores = (base..base + chunk.len()).filter(|&k| leaves[k]).map(|k| {
            let (id, s) = (temp_ident(k), int(slot[k]));
            quote! { w[#s] = #id; }
        });
        let (allow, inputs) = head(chunk);
        let doc = format!(" Temporaries {base}.. of [`super::{name}`].");
        items.push(quote! {
            mod #module {
                use super::*;
                #[doc = #doc]
                #[inline(never)]
                #allow
                pub(super) fn fill(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params, w: &mut [f64; #n]) {
                    #inputs
                    #(#loads)*
                    #(#lets)*
                    #(#stores)*
                }
            }
        });
        calls.push(quote! { #module::fill(t, x, u, p, &mut w); });
    }
    Parts {
        items,
        calls,
        slots,
        slot,
    }
}
