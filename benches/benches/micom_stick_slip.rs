//! The MICOM mirror's base-motion scenario ([`gimbalgen_sim::reports::micom_base_motion`]), one
//! second integrated by RODAS and by Dormand–Prince, with exact stick–slip bearings
//! (`micom_mirror_stick_slip` run by `StickSlip`, its mode switches located as events) against
//! the smoothed `−C tanh(rate/ε)` of `micom_mirror` (ε = 1e-5 rad/s), in one criterion run: the
//! same run at the same tolerances. The step and event counts are printed first.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_models::{micom_mirror as mm, micom_mirror_stick_slip as mss};
use gimbalgen_runtime::Method;
use gimbalgen_sim::hybrid::StickSlip;
use gimbalgen_sim::reports::micom_base_motion::{self as scenario, BaseMotion};

/// The tolerances: engineering accuracy, as the `micom` bench.
const RTOL: f64 = 1e-4;
const ATOL: f64 = 1e-7;

fn exact_against_tanh(c: &mut Criterion) {
    let smooth = mm::System::default();
    let motion = BaseMotion::of(&smooth).expect("micom_mirror has the study's inputs");
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let tanh = motion
        .closed_loop(&smooth, &feedforward)
        .expect("gain shape");
    let model = mss::System::default();
    let hybrid = StickSlip::new(&model).expect("micom_mirror_stick_slip has stick–slip bearings");
    let motion_x = BaseMotion::of(&hybrid).expect("and the study's inputs");
    let feedforward_x = |t: f64, u: &mut [f64]| motion_x.feedforward(t, u);
    let exact = motion_x
        .closed_loop(&hybrid, &feedforward_x)
        .expect("gain shape");
    let mut group = c.benchmark_group("micom_stick_slip_1s");
    for (name, method) in [
        ("rodas", Method::rosenbrock(RTOL, ATOL)),
        ("dopri5", Method::dopri5(RTOL, ATOL)),
    ] {
        let (_, s, events) = scenario::integrate_stick_slip(&exact, method, 1.0).expect("runs");
        let (_, t) = scenario::integrate(&tanh, method, 1.0).expect("runs");
        eprintln!(
            "{name}, 1 s at rtol {RTOL:e}: exact stick–slip {} steps ({} rejected), {events} \
             event instants, {} rhs; tanh {} steps ({} rejected), {} rhs",
            s.accepted, s.rejected, s.rhs_evaluations, t.accepted, t.rejected, t.rhs_evaluations
        );
        group.bench_function(format!("{name}/exact"), |bench| {
            bench.iter(|| black_box(scenario::integrate_stick_slip(&exact, method, 1.0).unwrap()))
        });
        group.bench_function(format!("{name}/tanh"), |bench| {
            bench.iter(|| black_box(scenario::integrate(&tanh, method, 1.0).unwrap()))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(3)).sample_size(15);
    targets = exact_against_tanh
}
criterion_main!(benches);
