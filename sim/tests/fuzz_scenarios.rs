//! Fuzzes scenario and sweep files: mutants of the shipped ones (`scenarios/*.json`) go
//! through the loader and, when they load, the preparation against the shipped model they
//! name (a sweep: its plan against the balloon step scenario). Every input must give a value
//! or an error, never a panic (`gimbalgen_test_support::fuzz`; `GIMBALGEN_FUZZ_INPUTS` sets
//! the number of inputs).

use std::path::{Path, PathBuf};

use gimbalgen_sim::plant_factory::GeneratedPlants;
use gimbalgen_sim::scenario::{Prepared, Scenario};
use gimbalgen_sim::sweep::SweepSpec;
use gimbalgen_test_support::fuzz::{campaign, inputs_or};

/// The most runs a fuzzed sweep is planned with: a plan holds every run's values (bounding
/// that is the sweep's own business, not this harness's).
const MAX_PLANNED_RUNS: usize = 10_000;

fn scenario_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// The shipped scenario and sweep files.
fn corpus() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(scenario_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.display().to_string(), text)
        })
        .collect();
    out.sort();
    assert!(out.len() >= 4);
    out
}

/// Loads `text` as a scenario and prepares it on its model.
fn scenario_target(text: &str) {
    let scenario = match Scenario::from_json(text, Path::new("fuzz.json")) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let Some(family) = gimbalgen_models::find_model(&scenario.model) else {
        return;
    };
    let plants = GeneratedPlants(family);
    if let Ok(prepared) = Prepared::new(&scenario, &scenario_dir(), &plants, None) {
        prepared.metric_names();
    }
}

/// Loads `text` as a sweep and plans it on `prepared`, when it has few enough runs.
fn sweep_target(text: &str, prepared: &Prepared<'_>) {
    let Ok(sweep) = gimbalgen_spec::json_from_str::<SweepSpec>(text) else {
        return;
    };
    let runs = match (&sweep.monte_carlo, &sweep.grid) {
        (Some(mc), _) => mc.runs,
        (None, Some(grid)) => grid
            .values()
            .try_fold(1usize, |n, v| n.checked_mul(v.len()))
            .unwrap_or(usize::MAX),
        (None, None) => 0,
    };
    if runs <= MAX_PLANNED_RUNS {
        let _ = sweep.plan(prepared);
    }
}

#[test]
fn mutated_scenarios_and_sweeps_load_and_prepare_without_panic() {
    let step = Scenario::load(&scenario_dir().join("balloon_step.json")).unwrap();
    let family = gimbalgen_models::find_model(&step.model).unwrap();
    let plants = GeneratedPlants(family);
    let prepared = Prepared::new(&step, &scenario_dir(), &plants, None).unwrap();
    let inputs = inputs_or(50_000);
    let stats = campaign("scenarios and sweeps", &corpus(), inputs, &mut |text| {
        if text.contains("\"scenario\"") {
            sweep_target(text, &prepared);
        } else {
            scenario_target(text);
        }
    });
    assert_eq!(stats.inputs, inputs);
}
