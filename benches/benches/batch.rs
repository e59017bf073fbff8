//! The batched right-hand side against the single call, per state, in one run: for the 4- and
//! 16-link chains and the balloon model, `single` is one `rhs` call (one state), `lanes_4` one
//! `rhs_lanes` call over 4 states. Criterion's throughput is in states, so
//! its `elem/s` figures compare per state directly.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gimbalgen_benches::{chain_4, chain_16};
use gimbalgen_models::balloon_pointing;
use gimbalgen_test_support::Rng;

/// Adds `single` and `lanes_4` of the module `$m` to a group named after it.
macro_rules! bench_lanes {
    ($c:expr, $m:ident) => {{
        let mut rng = Rng::new(0x5EED);
        let xs: [[f64; $m::N_STATES]; 8] = std::array::from_fn(|_| rng.state());
        let us: [[f64; $m::N_INPUTS]; 8] = std::array::from_fn(|_| rng.input());
        let p = $m::Params::default();
        let t = 0.25;
        let mut group = $c.benchmark_group(concat!("batch/", stringify!($m)));
        group.throughput(Throughput::Elements(1));
        group.bench_function("single", |b| {
            let mut xdot = [0.0; $m::N_STATES];
            b.iter(|| {
                $m::rhs(black_box(t), black_box(&xs[0]), black_box(&us[0]), &p, &mut xdot);
                black_box(&xdot);
            })
        });
        bench_lanes!(@lanes group, $m, 4, t, xs, us, p);
        group.finish();
    }};
    (@lanes $group:ident, $m:ident, $l:literal, $t:ident, $xs:ident, $us:ident, $p:ident) => {{
        let x: [[f64; $l]; $m::N_STATES] = std::array::from_fn(|i| std::array::from_fn(|l| $xs[l][i]));
        let u: [[f64; $l]; $m::N_INPUTS] = std::array::from_fn(|i| std::array::from_fn(|l| $us[l][i]));
        let p = [$p; $l];
        $group.throughput(Throughput::Elements($l));
        $group.bench_function(concat!("lanes_", $l), |b| {
            let mut xdot = [[0.0; $l]; $m::N_STATES];
            b.iter(|| {
                $m::rhs_lanes(black_box($t), black_box(&x), black_box(&u), &p, &mut xdot);
                black_box(&xdot);
            })
        });
    }};
}

fn batch(c: &mut Criterion) {
    bench_lanes!(c, chain_4);
    bench_lanes!(c, chain_16);
    bench_lanes!(c, balloon_pointing);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = batch
}
criterion_main!(benches);
