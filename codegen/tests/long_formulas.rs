//! Formulas at the parser's limits — a flat sum of `MAX_OPERATORS` operators, a nesting
//! `MAX_DEPTH` levels deep — go through validation, derivation, linearization and emission on
//! a small stack: a long flat sum costs no stack (walkers iterate over it), only real nesting
//! does, and that is bounded.

use gimbalgen_codegen::{DerivedModel, EmitOptions, Evaluator, emit_module};
use gimbalgen_spec::{MAX_DEPTH, MAX_OPERATORS};
use serde_json::{Value, json};

/// The simple pendulum with one output `x_bob` of formula `value`.
fn pendulum_with_output(value: &str) -> gimbalgen_spec::Spec {
    let text = include_str!("../../model-spec/models/simple_pendulum.json");
    let mut spec: Value = serde_json::from_str(text).unwrap();
    spec["outputs"][0]["value"] = json!(value);
    gimbalgen_spec::from_str(&spec.to_string(), "long.json").unwrap_or_else(|e| panic!("{e}"))
}

/// Runs `f` on a thread with a 1 MiB stack (half a test thread's, an eighth of a main
/// thread's).
fn on_a_small_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new()
        .stack_size(1 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .expect("no stack overflow or panic");
}

/// Its output at theta = 0.5 through the evaluator, and the module's length.
fn derive_and_emit(spec: &gimbalgen_spec::Spec) -> (f64, usize) {
    let model = DerivedModel::derive(spec).unwrap_or_else(|e| panic!("{e}"));
    let code = emit_module(&model, &EmitOptions::default()).unwrap();
    let eval = Evaluator::new(model);
    let mut ws = eval.workspace();
    let mut y = [0.0];
    eval.outputs(0.0, &[0.5, 0.0], &[0.0], &mut y, &mut ws);
    (y[0], code.len())
}

#[test]
fn a_flat_sum_of_the_most_operators_derives_on_a_small_stack() {
    on_a_small_stack(|| {
        // theta * 1 + theta * 2 + … : distinct terms, so nothing folds away; sum = θ n(n+1)/2
        let n = MAX_OPERATORS / 2;
        let terms: Vec<String> = (1..=n).map(|k| format!("theta * {k}")).collect();
        let spec = pendulum_with_output(&terms.join(" + "));
        let (y, _) = derive_and_emit(&spec);
        let exact = 0.5 * (n * (n + 1) / 2) as f64;
        assert!((y - exact).abs() <= 1e-9 * exact, "{y} vs {exact}");
    });
}

#[test]
fn the_deepest_nesting_derives_on_a_small_stack() {
    on_a_small_stack(|| {
        // (theta + 1 * (theta + 1 * (… theta …))): alternating levels, each in parentheses
        let depth = MAX_DEPTH / 2 - 1;
        let text = format!(
            "{}theta{}",
            "(theta + 1 * ".repeat(depth),
            ")".repeat(depth)
        );
        let spec = pendulum_with_output(&text);
        let (y, _) = derive_and_emit(&spec);
        assert!((y - 0.5 * (depth + 1) as f64).abs() < 1e-9, "{y}");
        let calls = format!(
            "{}theta{}",
            "sin(".repeat(MAX_DEPTH - 1),
            ")".repeat(MAX_DEPTH - 1)
        );
        let spec = pendulum_with_output(&calls);
        let (y, _) = derive_and_emit(&spec);
        let exact = (0..MAX_DEPTH - 1).fold(0.5f64, |x, _| x.sin());
        assert!((y - exact).abs() < 1e-12, "{y} vs {exact}");
    });
}
