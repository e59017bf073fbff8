//! The Rust printer: a [`DerivedModel`] becomes one formatted, documented module — constants,
//! `Params`, `rhs`, `mass_matrix`, `forcing`, `outputs`, `energy`, the linearization, and
//! (through [`contract`]) the runtime's `Model` trait on `System` and its
//! `Family`. Built with `quote` into a `syn::File`, printed by `prettyplease`.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::bindings::Bindings;
use super::body::{float, int, unsuffixed};
use super::contract;
use super::emission::Emission;
use super::function::{FnSpec, dense_function, fma_trig_items, function};
use super::requirements;
use crate::error::CodegenError;
use crate::expr::{Entry, Id, Node, OpCount, Unary};
use crate::model::DerivedModel;

/// Options of the printer.
#[derive(Debug, Clone)]
pub struct EmitOptions {
    /// The spec file the module comes from, named in its header.
    pub source: String,
    /// The spec file as the generator was given it (the module's `SPEC_FILE`).
    pub spec_file: String,
    /// `gimbalgen_spec::digest` of the spec file's text (the module's `SPEC_DIGEST`).
    pub spec_digest: String,
    /// Implement `gimbalgen_runtime::Model` for `System` (needs the runtime crate).
    pub runtime_impl: bool,
    /// Emit the linearization: `jacobians`, `output_jacobians` and the sparsity patterns.
    pub linearization: bool,
    /// The most operations the module's functions may have together (default
    /// [`MAX_EMIT_OPS`]); a larger model is an error ([`CodegenError::TooLarge`]) before any
    /// code is built.
    pub max_ops: usize,
    /// Emit the batched right-hand side `rhs_lanes` ([`super::lanes`]) and, with the runtime
    /// implementation, `SystemLanes` and `Family::instantiate_lanes`.
    pub lanes: bool,
    /// How function bodies are written (default [`Emission::Tuned`]).
    pub emission: Emission,
}

/// The default limit of [`EmitOptions::max_ops`]: 500,000 operations, about 1 GB of memory
/// while emitting (some 2 KB an operation) and some 15 MB of Rust. The 16-link benchmark
/// chain with its linearization has about 110,000; the linearization of an n-link chain grows
/// about as n², past the limit at about 40 links.
pub const MAX_EMIT_OPS: usize = 500_000;

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            source: String::new(),
            spec_file: String::new(),
            spec_digest: String::new(),
            runtime_impl: true,
            linearization: true,
            max_ops: MAX_EMIT_OPS,
            lanes: false,
            emission: Emission::Tuned,
        }
    }
}

/// Rust keywords that cannot be field names as they are.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// The Rust identifier of a spec name.
pub fn ident(name: &str) -> Ident {
    if KEYWORDS.contains(&name) {
        format_ident!("r#{}", name)
    } else {
        format_ident!("{}", name)
    }
}

/// Emits the module of a model as formatted Rust source.
///
/// Fails before building any code when the module would have more than
/// [`EmitOptions::max_ops`] operations.
pub fn emit_module(model: &DerivedModel, opts: &EmitOptions) -> Result<String, CodegenError> {
    if opts.linearization && !model.is_linearized() {
        return Err(CodegenError::NotLinearized {
            model: model.name.clone(),
        });
    }
    check_size(model, opts)?;
    let tokens = unsuffixed(module_tokens(model, opts));
    let file: syn::File = syn::parse2(tokens).map_err(|e| CodegenError::Emit {
        model: model.name.clone(),
        message: e.to_string(),
    })?;
    Ok(prettyplease::unparse(&file))
}

/// Fails when the functions `emit_module` would write have more than `opts.max_ops`
/// operations together (counted per function, as their docs state them).
fn check_size(m: &DerivedModel, opts: &EmitOptions) -> Result<(), CodegenError> {
    let g = &m.graph;
    let ops = |roots: &[Id]| OpCount::of(g, roots).total();
    let entries = |lists: &[&Vec<Entry>]| -> Vec<Id> {
        lists.iter().flat_map(|e| e.iter().map(|x| x.2)).collect()
    };
    let base = ops(&m.rhs)
        + ops(&m.mass_matrix_flat())
        + ops(&m.forcing)
        + ops(&m.output_exprs)
        + ops(&[m.energy]);
    let linearization = if opts.linearization {
        ops(&entries(&[&m.jac_a, &m.jac_b]))
            + m.solve_stage.as_ref().map_or(0, |s| ops(&s.roots()))
            + ops(&entries(&[&m.jac_c, &m.jac_d]))
            + ops(&entries(&[&m.desc_m]))
    } else {
        0
    };
    let total = base + linearization;
    if total <= opts.max_ops {
        return Ok(());
    }
    Err(CodegenError::TooLarge {
        model: m.name.clone(),
        ops: total,
        linearization,
        limit: opts.max_ops,
        memory_mb: total * 2 / 1000,
    })
}

fn module_tokens(m: &DerivedModel, opts: &EmitOptions) -> TokenStream {
    let l = &m.layout;
    let g = &m.graph;
    let (ns, ni, no, np, nq) = (
        l.states.len(),
        l.inputs.len(),
        m.outputs.len(),
        l.params.len(),
        l.n_speeds,
    );
    let name = &m.name;
    let strs = |v: Vec<&str>| quote! { [#(#v),*] };
    let state_names = strs(l.states.iter().map(|s| s.name.as_str()).collect());
    let state_units = strs(l.states.iter().map(|s| s.unit.as_str()).collect());
    let input_names = strs(l.inputs.iter().map(|s| s.name.as_str()).collect());
    let input_units = strs(l.inputs.iter().map(|s| s.unit.as_str()).collect());
    let output_names = strs(m.outputs.iter().map(|s| s.name.as_str()).collect());
    let output_units = strs(m.outputs.iter().map(|s| s.unit.as_str()).collect());
    let param_names = strs(l.params.iter().map(|s| s.name.as_str()).collect());
    let param_units = strs(l.params.iter().map(|s| s.unit.as_str()).collect());
    let initial: Vec<TokenStream> = l.initial.iter().map(|&v| float(v)).collect();

    let bindings = Bindings::new(l);

    let nonsmooth: Vec<&str> = m.nonsmooth.iter().map(String::as_str).collect();
    let n_nonsmooth = nonsmooth.len();
    let rhs_ops = OpCount::of(g, &m.rhs);
    let mass_flat = m.mass_matrix_flat();
    let mass_ops = OpCount::of(g, &mass_flat);
    let forcing_ops = OpCount::of(g, &m.forcing);
    let output_ops = OpCount::of(g, &m.output_exprs);
    let energy_ops = OpCount::of(g, &[m.energy]);

    let fields: Vec<TokenStream> = l
        .params
        .iter()
        .map(|p| {
            let f = ident(&p.name);
            let doc = format!(
                " {}{}",
                if p.doc.is_empty() { &p.name } else { &p.doc },
                unit_suffix(&p.unit)
            );
            quote! { #[doc = #doc] pub #f: f64 }
        })
        .collect();
    let field_idents: Vec<Ident> = l.params.iter().map(|p| ident(&p.name)).collect();
    let defaults: Vec<TokenStream> = l.params.iter().map(|p| float(p.default)).collect();
    let field_strs: Vec<&str> = l.params.iter().map(|p| p.name.as_str()).collect();
    let idx: Vec<_> = (0..np).map(int).collect();

    let params_impl = if np == 0 {
        quote! {
            /// Parameters from values in [`PARAM_NAMES`] order (this model has none).
            pub fn from_array(_values: &[f64; N_PARAMS]) -> Params {
                Params::DEFAULT
            }

            /// Sets the parameter called `name`; `false` if there is none (this model has none).
            pub fn set(&mut self, _name: &str, _value: f64) -> bool {
                false
            }
        }
    } else {
        quote! {
            /// Parameters from values in [`PARAM_NAMES`] order.
            pub fn from_array(a: &[f64; N_PARAMS]) -> Params {
                Params { #(#field_idents: a[#idx]),* }
            }

            /// Sets the parameter called `name`; `false` if there is none.
            pub fn set(&mut self, name: &str, value: f64) -> bool {
                match name {
                    #(#field_strs => self.#field_idents = value,)*
                    _ => return false,
                }
                true
            }
        }
    };
    let docs = module_doc(
        m,
        opts,
        [rhs_ops, mass_ops, forcing_ops, output_ops, energy_ops],
    );
    let (rhs_total, mass_total) = (rhs_ops.total(), mass_ops.total());
    let rhs_doc = format!(
        " The right-hand side `xdot = f(t, x, u, p)`: the free coordinates' rates, then their\n accelerations by the articulated-body recursion.\n\n Cost: {rhs_ops}."
    );
    let mass_doc = format!(
        " The mass matrix `M(q)` of `M q̈ = f` over the free coordinates (symmetric).\n\n Cost: {mass_ops}."
    );
    let forcing_doc = format!(
        " The generalized forcing `f(t, x, u, p)` of `M q̈ = f`: applied forces minus velocity,\n gravity and base-motion terms.\n\n Cost: {forcing_ops}."
    );
    let outputs_doc = format!(
        " The outputs `y = h(t, x, u, p)`, in [`OUTPUT_NAMES`] order.\n\n Cost: {output_ops}."
    );
    let energy_doc = format!(
        " Total energy: kinetic (relative to the base frame) + gravitational + springs.\n\n Cost: {energy_ops}."
    );

    let mut functions = Vec::new();
    let out = |ty: TokenStream| Some(ty);
    let fun = |name: &str,
               doc: String,
               out: Option<TokenStream>,
               roots: &[Id],
               fma: Option<&str>,
               dest: &dyn Fn(usize) -> TokenStream| {
        function(
            g,
            &bindings,
            FnSpec {
                name,
                doc,
                out,
                prelude: quote! {},
                roots,
                dest,
                emission: opts.emission,
                fma,
            },
        )
    };
    functions.push(fun(
        "rhs",
        rhs_doc,
        out(quote! { xdot: &mut [f64; N_STATES] }),
        &m.rhs,
        Some("xdot"),
        &|i| {
            let i = int(i);
            quote! { xdot[#i] }
        },
    ));
    if opts.lanes {
        // a module of its own: rustc compiles it in a codegen unit of its own, in parallel
        let lanes = super::lanes::rhs_lanes(g, &bindings, l, &m.rhs, opts.emission);
        functions.push(quote! { mod lanes { use super::*; #lanes } pub use lanes::*; });
    }
    functions.push(fun(
        "mass_matrix",
        mass_doc,
        out(quote! { m: &mut [[f64; N_SPEEDS]; N_SPEEDS] }),
        &mass_flat,
        None,
        &|k| {
            let (i, j) = (int(k / nq.max(1)), int(k % nq.max(1)));
            quote! { m[#i][#j] }
        },
    ));
    functions.push(fun(
        "forcing",
        forcing_doc,
        out(quote! { f: &mut [f64; N_SPEEDS] }),
        &m.forcing,
        None,
        &|i| {
            let i = int(i);
            quote! { f[#i] }
        },
    ));
    functions.push(fun(
        "outputs",
        outputs_doc,
        out(quote! { y: &mut [f64; N_OUTPUTS] }),
        &m.output_exprs,
        Some("y"),
        &|i| {
            let i = int(i);
            quote! { y[#i] }
        },
    ));
    functions.push(fun(
        "energy",
        energy_doc,
        None,
        &[m.energy],
        None,
        &|_| quote! {},
    ));
    if opts.linearization {
        let (ns_, ni_, no_) = (
            quote! { N_STATES },
            quote! { N_INPUTS },
            quote! { N_OUTPUTS },
        );
        let st = (ns_.clone(), ns_.clone());
        let si = (ns_.clone(), ni_.clone());
        let os = (no_.clone(), ns_.clone());
        let oi = (no_, ni_);
        functions.push(match &m.solve_stage {
            Some(stage) => super::solve_stage::jacobians(m, stage, &bindings, opts.emission),
            None => dense_function(
                g,
                &bindings,
                "jacobians",
                " The exact Jacobians `A = ∂f/∂x` and `B = ∂f/∂u` at `(t, x, u)`: only the structurally\n nonzero entries ([`A_SPARSITY`], [`B_SPARSITY`]) are computed; the rest are set to 0.",
                &[("a", &m.jac_a, st.clone()), ("b", &m.jac_b, si.clone())],
                opts.emission,
            ),
        });
        functions.push(dense_function(
            g,
            &bindings,
            "output_jacobians",
            " The exact output Jacobians `C = ∂h/∂x` and `D = ∂h/∂u` at `(t, x, u)` (nonzeros in\n [`C_SPARSITY`], [`D_SPARSITY`]).",
            &[("c", &m.jac_c, os), ("d", &m.jac_d, oi)],
            opts.emission,
        ));
        functions.push(dense_function(
            g,
            &bindings,
            "descriptor_mass",
            " The mass matrix `M` of the descriptor form [`descriptor`]: Kane's mass matrix\n `Wᵀ M(q) W` (`W = ∂q̇/∂w`) on the generalized-speed rows and columns, the identity on the others.",
            &[("m", &m.desc_m, st.clone())],
            opts.emission,
        ));
        functions.push(quote! {
            /// The linearization in descriptor form `M ẋ = K x + C u` at `(t, x, u)`, before
            /// inversion: `M` from [`descriptor_mass`], `K = M A` and `C = M B` with `A`, `B` from
            /// [`jacobians`] (products taken numerically: the symbolic ones would only repeat
            /// the Jacobians' code).
            #[allow(clippy::needless_range_loop, clippy::reversed_empty_ranges)]
            pub fn descriptor(
                t: f64,
                x: &[f64; N_STATES],
                u: &[f64; N_INPUTS],
                p: &Params,
                m: &mut [[f64; N_STATES]; N_STATES],
                k: &mut [[f64; N_STATES]; N_STATES],
                c: &mut [[f64; N_INPUTS]; N_STATES],
            ) {
                let mut a = [[0.0; N_STATES]; N_STATES];
                let mut b = [[0.0; N_INPUTS]; N_STATES];
                jacobians(t, x, u, p, &mut a, &mut b);
                descriptor_mass(t, x, u, p, m);
                for i in 0..N_STATES {
                    for j in 0..N_STATES {
                        k[i][j] = (0..N_STATES).map(|q| m[i][q] * a[q][j]).sum();
                    }
                    for j in 0..N_INPUTS {
                        c[i][j] = (0..N_STATES).map(|q| m[i][q] * b[q][j]).sum();
                    }
                }
            }
        });
        for (name, e, doc) in [
            (
                "A_SPARSITY",
                &m.jac_a,
                "Structurally nonzero `(row, column)` entries of `A = ∂f/∂x`.",
            ),
            (
                "B_SPARSITY",
                &m.jac_b,
                "Structurally nonzero entries of `B = ∂f/∂u`.",
            ),
            (
                "C_SPARSITY",
                &m.jac_c,
                "Structurally nonzero entries of `C = ∂h/∂x`.",
            ),
            (
                "D_SPARSITY",
                &m.jac_d,
                "Structurally nonzero entries of `D = ∂h/∂u`.",
            ),
        ] {
            let id = format_ident!("{}", name);
            let n = e.len();
            let rows = e.iter().map(|x| x.0);
            let cols = e.iter().map(|x| x.1);
            functions.push(quote! {
                #[doc = #doc]
                pub const #id: [(usize, usize); #n] = [#((#rows, #cols)),*];
            });
        }
    }

    // The Jacobians count too: the derivative of `abs` is `sign` (a LuGre friction's |q̇|).
    let jacobian_exprs: Vec<Id> = [&m.jac_a, &m.jac_b, &m.jac_c, &m.jac_d, &m.desc_m]
        .iter()
        .flat_map(|entries| DerivedModel::entry_exprs(entries))
        .chain(m.solve_stage.iter().flat_map(|s| s.roots()))
        .collect();
    // The parameter check comes with the runtime implementation (it returns a runtime error).
    let margins = if opts.runtime_impl {
        requirements::margins(m)
    } else {
        Vec::new()
    };
    let uses_sign = [
        &m.rhs[..],
        &mass_flat,
        &m.forcing,
        &m.output_exprs,
        &[m.energy],
        &jacobian_exprs,
        &margins,
    ]
    .iter()
    .any(|roots| {
        g.reachable(roots)
            .iter()
            .any(|&id| matches!(g.node(id), Node::Unary(Unary::Sign, _)))
    });
    let sign_fn = if uses_sign {
        quote! {
            /// `sign(x)` with `sign(0) = 0` (unlike `f64::signum`).
            fn sign(x: f64) -> f64 {
                if x > 0.0 { 1.0 } else if x < 0.0 { -1.0 } else { x }
            }
        }
    } else {
        quote! {}
    };

    let fma_trig = if opts.emission == Emission::Fma {
        fma_trig_items(g, &[&m.rhs[..], &m.output_exprs].concat(), false)
    } else {
        quote! {}
    };

    let provenance = contract::provenance(opts);
    let runtime = contract::runtime_impl(m, opts);
    let parameter_check = if opts.runtime_impl {
        requirements::check_parameters(m, &bindings, opts.emission)
    } else {
        quote! {}
    };

    quote! {
            #(#![doc = #docs])*

            /// Model name.
            pub const NAME: &str = #name;
            #provenance
            /// Number of states.
            pub const N_STATES: usize = #ns;
            /// Number of inputs.
            pub const N_INPUTS: usize = #ni;
            /// Number of outputs.
            pub const N_OUTPUTS: usize = #no;
            /// Number of numeric parameters (fields of [`Params`]).
            pub const N_PARAMS: usize = #np;
            /// Number of generalized speeds (rows of the mass matrix).
            pub const N_SPEEDS: usize = #nq;
            /// State names, in state-vector order.
            pub const STATE_NAMES: [&str; N_STATES] = #state_names;
            /// State units.
            pub const STATE_UNITS: [&str; N_STATES] = #state_units;
            /// Input names, in input-vector order.
            pub const INPUT_NAMES: [&str; N_INPUTS] = #input_names;
            /// Input units.
            pub const INPUT_UNITS: [&str; N_INPUTS] = #input_units;
            /// Output names.
            pub const OUTPUT_NAMES: [&str; N_OUTPUTS] = #output_names;
            /// Output units.
            pub const OUTPUT_UNITS: [&str; N_OUTPUTS] = #output_units;
            /// Parameter names, in [`Params::to_array`] order.
            pub const PARAM_NAMES: [&str; N_PARAMS] = #param_names;
            /// Parameter units.
            pub const PARAM_UNITS: [&str; N_PARAMS] = #param_units;
            /// The spec's initial state.
            pub const INITIAL_STATE: [f64; N_STATES] = [#(#initial),*];
            /// The position of the state `name` in the state vector.
            pub fn state_index(name: &str) -> Option<usize> {
                STATE_NAMES.iter().position(|n| *n == name)
            }
            /// The position of the input `name` in the input vector.
            pub fn input_index(name: &str) -> Option<usize> {
                INPUT_NAMES.iter().position(|n| *n == name)
            }
            /// Arithmetic operations in one [`rhs`] call.
            pub const RHS_OPS: usize = #rhs_total;
            /// Arithmetic operations in one [`mass_matrix`] call.
            pub const MASS_MATRIX_OPS: usize = #mass_total;
        /// Terms that are not differentiable everywhere (Coulomb or Dahl friction's `sgn(q̇)`,
        /// LuGre friction's `|q̇|`): the generated `jacobians` take their derivative as zero,
        /// which holds away from `q̇ = 0`.
        pub const NONSMOOTH: [&str; #n_nonsmooth] = [#(#nonsmooth),*];

            /// The numeric parameters, defaults from the spec. Formula parameters of the spec are
            /// not fields: they are recomputed from these wherever they are used.
            #[derive(Debug, Clone, Copy, PartialEq)]
            #[allow(non_snake_case)]
            pub struct Params {
                #(#fields,)*
            }

            impl Params {
                /// The spec's default values.
                pub const DEFAULT: Params = Params { #(#field_idents: #defaults),* };

                /// The values in [`PARAM_NAMES`] order.
                pub fn to_array(&self) -> [f64; N_PARAMS] {
                    [#(self.#field_idents),*]
                }

    #params_impl
            }

            impl Default for Params {
                fn default() -> Self {
                    Params::DEFAULT
                }
            }

            #(#functions)*

            #sign_fn
            #fma_trig

            /// The model with its parameters bound.
            #[derive(Debug, Clone, Copy, Default, PartialEq)]
            pub struct System {
                /// Parameter values.
                pub params: Params,
            }

            #runtime
            #parameter_check
        }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        // escaped: rustdoc would read `[m]` as a link
        format!(" \\[{unit}\\]")
    }
}

/// Doc text lines are wrapped to this many characters, so that `//! ` + text fits 96 columns.
const DOC_WIDTH: usize = 92;

/// A paragraph of doc text as doc lines (each with its leading space) of at most
/// [`DOC_WIDTH`] characters; a word longer than that gets a line of its own. An empty
/// paragraph is one empty line.
fn wrap(text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > DOC_WIDTH {
            lines.push(format!(" {line}"));
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(if line.is_empty() {
            line
        } else {
            format!(" {line}")
        });
    }
    lines
}

fn module_doc(m: &DerivedModel, opts: &EmitOptions, ops: [OpCount; 5]) -> Vec<String> {
    let l = &m.layout;
    let mut d = vec![format!(" # `{}`", m.name), String::new()];
    let source = if opts.source.is_empty() {
        String::new()
    } else {
        format!(" from `{}`", opts.source)
    };
    d.extend(wrap(&format!("Generated by gimbalgen{source}.")));
    // Its own line, so a long spec path never splits the phrase a reader (or grep) looks for.
    d.push(" Do not edit: edit the spec and rebuild.".to_string());
    d.push(String::new());
    for line in m.doc.lines() {
        d.extend(wrap(line));
    }
    if !m.doc.is_empty() {
        d.push(String::new());
    }
    let (len, mass, force, time) = m.units;
    d.push(format!(
        " Units: length {len}, mass {mass}, force {force}, time {time}."
    ));
    let table = |d: &mut Vec<String>, title: &str, rows: Vec<(String, String, String)>| {
        d.push(String::new());
        d.push(format!(" ## {title}"));
        d.push(String::new());
        if rows.is_empty() {
            d.push(" None.".into());
            return;
        }
        d.push(" | # | name | unit | meaning |".into());
        d.push(" |---|---|---|---|".into());
        for (i, (n, u, doc)) in rows.into_iter().enumerate() {
            d.push(format!(" | {i} | `{n}` | {u} | {doc} |"));
        }
    };
    let sig = |s: &crate::model::Signal| (s.name.clone(), s.unit.clone(), s.doc.clone());
    // Each state's role in `M q̈ = f`.
    let role = |i: usize| {
        if let Some(k) = l.coordinate_states.iter().position(|&s| s == i) {
            format!(" (free coordinate {k})")
        } else if let Some(k) = l.speed_states.iter().position(|&s| s == i) {
            format!(" (generalized speed {k}: row {k} of [`mass_matrix`] and [`forcing`])")
        } else {
            String::new()
        }
    };
    let states = l.states.iter().enumerate().map(|(i, s)| {
        let (n, u, doc) = sig(s);
        (n, u, format!("{doc}{}", role(i)))
    });
    table(&mut d, "States", states.collect());
    table(&mut d, "Inputs", l.inputs.iter().map(sig).collect());
    table(&mut d, "Outputs", m.outputs.iter().map(sig).collect());
    table(
        &mut d,
        "Parameters (fields of [`Params`])",
        l.params
            .iter()
            .map(|p| {
                (
                    p.name.clone(),
                    p.unit.clone(),
                    format!("{} (default {:?})", p.doc, p.default),
                )
            })
            .collect(),
    );
    d.push(String::new());
    d.push(" ## Cost".into());
    d.push(String::new());
    d.push(" | function | arithmetic operations |".into());
    d.push(" |---|---|".into());
    for (f, c) in ["rhs", "mass_matrix", "forcing", "outputs", "energy"]
        .iter()
        .zip(ops)
    {
        d.push(format!(" | [`{f}`] | {c} |"));
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doc_paragraphs_wrap_at_96_columns() {
        let text = "word ".repeat(60);
        let lines = wrap(&text);
        assert!(lines.len() > 2);
        assert!(
            lines
                .iter()
                .all(|l| l.len() <= DOC_WIDTH + 1 && l.starts_with(" word"))
        );
        assert_eq!(lines.join(" ").split_whitespace().count(), 60);
        assert_eq!(wrap(""), [""]);
    }
}
