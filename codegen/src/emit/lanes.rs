//! The batched right-hand side: `rhs_lanes`, the scalar `rhs`'s schedule evaluated for `LANES`
//! (4) states at once in structure-of-arrays form (`x[i][l]` is state `i` of lane `l`), every
//! temporary a `Lanes<LANES>` (an emitted `[f64; LANES]` whose operators work lane by lane),
//! so that LLVM packs each operation's lanes into vector instructions. Each lane computes
//! exactly what `rhs` computes for it (the same operations in the same order, no fused
//! multiply–add), so lanes are bit-identical to scalar calls and a NaN in one lane stays in it.
//! The functions are not generic: they compile once, in the crate that generates them.
//!
//! On x86-64 the body is compiled twice: for the build's target (SSE2 by default, two `f64` a
//! register) and under `#[target_feature(enable = "avx2")]` (four), picked at each call by
//! `is_x86_feature_detected!` (std caches the CPU query). The AVX2 copy fuses nothing either:
//! Rust never contracts `a * b + c` into an FMA by itself.
//!
//! With the runtime implementation, `SystemLanes` implements `gimbalgen_runtime::ModelLanes`
//! over `gimbalgen_runtime::LANES` lanes, and `Family::instantiate_lanes` builds it.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::bindings::Bindings;
use super::body::{RustSyntax, float, temp_ident};
use super::print::{Notation, Prec, Rendered, print};
use crate::expr::schedule::MAX_INLINE_DEPTH;
use crate::expr::{Binary, Graph, Id, Schedule, Term, Unary};
use crate::layout::{Layout, VarKind};

/// Rust tokens of scheduled terms over the emitted `Lanes` values: numbers are
/// splatted, functions mapped lane by lane; sums, products and negations are the scalar
/// printer's, on the type's operators.
struct LaneSyntax<'a>(RustSyntax<'a>);

impl Notation for LaneSyntax<'_> {
    type Text = TokenStream;

    fn temp(&self, k: usize) -> TokenStream {
        self.0.temp(k)
    }

    fn node(&self, term: &Term, o: &[Rendered<TokenStream>]) -> Rendered<TokenStream> {
        let a = || {
            let t = &o[0].text;
            if o[0].prec >= Prec::Atom {
                t.clone()
            } else {
                quote! { (#t) }
            }
        };
        let atom = |t: TokenStream| Rendered::new(t, Prec::Atom);
        match *term {
            Term::Num(v) => {
                let v = float(v);
                atom(quote! { Lanes::splat(#v) })
            }
            Term::Unary(Unary::Sign, _) => {
                let a = a();
                atom(quote! { #a.map(sign) })
            }
            Term::Unary(f, _) => {
                let (a, m) = (a(), format_ident!("{}", f.name()));
                atom(quote! { #a.map(f64::#m) })
            }
            Term::Powi(_, n) => {
                let (a, n) = (a(), Literal::i32_unsuffixed(n));
                atom(quote! { #a.map(|a| a.powi(#n)) })
            }
            Term::Binary(f, ..) => {
                let (a, b) = (a(), &o[1].text);
                let m = match f {
                    Binary::Atan2 => format_ident!("atan2"),
                    Binary::Min => format_ident!("min"),
                    Binary::Max => format_ident!("max"),
                };
                atom(quote! { #a.zip(#b, f64::#m) })
            }
            _ => self.0.node(term, o),
        }
    }
}

/// `rhs_lanes` (the dispatch), its AVX2 copy and the shared body, for the roots `rhs` computes.
pub fn rhs_lanes(g: &Graph, b: &Bindings, layout: &Layout, roots: &[Id]) -> TokenStream {
    let sch = Schedule::new(g, roots, MAX_INLINE_DEPTH);
    let var = |v: u32| b.var(v);
    let syntax = LaneSyntax(RustSyntax {
        var: &var,
        temp: &|k| {
            let id = temp_ident(k);
            quote! { #id }
        },
        // Unfused, so that every lane is bit-identical to the portable `rhs`.
        fma: false,
    });
    let mut used = Vec::new();
    for t in sch.temps.iter().chain(&sch.values) {
        t.mark_vars(&mut used);
    }
    let lets = used.iter().enumerate().filter(|&(_, &u)| u).map(|(v, _)| {
        let name = b.var(v as u32);
        match layout.classify(v as u32) {
            VarKind::Time => quote! { let t: Lanes<LANES> = Lanes::splat(t); },
            VarKind::State(i) => quote! { let #name = Lanes(x[#i]); },
            VarKind::Input(i) => quote! { let #name = Lanes(u[#i]); },
            VarKind::Param(i) => {
                let f = super::rust::ident(&layout.params[i].name);
                quote! { let #name: Lanes<LANES> = Lanes(core::array::from_fn(|k| p[k].#f)); }
            }
        }
    });
    let binds = sch.temps.iter().enumerate().map(|(k, e)| {
        let id = temp_ident(k);
        let e = print(&syntax, e).text;
        quote! { let #id: Lanes<LANES> = #e; }
    });
    let sets = sch.values.iter().enumerate().map(|(i, e)| {
        let e = print(&syntax, e).text;
        quote! { xdot[#i] = (#e).0; }
    });
    let allow = if b.any_not_snake_case(&used) {
        quote! { #[allow(unused_variables, non_snake_case, clippy::approx_constant)] }
    } else {
        quote! { #[allow(unused_variables, clippy::approx_constant)] }
    };
    let ops = sch.ops();
    let doc = format!(
        " [`rhs`] for [`LANES`] states at once, structure of arrays: `x[i][l]` is state `i` of lane\n \
         `l`, `p[l]` lane `l`'s parameters, `t` shared. Every lane computes exactly what [`rhs`]\n \
         computes for it (bit-identical; a non-finite lane leaves the others alone). On x86-64\n \
         CPUs with AVX2 the lanes run four to a register, otherwise as the build's target allows\n \
         (two with SSE2).\n\n Cost per lane: {ops}."
    );
    let sig = quote! {
        (
            t: f64,
            x: &[[f64; LANES]; N_STATES],
            u: &[[f64; LANES]; N_INPUTS],
            p: &[Params; LANES],
            xdot: &mut [[f64; LANES]; N_STATES],
        )
    };
    quote! {
        /// The states [`rhs_lanes`] evaluates at once.
        pub const LANES: usize = 4;

        #[doc = #doc]
        pub fn rhs_lanes #sig {
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, checked just above.
                return unsafe { rhs_lanes_avx2(t, x, u, p, xdot) };
            }
            rhs_lanes_body(t, x, u, p, xdot)
        }

        /// [`rhs_lanes`] compiled for AVX2 (four lanes a register).
        ///
        /// # Safety
        ///
        /// The CPU must have AVX2.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        unsafe fn rhs_lanes_avx2 #sig {
            rhs_lanes_body(t, x, u, p, xdot)
        }

        /// One value a lane, the type of [`rhs_lanes`]'s temporaries: arithmetic lane by lane,
        /// which LLVM packs into vector instructions.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Lanes<const L: usize>(pub [f64; L]);

        impl<const L: usize> Lanes<L> {
            /// `v` in every lane.
            #[inline(always)]
            pub fn splat(v: f64) -> Self {
                Lanes([v; L])
            }
            /// `f` of every lane.
            #[inline(always)]
            pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
                Lanes(core::array::from_fn(|k| f(self.0[k])))
            }
            /// `f` of every lane of `self` and `other`.
            #[inline(always)]
            pub fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
                Lanes(core::array::from_fn(|k| f(self.0[k], other.0[k])))
            }
        }

        impl<const L: usize> core::ops::Add for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                self.zip(o, |a, b| a + b)
            }
        }

        impl<const L: usize> core::ops::Sub for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                self.zip(o, |a, b| a - b)
            }
        }

        impl<const L: usize> core::ops::Mul for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                self.zip(o, |a, b| a * b)
            }
        }

        impl<const L: usize> core::ops::Div for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                self.zip(o, |a, b| a / b)
            }
        }

        impl<const L: usize> core::ops::Neg for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                self.map(|a| -a)
            }
        }

        /// The body of [`rhs_lanes`], inlined into its two copies.
        #[inline(always)]
        #allow
        fn rhs_lanes_body #sig {
            #(#lets)*
            #(#binds)*
            #(#sets)*
        }
    }
}

/// `SystemLanes` and its `gimbalgen_runtime::ModelLanes` implementation (with the runtime
/// implementation only).
pub fn lanes_system() -> TokenStream {
    quote! {
        /// [`gimbalgen_runtime::LANES`] systems of this model evaluated together by
        /// [`rhs_lanes`]: one parameter set a lane.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct SystemLanes {
            /// Each lane's parameters.
            pub params: [Params; gimbalgen_runtime::LANES],
        }

        impl gimbalgen_runtime::ModelLanes for SystemLanes {
            fn rhs_lanes(
                &self,
                t: f64,
                x: &[[f64; gimbalgen_runtime::LANES]],
                u: &[[f64; gimbalgen_runtime::LANES]],
                xdot: &mut [[f64; gimbalgen_runtime::LANES]],
            ) {
                let lanes = "the runtime passes slices of the model's sizes";
                rhs_lanes(
                    t,
                    x.try_into().expect(lanes),
                    u.try_into().expect(lanes),
                    &self.params,
                    xdot.try_into().expect(lanes),
                );
            }
        }
    }
}

/// `Family::instantiate_lanes`: every lane's parameters checked as `instantiate` checks them.
pub fn instantiate_lanes() -> TokenStream {
    quote! {
        fn instantiate_lanes(
            &self,
            params: [&[f64]; gimbalgen_runtime::LANES],
        ) -> Result<Option<Box<dyn gimbalgen_runtime::ModelLanes>>, gimbalgen_runtime::ParamError> {
            let mut lanes = [Params::DEFAULT; gimbalgen_runtime::LANES];
            for (lane, values) in lanes.iter_mut().zip(params) {
                let values: &[f64; N_PARAMS] =
                    values.try_into().map_err(|_| gimbalgen_runtime::ParamCount {
                        model: NAME,
                        expected: N_PARAMS,
                        got: values.len(),
                    })?;
                *lane = Params::from_array(values);
                check_parameters(lane)?;
            }
            Ok(Some(Box::new(SystemLanes { params: lanes })))
        }
    }
}
