//! # gimbalgen-codegen
//!
//! Turns a gimbalgen model spec into equations of motion and Rust code.
//!
//! * [`expr`]: the symbolic core — a hash-consed expression DAG with constant folding,
//!   exact differentiation, operation counts and a tape evaluator.
//! * [`mechanics`]: the multibody tree and the algorithms over it (articulated-body
//!   accelerations, composite-rigid-body mass matrix, Newton–Euler forcing, energy).
//! * [`lower`] turns a validated spec's resolved view into symbols ([`layout`] is the variable
//!   layout, [`formulas`] lowers each formula); [`DerivedModel::derive`] derives every function.
//! * [`forces`]: the force elements, one per file (springs, dampers, joint torques, Coulomb,
//!   Dahl and LuGre friction, wire drives, body torques), each with its lowering and its physics.
//! * [`emit`] prints the Rust module (and the equations as Markdown or LaTeX); [`Builder`] does it
//!   all from a `build.rs`.
//!
//!   **Last bits.** With [`Emission::Fma`] (opt-in: [`Builder::emission`]) a module's `rhs` and
//!   `outputs` have a second body for x86-64 CPUs with FMA and AVX2, chosen at the call (no
//!   `-C target-cpu` needed):
//!   each `a * b ± c` there is one fused `f64::mul_add`, rounded once where the portable body
//!   rounds twice, and `sin`/`cos` are the module's own (within 1 ulp of `f64::sin`/`f64::cos`
//!   for angles under 1e5 rad). Their results may therefore differ from the portable body, from
//!   other machines and from the [`Evaluator`] in the last bits: about one rounding (relative
//!   1e-16) per fused operation, carried through the computation (on the 16-link chain,
//!   relative 1e-14 at most). The arguments of `sign`, `abs`, `min` and `max` are never fused.
//!   The other functions (mass matrix, forcing, Jacobians) are the same on every machine, and
//!   the default [`Emission::Tuned`] computes bit for bit what [`Emission::Baseline`] does.
//! * [`Evaluator`] runs a model from its spec without compiling anything; [`linearize()`] gives the
//!   numeric A, B, C, D and descriptor form at an operating point, [`export`] writes them for
//!   MATLAB/Octave, python-control and spreadsheets; [`report`] builds the equations report.
//!   With the `runtime-model` feature, `EvalModel` is an evaluator as gimbalgen-runtime's
//!   `Model` (the CLI's and the Python package's way to run a spec without a rebuild).
//!
//! ```
//! use gimbalgen_codegen::{DerivedModel, Evaluator};
//!
//! let spec = gimbalgen_spec::from_str(r#"{
//!     "name": "pendulum",
//!     "parameters": [{"name": "l", "value": 2.0}],
//!     "gravity": [0, 0, "-g"],
//!     "bodies": [{"name": "bob", "parent": "base", "mass": 1.0, "com": [0, 0, "-l"],
//!                 "joint": {"type": "revolute", "axis": "y", "coordinate": "theta"}}]
//! }"#, "pendulum.json").unwrap();
//! let model = DerivedModel::derive(&spec).unwrap();
//! let eval = Evaluator::new(model);
//! let mut ws = eval.workspace();
//! let mut xdot = [0.0; 2];
//! eval.rhs(0.0, &[0.1, 0.0], &[], &mut xdot, &mut ws);
//! // θ̈ = -(g/l) sin θ
//! assert!((xdot[1] + 9.80665 / 2.0 * 0.1f64.sin()).abs() < 1e-12);
//! ```
#![warn(missing_docs)]

pub mod admissible;
pub mod builder;
pub mod emit;
pub mod error;
#[cfg(feature = "runtime-model")]
pub mod eval_model;
pub mod evaluator;
pub mod export;
pub mod expr;
pub mod forces;
pub mod formulas;
pub mod layout;
pub mod ldlt_solve;
pub mod linearize;
pub mod lower;
pub mod mechanics;
pub mod model;
pub mod report;
pub mod requirements;
pub mod solve_stage;

pub use admissible::ParamViolation;
pub use builder::{Builder, GeneratedModel};
pub use emit::{Emission, EmitOptions, MAX_EMIT_OPS, emit_module};
pub use error::CodegenError;
#[cfg(feature = "runtime-model")]
pub use eval_model::EvalModel;
pub use evaluator::{Evaluator, Workspace};
pub use linearize::{Linearization, linearize};
pub use model::{DerivedModel, JacobianMethod};
pub use solve_stage::JacobianSolve;
