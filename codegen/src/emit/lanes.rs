//! The batched right-hand side: `rhs_lanes`, the scalar `rhs`'s schedule evaluated for `LANES`
//! (4) states at once in structure-of-arrays form (`x[i][l]` is state `i` of lane `l`), every
//! temporary a `Lanes<LANES>` (an emitted `[f64; LANES]` whose operators work lane by lane),
//! so that LLVM packs each operation's lanes into vector instructions. Each lane computes
//! exactly what `rhs` computes for it on the same CPU (the same operations in the same order,
//! the same roundings), so lanes are bit-identical to scalar calls and a NaN in one lane stays
//! in it. The functions are not generic: they compile once, in the crate that generates them.
//!
//! Which copies of the body there are, each picked at the call by `is_x86_feature_detected!`
//! (std caches the CPU query):
//! - [`Emission::Tuned`] and [`Emission::Baseline`]: the body compiled for the build's target
//!   (SSE2 by default, two `f64` a register) and on x86-64 again under `avx2` (four a
//!   register), both unfused as the scalar `rhs`, every `sin`, `cos`, ... the library's, lane
//!   by lane;
//! - [`Emission::Fma`] (whose `rhs` runs `rhs_fma` on x86-64 CPUs with FMA and AVX2): the body
//!   under `fma,avx2` with every `a * b ± c` fused exactly where `rhs_fma` fuses it and `sin`,
//!   `cos` as `sin_lanes`, `cos_lanes` (`fma_trig.rs`: `rhs_fma`'s `sin_fma`, `cos_fma` lane by
//!   lane, branch-free, so vectorized); without those features `rhs_lanes` calls the scalar
//!   `rhs` (then its plain body) lane by lane, which saves compiling a plain copy.
//!
//! With the runtime implementation, `SystemLanes` implements `gimbalgen_runtime::ModelLanes`
//! over `gimbalgen_runtime::LANES` lanes, and `Family::instantiate_lanes` builds it.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::bindings::Bindings;
use super::body::{Fusing, RustSyntax, float, temp_ident};
use super::emission::Emission;
use super::function::{MAX_LET_TEMPS, fma_trig_items};
use super::order::register_order;
use super::print::{Notation, Prec, Rendered, print};
use crate::expr::schedule::{MAX_INLINE_DEPTH, temporaries};
use crate::expr::{Binary, Graph, Id, Schedule, Term, Unary};
use crate::layout::{Layout, VarKind};

/// Rust tokens of scheduled terms over the emitted `Lanes` values: numbers are
/// splatted, functions mapped lane by lane; sums, products and negations are the scalar
/// printer's, on the type's operators. With `fma`, what the scalar printer fuses
/// ([`RustSyntax::fma`]) is one `Lanes::mul_add` and `sin`, `cos` are `sin_lanes`,
/// `cos_lanes`.
struct LaneSyntax<'a> {
    plain: RustSyntax<'a>,
    fma: bool,
}

impl Fusing for LaneSyntax<'_> {
    fn number(&self, v: f64) -> TokenStream {
        let v = float(v);
        quote! { Lanes::splat(#v) }
    }

    fn mul_add(&self, [a, b, c]: [TokenStream; 3]) -> TokenStream {
        quote! { Lanes::mul_add(#a, #b, #c) }
    }
}

impl Notation for LaneSyntax<'_> {
    type Text = TokenStream;

    fn temp(&self, k: usize) -> TokenStream {
        self.plain.temp(k)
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
        if self.fma {
            if let Some(t) = self.fused(term) {
                return atom(t);
            }
            // The arguments of the nonsmooth functions, as the plain code computes them.
            if matches!(
                term,
                Term::Unary(Unary::Sign | Unary::Abs, _)
                    | Term::Binary(Binary::Min | Binary::Max, ..)
            ) {
                let plain = LaneSyntax {
                    plain: RustSyntax { ..self.plain },
                    fma: false,
                };
                let o: Vec<_> = term
                    .operands()
                    .into_iter()
                    .map(|a| print(&plain, a))
                    .collect();
                return plain.node(term, &o);
            }
        }
        match *term {
            Term::Num(v) => {
                let v = float(v);
                atom(quote! { Lanes::splat(#v) })
            }
            Term::Unary(Unary::Sign, _) => {
                let a = a();
                atom(quote! { #a.map(sign) })
            }
            Term::Unary(f @ (Unary::Sin | Unary::Cos), _) if self.fma => {
                let (a, m) = (a(), format_ident!("{}_lanes", f.name()));
                atom(quote! { Lanes(#m(#a.0)) })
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
            _ => self.plain.node(term, o),
        }
    }
}

/// `rhs_lanes` (the dispatch), its x86-64 copy and the body (see the module doc), for the
/// roots `rhs` computes with `emission`.
pub fn rhs_lanes(
    g: &Graph,
    b: &Bindings,
    layout: &Layout,
    roots: &[Id],
    emission: Emission,
) -> TokenStream {
    // the scalar `rhs`'s temporaries, in its order
    let mut temps = temporaries(g, roots, MAX_INLINE_DEPTH);
    let tuned = emission != Emission::Baseline && temps.len() <= MAX_LET_TEMPS;
    if tuned {
        temps = register_order(g, roots, &temps);
    }
    // the scalar `rhs` has an FMA variant (`super::function::function`)
    let fused = tuned && emission == Emission::Fma && !roots.is_empty();
    let sch = Schedule::with_temps(g, roots, &temps);
    let var = |v: u32| b.var(v);
    let temp = |k| {
        let id = temp_ident(k);
        quote! { #id }
    };
    let mut used = Vec::new();
    for t in sch.temps.iter().chain(&sch.values) {
        t.mark_vars(&mut used);
    }
    let lets: Vec<_> = used
        .iter()
        .enumerate()
        .filter(|&(_, &u)| u)
        .map(|(v, _)| {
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
        })
        .collect();
    let body = |fma: bool| {
        let syntax = LaneSyntax {
            plain: RustSyntax {
                var: &var,
                temp: &temp,
                fma: false,
            },
            fma,
        };
        let binds = sch.temps.iter().enumerate().map(|(k, e)| {
            let id = temp_ident(k);
            let e = print(&syntax, e).text;
            quote! { let #id: Lanes<LANES> = #e; }
        });
        let sets = sch.values.iter().enumerate().map(|(i, e)| {
            let e = print(&syntax, e).text;
            quote! { xdot[#i] = (#e).0; }
        });
        quote! {
            #(#lets)*
            #(#binds)*
            #(#sets)*
        }
    };
    let allow = if b.any_not_snake_case(&used) {
        quote! { #[allow(unused_variables, non_snake_case, clippy::approx_constant)] }
    } else {
        quote! { #[allow(unused_variables, clippy::approx_constant)] }
    };
    let ops = sch.ops();
    let copies = if fused {
        "On x86-64 CPUs with FMA and AVX2\n (where [`rhs`] runs `rhs_fma`) the lanes run four to a register with the same fused\n operations and sines and cosines as `rhs_fma`; elsewhere it calls [`rhs`] lane by lane."
    } else {
        "On x86-64 CPUs with AVX2 the lanes run\n four to a register, otherwise as the build's target allows (two with SSE2)."
    };
    let doc = format!(
        " [`rhs`] for [`LANES`] states at once, structure of arrays: `x[i][l]` is state `i` of lane\n \
         `l`, `p[l]` lane `l`'s parameters, `t` shared. Every lane computes exactly what [`rhs`]\n \
         computes for it on this CPU (bit-identical; a non-finite lane leaves the others alone).\n \
         {copies}\n\n Cost per lane: {ops}."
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
    let functions = if fused {
        let fused = body(true);
        let trig = fma_trig_items(g, roots, true);
        quote! {
            #[doc = #doc]
            pub fn rhs_lanes #sig {
                #[cfg(target_arch = "x86_64")]
                if std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has the features the function is compiled for.
                    return unsafe { rhs_lanes_fma(t, x, u, p, xdot) };
                }
                // Where `rhs` runs its plain body: the same, a lane at a time (one copy of the
                // body less to compile, for CPUs the FMA variant is not for).
                for (l, p) in p.iter().enumerate() {
                    let mut lane = [0.0; N_STATES];
                    rhs(t, &x.map(|s| s[l]), &u.map(|s| s[l]), p, &mut lane);
                    for (row, v) in xdot.iter_mut().zip(lane) {
                        row[l] = v;
                    }
                }
            }

            /// [`rhs_lanes`] compiled for FMA and AVX2 (four lanes a register), fused as
            /// `rhs_fma`.
            ///
            /// # Safety
            ///
            /// The CPU must have FMA and AVX2.
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "fma,avx2")]
            #allow
            unsafe fn rhs_lanes_fma #sig {
                #fused
            }

            #trig
        }
    } else {
        let plain = body(false);
        quote! {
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

            /// The body of [`rhs_lanes`], inlined into its two copies.
            #[inline(always)]
            #allow
            fn rhs_lanes_body #sig {
                #plain
            }
        }
    };
    quote! {
        /// The states [`rhs_lanes`] evaluates at once.
        pub const LANES: usize = 4;

        #functions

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
            /// `self * b + c` in every lane with one rounding (`f64::mul_add`).
            #[inline(always)]
            pub fn mul_add(self, b: Self, c: Self) -> Self {
                Lanes(core::array::from_fn(|k| f64::mul_add(self.0[k], b.0[k], c.0[k])))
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
