//! Scenario files and sweeps on a hand-written plant (a torsion-spring rotor with a PID loop):
//! a scenario runs and summarizes, errors name the field and what the model has, the linear
//! plant of a linear model is the model, grids and Monte Carlo plans are what the file says and
//! do not depend on sharding, and merged shards are the whole sweep.

use gimbalgen_runtime::Model;
use gimbalgen_runtime::{LinearPlant, LinearPlantError};
use gimbalgen_sim::plant_factory::PlantFactory;
use gimbalgen_sim::scenario::{PlantKind, Prepared, Scenario};
use gimbalgen_sim::sweep::{Shard, SweepSpec, collect_sweep, merge};
use std::path::Path;

/// `J θ̈ = T − k θ + d`: states `[theta, omega]`, inputs `[T, d]`, output `angle`, parameters
/// `[J, k]`.
struct Rotor {
    j: f64,
    k: f64,
}

impl Model for Rotor {
    fn name(&self) -> &str {
        "rotor"
    }
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> &str {
        ["theta", "omega"][i]
    }
    fn input_name(&self, i: usize) -> &str {
        ["T", "d"][i]
    }
    fn output_name(&self, _: usize) -> &str {
        "angle"
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = (u[0] - self.k * x[0] + u[1]) / self.j;
    }
    fn outputs(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = x[0];
    }
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * self.j * x[1] * x[1] + 0.5 * self.k * x[0] * x[0]
    }
    fn jacobians(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        a.copy_from_slice(&[0.0, 1.0, -self.k / self.j, 0.0]);
        b.copy_from_slice(&[0.0, 0.0, 1.0 / self.j, 1.0 / self.j]);
        true
    }
    fn output_jacobians(&self, _: f64, _: &[f64], _: &[f64], c: &mut [f64], d: &mut [f64]) -> bool {
        c.copy_from_slice(&[1.0, 0.0]);
        d.fill(0.0);
        true
    }
}

/// Fails with [`LinearPlantError::Size`] unless there is one value per parameter.
fn check_param_count(params: &[f64], expected: usize) -> Result<(), LinearPlantError> {
    if params.len() == expected {
        Ok(())
    } else {
        Err(LinearPlantError::Size {
            what: "parameters",
            expected,
            got: params.len(),
        })
    }
}

struct RotorFactory;

impl PlantFactory for RotorFactory {
    fn model_name(&self) -> &str {
        "rotor"
    }
    fn param_names(&self) -> &[&str] {
        &["J", "k"]
    }
    fn default_params(&self) -> Vec<f64> {
        vec![2.0, 1.0]
    }
    fn nonlinear(&self, p: &[f64]) -> Result<Box<dyn Model + Send>, LinearPlantError> {
        check_param_count(p, 2)?;
        Ok(Box::new(Rotor { j: p[0], k: p[1] }))
    }
    fn linear(
        &self,
        p: &[f64],
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<LinearPlant, LinearPlantError> {
        check_param_count(p, 2)?;
        let model = Rotor { j: p[0], k: p[1] };
        LinearPlant::linearize(&model, x0, u0, scheduled)
    }
}

const SCENARIO: &str = r#"{
  "name": "rotor_step",
  "model": "rotor",
  "parameters": { "k": 1.5 },
  "duration": 6.0,
  "sample_time": 0.01,
  "inputs": { "d": { "step": { "at": 3.0, "after": -0.2 } } },
  "controller": {
    "pid": [{ "input": "T", "measured": "angle", "rate": "omega",
              "command": { "step": { "at": 0.0, "after": 0.1 } },
              "kp": 40.0, "ki": 20.0, "kd": 12.0,
              "integral_limit": 0.05, "output_limit": 3.0 }]
  },
  "summary": { "signals": [{ "signal": "angle", "target": 0.1 }] },
  "plots": [{ "file": "rotor.png", "panels": [["angle"], ["T", "d"]] }]
}"#;

fn scenario(text: &str) -> Scenario {
    Scenario::from_json(text, Path::new("rotor.json")).unwrap()
}

#[test]
fn a_scenario_runs_its_pid_loop_and_summarizes_the_step() {
    let s = scenario(SCENARIO);
    let f = RotorFactory;
    let prepared = Prepared::new(&s, Path::new("."), &f, None).unwrap();
    assert_eq!(prepared.nominal_params(), &[2.0, 1.5]);
    let result = prepared.run(None, None).unwrap();
    let traj = &result.run.trajectory;
    assert_eq!(traj.len(), 601);
    let angle = &result.summary.signals[0];
    // The loop settles on the command, and the integrator removes the disturbance's offset.
    assert!((angle.final_value - 0.1).abs() < 1e-3, "{angle:?}");
    assert!(angle.settling_time.is_some());
    // The torque was at its 3 N·m limit at the step.
    assert_eq!(result.summary.limits[0].name, "T");
    assert!(result.summary.limits[0].time_at_limit > 0.0);
    let d = traj.column("d").unwrap();
    assert_eq!((d[299], d[300]), (0.0, -0.2));
    assert_eq!(
        prepared.metric_names().len(),
        result.summary.metrics().len()
    );
}

#[test]
fn the_linear_plant_of_a_linear_model_runs_the_same_trajectory() {
    let s = scenario(SCENARIO);
    let f = RotorFactory;
    let run = |kind| {
        let p = Prepared::new(&s, Path::new("."), &f, Some(kind)).unwrap();
        p.run(None, None).unwrap().run.trajectory
    };
    let (a, b) = (run(PlantKind::Nonlinear), run(PlantKind::Linear));
    assert_eq!(b.model, "rotor_linear");
    for (xa, xb) in a.x.iter().zip(&b.x) {
        assert!((xa[0] - xb[0]).abs() < 1e-12);
    }
}

#[test]
fn scenario_errors_name_the_field_and_what_the_model_has() {
    let f = RotorFactory;
    let prepare = |text: &str| {
        let s = Scenario::from_json(text, Path::new("rotor.json")).map_err(|e| e.to_string())?;
        Prepared::new(&s, Path::new("."), &f, None)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let e = prepare(&SCENARIO.replace("\"measured\": \"angle\"", "\"measured\": \"angel\""))
        .unwrap_err();
    assert!(
        e.contains("controller.pid[0].measured")
            && e.contains("angle")
            && e.contains("theta, omega"),
        "{e}"
    );
    let e = prepare(&SCENARIO.replace("\"k\": 1.5", "\"c\": 1.5")).unwrap_err();
    assert!(e.contains("parameters.c") && e.contains("J, k"), "{e}");
    let e = prepare(&SCENARIO.replace("\"d\": { \"step\"", "\"T\": { \"step\"")).unwrap_err();
    assert!(
        e.contains("inputs.T") && e.contains("the controller drives this input"),
        "{e}"
    );
    let e = prepare(&SCENARIO.replace("\"duration\"", "\"duraton\"")).unwrap_err();
    assert!(e.starts_with("rotor.json:") && e.contains("duraton"), "{e}");
    let e = prepare(&SCENARIO.replace("\"sample_time\": 0.01", "\"sample_time\": -1")).unwrap_err();
    assert!(e.contains("sample_time"), "{e}");
    let e =
        prepare(&SCENARIO.replace("\"model\": \"rotor\"", "\"model\": \"gimbal\"")).unwrap_err();
    assert!(e.contains("`gimbal`") && e.contains("`rotor`"), "{e}");
}

#[test]
fn a_stop_when_condition_ends_the_run_at_the_instant_it_becomes_true() {
    let f = RotorFactory;
    let full = Prepared::new(&scenario(SCENARIO), Path::new("."), &f, None).unwrap();
    let full = full.run(None, None).unwrap().run;
    assert_eq!(full.stopped_at, None);
    let with_stop = SCENARIO.replace(
        "\"summary\"",
        "\"stop_when\": \"angle > 0.05\",\n  \"summary\"",
    );
    let stopped = Prepared::new(&scenario(&with_stop), Path::new("."), &f, None).unwrap();
    let run = stopped.run(None, None).unwrap().run;
    let t_stop = run
        .stopped_at
        .expect("the angle passes 0.05 on its way to 0.1");
    // the crossing lies between the full run's last sample below 0.05 and its first above
    let angle = full.trajectory.column("angle").unwrap();
    let first_above = angle.iter().position(|a| *a > 0.05).unwrap();
    assert!(
        t_stop > full.trajectory.t[first_above - 1] && t_stop <= full.trajectory.t[first_above]
    );
    let traj = &run.trajectory;
    assert_eq!(traj.final_time(), Some(t_stop));
    assert_eq!(traj.len(), first_above + 1);
    let last = traj.column("angle").unwrap()[traj.len() - 1];
    assert!((last - 0.05).abs() < 1e-9, "angle {last} at the stop");
}

#[test]
fn a_stop_when_signal_that_is_not_a_state_or_output_is_rejected_with_the_field_and_a_suggestion() {
    let f = RotorFactory;
    let prepare = |condition: &str| {
        let text = SCENARIO.replace(
            "\"summary\"",
            &format!("\"stop_when\": \"{condition}\",\n  \"summary\""),
        );
        Prepared::new(&scenario(&text), Path::new("."), &f, None)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let e = prepare("angel > 0.05");
    assert!(
        e.contains("stop_when") && e.contains("did you mean `angle`") && e.contains("theta, omega"),
        "{e}"
    );
    let e = prepare("angle 0.05");
    assert!(
        e.contains("stop_when") && e.contains("theta_P > 0.1"),
        "{e}"
    );
    let e = prepare("angle > lots");
    assert!(e.contains("stop_when"), "{e}");
}

const SWEEP: &str = r#"{
  "scenario": "rotor.json",
  "monte_carlo": { "runs": 12, "seed": 7,
                   "parameters": { "J": { "relative_uniform": 0.1 }, "k": { "uniform": { "low": 1.0, "high": 2.0 } } } }
}"#;

#[test]
fn monte_carlo_draws_are_within_their_bounds_and_shards_merge_to_the_whole_sweep() {
    let s = scenario(SCENARIO);
    let f = RotorFactory;
    let prepared = Prepared::new(&s, Path::new("."), &f, None).unwrap();
    let spec: SweepSpec = serde_json::from_str(SWEEP).unwrap();
    let plan = spec.plan(&prepared).unwrap();
    assert_eq!(plan.names, ["J", "k"]);
    assert_eq!(plan.len(), 12);
    for run in (0..12).map(|r| plan.run(r)) {
        assert!(
            (1.8..=2.2).contains(&run[0]) && (1.0..2.0).contains(&run[1]),
            "{run:?}"
        );
    }
    assert_eq!(
        spec.plan(&prepared).unwrap(),
        plan,
        "the plan depends on the file only"
    );
    let whole = collect_sweep(&prepared, &plan, Shard::ALL, &|| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("gimbalgen-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for index in 1..=3 {
        let shard = Shard { index, count: 3 };
        let table = collect_sweep(&prepared, &plan, shard, &|| {}).unwrap();
        assert_eq!(table.rows.len(), 4);
        let path = dir.join(format!("shard{index}.csv"));
        table
            .write_csv(std::fs::File::create(&path).unwrap())
            .unwrap();
        files.push(path);
    }
    let merged = merge(&files).unwrap();
    let mut whole_csv = Vec::new();
    whole.write_csv(&mut whole_csv).unwrap();
    let mut merged_csv = Vec::new();
    merged.write_csv(&mut merged_csv).unwrap();
    assert_eq!(
        String::from_utf8(merged_csv).unwrap(),
        String::from_utf8(whole_csv).unwrap()
    );
    let e = merge(&[files[0].clone(), files[0].clone()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("run 0"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
    // Every run's J and k show in the statistics.
    let stats = whole.statistics();
    assert_eq!(stats[0].name, "J");
    assert_eq!(stats[0].count, 12);
}

#[test]
fn a_grid_runs_every_combination_in_name_order() {
    let s = scenario(SCENARIO);
    let f = RotorFactory;
    let prepared = Prepared::new(&s, Path::new("."), &f, None).unwrap();
    let spec: SweepSpec = serde_json::from_str(
        r#"{ "scenario": "x.json", "grid": { "k": [1, 2, 3], "J": [1, 4] } }"#,
    )
    .unwrap();
    let plan = spec.plan(&prepared).unwrap();
    assert_eq!(plan.names, ["J", "k"]);
    let expected: Vec<Vec<f64>> = [1.0, 4.0]
        .iter()
        .flat_map(|&j| [1.0, 2.0, 3.0].map(move |k| vec![j, k]))
        .collect();
    assert_eq!(plan.len(), 6);
    let runs: Vec<Vec<f64>> = (0..6).map(|r| plan.run(r)).collect();
    assert_eq!(runs, expected);
    let bad: SweepSpec = serde_json::from_str(r#"{ "scenario": "x.json" }"#).unwrap();
    assert!(bad.plan(&prepared).is_err());
}

#[test]
fn the_pointing_law_names_no_model_itself_a_missing_name_is_an_error_naming_the_field() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/balloon_step.json");
    let text = std::fs::read_to_string(&path).unwrap();
    Scenario::from_json(&text, &path).unwrap();
    for field in [
        "inertia",
        "coarse_elevation",
        "pointing_angles",
        "body_rates",
        "gimbal_angles",
        "torques",
    ] {
        let key = format!("\"{field}\":");
        let without: String = text
            .lines()
            .filter(|line| !line.trim_start().starts_with(&key))
            .collect::<Vec<_>>()
            .join("\n");
        assert_ne!(without.lines().count(), text.lines().count(), "{field}");
        let e = Scenario::from_json(&without, &path)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("missing field `{field}`")) && e.contains("balloon_step.json:"),
            "{e}"
        );
    }
}

#[test]
fn output_names_that_leave_the_output_folder_are_errors_naming_the_field() {
    let base = r#"{"name": "NAME", "model": "rotor", "duration": 1.0, "sample_time": 0.1,
                   "plots": [{"file": "FILE", "panels": [["theta"]]}]}"#;
    let cases = [
        ("ok", "../../x.png", "plots[0].file"),
        ("ok", "/tmp/x.png", "plots[0].file"),
        ("ok", "", "plots[0].file"),
        ("../up", "a.png", "name"),
        ("/abs", "a.png", "name"),
    ];
    for (name, file, field) in cases {
        let text = base.replace("NAME", name).replace("FILE", file);
        let e = Scenario::from_json(&text, Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("scenario field `{field}`:"))
                && e.contains("outside the output folder"),
            "{name} {file}: {e}"
        );
    }
    let inside = base
        .replace("NAME", "ok")
        .replace("FILE", "plots/angles.png");
    Scenario::from_json(&inside, Path::new("s.json")).unwrap();
}
