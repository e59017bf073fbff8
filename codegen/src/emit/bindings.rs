//! The named bindings at the top of each generated function: every state, input and parameter
//! the function reads gets a `let` under its spec name (`let theta_1 = x[0];`,
//! `let phi_A = u[3];`, `let LC = p.LC;`), sanitised to a Rust identifier that shadows nothing
//! the function needs.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::body::int;
use super::rust::ident;
use crate::model::{Layout, VarKind};

/// Names a binding must not take: the functions' arguments and temporaries, the helpers they
/// call, and the module's items (a `let` cannot shadow a constant or a struct).
const RESERVED: &[&str] = &[
    "t",
    "x",
    "u",
    "p",
    "xdot",
    "m",
    "f",
    "y",
    "a",
    "b",
    "c",
    "d",
    "k",
    "w",
    "terms",
    "dense",
    "dense_a",
    "dense_b",
    "dense_c",
    "dense_d",
    "sign",
    "sized",
    "sized_mut",
    "f64",
    "Params",
    "System",
    "SystemLanes",
    "Lanes",
    "LANES",
    "Family",
    "Self",
    "Some",
    "None",
    "Ok",
    "Err",
    "NAME",
    "N_STATES",
    "N_INPUTS",
    "N_OUTPUTS",
    "N_PARAMS",
    "N_SPEEDS",
    "STATE_NAMES",
    "STATE_UNITS",
    "INPUT_NAMES",
    "INPUT_UNITS",
    "OUTPUT_NAMES",
    "OUTPUT_UNITS",
    "PARAM_NAMES",
    "PARAM_UNITS",
    "INITIAL_STATE",
    "RHS_OPS",
    "MASS_MATRIX_OPS",
    "NONSMOOTH",
    "A_SPARSITY",
    "B_SPARSITY",
    "C_SPARSITY",
    "D_SPARSITY",
    "JACOBIAN_SOLVED_ROWS",
    "JACOBIAN_SCRATCH",
    "GENERATOR_VERSION",
    "SPEC_DIGEST",
    "SPEC_FILE",
];

/// Rust keywords (strict and reserved), which a binding cannot be named as written.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "union",
];

/// The binding of each variable of a model's layout.
pub struct Bindings {
    /// Variable `v`'s name (`None` for time, which is the argument `t`).
    names: Vec<Option<Ident>>,
    /// Where variable `v` is read from (`x[0]`, `u[3]`, `p.LC`).
    sources: Vec<TokenStream>,
}

impl Bindings {
    /// Names every variable of `layout` after its spec name, made unique.
    pub fn new(layout: &Layout) -> Bindings {
        let mut taken: Vec<String> = Vec::new();
        let mut names = Vec::new();
        let mut sources = Vec::new();
        for v in 0..layout.n_vars() as u32 {
            let (name, source) = match layout.classify(v) {
                VarKind::Time => (None, quote! { t }),
                VarKind::State(i) => (Some(&layout.states[i].name), {
                    let i = int(i);
                    quote! { x[#i] }
                }),
                VarKind::Input(i) => (Some(&layout.inputs[i].name), {
                    let i = int(i);
                    quote! { u[#i] }
                }),
                VarKind::Param(i) => {
                    let f = ident(&layout.params[i].name);
                    (Some(&layout.params[i].name), quote! { p.#f })
                }
            };
            names.push(name.map(|n| {
                let mut s = sanitize(n);
                while RESERVED.contains(&s.as_str()) || is_temp(&s) || taken.contains(&s) {
                    s.push('_');
                }
                taken.push(s.clone());
                format_ident!("{}", s)
            }));
            sources.push(source);
        }
        Bindings { names, sources }
    }

    /// How variable `v` is written in a function body.
    pub fn var(&self, v: u32) -> TokenStream {
        match &self.names[v as usize] {
            Some(n) => quote! { #n },
            None => quote! { t },
        }
    }

    /// The `let`s of the variables marked in `used` (indexed by variable), in layout order:
    /// states, inputs, parameters.
    pub fn lets(&self, used: &[bool]) -> TokenStream {
        let lets = used
            .iter()
            .enumerate()
            .filter(|&(_, &u)| u)
            .filter_map(|(v, _)| {
                let name = self.names[v].as_ref()?;
                let src = &self.sources[v];
                Some(quote! { let #name = #src; })
            });
        quote! { #(#lets)* }
    }

    /// Whether one of the variables marked in `used` has a name that is not snake case
    /// (`phi_A`, `LC`), so its function allows `non_snake_case`.
    pub fn any_not_snake_case(&self, used: &[bool]) -> bool {
        used.iter().zip(&self.names).any(|(&u, n)| {
            u && n
                .as_ref()
                .is_some_and(|n| n.to_string().chars().any(|c| c.is_ascii_uppercase()))
        })
    }
}

/// A spec name as a Rust identifier: other characters become `_`, a leading digit gets a `_`
/// in front, a keyword a `_` behind.
fn sanitize(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    if s == "_" || KEYWORDS.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

/// Whether `s` is a temporary's name (`v0`, `v17`).
fn is_temp(s: &str) -> bool {
    s.strip_prefix('v')
        .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_identifiers() {
        assert_eq!(sanitize("phi_A"), "phi_A");
        assert_eq!(sanitize("type"), "type_");
        assert_eq!(sanitize("2nd"), "_2nd");
        assert_eq!(sanitize("a-b"), "a_b");
        assert!(is_temp("v12") && !is_temp("v") && !is_temp("vx"));
    }
}
