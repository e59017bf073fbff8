//! Derivation + emission time per generated model — shipped specs and chains: parse and
//! validate the spec text, derive the equations of motion, print the Rust module.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_benches::MODELS;
use gimbalgen_codegen::{CodegenError, DerivedModel, EmitOptions, emit_module};

/// The work `build.rs` does for one spec, from its text to the module's source.
fn derive_and_emit(text: &str, file: &str) -> Result<String, CodegenError> {
    let spec = gimbalgen_spec::from_str(text, file)?;
    let model = DerivedModel::derive(&spec)?;
    emit_module(
        &model,
        &EmitOptions {
            source: file.to_string(),
            runtime_impl: true, ..Default::default() },
    )
}

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive_emit");
    for model in &MODELS {
        let text = match std::fs::read_to_string(model.spec) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {}: cannot read: {e}", model.spec);
                std::process::exit(1);
            }
        };
        if let Err(e) = derive_and_emit(&text, model.spec) {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
        group.bench_function(model.name, |b| {
            b.iter(|| derive_and_emit(black_box(&text), model.spec))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(20);
    targets = derive
}
criterion_main!(benches);
