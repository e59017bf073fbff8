//! One generated function over `(t, x, u, p)`: its named bindings, its schedule's temporaries
//! as `let`s (or, for a very long one, a work array filled by part functions), and the
//! assignment of its outputs; unless [`Emission::Baseline`], the `let`s in register order
//! ([`super::order`]) and a long body's parts as modules ([`super::parts`]); for
//! [`Emission::Fma`], a second body of `rhs` and `outputs` compiled for x86-64 with FMA.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::bindings::Bindings;
use super::body::{RustSyntax, int, temp_ident};
use super::emission::Emission;
use super::order::register_order;
use super::parts::split;
use super::print::print;
use crate::expr::schedule::{MAX_INLINE_DEPTH, temporaries};
use crate::expr::{Entry, Graph, Id, Node, OpCount, Schedule, Term, Unary};

/// Temporaries beyond this count go to a work array filled by several functions, so that rustc
/// does not face one huge function.
pub(super) const MAX_LET_TEMPS: usize = 2500;
/// Temporaries per part function when split ([`Emission::Baseline`]).
const PART_TEMPS: usize = 1500;
/// Temporaries per part when split (not [`Emission::Baseline`], [`super::parts`]): small enough
/// that the parts spread over rustc's threads.
const TUNED_PART_TEMPS: usize = 600;

/// Outputs beyond this count (in a function split into parts) are assigned by part functions
/// too.
const MAX_LET_OUTPUTS: usize = 2000;
/// Outputs per such part.
const PART_OUTPUTS: usize = 1000;

/// The names of the parameters `out` declares (`a: &mut [..], b: &mut [..]` gives `a`, `b`):
/// the first identifier of each top-level comma-separated piece.
fn arg_names(out: &TokenStream) -> Vec<proc_macro2::Ident> {
    let mut names = Vec::new();
    let mut fresh = true;
    for tree in out.clone() {
        match tree {
            proc_macro2::TokenTree::Punct(p) if p.as_char() == ',' => fresh = true,
            proc_macro2::TokenTree::Ident(id) if fresh => {
                names.push(id);
                fresh = false;
            }
            _ => fresh = false,
        }
    }
    names
}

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
    /// How the body is written.
    pub emission: Emission,
    /// For a function that [`Emission::Fma`] gives an FMA variant (`<name>_fma`) and its
    /// dispatch: the name of its output parameter (which `out` declares).
    pub fma: Option<&'a str>,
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
    let sig_out = f.out.as_ref().map(|o| quote! { , #o });
    let ret = if sig_out.is_none() {
        quote! { -> f64 }
    } else {
        quote! {}
    };
    let tuned = f.emission != Emission::Baseline;
    let mut temps = temporaries(g, f.roots, MAX_INLINE_DEPTH);
    if tuned && temps.len() <= MAX_LET_TEMPS {
        temps = register_order(g, f.roots, &temps);
    }
    let mut sch = Schedule::with_temps(g, f.roots, &temps);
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
        let temp = |k| {
            let id = temp_ident(k);
            quote! { #id }
        };
        let used = used_vars(sch.temps.iter().chain(&sch.values));
        let (allow, inputs) = (allowances(b, &used), b.lets(&used));
        let body = |fma: bool| {
            let syntax = RustSyntax {
                var: &var,
                temp: &temp,
                fma,
            };
            let binds = sch.temps.iter().enumerate().map(|(k, e)| {
                let id = temp_ident(k);
                let e = print(&syntax, e).text;
                quote! { let #id = #e; }
            });
            let end = finish(&syntax);
            quote! {
                #prelude
                #inputs
                #(#binds)*
                #end
            }
        };
        let plain = body(false);
        // (a function with nothing to compute has no variant)
        let fma = f.emission == Emission::Fma && sig_out.is_some() && !f.roots.is_empty();
        let Some(out_arg) = f.fma.filter(|_| fma) else {
            return quote! {
                #[doc = #doc]
                #allow
                pub fn #name(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params #sig_out) #ret {
                    #plain
                }
            };
        };
        let fused = body(true);
        let fma_name = format_ident!("{}_fma", f.name);
        let out_arg = format_ident!("{}", out_arg);
        let doc = format!(
            "{doc}\n\n On x86-64 with FMA and AVX2 (checked at the call; the check caches its answer) it runs\n `{fma_name}`, the same code compiled for them with each `a * b ± c` fused into one\n `f64::mul_add`: one rounding where this body rounds twice, so results may differ in the\n last bits (about one rounding of a product per fused operation)."
        );
        let fma_doc = format!(
            " [`{0}`] compiled for x86-64 CPUs with FMA and AVX2, each `a * b ± c` one `f64::mul_add`\n (call it only on such a CPU: [`{0}`] checks).",
            f.name
        );
        return quote! {
            #[doc = #doc]
            #allow
            pub fn #name(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params #sig_out) {
                #[cfg(target_arch = "x86_64")]
                if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has the features the function is compiled for.
                    unsafe { #fma_name(t, x, u, p, #out_arg) };
                    return;
                }
                #plain
            }

            #[doc = #fma_doc]
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "fma,avx2")]
            #allow
            fn #fma_name(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params #sig_out) {
                #fused
            }
        };
    }
    if tuned {
        let head = |terms: &[Term]| {
            let used = used_vars(terms);
            (allowances(b, &used), b.lets(&used))
        };
        let parts = split(
            f.name,
            &sch.temps,
            &sch.values,
            TUNED_PART_TEMPS,
            &var,
            &head,
        );
        let syntax = RustSyntax {
            var: &var,
            temp: &|k| {
                let s = int(parts.slot[k]);
                quote! { w[#s] }
            },
            fma: false,
        };
        let n = int(parts.slots);
        let (mut items, mut calls) = (parts.items, parts.calls);
        let (allow, inputs, end) = match (&f.out, sch.values.len() > MAX_LET_OUTPUTS) {
            // very many outputs (a long chain's Jacobians): their assignments in parts too, so
            // no function of the module holds tens of thousands of statements
            (Some(out), true) => {
                let args = arg_names(out);
                for (pi, chunk) in sch.values.chunks(PART_OUTPUTS).enumerate() {
                    let module = format_ident!("{}_out{}", f.name, pi);
                    let (allow, inputs) = head(chunk);
                    let sets = chunk.iter().enumerate().map(|(k, v)| {
                        let d = (f.dest)(pi * PART_OUTPUTS + k);
                        let v = print(&syntax, v).text;
                        quote! { #d = #v; }
                    });
                    let pdoc =
                        format!(" Outputs {}.. of [`super::{}`].", pi * PART_OUTPUTS, f.name);
                    items.push(quote! {
                        mod #module {
                            use super::*;
                            #[doc = #pdoc]
                            #[inline(never)]
                            #allow
                            #[allow(clippy::too_many_arguments)]
                            pub(super) fn store(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params, w: &[f64; #n] #sig_out) {
                                #inputs
                                #(#sets)*
                            }
                        }
                    });
                    calls.push(quote! { #module::store(t, x, u, p, &w, #(#args),*); });
                }
                let (allow, _) = head(&[]);
                (allow, quote! {}, quote! {})
            }
            _ => {
                let (allow, inputs) = head(&sch.values);
                (allow, inputs, finish(&syntax))
            }
        };
        return quote! {
            #[doc = #doc]
            #allow
            pub fn #name(t: f64, x: &[f64; N_STATES], u: &[f64; N_INPUTS], p: &Params #sig_out) #ret {
                #prelude
                #inputs
                let mut w = [0.0; #n];
                #(#calls)*
                #end
            }
            #(#items)*
        };
    }
    // Split: temporaries live in a stack array `w`, filled part by part.
    let syntax = RustSyntax {
        var: &var,
        temp: &|k| {
            let k = int(k);
            quote! { w[#k] }
        },
        fma: false,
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
    emission: Emission,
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
            emission,
            fma: None,
        },
    )
}

/// The sine and cosine the FMA variants of the functions of `roots` call (`sin_fma` if they
/// take a sine, `cos_fma` if a cosine; the items of `fma_trig.rs` without its tests), or with
/// `lanes` those of the FMA copy of `rhs_lanes` (`sin_lanes`, `cos_lanes`: the items named
/// `*_lanes`, which call the others), for x86-64 only.
pub fn fma_trig_items(g: &Graph, roots: &[Id], lanes: bool) -> TokenStream {
    let reached = g.reachable(roots);
    let uses = |f: Unary| {
        reached
            .iter()
            .any(|&id| matches!(g.node(id), Node::Unary(u, _) if u == f))
    };
    let (sin, cos) = (uses(Unary::Sin), uses(Unary::Cos));
    let file: syn::File = syn::parse_str(include_str!("fma_trig.rs")).expect("fma_trig.rs is Rust");
    let items = file.items.iter().filter(|i| match i {
        syn::Item::Fn(f) => {
            let name = f.sig.ident.to_string();
            name.ends_with("_lanes") == lanes
                && match name.as_str() {
                    "sin_fma" | "sin_lanes" => sin,
                    "cos_fma" | "cos_lanes" => cos,
                    _ => sin || cos,
                }
        }
        _ => false,
    });
    quote! { #(#[cfg(target_arch = "x86_64")] #items)* }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_output_parameters_are_named_by_their_first_identifiers() {
        let out = quote! {
            a: &mut [[f64; N_STATES]; N_STATES], b: &mut [[f64; 3]; 2], terms: &mut [f64; 12]
        };
        let names: Vec<String> = arg_names(&out).iter().map(|i| i.to_string()).collect();
        assert_eq!(names, ["a", "b", "terms"]);
        assert!(arg_names(&quote! {}).is_empty());
    }
}
