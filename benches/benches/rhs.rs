//! The right-hand side of every generated model — shipped specs and chains — through the
//! emitted Rust (`emitted`) and through the evaluator tape of the same spec (`tape`), at the
//! same random state and input, in one criterion group per model.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_benches::{ModelInfo, ModelVisitor, visit_models};
use gimbalgen_test_support::Rng;

/// Benchmarks each visited model in `criterion`.
struct RhsBench<'a> {
    criterion: &'a mut Criterion,
}

impl ModelVisitor for RhsBench<'_> {
    fn visit<const NS: usize, const NI: usize>(
        &mut self,
        model: &ModelInfo,
        rhs: impl Fn(f64, &[f64; NS], &[f64; NI], &mut [f64; NS]),
    ) {
        let eval = match model.evaluator() {
            Ok(e) => e,
            Err(e) => {
                eprintln!("error: {}: {e}", model.name);
                std::process::exit(1);
            }
        };
        let mut rng = Rng::new(0x5EED);
        let (x, u) = (rng.state::<NS>(), rng.input::<NI>());
        let t = 0.25;
        let mut group = self.criterion.benchmark_group(model.name);
        group.bench_function("emitted", |b| {
            let mut xdot = [0.0; NS];
            b.iter(|| {
                rhs(black_box(t), black_box(&x), black_box(&u), &mut xdot);
                black_box(&xdot);
            })
        });
        group.bench_function("tape", |b| {
            let mut ws = eval.workspace();
            let mut xdot = [0.0; NS];
            b.iter(|| {
                eval.rhs(
                    black_box(t),
                    black_box(&x),
                    black_box(&u),
                    &mut xdot,
                    &mut ws,
                );
                black_box(&xdot);
            })
        });
        group.finish();
    }
}

fn rhs(c: &mut Criterion) {
    visit_models(&mut RhsBench { criterion: c });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(25);
    targets = rhs
}
criterion_main!(benches);
