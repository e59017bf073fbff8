//! One generated function over `(t, x, u, p)`: its named bindings, its schedule's temporaries
//! as `let`s (or, for a very long one, a work array filled by part functions), and the
//! assignment of its outputs.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::bindings::Bindings;
use super::body::{RustSyntax, int, temp_ident};
use super::print::print;
use crate::expr::schedule::MAX_INLINE_DEPTH;
use crate::expr::{Entry, Graph, Id, OpCount, Schedule, Term};

/// Temporaries beyond this count go to a work array filled by several functions, so that rustc
/// does not face one huge function.
const MAX_LET_TEMPS: usize = 2500;
/// Temporaries per part function when split.
const PART_TEMPS: usize = 1500;

/// One generated function over `(t, x, u, p)`.
pub struct FnSpec<'a> {
    /// The function's name.
    pub name: &'a str,
    /// Its doc comment.
    pub doc: String,
    /// The output parameter, or `None` for a function returning its single root.
    pub out: Option<TokenStream>,
    /// Statements before the assignments (zeroing dense outputs).
    pub prelude: TokenStream,
    /// The expressions it computes.
    pub roots: &'a [Id],
    /// Where root `i` is written.
    pub dest: &'a dyn Fn(usize) -> TokenStream,
}

/// The variables `terms` read, indexed by variable.
fn used_vars<'t>(terms: impl IntoIterator<Item = &'t Term>) -> Vec<bool> {
    let mut used = Vec::new();
    for t in terms {
        t.mark_vars(&mut used);
    }
    used
}

/// The lint allowances of a generated function. The literals are the exact `f64` values the
/// derivation folded (`sin 45°` is one ulp below `1/√2`), not approximations of named
/// constants, hence `approx_constant`; spec names such as `phi_A` need `non_snake_case`.
fn allowances(b: &Bindings, used: &[bool]) -> TokenStream {
    if b.any_not_snake_case(used) {
        quote! { #[allow(unused_variables, non_snake_case, clippy::approx_constant)] }
    } else {
        quote! { #[allow(unused_variables, clippy::approx_constant)] }
    }
}

/// Emits one generated function, split into parts when it is long.
pub fn function(g: &Graph, b: &Bindings, f: FnSpec) -> TokenStream {
    let name = format_ident!("{}", f.name);
    let doc = f.doc;
    let prelude = f.prelude;
    let sig_out = f.out.map(|o| quote! { , #o });
    let ret = if sig_out.is_none() {
        quote! { -> f64 }
    } else {
        quote! {}
    };
    let mut sch = Schedule::new(g, f.roots, MAX_INLINE_DEPTH);
    // A function returning its last temporary returns that expression instead.
    if sig_out.is_none()
        && let Some(last) = sch.temps.len().checked_sub(1)
        && sch.values[0] == Term::Temp(last)
    {
        sch.values[0] = sch.temps.pop().unwrap_or(Term::Num(0.0));
    }
    let var = |v: u32| b.var(v);
    let finish = |syntax: &RustSyntax| {
        let values = sch.values.iter().map(|v| print(syntax, v).text);
        if sig_out.is_none() {
            quote! { #(#values)* }
        } else {
            let sets = values.enumerate().map(|(i, v)| {
                let d = (f.dest)(i);
                quote! { #d = #v; }
            });
            quote! { #(#sets)* }
        }
    };
    if sch.temps.len() <= MAX_LET_TEMPS {
        let syntax = RustSyntax {
            var: &var,
            temp: &|k| {
                let id = temp_ident(k);
                quote! { #id }
            },
        };
        let used = used_vars(sch.temps.iter().chain(&sch.values));
        let (allow, inputs) = (allowances(b, &used), b.lets(&used));
        let binds = sch.temps.iter().enumerate().map(|(k, e)| {
            let id = temp_ident(k);
            let e = print(&syntax, e).text;
            quote! { let #id = #e; }
        });
        let end = finish(&syntax);
        return quote! {
            #[doc = #doc]
            #allow
            pub fn #name(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params #sig_out) #ret {
                #prelude
                #inputs
                #(#binds)*
                #end
            }
        };
    }
    // Split: temporaries live in a stack array `w`, filled part by part.
    let syntax = RustSyntax {
        var: &var,
        temp: &|k| {
            let k = int(k);
            quote! { w[#k] }
        },
    };
    let n = int(sch.temps.len());
    let mut parts = Vec::new();
    let mut calls = Vec::new();
    for (pi, chunk) in sch.temps.chunks(PART_TEMPS).enumerate() {
        let part = format_ident!("{}_part{}", f.name, pi);
        let base = pi * PART_TEMPS;
        let used = used_vars(chunk);
        let (allow, inputs) = (allowances(b, &used), b.lets(&used));
        let sets = chunk.iter().enumerate().map(|(k, e)| {
            let k = int(base + k);
            let e = print(&syntax, e).text;
            quote! { w[#k] = #e; }
        });
        let pdoc = format!(" Temporaries {base}.. of [`{}`].", f.name);
        parts.push(quote! {
            #[doc = #pdoc]
            #[inline(never)]
            #allow
            fn #part(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params, w: &mut [f64; #n]) {
                #inputs
                #(#sets)*
            }
        });
        calls.push(quote! { #part(t, x, u, p, &mut w); });
    }
    let used = used_vars(&sch.values);
    let (allow, inputs) = (allowances(b, &used), b.lets(&used));
    let end = finish(&syntax);
    quote! {
        #[doc = #doc]
        #allow
        pub fn #name(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params #sig_out) #ret {
            #prelude
            #inputs
            let mut w = [0.0; #n];
            #(#calls)*
            #end
        }
        #(#parts)*
    }
}

/// A function writing dense matrices from their structurally nonzero entries.
pub fn dense_function(
    g: &Graph,
    b: &Bindings,
    name: &str,
    doc_head: &str,
    mats: &[(&str, &Vec<Entry>, (TokenStream, TokenStream))],
) -> TokenStream {
    let roots: Vec<Id> = mats
        .iter()
        .flat_map(|(_, e, _)| e.iter().map(|x| x.2))
        .collect();
    let ops = OpCount::of(g, &roots);
    let doc = format!("{doc_head}\n\n Cost: {ops}.");
    let args = mats.iter().map(|(n, _, (rows, cols))| {
        let id = format_ident!("{}", n);
        quote! { #id: &mut [[f64; #cols]; #rows] }
    });
    let zeroing = mats.iter().map(|(n, _, (rows, cols))| {
        let id = format_ident!("{}", n);
        quote! { *#id = [[0.0; #cols]; #rows]; }
    });
    let targets: Vec<TokenStream> = mats
        .iter()
        .flat_map(|(n, e, _)| {
            let id = format_ident!("{}", n);
            e.iter().map(move |&(i, j, _)| {
                let (i, j) = (int(i), int(j));
                quote! { #id[#i][#j] }
            })
        })
        .collect();
    function(
        g,
        b,
        FnSpec {
            name,
            doc,
            out: Some(quote! { #(#args),* }),
            prelude: quote! { #(#zeroing)* },
            roots: &roots,
            dest: &|k| targets[k].clone(),
        },
    )
}
