//! One 15 s closed-loop run of the balloon report's step response —
//! `scenarios/balloon_step.json`: the report's pointing law sampled every 0.05 s (301 samples),
//! Dormand–Prince at rtol 1e-11 between samples — on the generated linearization (`linear`,
//! `a_B1` scheduled into `A`) and on the generated nonlinear model (`nonlinear`), and the
//! linearization stepped by its exact zero-order-hold discretization (`linear_exact_zoh`: one
//! matrix exponential per run, then a matrix–vector product per sample), and the nonlinear
//! model with one RK4 step per sample (`nonlinear_aligned`: `rk4_aligned`'s default for the
//! balloon, within 1e-6 of the pointing angles' peaks of Dormand–Prince at rtol 1e-12).
//!
//! The controller is built here from gimbalgen-sim's blocks with the scenario's values, so only
//! the run is timed, not reading and preparing the scenario file.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gimbalgen_models::balloon_pointing as bp;
use gimbalgen_runtime::LinearPlant;
use gimbalgen_runtime::{Method, Model, zero_input};
use gimbalgen_sim::control::{AntiWindup, SignalRef};
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::reports::balloon_pointing_law::{PointingGains, PointingLaw, PointingLawConfig};
use gimbalgen_sim::{
    Budget, IntervalMethod, Profile, SampledOptions, simulate_sampled, simulate_sampled_linear,
};

/// The listing's gain crossover `WC` (rad/s): its namelist value, 1 Hz rounded, not 2π.
#[allow(clippy::approx_constant)]
const WC: f64 = 6.28;

/// The scenario's pointing law (the listing's namelist values).
fn pointing_law() -> PointingLaw {
    let p = bp::Params::default();
    let state = |name: &str| bp::STATE_NAMES.iter().position(|n| *n == name);
    let input = |name: &str| bp::INPUT_NAMES.iter().position(|n| *n == name);
    let (Some(wp1), Some(wp2), Some(wp3), Some(tp2), Some(tp3)) = (
        state("omega_P1"),
        state("omega_P2"),
        state("omega_P3"),
        state("theta_P2"),
        state("theta_P3"),
    ) else {
        fail("balloon_pointing lacks a state the pointing law reads")
    };
    let (Some(ta), Some(te), Some(tr)) = (input("T_A"), input("T_E"), input("T_R")) else {
        fail("balloon_pointing lacks a torque input")
    };
    let gains = PointingGains::from_crossover(WC, [65.0; 3], [p.IP11, p.IP22, p.IP33])
        .unwrap_or_else(|e| fail(&e.to_string()));
    let config = PointingLawConfig {
        gains,
        commands: [0, 1, 2].map(|_| Profile::Constant(0.003)),
        rate_command_limit: [0.000645; 3],
        integral_rate_limit: [0.000645; 3],
        anti_windup: AntiWindup::Clamp,
        torque_limit: [10.0; 3],
        coarse_elevation: p.TCE,
        pointing_angles: [0, 1, 2].map(SignalRef::Output),
        body_rates: [wp1, wp2, wp3].map(SignalRef::State),
        gimbal_angles: [tp2, tp3],
        torques: [ta, te, tr],
        hold_first_sample: true,
    };
    PointingLaw::new(config).unwrap_or_else(|e| fail(&e.to_string()))
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1)
}

/// The scenario's span and sample time with `method` between samples.
fn options(method: IntervalMethod) -> SampledOptions {
    SampledOptions {
        t0: 0.0,
        t_end: 15.0,
        sample_time: 0.05,
        method,
        budget: Budget::default(),
    }
}

/// One 15 s run of `plant` with Dormand–Prince; returns the final pointing angle θ2.
fn step_response(plant: &dyn Model, law: &PointingLaw) -> f64 {
    step_response_with(plant, law, Method::dopri5(1e-11, 1e-15).into())
}

/// One 15 s run of `plant` with `method` between samples; returns the final θ2.
fn step_response_with(plant: &dyn Model, law: &PointingLaw, method: IntervalMethod) -> f64 {
    let opts = options(method);
    let mut controller = law.clone();
    let x0 = vec![0.0; plant.n_states()];
    match simulate_sampled(plant, &mut controller, &x0, &zero_input, &opts, None) {
        Ok(run) => run.trajectory.y.last().map_or(f64::NAN, |y| y[1]),
        Err(e) => fail(&e.to_string()),
    }
}

/// The same run of the linear `plant` stepped exactly.
fn step_response_exact(plant: &LinearPlant, law: &PointingLaw) -> f64 {
    let opts = options(IntervalMethod::ExactZoh);
    let mut controller = law.clone();
    let x0 = vec![0.0; plant.n_states()];
    match simulate_sampled_linear(plant, &mut controller, &x0, &zero_input, &opts, None) {
        Ok(run) => run.trajectory.y.last().map_or(f64::NAN, |y| y[1]),
        Err(e) => fail(&e.to_string()),
    }
}

fn closed_loop(c: &mut Criterion) {
    let factory = GeneratedPlants(&gimbalgen_models::balloon_pointing::Family);
    let params = factory.default_params();
    let Some(a_b1) = bp::INPUT_NAMES.iter().position(|n| *n == "a_B1") else {
        fail("balloon_pointing has no input a_B1")
    };
    let linear = factory
        .linear(&params, &[0.0; bp::N_STATES], &[0.0; bp::N_INPUTS], &[a_b1])
        .unwrap_or_else(|e| fail(&e.to_string()));
    let nonlinear = factory
        .nonlinear(&params)
        .unwrap_or_else(|e| fail(&e.to_string()));
    let law = pointing_law();
    let mut group = c.benchmark_group("balloon_step_15s");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    group.bench_function("linear", |b| {
        b.iter(|| black_box(step_response(black_box(&linear), &law)))
    });
    group.bench_function("linear_exact_zoh", |b| {
        b.iter(|| black_box(step_response_exact(black_box(&linear), &law)))
    });
    group.bench_function("nonlinear", |b| {
        b.iter(|| black_box(step_response(black_box(nonlinear.as_ref()), &law)))
    });
    group.bench_function("nonlinear_aligned", |b| {
        let aligned = IntervalMethod::Rk4Aligned {
            steps_per_sample: 1,
        };
        b.iter(|| {
            black_box(step_response_with(
                black_box(nonlinear.as_ref()),
                &law,
                aligned,
            ))
        })
    });
    group.finish();
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
