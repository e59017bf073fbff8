//! Derivation + emission time per generated model — shipped specs and chains: parse and
//! validate the spec text, derive the equations of motion, print the Rust module. Timed twice:
//! `full` prints the whole module as `gimbalgen-models` does (with the linearization), and
//! `no_linearization` prints what this crate's build does (`rhs` and its companions).
//! `derive_chain` times the derivation alone of longer chains (32 and 64 links): `equations`
//! without the linearization (what `gimbalgen check` derives), `linearized` with it.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gimbalgen_benches::chain::{chain_name, chain_spec_json};
use gimbalgen_benches::models;
use gimbalgen_codegen::{CodegenError, DerivedModel, EmitOptions, emit_module};

/// The work a build script does for one spec, from its text to the module's source.
fn derive_and_emit(text: &str, file: &str, linearization: bool) -> Result<String, CodegenError> {
    let spec = gimbalgen_spec::from_str(text, file)?;
    let model = DerivedModel::derive(&spec)?;
    let opts = EmitOptions {
        source: file.to_string(),
        linearization,
        ..EmitOptions::default()
    };
    emit_module(&model, &opts)
}

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive_emit");
    for model in &models() {
        let text = match std::fs::read_to_string(model.spec) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {}: cannot read: {e}", model.spec);
                std::process::exit(1);
            }
        };
        for (variant, linearization) in [("full", true), ("no_linearization", false)] {
            if let Err(e) = derive_and_emit(&text, model.spec, linearization) {
                eprintln!("error: {e}");
                std::process::exit(1);
            }
            group.bench_function(BenchmarkId::new(variant, model.name), |b| {
                b.iter(|| derive_and_emit(black_box(&text), model.spec, linearization))
            });
        }
    }
    group.finish();
}

/// The derivation of one chain, from its spec text: with or without the linearization.
fn derive_chain(text: &str, file: &str, linearization: bool) -> Result<usize, CodegenError> {
    let spec = gimbalgen_spec::from_str(text, file)?;
    let model = if linearization {
        DerivedModel::derive(&spec)?
    } else {
        DerivedModel::derive_equations(&spec)?
    };
    Ok(model.graph.len())
}

fn long_chains(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive_chain");
    for n in [32, 64] {
        let (name, text) = (chain_name(n), chain_spec_json(n));
        let file = format!("{name}.json");
        for (variant, linearization) in [("equations", false), ("linearized", true)] {
            if let Err(e) = derive_chain(&text, &file, linearization) {
                eprintln!("error: {e}");
                std::process::exit(1);
            }
            group.bench_function(BenchmarkId::new(variant, &name), |b| {
                b.iter(|| derive_chain(black_box(&text), &file, linearization))
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // The 16-link chain takes on the order of a second per call: the fewest samples
    // criterion allows keeps the run to a minute or two on two cores.
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(10);
    targets = derive, long_chains
}
criterion_main!(benches);
