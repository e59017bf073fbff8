//! The balloon Monte Carlo of `scenarios/balloon_step_monte_carlo.json` — the 15 s step on the
//! nonlinear plant with seven inertias and the cable length drawn per run — on one thread: the
//! first 50 of its 1,000 draws, each run as `gimbalgen sweep` runs it (the draw's plant built,
//! the closed loop run, its summary computed), with the sweep file's integrator (`rk4_aligned`,
//! one RK4 step per 0.05 s sample) and with the scenario's own (Dormand–Prince at rtol 1e-11,
//! what the sweep ran before), and with the sweep file's integrator in lockstep lanes as
//! `gimbalgen sweep` runs it now (`rk4_aligned_lanes`: four draws' plants stepped together,
//! their right-hand sides by `rhs_lanes`, [`Prepared::run_lockstep`]). Criterion's throughput
//! is runs per second.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gimbalgen_sim::plant_factory::GeneratedPlants;
use gimbalgen_sim::scenario::{IntegratorSpec, Prepared, Scenario};
use gimbalgen_sim::sweep::{Plan, SweepSpec};

/// Runs per iteration.
const RUNS: usize = 50;

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1)
}

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// The sweep file and its scenario with the sweep's integrator, or `integrator` instead.
fn scenario(integrator: Option<IntegratorSpec>) -> (SweepSpec, Scenario) {
    let dir = scenarios();
    let mut sweep = SweepSpec::load(&dir.join("balloon_step_monte_carlo.json"))
        .unwrap_or_else(|e| fail(&e.to_string()));
    sweep.integrator = integrator.or(sweep.integrator);
    let mut scenario =
        Scenario::load(&dir.join(&sweep.scenario)).unwrap_or_else(|e| fail(&e.to_string()));
    sweep.apply_to(&mut scenario);
    (sweep, scenario)
}

/// The first [`RUNS`] runs of `plan`, one after another; the sum of a metric, so that nothing
/// is optimized away.
fn runs(prepared: &Prepared<'_>, plan: &Plan) -> f64 {
    (0..RUNS)
        .map(|r| {
            let setup = plan
                .setup(prepared, &plan.run(r))
                .unwrap_or_else(|e| fail(&e.to_string()));
            let run = setup
                .prepared()
                .run(Some(&setup.params), None)
                .unwrap_or_else(|e| fail(&e.to_string()));
            run.summary.metrics().first().map_or(0.0, |(_, v)| *v)
        })
        .sum()
}

/// The first [`RUNS`] runs of `plan` in lockstep, [`LANES`](gimbalgen_sim::runtime::LANES) at a time (the last group padded);
/// the sum of a metric, as [`runs`].
fn runs_in_lockstep(prepared: &Prepared<'_>, plan: &Plan) -> f64 {
    let nominal = prepared.nominal_params();
    let params: Vec<Vec<f64>> = (0..RUNS)
        .map(|r| plan.plant_params(nominal, &plan.run(r)))
        .collect();
    let params: Vec<&[f64]> = params.iter().map(Vec::as_slice).collect();
    prepared
        .run_lockstep(&params)
        .into_iter()
        .map(|run| {
            let run = run.unwrap_or_else(|e| fail(&e.to_string()));
            run.summary.metrics().first().map_or(0.0, |(_, v)| *v)
        })
        .sum()
}

fn monte_carlo(c: &mut Criterion) {
    let factory = GeneratedPlants(&gimbalgen_models::balloon_pointing::Family);
    let mut group = c.benchmark_group("balloon_monte_carlo_50_runs");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8))
        .throughput(Throughput::Elements(RUNS as u64));
    let dopri5 = IntegratorSpec::Dopri5 {
        rtol: 1e-11,
        atol: 1e-15,
        max_step: None,
    };
    for (name, integrator) in [("rk4_aligned", None), ("dopri5_rtol_1e-11", Some(dopri5))] {
        let sweep_files_own = integrator.is_none();
        let (sweep, scenario) = scenario(integrator);
        let prepared = Prepared::new(&scenario, &scenarios(), &factory, sweep.plant)
            .unwrap_or_else(|e| fail(&e.to_string()));
        let plan = sweep
            .plan(&prepared)
            .unwrap_or_else(|e| fail(&e.to_string()));
        group.bench_function(name, |b| b.iter(|| black_box(runs(&prepared, &plan))));
        if sweep_files_own {
            assert!(
                prepared.runs_in_lockstep(),
                "the sweep file's runs go in lockstep"
            );
            group.bench_function("rk4_aligned_lanes", |b| {
                b.iter(|| black_box(runs_in_lockstep(&prepared, &plan)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, monte_carlo);
criterion_main!(benches);
