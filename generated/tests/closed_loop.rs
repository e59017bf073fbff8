//! The closed-loop balloon scenarios (`scenarios/`) against the report's own
//! program: the Appendix D listing ported to Rust (`fixtures/appendix_d.rs`), on the listing's
//! `A`, `B`; gimbalgen-sim runs the scenario on the *generated* linearization
//! (`balloon_pointing::jacobians` at rest, `a_B1` scheduled into `A`), so agreement checks the
//! generated model, the sampled loop and the pointing law together. Then the nonlinear plant,
//! the disturbance scenario, anti-windup, the nonlinear plant on `rk4_aligned` against a tight
//! reference, and the Monte Carlo sweep against the statistics Dormand–Prince gave it.
//!
//! Run with `--nocapture` for the measured differences.

#[path = "fixtures/appendix_d.rs"]
mod appendix_d;
mod fixtures;

use appendix_d::{Namelist, Program, Record};
use fixtures::balloon_report::{ReportParams, report_state_space};
use gimbalgen_runtime::Trajectory;
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::reports::balloon_pointing_law::PointingGains;
use gimbalgen_sim::scenario::{
    ControllerSpec, IntegratorSpec, PlantKind, Prepared, ProfileSpec, Scenario, ScenarioRun,
};
use gimbalgen_sim::summary::compare;
use gimbalgen_sim::sweep::{Shard, SweepSpec, collect_sweep};
use gimbalgen_sim::{PlotOptions, save_plot};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The listing's gain crossover `WC` (rad/s): its namelist value, 1 Hz rounded, not 2π.
#[allow(clippy::approx_constant)]
const WC: f64 = 6.28;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn factory() -> impl PlantFactory {
    GeneratedPlants(&gimbalgen_models::balloon_pointing::Family)
}

fn load(name: &str) -> Scenario {
    Scenario::load(&scenarios().join(name)).unwrap()
}

fn run(scenario: &Scenario, kind: PlantKind) -> ScenarioRun {
    let f = factory();
    let prepared = Prepared::new(scenario, &scenarios(), &f, Some(kind)).unwrap();
    prepared.run(None, None).unwrap()
}

/// The listing's records for `namelist`.
fn listing(namelist: Namelist) -> Vec<Record> {
    Program::new(namelist).unwrap().run()
}

/// `max_k |a_k − b_k| / max_k |b_k|` over the first `n` samples.
fn relative_difference(a: &[f64], b: &[f64], n: usize) -> f64 {
    let scale = b[..n].iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let diff = a[..n]
        .iter()
        .zip(&b[..n])
        .fold(0.0f64, |s, (x, y)| s.max((x - y).abs()));
    diff / scale
}

/// The relative differences of θ1..3 (all samples to 15 s) and of T_A, T_E, T_R (every sample
/// the listing computes a torque at: it stops at `T.GE.TF` without one) between a runtime
/// trajectory and the listing's records.
fn compare_with_listing(traj: &Trajectory, records: &[Record]) -> [(String, f64); 6] {
    let n = traj.len();
    assert!(records.len() >= n, "{} records, {n} samples", records.len());
    for (k, (t, r)) in traj.t.iter().zip(records).enumerate() {
        assert!(
            (t - r.t).abs() < 1e-12,
            "sample {k}: t = {t} vs the listing's {}",
            r.t
        );
    }
    let mut out: Vec<(String, f64)> = Vec::new();
    for i in 0..3 {
        let name = format!("theta_{}", i + 1);
        let ours = traj.column(&name).unwrap();
        let theirs: Vec<f64> = records.iter().map(|r| r.theta[i]).collect();
        out.push((name, relative_difference(&ours, &theirs, n)));
    }
    for (i, name) in ["T_A", "T_E", "T_R"].iter().enumerate() {
        let ours = traj.column(name).unwrap();
        let theirs: Vec<f64> = records.iter().map(|r| r.u[i]).collect();
        out.push((name.to_string(), relative_difference(&ours, &theirs, n - 1)));
    }
    out.try_into().unwrap()
}

#[test]
fn the_ported_listing_builds_the_report_fixtures_a_and_b() {
    let p = ReportParams::default();
    let program = Program::new(Namelist::default()).unwrap();
    for ab1 in [0.0, 3.0, -12.5] {
        let (a, b) = report_state_space(&p, ab1).unwrap();
        let ours = program.a_at(ab1);
        for i in 0..16 {
            let scale = a[i].iter().chain(&b[i]).fold(0.0f64, |s, v| s.max(v.abs()));
            for j in 0..16 {
                assert!(
                    (ours[i][j] - a[i][j]).abs() <= 1e-13 * scale,
                    "A[{i}][{j}] at {ab1}"
                );
            }
            for (j, &bij) in b[i].iter().enumerate().take(7) {
                assert!(
                    (program.b()[i][j] - bij).abs() <= 1e-13 * scale,
                    "B[{i}][{j}]"
                );
            }
        }
    }
}

#[test]
fn the_ported_listing_has_converged_in_its_integration_steps() {
    let coarse = listing(Namelist::default());
    let fine = listing(Namelist {
        substeps: 200,
        ..Namelist::default()
    });
    for i in 0..3 {
        let a: Vec<f64> = coarse.iter().map(|r| r.theta[i]).collect();
        let b: Vec<f64> = fine.iter().map(|r| r.theta[i]).collect();
        let d = relative_difference(&a, &b, a.len());
        assert!(
            d < 1e-11,
            "theta_{}: 100 vs 200 RK4 steps per sample differ by {d:e}",
            i + 1
        );
    }
}

#[test]
fn the_runtime_gain_design_is_the_listings() {
    let program = Program::new(Namelist::default()).unwrap();
    let d = program.design();
    let g = PointingGains::from_crossover(WC, [65.0; 3], [79.0, 1830.0, 1830.0]).unwrap();
    for i in 0..3 {
        for (ours, theirs) in [(g.kp[i], d.kp[i]), (g.ki[i], d.ki[i]), (g.kr[i], d.kr[i])] {
            assert!(
                (ours - theirs).abs() <= 1e-14 * theirs.abs(),
                "{ours} vs {theirs}"
            );
        }
    }
}

#[test]
fn the_balloon_step_on_the_generated_linear_plant_reproduces_the_listing_at_every_sample() {
    let scenario = load("balloon_step.json");
    let result = run(&scenario, PlantKind::Linear);
    let traj = &result.run.trajectory;
    assert_eq!(traj.len(), 301, "samples at 0, 0.05, ..., 15 s");
    let records = listing(Namelist::default());
    for (name, d) in compare_with_listing(traj, &records) {
        println!("balloon step, linear plant vs listing: {name} differs by {d:.2e} of its peak");
        assert!(d < 1e-8, "{name}: relative difference {d:e}");
    }
    // The report's figures: the elevation and roll torques saturate at times.
    let limits = &result.summary.limits;
    println!("{}", result.summary);
    assert!(
        limits
            .iter()
            .any(|l| l.name == "T_E" && l.time_at_limit > 0.0)
    );
    assert!(
        limits
            .iter()
            .any(|l| l.name == "T_R" && l.time_at_limit > 0.0)
    );
}

#[test]
fn the_balloon_step_stepped_exactly_reproduces_the_listing_and_the_integrated_run() {
    // The linear plant's exact zero-order-hold step (one matrix exponential for the run: the
    // sample time and the scheduled a_B1 = 0 never change) against the listing and against
    // the Dormand–Prince run at rtol 1e-11.
    let mut scenario = load("balloon_step.json");
    let integrated = run(&scenario, PlantKind::Linear);
    scenario.integrator = IntegratorSpec::ExactZoh;
    let exact = run(&scenario, PlantKind::Linear);
    let traj = &exact.run.trajectory;
    assert_eq!(traj.len(), 301);
    assert_eq!(exact.run.rhs_evaluations, 0);
    for (name, d) in compare_with_listing(traj, &listing(Namelist::default())) {
        println!("balloon step, exact ZOH vs listing: {name} differs by {d:.2e} of its peak");
        assert!(d < 1e-8, "{name}: relative difference {d:e}");
    }
    let names = ["theta_1", "theta_2", "theta_3", "T_A", "T_E", "T_R"];
    for d in compare(traj, &integrated.run.trajectory, &names).unwrap() {
        println!(
            "balloon step, exact ZOH vs dopri5: {} differs by {:.2e} of its peak",
            d.name, d.relative
        );
        assert!(d.relative < 1e-9, "{}: {:e}", d.name, d.relative);
    }
    // The disturbance scenario's inputs ramp between samples: refused, naming one.
    let mut disturbed = load("balloon_disturbance.json");
    disturbed.integrator = IntegratorSpec::ExactZoh;
    let f = factory();
    let prepared = Prepared::new(&disturbed, &scenarios(), &f, Some(PlantKind::Linear)).unwrap();
    let e = prepared.run(None, None).unwrap_err().to_string();
    assert!(e.contains("changes between the samples"), "{e}");
    // and the nonlinear plant has no exact step.
    let e = Prepared::new(&scenario, &scenarios(), &f, Some(PlantKind::Nonlinear))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("integrator") && e.contains("exact_zoh"), "{e}");
}

#[test]
fn the_balloon_step_on_the_nonlinear_plant_stays_within_a_few_percent_of_the_linear() {
    let scenario = load("balloon_step.json");
    let linear = run(&scenario, PlantKind::Linear);
    let nonlinear = run(&scenario, PlantKind::Nonlinear);
    let names = ["theta_1", "theta_2", "theta_3", "T_A", "T_E", "T_R"];
    let diffs = compare(&nonlinear.run.trajectory, &linear.run.trajectory, &names).unwrap();
    for d in &diffs {
        println!(
            "balloon step, nonlinear vs linear plant: {} differs by {:.3e} ({:.3}% of its peak)",
            d.name,
            d.max_abs,
            100.0 * d.relative
        );
    }
    for d in diffs.iter().take(3) {
        assert!(d.relative < 0.03, "{}: {:.2}%", d.name, 100.0 * d.relative);
    }
    // The overshoots agree as closely.
    for (a, b) in nonlinear
        .summary
        .signals
        .iter()
        .zip(&linear.summary.signals)
        .take(3)
    {
        assert!(
            (a.overshoot_percent - b.overshoot_percent).abs() < 3.0,
            "{}",
            a.name
        );
    }
}

#[test]
fn the_balloon_disturbance_scenario_reproduces_the_listing_and_plots() {
    let scenario = load("balloon_disturbance.json");
    let result = run(&scenario, PlantKind::Linear);
    // The same inputs through the listing's UCALC (see the scenario's doc).
    let records = listing(Namelist {
        tc: [0.0; 3],
        ab1: [0.0, 0.05],
        tab1: [0.0, 20.0],
        ab2: [0.0, 0.02],
        tab2: [0.0, 20.0],
        ab3: [0.0, -0.03],
        tab3: [0.0, 20.0],
        omb: [0.0, 5e-6],
        omgab: 0.0,
        tomb: [0.0, 20.0],
        ..Namelist::default()
    });
    let traj = &result.run.trajectory;
    for (name, d) in compare_with_listing(traj, &records) {
        println!("balloon disturbance, linear plant vs listing: {name} differs by {d:.2e}");
        assert!(d < 1e-8, "{name}: relative difference {d:e}");
    }
    // The disturbances move the instrument, and the loop brings it back.
    println!("{}", result.summary);
    let peak = |name: &str| {
        let v = traj.column(name).unwrap();
        v.iter().fold(0.0f64, |s, v| s.max(v.abs()))
    };
    // The cable swings by milliradians; the pointing loop holds the instrument far closer.
    assert!(
        peak("theta_C3") > 1e-4,
        "theta_C3 peak {:e}",
        peak("theta_C3")
    );
    assert!(peak("theta_2") < 1e-3 * peak("theta_C3"));
    let dir = std::env::temp_dir().join(format!("gimbalgen-closed-loop-{}", std::process::id()));
    for plot in &scenario.plots {
        let path = dir.join(&plot.file);
        save_plot(traj, &plot.panels, &path, &PlotOptions::default()).unwrap();
        assert!(
            std::fs::metadata(&path).unwrap().len() > 1000,
            "{}",
            path.display()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
    // The nonlinear plant runs the same disturbances.
    let nonlinear = run(&scenario, PlantKind::Nonlinear);
    let names = ["theta_1", "theta_2", "theta_3", "theta_C2", "theta_C3"];
    for d in compare(&nonlinear.run.trajectory, traj, &names).unwrap() {
        println!(
            "balloon disturbance, nonlinear vs linear: {} differs by {:.3e} ({:.3}% of its peak)",
            d.name,
            d.max_abs,
            100.0 * d.relative
        );
    }
}

/// The step scenario with a step of `step` rad and the integrator clamp on or off.
fn with_anti_windup(on: bool, step: f64) -> ScenarioRun {
    let mut scenario = load("balloon_step.json");
    if let Some(ControllerSpec::PointingLaw(p)) = &mut scenario.controller {
        p.anti_windup = on;
        p.commands = [0, 1, 2].map(|_| ProfileSpec::Constant(step));
    }
    for s in &mut scenario.summary.signals {
        s.target = s.target.map(|_| step);
    }
    run(&scenario, PlantKind::Linear)
}

#[test]
fn without_the_integrator_clamp_the_balloon_step_overshoots_more() {
    let clamped = with_anti_windup(true, 0.003);
    let wound = with_anti_windup(false, 0.003);
    let i_max = 0.000645 / Program::new(Namelist::default()).unwrap().design().ki[1];
    let states = |r: &ScenarioRun| r.run.trajectory.column("integrator_2").unwrap();
    // With the clamp the integrator state never leaves its limit; without, it winds past it.
    assert!(
        states(&clamped)
            .iter()
            .all(|s| s.abs() <= i_max * (1.0 + 1e-12))
    );
    let wound_peak = states(&wound).iter().fold(0.0f64, |s, v| s.max(v.abs()));
    assert!(
        wound_peak > 2.0 * i_max,
        "wound-up state {wound_peak:e} vs limit {i_max:e}"
    );
    for i in 0..3 {
        let (a, b) = (&clamped.summary.signals[i], &wound.summary.signals[i]);
        let (ta, tb) = (a.settling_time.unwrap(), b.settling_time.unwrap());
        println!(
            "{}: overshoot {:.2}% with the clamp, {:.2}% without; settles (2%) at {ta:.2} s \
             with, {tb:.2} s without",
            a.name, a.overshoot_percent, b.overshoot_percent
        );
        // The wound-up integrator holds its output at the limit after the error has reversed,
        // so the angle runs on past the target and settles later.
        assert!(b.overshoot_percent >= a.overshoot_percent, "{}", a.name);
        assert!(
            tb > ta + 1.0,
            "{}: settles at {tb} s without the clamp, {ta} s with",
            a.name
        );
    }
    for i in [0, 2] {
        let (a, b) = (&clamped.summary.signals[i], &wound.summary.signals[i]);
        assert!(
            b.overshoot_percent > a.overshoot_percent + 0.3,
            "{}",
            a.name
        );
    }
}

/// The balloon step on the nonlinear plant with `integrator`.
fn nonlinear_step(integrator: IntegratorSpec) -> ScenarioRun {
    let mut scenario = load("balloon_step.json");
    scenario.integrator = integrator;
    run(&scenario, PlantKind::Nonlinear)
}

#[test]
fn the_balloon_step_on_the_nonlinear_plant_with_aligned_rk4_is_within_1e_6_of_a_tight_reference() {
    // The stated accuracy of `rk4_aligned`: its default on the balloon (fastest linearized
    // mode 4.26 rad/s, so 4.26 · 0.05 = 0.21 rad per sample: one RK4 step per sample, 1,200
    // right-hand sides for the 15 s) against Dormand–Prince at rtol 1e-12, whose own error is
    // below 1e-12 of the peaks (it agrees with rtol 1e-13 to 3e-14). Measured: the pointing
    // angles within 1.8e-7 of their peak, the torques within 2e-6; two steps per sample are
    // 16 times closer (RK4's fourth order).
    let reference = nonlinear_step(IntegratorSpec::Dopri5 {
        rtol: 1e-12,
        atol: 1e-16,
        max_step: None,
    });
    let aligned = nonlinear_step(IntegratorSpec::Rk4Aligned {
        steps_per_sample: None,
    });
    assert_eq!(
        aligned.run.rhs_evaluations,
        4 * 300,
        "one RK4 step per sample"
    );
    assert_eq!(aligned.run.trajectory.len(), 301);
    let names = ["theta_1", "theta_2", "theta_3", "T_A", "T_E", "T_R"];
    let one = compare(&aligned.run.trajectory, &reference.run.trajectory, &names).unwrap();
    for (d, tolerance) in one.iter().zip([1e-6, 1e-6, 1e-6, 1e-5, 1e-5, 1e-5]) {
        println!(
            "balloon step, nonlinear, rk4_aligned (1 step per sample) vs dopri5 rtol 1e-12: {} \
             differs by {:.2e} of its peak",
            d.name, d.relative
        );
        assert!(d.relative < tolerance, "{}: {:e}", d.name, d.relative);
    }
    let two = nonlinear_step(IntegratorSpec::Rk4Aligned {
        steps_per_sample: Some(2),
    });
    assert_eq!(two.run.rhs_evaluations, 8 * 300);
    let two = compare(&two.run.trajectory, &reference.run.trajectory, &names).unwrap();
    for (a, b) in one.iter().zip(&two) {
        let ratio = a.max_abs / b.max_abs;
        println!(
            "{}: halving the step cuts the error {ratio:.1} times",
            a.name
        );
        assert!((12.0..20.0).contains(&ratio), "{}: {ratio}", a.name);
    }
}

#[test]
fn aligned_rk4_is_refused_with_events_and_bad_step_counts_naming_the_field() {
    let f = factory();
    let mut scenario = load("balloon_step.json");
    for steps in [0, 5_000_000] {
        scenario.integrator = IntegratorSpec::Rk4Aligned {
            steps_per_sample: Some(steps),
        };
        let e = Prepared::new(&scenario, &scenarios(), &f, Some(PlantKind::Nonlinear))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("integrator.steps_per_sample"), "{e}");
    }
    scenario.integrator = IntegratorSpec::Rk4Aligned {
        steps_per_sample: Some(1),
    };
    scenario.stop_when = Some("theta_2 > 0.002".into());
    let e = Prepared::new(&scenario, &scenarios(), &f, Some(PlantKind::Nonlinear))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("integrator") && e.contains("locates no events"),
        "{e}"
    );
}

#[test]
fn a_monte_carlo_with_aligned_rk4_has_the_statistics_of_dormand_prince() {
    // The shipped Monte Carlo steps the nonlinear plant with one RK4 step per sample; its
    // statistics against the scenario's own Dormand–Prince at rtol 1e-11 over the same draws
    // (see assert_same_statistics).
    let runs = 40;
    let (aligned, _, t_aligned) = monte_carlo_table(runs, None);
    let (dopri, _, t_dopri) = monte_carlo_table(
        runs,
        Some(IntegratorSpec::Dopri5 {
            rtol: 1e-11,
            atol: 1e-15,
            max_step: None,
        }),
    );
    println!("{runs} runs: rk4_aligned {t_aligned:.2?}, dopri5 {t_dopri:.2?}");
    assert_eq!((aligned.failures(), dopri.failures()), (0, 0));
    let ours: Vec<Stats> = aligned.statistics().iter().map(Stats::of).collect();
    let theirs: Vec<Stats> = dopri.statistics().iter().map(Stats::of).collect();
    assert_same_statistics(&ours, &theirs, 1e-5);
}

/// One column's statistics: name, count, mean, std_dev, min, p5, median, p95, max and the runs
/// of the minimum and maximum.
struct Stats {
    name: String,
    count: usize,
    values: [f64; 7],
    runs: (usize, usize),
}

impl Stats {
    fn of(s: &gimbalgen_sim::sweep::ColumnStats) -> Self {
        Self {
            name: s.name.clone(),
            count: s.count,
            values: [s.mean, s.std_dev, s.min, s.p5, s.median, s.p95, s.max].map(Option::unwrap),
            runs: (s.min_run.unwrap(), s.max_run.unwrap()),
        }
    }

    /// The rows of a `gimbalgen sweep` statistics CSV.
    fn read_csv(text: &str) -> Vec<Self> {
        text.lines()
            .skip(1)
            .map(|line| {
                let f: Vec<&str> = line.split(',').collect();
                Self {
                    name: f[0].into(),
                    count: f[1].parse().unwrap(),
                    values: std::array::from_fn(|i| f[2 + i].parse().unwrap()),
                    runs: (f[9].parse().unwrap(), f[10].parse().unwrap()),
                }
            })
            .collect()
    }
}

/// Every statistic of every column of `ours` within `tolerance` of `theirs`, relative to the
/// column's largest magnitude (of its signal's peak, for a final value: the body rates end near
/// 1e-6 of their peaks, where the runs' state errors of 1e-6 of those peaks are not small); the
/// sample-quantized ones (peak times, settling times, time at the torque limits) equal, and
/// the counts and the runs of every minimum and maximum the same.
fn assert_same_statistics(ours: &[Stats], theirs: &[Stats], tolerance: f64) {
    assert_eq!(ours.len(), theirs.len());
    let magnitude = |name: &str| {
        theirs
            .iter()
            .find(|s| s.name == name)
            .map_or(0.0, |s| s.values[2].abs().max(s.values[6].abs()))
    };
    let mut worst = (0.0f64, String::new());
    for (a, b) in ours.iter().zip(theirs) {
        assert_eq!((&a.name, a.count), (&b.name, b.count));
        assert_eq!(
            a.runs, b.runs,
            "{}: the runs of the minimum and maximum",
            a.name
        );
        let scale = match a.name.strip_suffix(".final") {
            Some(signal) => magnitude(&format!("{signal}.peak")),
            None => magnitude(&a.name),
        };
        let quantized = a.name.ends_with("_time") || a.name.ends_with("time_at_limit");
        for (x, y) in a.values.iter().zip(&b.values) {
            let d = (x - y).abs() / scale.max(f64::MIN_POSITIVE);
            if d > worst.0 {
                worst = (d, a.name.clone());
            }
            if quantized {
                assert_eq!(x, y, "{}", a.name);
            }
            assert!(d <= tolerance, "{}: {x} vs {y}", a.name);
        }
    }
    println!(
        "largest difference of a statistic: {:.2e} of its column ({})",
        worst.0, worst.1
    );
}

fn monte_carlo(runs: usize) -> (usize, usize, std::time::Duration) {
    let (table, done, elapsed) = monte_carlo_table(runs, None);
    let stats = table.statistics();
    let overshoot = stats
        .iter()
        .find(|s| s.name == "theta_2.overshoot_pct")
        .unwrap();
    println!(
        "{runs} Monte Carlo runs in {elapsed:.2?}: theta_2 overshoot {:.2}% ± {:.2}% [{:.2}, {:.2}]",
        overshoot.mean.unwrap(),
        overshoot.std_dev.unwrap(),
        overshoot.min.unwrap(),
        overshoot.max.unwrap()
    );
    (table.failures(), done, elapsed)
}

/// `runs` runs of the balloon Monte Carlo with the sweep file's integrator, or `integrator`;
/// the table, the runs done and the time they took.
fn monte_carlo_table(
    runs: usize,
    integrator: Option<IntegratorSpec>,
) -> (gimbalgen_sim::sweep::SweepTable, usize, std::time::Duration) {
    let path = scenarios().join("balloon_step_monte_carlo.json");
    let mut sweep = SweepSpec::load(&path).unwrap();
    if let Some(mc) = &mut sweep.monte_carlo {
        mc.runs = runs;
    }
    sweep.integrator = integrator.or(sweep.integrator);
    let mut scenario = Scenario::load(&scenarios().join(&sweep.scenario)).unwrap();
    sweep.apply_to(&mut scenario);
    let f = factory();
    let prepared = Prepared::new(&scenario, &scenarios(), &f, sweep.plant).unwrap();
    let plan = sweep.plan(&prepared).unwrap();
    let done = AtomicUsize::new(0);
    let start = std::time::Instant::now();
    let table = collect_sweep(&prepared, &plan, Shard::ALL, &|| {
        done.fetch_add(1, Ordering::Relaxed);
    })
    .unwrap();
    let elapsed = start.elapsed();
    let mut csv = Vec::new();
    table.write_csv(&mut csv).unwrap();
    assert_eq!(String::from_utf8(csv).unwrap().lines().count(), runs + 1);
    (table, done.load(Ordering::Relaxed), elapsed)
}

#[test]
fn a_small_monte_carlo_of_the_balloon_step_runs_every_draw() {
    let (failures, done, _) = monte_carlo(20);
    assert_eq!((failures, done), (0, 20));
}

#[test]
fn the_thousand_run_monte_carlo_has_the_statistics_dormand_prince_gave() {
    // fixtures/balloon_monte_carlo_dopri5_stats.csv is the statistics file `gimbalgen sweep
    // scenarios/balloon_step_monte_carlo.json` wrote when the sweep ran its scenario's
    // Dormand–Prince at rtol 1e-11 (10.5 s of CPU on one loaded thread); now with rk4_aligned
    // (about 0.7 s) every statistic is within 3e-6 of its column (1e-5 asked).
    let (table, done, elapsed) = monte_carlo_table(1000, None);
    println!(
        "RAYON_NUM_THREADS={}: 1000 runs in {elapsed:.2?}",
        std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "(all cores)".into())
    );
    assert_eq!((table.failures(), done), (0, 1000));
    let ours: Vec<Stats> = table.statistics().iter().map(Stats::of).collect();
    let theirs = Stats::read_csv(include_str!(
        "fixtures/balloon_monte_carlo_dopri5_stats.csv"
    ));
    assert_same_statistics(&ours, &theirs, 1e-5);
}

#[test]
fn at_the_texts_ten_samples_per_second_the_sampled_rate_loop_is_unstable() {
    // The rate loop K_R (ω_c − ω) on the instrument inertia, held over T, has the discrete
    // pole 1 − K_R T / I_P = 1 − W2 T (W2 = WC²/W1 = 28.3 rad/s for 65°): stable for
    // T < 2/W2 = 0.071 s. The listing's DELT = 0.05 s gives −0.42; the text's 10 samples/s
    // give −1.83, and the loop rings up until the torques sit at TQMAX.
    let d = Program::new(Namelist::default()).unwrap();
    let w2 = d.design().kr[0] / 79.0;
    assert!(
        (2.0 / w2 - 0.0706).abs() < 1e-3,
        "stability bound {} s",
        2.0 / w2
    );
    let mut scenario = load("balloon_step.json");
    let fast = run(&scenario, PlantKind::Linear);
    scenario.sample_time = 0.1;
    let slow = run(&scenario, PlantKind::Linear);
    for (f, s) in fast.summary.limits.iter().zip(&slow.summary.limits) {
        println!(
            "{}: at the torque limit {:.2} s of 15 at 20 samples/s, {:.2} s at 10 samples/s",
            f.name, f.time_at_limit, s.time_at_limit
        );
        assert!(f.time_at_limit < 1.0 && s.time_at_limit > 7.5, "{}", f.name);
    }
    let peak = |r: &ScenarioRun| {
        let v = r.run.trajectory.column("omega_P1").unwrap();
        v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    };
    println!(
        "omega_P1 peak {:.2e} vs {:.2e} rad/s",
        peak(&fast),
        peak(&slow)
    );
    assert!(peak(&slow) > 3.0 * peak(&fast));
}
