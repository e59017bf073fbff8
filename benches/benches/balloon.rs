//! The balloon pointing model (report 000): the generated nonlinear `rhs` and exact
//! `jacobians`, against the report's way of evaluating its model — a dense 16×16 `A·x` plus a
//! dense 16×7 `B·u` product, as its FCN does with IMSL MURRV — in one criterion group.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_models::balloon_pointing as bp;
use gimbalgen_test_support::Rng;

fn balloon(c: &mut Criterion) {
    let p = bp::Params::default();
    let mut rng = Rng::new(0xBA11);
    let x: [f64; bp::N_STATES] = rng.state::<{ bp::N_STATES }>().map(|v| 1e-2 * v);
    let u: [f64; bp::N_INPUTS] = rng.input::<{ bp::N_INPUTS }>();
    // the report's matrices: A, B at rest (the first seven inputs are the report's U)
    let mut a = [[0.0; bp::N_STATES]; bp::N_STATES];
    let mut b = [[0.0; bp::N_INPUTS]; bp::N_STATES];
    bp::jacobians(
        0.0,
        &[0.0; bp::N_STATES],
        &[0.0; bp::N_INPUTS],
        &p,
        &mut a,
        &mut b,
    );
    let b7: [[f64; 7]; 16] = std::array::from_fn(|i| std::array::from_fn(|j| b[i][j]));
    let u7: [f64; 7] = std::array::from_fn(|j| u[j]);

    let mut group = c.benchmark_group("balloon_pointing");
    group.bench_function("dense_ax_plus_bu", |bench| {
        let mut xdot = [0.0; 16];
        bench.iter(|| {
            let (a, b7, x, u7) = (black_box(&a), black_box(&b7), black_box(&x), black_box(&u7));
            for i in 0..16 {
                let mut s = 0.0;
                for j in 0..16 {
                    s += a[i][j] * x[j];
                }
                for j in 0..7 {
                    s += b7[i][j] * u7[j];
                }
                xdot[i] = s;
            }
            black_box(&xdot);
        })
    });
    gimbalgen_benches::bench_rhs_and_jacobians!(group, bp, 0.0, &x, &u, &p);
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(2)).sample_size(25);
    targets = balloon
}
criterion_main!(benches);
