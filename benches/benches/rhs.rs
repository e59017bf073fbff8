//! The right-hand side of every generated model — shipped specs and chains — through the
//! emitted Rust (`emitted`) and through the evaluator tape of the same spec (`tape`), at the
//! same random state and input, in one criterion group per model; and the 4- and 16-link
//! chains' emission (`tuned`: `Emission::Fma`, register order and FMA variant) against
//! the emission before tuning (`baseline`), in groups `emission/chain_4`, `emission/chain_16`.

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

/// `baseline` and `tuned` of one chain module `$m` (of the crate and of its `baseline`).
macro_rules! emission_group {
    ($c:expr, $m:ident) => {{
        use gimbalgen_benches::{baseline::$m as baseline, $m as tuned};
        let mut rng = Rng::new(0x5EED);
        let (x, u) = (
            rng.state::<{ tuned::N_STATES }>(),
            rng.input::<{ tuned::N_INPUTS }>(),
        );
        let mut group = $c.benchmark_group(concat!("emission/", stringify!($m)));
        let (pb, pt) = (baseline::Params::default(), tuned::Params::default());
        group.bench_function("baseline", |b| {
            let mut xdot = [0.0; tuned::N_STATES];
            b.iter(|| {
                baseline::rhs(
                    black_box(0.25),
                    black_box(&x),
                    black_box(&u),
                    &pb,
                    &mut xdot,
                );
                black_box(&xdot);
            })
        });
        group.bench_function("tuned", |b| {
            let mut xdot = [0.0; tuned::N_STATES];
            b.iter(|| {
                tuned::rhs(
                    black_box(0.25),
                    black_box(&x),
                    black_box(&u),
                    &pt,
                    &mut xdot,
                );
                black_box(&xdot);
            })
        });
        group.finish();
    }};
}

fn emission(c: &mut Criterion) {
    emission_group!(c, chain_4);
    emission_group!(c, chain_16);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(25);
    targets = emission, rhs
}
criterion_main!(benches);
