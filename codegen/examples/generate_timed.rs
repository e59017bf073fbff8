//! Derives and emits one spec with a chosen Jacobian method, timing each phase: the
//! measurement behind the scaling figures of long chains (`/usr/bin/time -v` around it gives
//! the memory).
//!
//! `cargo run --release -p gimbalgen-codegen --example generate_timed -- SPEC OUT.rs
//! analytical|forward|none [straight|loop]` (`none`: without the linearization; `straight`,
//! `loop`: the analytical route's `M⁻¹` straight-line or in the loop stage at any size). The
//! module is written without the runtime's `Model` impl, so it compiles in a crate of its own.

use std::time::Instant;

use gimbalgen_codegen::{DerivedModel, EmitOptions, JacobianMethod, JacobianSolve, emit_module};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (spec, out, method, solve) = match args.as_slice() {
        [s, o, m] => (s, o, m, JacobianSolve::Auto),
        [s, o, m, x] if x == "straight" => (s, o, m, JacobianSolve::StraightLine),
        [s, o, m, x] if x == "loop" => (s, o, m, JacobianSolve::Loop),
        _ => {
            return Err(
                "usage: generate_timed SPEC OUT.rs analytical|forward|none [straight|loop]".into(),
            );
        }
    };
    let method = match method.as_str() {
        "analytical" => Some(JacobianMethod::Analytical),
        "forward" => Some(JacobianMethod::ForwardMode),
        "none" => None,
        other => return Err(format!("unknown method `{other}`").into()),
    };
    let start = Instant::now();
    let spec = gimbalgen_spec::load(std::path::Path::new(spec))?;
    let mut model = DerivedModel::derive_equations(&spec)?;
    let derived = start.elapsed();
    if let Some(m) = method {
        model.linearize_solving(m, solve);
    }
    let linearized = start.elapsed();
    let opts = EmitOptions {
        linearization: method.is_some(),
        max_ops: usize::MAX,
        runtime_impl: false,
        ..EmitOptions::default()
    };
    let code = emit_module(&model, &opts)?;
    let emitted = start.elapsed();
    std::fs::write(out, &code)?;
    println!(
        "{}: derive {:.2} s, linearize {:.2} s, emit {:.2} s; {} nodes, {} bytes, stage {}",
        model.name,
        derived.as_secs_f64(),
        (linearized - derived).as_secs_f64(),
        (emitted - linearized).as_secs_f64(),
        model.graph.len(),
        code.len(),
        model.solve_stage.is_some()
    );
    Ok(())
}
