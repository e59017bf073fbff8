//! Sweeps over scenario fields by path (the controller's crossover, the sample time, an initial
//! state) on the compiled balloon model: each row equals a run of the scenario edited by hand;
//! plant parameters by bare name and as `params.NAME` are the same variable; a path that does
//! not exist, leads to no number, or gets a value its field does not take is an error naming
//! the sweep file's field and the valid paths near it; shards of a sweep over paths merge.

use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::scenario::{Prepared, Scenario};
use gimbalgen_sim::sweep::{Shard, SweepSpec, collect_sweep, merge};
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn factory() -> impl PlantFactory {
    GeneratedPlants(&gimbalgen_models::balloon_pointing::Family)
}

/// The shipped balloon step, shortened to 2 s, with `edit` applied to its text.
fn balloon_step(edit: &dyn Fn(String) -> String) -> Scenario {
    let path = scenarios().join("balloon_step.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = edit(text.replace("\"duration\": 15.0", "\"duration\": 2.0"));
    Scenario::from_json(&text, &path).unwrap()
}

fn sweep(json: &str) -> SweepSpec {
    serde_json::from_str(json).unwrap()
}

fn plan_error(json: &str) -> String {
    let f = factory();
    let s = balloon_step(&|t| t);
    let prepared = Prepared::new(&s, &scenarios(), &f, None).unwrap();
    sweep(json).plan(&prepared).unwrap_err().to_string()
}

#[test]
fn each_row_of_a_grid_over_scenario_fields_is_the_run_of_the_scenario_edited_by_hand() {
    let f = factory();
    let s = balloon_step(&|t| t);
    let prepared = Prepared::new(&s, &scenarios(), &f, None).unwrap();
    let spec = sweep(
        r#"{ "scenario": "balloon_step.json",
             "grid": { "controller.pointing_law.crossover": [3.0, 6.28],
                       "sample_time": [0.05, 0.1],
                       "initial_state.theta_P2": [0.0, 0.001] } }"#,
    );
    let plan = spec.plan(&prepared).unwrap();
    assert_eq!(
        plan.names,
        [
            "controller.pointing_law.crossover",
            "initial_state.theta_P2",
            "sample_time"
        ]
    );
    let table = collect_sweep(&prepared, &plan, Shard::ALL, &|| {}).unwrap();
    assert_eq!(table.rows.len(), 8);
    for row in &table.rows {
        assert!(row.error.is_none(), "{:?}", row.error);
        let [wc, theta, ts] = row.params[..] else {
            panic!("{:?}", row.params)
        };
        let by_hand = balloon_step(&|t| {
            t.replace("\"crossover\": 6.28", &format!("\"crossover\": {wc:?}"))
                .replace("\"sample_time\": 0.05", &format!("\"sample_time\": {ts:?}"))
                .replace(
                    "\"duration\"",
                    &format!("\"initial_state\": {{ \"theta_P2\": {theta:?} }}, \"duration\""),
                )
        });
        let p = Prepared::new(&by_hand, &scenarios(), &f, None).unwrap();
        let run = p.run(None, None).unwrap();
        let expected: Vec<f64> = run.summary.metrics().into_iter().map(|(_, v)| v).collect();
        assert_eq!(row.metrics.len(), expected.len());
        for (a, b) in row.metrics.iter().zip(&expected) {
            assert!(
                a == b || (a.is_nan() && b.is_nan()),
                "run {}: {a} != {b}",
                row.run
            );
        }
    }
    // The crossover changes the response: the rows are not all one run.
    assert_ne!(table.rows[0].metrics, table.rows[7].metrics);
    // Shards of it merge back to the whole, the path columns kept apart from the metrics.
    let dir = std::env::temp_dir().join(format!("gimbalgen-sweep-fields-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files: Vec<PathBuf> = (1..=3)
        .map(|index| {
            let shard = collect_sweep(&prepared, &plan, Shard { index, count: 3 }, &|| {}).unwrap();
            let path = dir.join(format!("shard{index}.csv"));
            shard
                .write_csv(std::fs::File::create(&path).unwrap())
                .unwrap();
            path
        })
        .collect();
    let merged = merge(&files).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(merged.params, table.params);
    assert_eq!(merged.metrics, table.metrics);
    assert_eq!(format!("{:?}", merged.rows), format!("{:?}", table.rows));
}

#[test]
fn a_plant_parameter_by_name_and_as_params_name_is_one_variable() {
    let f = factory();
    let s = balloon_step(&|t| t);
    let prepared = Prepared::new(&s, &scenarios(), &f, None).unwrap();
    let rows = |key: &str| {
        let spec = sweep(&format!(
            r#"{{ "scenario": "balloon_step.json", "monte_carlo": {{ "runs": 3, "seed": 5,
                 "parameters": {{ "{key}": {{ "relative_uniform": 0.1 }} }} }} }}"#
        ));
        let plan = spec.plan(&prepared).unwrap();
        collect_sweep(&prepared, &plan, Shard::ALL, &|| {})
            .unwrap()
            .rows
    };
    let bare = rows("IP11");
    let prefixed = rows("params.IP11");
    for (a, b) in bare.iter().zip(&prefixed) {
        assert_eq!(a.params, b.params);
        assert!(a.params[0] != 79.5 && (a.params[0] / 79.5 - 1.0).abs() <= 0.1);
        assert_eq!(format!("{:?}", a.metrics), format!("{:?}", b.metrics));
    }
}

#[test]
fn a_misspelt_path_names_the_sweep_field_and_the_paths_near_it() {
    let e = plan_error(
        r#"{ "scenario": "s.json", "grid": { "controller.pointing_law.crossver": [1.0] } }"#,
    );
    assert!(e.contains("`grid.controller.pointing_law.crossver`"), "{e}");
    assert!(
        e.contains("did you mean `controller.pointing_law.crossover`?"),
        "{e}"
    );
    assert!(
        e.contains("the numbers under `controller.pointing_law` are:")
            && e.contains("controller.pointing_law.torque_limit"),
        "{e}"
    );
    let e = plan_error(r#"{ "scenario": "s.json", "grid": { "IP1": [1.0] } }"#);
    assert!(
        e.contains("IP11") && e.contains("plant parameters are"),
        "{e}"
    );
    let e = plan_error(r#"{ "scenario": "s.json", "grid": { "params.XX": [1.0] } }"#);
    assert!(
        e.contains("`grid.params.XX`") && e.contains("no parameter `XX`"),
        "{e}"
    );
}

#[test]
fn a_path_to_no_number_or_a_value_its_field_does_not_take_is_an_error() {
    let e = plan_error(
        r#"{ "scenario": "s.json", "grid": { "controller.pointing_law.torques[0]": [1.0] } }"#,
    );
    assert!(
        e.contains("is a string in the scenario, not a number"),
        "{e}"
    );
    let e = plan_error(r#"{ "scenario": "s.json", "grid": { "controller.pointing_law": [1.0] } }"#);
    assert!(
        e.contains("an object") && e.contains("controller.pointing_law.crossover"),
        "{e}"
    );
    let e = plan_error(r#"{ "scenario": "s.json", "grid": { "max_steps": [100.5] } }"#);
    assert!(
        e.contains("`grid.max_steps[0]`") && e.contains("does not take"),
        "{e}"
    );
    let e = plan_error(r#"{ "scenario": "s.json", "grid": { "sample_time": [0.05, -1.0] } }"#);
    assert!(e.contains("`grid.sample_time[1]`"), "{e}");
    let e = plan_error(
        r#"{ "scenario": "s.json", "monte_carlo": { "runs": 2, "seed": 1,
             "parameters": { "initial_state.theta_P2": { "relative_normal": 0.1 } } } }"#,
    );
    assert!(e.contains("needs a nominal value"), "{e}");
    let e =
        plan_error(r#"{ "scenario": "s.json", "grid": { "initial_state.no_such_state": [1.0] } }"#);
    assert!(e.contains("no_such_state"), "{e}");
}
