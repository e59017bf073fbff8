//! The emitted `jacobians` of a model whose analytical Jacobians take the loop stage
//! ([`crate::solve_stage`]): `jacobian_terms` computes, straight-line, the mass matrix's lower
//! triangle, the right-hand sides `R` and every entry of `A` and `B` outside the free
//! accelerations' rows; `jacobians` then solves `M⁻¹ R` with the module's copy of
//! [`crate::ldlt_solve::ldlt_solve`] and scatters the solution's rows into those rows.

use proc_macro2::TokenStream;
use quote::quote;

use super::bindings::Bindings;
use super::body::int;
use super::emission::Emission;
use super::function::{FnSpec, function};
use crate::expr::{Id, OpCount};
use crate::model::DerivedModel;
use crate::solve_stage::SolveStage;

/// The `jacobians` function (and its helpers) of `m`, whose loop stage is `stage`.
pub fn jacobians(
    m: &DerivedModel,
    stage: &SolveStage,
    b: &Bindings,
    emission: Emission,
) -> TokenStream {
    let g = &m.graph;
    let ns = m.layout.states.len();
    // rows of the solution and the rows of A and B they fill; the other entries straight-line
    let mut solved: Vec<(usize, usize)> = Vec::new();
    let mut roots: Vec<Id> = stage.roots();
    let mut dest: Vec<TokenStream> = (0..roots.len())
        .map(|k| {
            let k = int(k);
            quote! { terms[#k] }
        })
        .collect();
    for (name, entries, offset) in [("a", &m.jac_a, 0), ("b", &m.jac_b, ns)] {
        let id = quote::format_ident!("{}", name);
        for &(i, j, e) in entries {
            match stage.placeholder(g, e) {
                Some(p) => {
                    debug_assert_eq!(p % stage.columns, j + offset, "a placeholder's column");
                    let k = p / stage.columns;
                    if !solved.contains(&(k, i)) {
                        solved.push((k, i));
                    }
                }
                None => {
                    roots.push(e);
                    let (i, j) = (int(i), int(j));
                    dest.push(quote! { #id[#i][#j] });
                }
            }
        }
    }
    let ops = OpCount::of(g, &roots);
    let (nm, np, nt) = (
        int(stage.free * stage.free),
        int(stage.mass.len()),
        int(stage.mass.len() + stage.rhs.len()),
    );
    let terms = function(
        g,
        b,
        FnSpec {
            name: "jacobian_terms",
            doc: format!(
                " The straight-line part of [`jacobians`]: the mass matrix's lower triangle (row by\n row), then the right-hand sides `R` whose `M⁻¹ R` are the free accelerations' rows of\n `A` and `B` (row-major), into `terms`; and the other entries of `A` and `B`\n (the rest set to 0).\n\n Cost: {ops}."
            ),
            out: Some(quote! {
                a: &mut [[f64; N_STATES]; N_STATES], b: &mut [[f64; N_INPUTS]; N_STATES],
                terms: &mut [f64; #nt]
            }),
            prelude: quote! {
                *a = [[0.0; N_STATES]; N_STATES];
                *b = [[0.0; N_INPUTS]; N_STATES];
            },
            roots: &roots,
            dest: &|k| dest[k].clone(),
            emission,
            fma: None,
        },
    );
    // `terms` begins with the lower triangle, packed; the solve reads it square
    let n = int(stage.free);
    let nc = int(stage.columns);
    let ns_ = int(ns);
    let n_solved = solved.len();
    let (ks, is): (Vec<usize>, Vec<usize>) = solved.into_iter().unzip();
    let solve: syn::File =
        syn::parse_str(include_str!("../ldlt_solve.rs")).expect("ldlt_solve.rs is Rust");
    let solve = solve.items.iter().filter(|i| matches!(i, syn::Item::Fn(_)));
    quote! {
        /// The exact Jacobians `A = ∂f/∂x` and `B = ∂f/∂u` at `(t, x, u)`: only the structurally
        /// nonzero entries ([`A_SPARSITY`], [`B_SPARSITY`]) are computed; the rest are set to 0.
        /// The free accelerations' rows are `M⁻¹ R`, solved by [`ldlt_solve`] over what
        /// [`jacobian_terms`] computes.
        pub fn jacobians(
            t: f64,
            x: &[f64; N_STATES],
            u: &[f64; N_INPUTS],
            p: &Params,
            a: &mut [[f64; N_STATES]; N_STATES],
            b: &mut [[f64; N_INPUTS]; N_STATES],
        ) {
            JACOBIAN_SCRATCH.with_borrow_mut(|scratch| {
                scratch.clear();
                scratch.resize(#nt + #nm, 0.0);
                let (terms, mass) = scratch
                    .split_first_chunk_mut::<#nt>()
                    .expect("the scratch holds the terms");
                jacobian_terms(t, x, u, p, a, b, terms);
                let mut at = 0;
                for i in 0..#n {
                    for j in 0..=i {
                        mass[i * #n + j] = terms[at];
                        at += 1;
                    }
                }
                let solution = &mut terms[#np..];
                ldlt_solve(#n, mass, #nc, solution);
                for &(k, i) in &JACOBIAN_SOLVED_ROWS {
                    let row = &solution[k * #nc..(k + 1) * #nc];
                    a[i].copy_from_slice(&row[..#ns_]);
                    b[i].copy_from_slice(&row[#ns_..]);
                }
            });
        }

        thread_local! {
            /// [`jacobians`]' working arrays (the terms, then the square mass matrix), allocated
            /// at a thread's first call and reused after, so later calls do not allocate: on the
            /// stack, a long chain's would crowd a thread's.
            static JACOBIAN_SCRATCH: std::cell::RefCell<Vec<f64>> =
                const { std::cell::RefCell::new(Vec::new()) };
        }

        /// The rows of `M⁻¹ R` in [`jacobians`] and the rows of `A` and `B` they are.
        pub const JACOBIAN_SOLVED_ROWS: [(usize, usize); #n_solved] = [#((#ks, #is)),*];

        #terms
        #(#solve)*
    }
}
