//! A sweep of plant parameters on the sample-aligned RK4 runs its runs in lockstep lanes of
//! the compiled balloon model (`rhs_lanes`): each row equals the run alone
//! ([`Prepared::run`], the scalar path) to 1e-12 of each value, with the statistics' counts
//! and extreme runs exactly; shards of it merge to the whole byte for byte (the groups of
//! lanes differ by shard); and a draw whose plant does not bind fails alone with the error it
//! gets alone while the runs beside it in its group succeed.

use gimbalgen_runtime::LANES;
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::scenario::{IntegratorSpec, PlantKind, Prepared, Scenario};
use gimbalgen_sim::sweep::{
    Plan, Shard, Statistics, SweepRow, SweepSpec, collect_sweep, merge, row_of,
};
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn factory() -> GeneratedPlants {
    GeneratedPlants(&gimbalgen_models::balloon_pointing::Family)
}

/// The sweep (the shipped Monte Carlo file, or `json` over its scenario) and its scenario.
fn sweep(json: Option<&str>) -> (SweepSpec, Scenario) {
    let dir = scenarios();
    let spec = match json {
        Some(json) => serde_json::from_str(json).unwrap(),
        None => SweepSpec::load(&dir.join("balloon_step_monte_carlo.json")).unwrap(),
    };
    let mut scenario = Scenario::load(&dir.join(&spec.scenario)).unwrap();
    spec.apply_to(&mut scenario);
    (spec, scenario)
}

/// The rows of `plan`'s runs in `shard`, each run alone through [`Prepared::run`].
fn alone(prepared: &Prepared<'_>, plan: &Plan, shard: Shard) -> Vec<SweepRow> {
    let metrics = prepared.metric_names();
    (0..plan.len())
        .filter(|&r| shard.contains(r))
        .map(|r| {
            let values = plan.run(r);
            let setup = plan.setup(prepared, &values).unwrap();
            let result = setup.prepared().run(Some(&setup.params), None);
            row_of(&metrics, r, values, result.as_ref())
        })
        .collect()
}

/// Whether `a` and `b` agree to 1e-12 of the larger (both NaN, or equal, included).
fn close(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// Asserts the lockstep rows `got` are the rows `want` of the runs alone; returns how many of
/// the values are equal bit for bit, and how many there are.
fn assert_rows(got: &[SweepRow], want: &[SweepRow]) -> (usize, usize) {
    assert_eq!(got.len(), want.len());
    let (mut same, mut all) = (0, 0);
    for (g, w) in got.iter().zip(want) {
        assert_eq!((g.run, &g.params, &g.error), (w.run, &w.params, &w.error));
        assert_eq!(g.metrics.len(), w.metrics.len());
        for (k, (a, b)) in g.metrics.iter().zip(&w.metrics).enumerate() {
            assert!(
                close(*a, *b),
                "run {} column {k}: {a} in lockstep, {b} alone",
                g.run
            );
            same += usize::from(a.to_bits() == b.to_bits());
            all += 1;
        }
    }
    (same, all)
}

#[test]
fn the_monte_carlo_rows_in_lockstep_are_the_runs_alone_with_the_same_statistics() {
    let f = factory();
    let (spec, scenario) = sweep(None);
    let prepared = Prepared::new(&scenario, &scenarios(), &f, spec.plant).unwrap();
    let plan = spec.plan(&prepared).unwrap();
    // the lanes apply: otherwise this would compare the scalar path with itself
    assert!(prepared.runs_in_lockstep() && !plan.varies_scenario());
    let nominal = prepared.nominal_params();
    assert!(f.nonlinear_lanes([nominal; LANES]).is_some());
    // 25 runs: six groups of four and a short one
    let shard = Shard {
        index: 1,
        count: 40,
    };
    let table = collect_sweep(&prepared, &plan, shard, &|| {}).unwrap();
    let want = alone(&prepared, &plan, shard);
    assert_eq!(want.len() % LANES, 1);
    let (same, all) = assert_rows(&table.rows, &want);
    eprintln!("{same} of {all} values equal bit for bit");
    let stats = |rows: &[SweepRow]| {
        let mut s = Statistics::new(&table.params, &table.metrics);
        rows.iter().for_each(|r| s.add(r));
        s.columns()
    };
    for (g, w) in stats(&table.rows).iter().zip(stats(&want)) {
        assert_eq!(
            (&g.name, g.count, g.min_run, g.max_run),
            (&w.name, w.count, w.min_run, w.max_run)
        );
        for (a, b) in [
            (g.mean, w.mean),
            (g.std_dev, w.std_dev),
            (g.median, w.median),
        ] {
            assert!(close(a.unwrap(), b.unwrap()), "{}: {a:?} and {b:?}", g.name);
        }
    }
    assert_eq!(table.failures(), 0);
}

#[test]
fn shards_of_a_lockstep_sweep_merge_to_the_whole_byte_for_byte() {
    let f = factory();
    let (spec, scenario) = sweep(Some(
        r#"{ "scenario": "balloon_step.json", "plant": "nonlinear",
             "integrator": { "method": "rk4_aligned", "steps_per_sample": 1 },
             "monte_carlo": { "runs": 10, "seed": 7,
                              "parameters": { "IP11": { "relative_uniform": 0.2 },
                                              "LC": { "relative_uniform": 0.2 } } } }"#,
    ));
    let prepared = Prepared::new(&scenario, &scenarios(), &f, spec.plant).unwrap();
    let plan = spec.plan(&prepared).unwrap();
    let csv = |table: &gimbalgen_sim::sweep::SweepTable| {
        let mut bytes = Vec::new();
        table.write_csv(&mut bytes).unwrap();
        bytes
    };
    let whole = collect_sweep(&prepared, &plan, Shard::ALL, &|| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("gimbalgen-sweep-lockstep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // shards of 4, 3 and 3 runs: the lanes group other runs than the whole sweep's
    let files: Vec<PathBuf> = (1..=3)
        .map(|index| {
            let shard = collect_sweep(&prepared, &plan, Shard { index, count: 3 }, &|| {}).unwrap();
            let path = dir.join(format!("shard{index}.csv"));
            std::fs::write(&path, csv(&shard)).unwrap();
            path
        })
        .collect();
    let merged = merge(&files).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        String::from_utf8(csv(&merged)),
        String::from_utf8(csv(&whole))
    );
    assert_rows(&whole.rows, &alone(&prepared, &plan, Shard::ALL));
}

#[test]
fn a_draw_whose_plant_does_not_bind_fails_alone_beside_runs_that_succeed() {
    let f = factory();
    let ip11 = f.param_names().iter().position(|p| *p == "IP11").unwrap();
    let nominal = f.default_params()[ip11];
    let (spec, scenario) = sweep(Some(&format!(
        r#"{{ "scenario": "balloon_step.json", "plant": "nonlinear",
              "integrator": {{ "method": "rk4_aligned", "steps_per_sample": 1 }},
              "grid": {{ "IP11": [{}, {}, {}] }} }}"#,
        nominal,
        -nominal,
        1.1 * nominal
    )));
    let prepared = Prepared::new(&scenario, &scenarios(), &f, spec.plant).unwrap();
    let plan = spec.plan(&prepared).unwrap();
    let table = collect_sweep(&prepared, &plan, Shard::ALL, &|| {}).unwrap();
    let want = alone(&prepared, &plan, Shard::ALL);
    assert_rows(&table.rows, &want);
    let errors: Vec<bool> = table.rows.iter().map(|r| r.error.is_some()).collect();
    assert_eq!(errors, [false, true, false]);
    let error = table.rows[1].error.as_deref().unwrap();
    assert!(error.contains("IP11"), "{error}");
    assert!(table.rows[1].metrics.iter().all(|v| v.is_nan()));
    // the two that run differ: the failed lane did not stand in for either
    assert_ne!(table.rows[0].metrics, table.rows[2].metrics);
}

#[test]
fn lockstep_applies_only_to_the_aligned_rk4_on_the_nonlinear_plant_without_a_wall_clock_budget() {
    let f = factory();
    let (spec, scenario) = sweep(None);
    let lockstep = |scenario: &Scenario, kind| {
        Prepared::new(scenario, &scenarios(), &f, kind)
            .unwrap()
            .runs_in_lockstep()
    };
    assert!(lockstep(&scenario, spec.plant));
    assert!(!lockstep(&scenario, Some(PlantKind::Linear)));
    let mut timed = scenario.clone();
    timed.max_wall_s = Some(60.0);
    assert!(!lockstep(&timed, spec.plant));
    // the scenario's own integrator (Dormand–Prince) adapts its steps run by run
    let (_, own) = sweep(Some(
        r#"{ "scenario": "balloon_step.json", "plant": "nonlinear",
             "monte_carlo": { "runs": 2, "seed": 1, "parameters": { "LC": { "relative_uniform": 0.1 } } } }"#,
    ));
    assert!(!matches!(own.integrator, IntegratorSpec::Rk4Aligned { .. }));
    assert!(!lockstep(&own, spec.plant));
}
