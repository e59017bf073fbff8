//! The MICOM mirror (report 001): the generated `rhs` and exact `jacobians` at random operating
//! points, and one second of its base-motion scenario
//! ([`gimbalgen_sim::reports::micom_base_motion`]: the mount pitching 0.05 rad at 2 Hz, analog loops
//! on both gyros) integrated by the stiff RODAS method with the loop's exact Jacobian and by
//! adaptive Dormand–Prince, at the same tolerances, in one criterion run. The step counts of
//! each are printed before the timings (they do not depend on the machine).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_models::micom_mirror as mm;
use gimbalgen_runtime::Method;
use gimbalgen_sim::reports::micom_base_motion::{self as scenario, BaseMotion};
use gimbalgen_test_support::Rng;

/// The tolerances of both integrators: engineering accuracy (1e-4 relative, 1e-7 absolute).
const RTOL: f64 = 1e-4;
const ATOL: f64 = 1e-7;

fn functions(c: &mut Criterion) {
    let p = mm::Params::default();
    let mut rng = Rng::new(0x41C0);
    let x: [f64; mm::N_STATES] = rng.state::<{ mm::N_STATES }>().map(|v| 0.1 * v);
    let u: [f64; mm::N_INPUTS] = rng.input::<{ mm::N_INPUTS }>();
    let mut group = c.benchmark_group("micom_mirror");
    gimbalgen_benches::bench_rhs_and_jacobians!(group, mm, 0.1, &x, &u, &p);
    group.finish();
}

fn scenario_one_second(c: &mut Criterion) {
    let model = mm::System::default();
    let motion = BaseMotion::of(&model).expect("the study's inputs and states are the model's");
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion
        .closed_loop(&model, &feedforward)
        .expect("the study's gain has the model's shape");
    let (dopri5, rodas) = (Method::dopri5(RTOL, ATOL), Method::rosenbrock(RTOL, ATOL));
    let (_, dp) = scenario::integrate(&plant, dopri5, 1.0).expect("DP5 runs");
    let (_, rb) = scenario::integrate(&plant, rodas, 1.0).expect("RODAS runs");
    eprintln!(
        "micom_base_motion, 1 s at rtol {RTOL:e}, atol {ATOL:e}:\n  \
         dopri5: {} steps ({} rejected), {} rhs evaluations\n  \
         rodas:  {} steps ({} rejected), {} rhs evaluations, {} exact Jacobians, {} LU",
        dp.accepted,
        dp.rejected,
        dp.rhs_evaluations,
        rb.accepted,
        rb.rejected,
        rb.rhs_evaluations,
        rb.jacobian_evaluations,
        rb.factorizations
    );
    let mut group = c.benchmark_group("micom_base_motion_1s");
    group.bench_function("rodas", |bench| {
        bench.iter(|| black_box(scenario::integrate(&plant, rodas, 1.0).unwrap()))
    });
    group.bench_function("dopri5", |bench| {
        bench.iter(|| black_box(scenario::integrate(&plant, dopri5, 1.0).unwrap()))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(4)).sample_size(20);
    targets = functions, scenario_one_second
}
criterion_main!(benches);
