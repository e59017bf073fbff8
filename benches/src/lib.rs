//! # gimbalgen-benches
//!
//! Benchmarks of gimbalgen (`cargo bench -p gimbalgen-benches`):
//!
//! * `benches/rhs.rs` times the right-hand side of every shipped model and of the n-link
//!   spatial chains (n = 2, 4, 8, 16; see [`chain`]) twice in the same run: through the
//!   emitted Rust (`emitted`) and through the evaluator tape of the same spec (`tape`), at the
//!   same random state; and (group `emission/chain_<n>`) the 4- and 16-link chains' FMA
//!   emission (`tuned`) against the emission before tuning ([`baseline`]).
//! * `benches/derive.rs` times derivation + emission (parse the spec, derive the equations,
//!   print the Rust module) per shipped model and per chain, with and without the
//!   linearization (`jacobians`, descriptor form).
//! * `benches/balloon.rs`: the balloon model's `rhs` and `jacobians` against the report's dense
//!   `A·x + B·u`; `benches/closed_loop.rs`: a 15 s closed-loop run of its pointing law.
//! * `benches/micom.rs`: the MICOM mirror's `rhs` and `jacobians`, and one second of its
//!   base-motion scenario by the stiff RODAS method against Dormand–Prince, with their steps.
//!
//! * `benches/jacobians.rs`: the 8- and 16-link chains' emitted `jacobians` by the analytical
//!   derivatives of the recursive algorithms (`chain_16_analytical`) against forward mode
//!   (`chain_16_forward`, with the feature `jacobian-baseline`), in one run.
//!
//! `build.rs` generates the chains' code into this crate, one module per chain
//! (`gimbalgen_benches::chain_16::rhs`, …), without the linearization: only `rhs` is timed,
//! and the 16-link chain's Jacobians alone would take rustc minutes to optimize. The shipped
//! models are `gimbalgen-models`' own, generated once; [`registry`] lists both. `tests/chain_ops.rs` checks the chains' op counts and holds their
//! emitted code against the tape.
//!
//! ```
//! use gimbalgen_benches::chain_4;
//! use gimbalgen_test_support::Rng;
//!
//! let mut rng = Rng::new(7);
//! let (x, u) = (rng.state::<{ chain_4::N_STATES }>(), rng.input::<{ chain_4::N_INPUTS }>());
//! let mut xdot = [0.0; chain_4::N_STATES];
//! chain_4::rhs(0.0, &x, &u, &chain_4::Params::default(), &mut xdot);
//! assert_eq!(xdot[..4], x[4..]); // the coordinates' rates are the speeds
//! ```
#![warn(missing_docs)]

// first: the chains' modules and their `for_each_model!`, which `registry` uses by its
// textual scope (a macro exported from an `include!` cannot be named by path in its own crate)
include!(concat!(env!("OUT_DIR"), "/models.rs"));

pub mod chain;
pub mod registry;

/// The 4- and 16-link chains as the printer wrote them before its tuning
/// (`gimbalgen_codegen::Emission::Baseline`: `let`s in graph order, no FMA variant), which
/// `benches/rhs.rs` times against the default emission in the same run.
pub mod baseline {
    include!(concat!(env!("OUT_DIR"), "/baseline.rs"));
}

pub use registry::{Family, ModelInfo, ModelVisitor, models, visit_models};

/// Adds benchmarks `rhs` and `jacobians` of the generated model module `$m` (a module of
/// `gimbalgen-models`, with its linearization) at `(t, x, u)` and parameters `p` to a criterion
/// benchmark group.
#[macro_export]
macro_rules! bench_rhs_and_jacobians {
    ($group:expr, $m:ident, $t:expr, $x:expr, $u:expr, $p:expr) => {{
        use std::hint::black_box;
        let (t, x, u, p) = ($t, $x, $u, $p);
        $group.bench_function("rhs", |bench| {
            let mut xdot = [0.0; $m::N_STATES];
            bench.iter(|| {
                $m::rhs(black_box(t), black_box(x), black_box(u), p, &mut xdot);
                black_box(&xdot);
            })
        });
        $group.bench_function("jacobians", |bench| {
            let (mut a, mut b) = (
                [[0.0; $m::N_STATES]; $m::N_STATES],
                [[0.0; $m::N_INPUTS]; $m::N_STATES],
            );
            bench.iter(|| {
                $m::jacobians(black_box(t), black_box(x), black_box(u), p, &mut a, &mut b);
                black_box((&a, &b));
            })
        });
    }};
}
