//! Scenarios on models with hybrid elements: `scenarios/micom_base_motion_stick_slip.json`
//! (exact stick–slip bearings, run by `StickSlip` inside `Prepared`) runs on RODAS and on
//! Dormand–Prince without chattering, the two agree on the line of sight, and it agrees with
//! the smoothed-friction scenario `micom_base_motion.json`; a scenario on a hand-written
//! model with an impact end stop (run by `EndStops`) reports the closed-form time at the stop.

use gimbalgen_runtime::{LinearPlant, LinearPlantError, Model};
use gimbalgen_sim::plant_factory::{GeneratedPlants, PlantFactory};
use gimbalgen_sim::scenario::{IntegratorSpec, Prepared, Scenario, ScenarioRun};
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// The first `duration` seconds of scenario `file` on `factory`, with `integrator` if given.
fn run(
    file: &str,
    factory: &GeneratedPlants,
    duration: f64,
    integrator: Option<IntegratorSpec>,
) -> ScenarioRun {
    let dir = scenarios();
    let mut scenario = Scenario::load(&dir.join(file)).unwrap();
    scenario.duration = duration;
    if let Some(i) = integrator {
        scenario.integrator = i;
    }
    Prepared::new(&scenario, &dir, factory, None)
        .unwrap()
        .run(None, None)
        .unwrap()
}

fn los(run: &ScenarioRun) -> Vec<f64> {
    run.run.trajectory.column("los_elevation").unwrap()
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

const DURATION: f64 = 0.5;

#[test]
fn the_stick_slip_base_motion_scenario_runs_on_rodas_and_dormand_prince_alike_without_chattering() {
    let factory = GeneratedPlants(&gimbalgen_models::micom_mirror_stick_slip::Family);
    let file = "micom_base_motion_stick_slip.json";
    let rodas = run(file, &factory, DURATION, None);
    let dp = run(
        file,
        &factory,
        DURATION,
        Some(IntegratorSpec::Dopri5 {
            rtol: 1e-6,
            atol: 1e-9,
            max_step: None,
        }),
    );
    let (a, b) = (los(&rodas), los(&dp));
    assert_eq!(a.len(), b.len());
    let diff = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let samples = (DURATION / rodas.run.sample_time).round() as usize;
    println!(
        "{samples} samples: RODAS {} step attempts, Dormand–Prince {}; peak LOS error {:.4e} rad, \
         largest difference {diff:.3e} rad",
        rodas.run.step_attempts,
        dp.run.step_attempts,
        peak(&a)
    );
    // each sample interval is one integration (measured: RODAS 2,743 step attempts,
    // Dormand–Prince 2,242 for 1,000 samples): a few steps per interval and around the
    // bearings' events; a chattering bearing would take hundreds per switch
    for (name, r) in [("RODAS", &rodas), ("Dormand–Prince", &dp)] {
        assert!(
            r.run.step_attempts < 4 * samples,
            "{name}: {} step attempts for {samples} samples",
            r.run.step_attempts
        );
    }
    assert!(peak(&a) > 0.0);
    // measured 4.0e-9 rad of a 2.5e-3 rad peak
    assert!(diff < 1e-5 * peak(&a), "{diff} vs peak {}", peak(&a));
}

#[test]
fn exact_stick_slip_and_smoothed_friction_scenarios_agree_on_the_peak_line_of_sight_error() {
    let exact = run(
        "micom_base_motion_stick_slip.json",
        &GeneratedPlants(&gimbalgen_models::micom_mirror_stick_slip::Family),
        DURATION,
        None,
    );
    let smooth = run(
        "micom_base_motion.json",
        &GeneratedPlants(&gimbalgen_models::micom_mirror::Family),
        DURATION,
        None,
    );
    let (e, s) = (peak(&los(&exact)), peak(&los(&smooth)));
    println!("peak LOS error: exact stick–slip {e:.6e} rad, tanh (ε = 1e-5) {s:.6e} rad");
    // tanh creeps at about ε atanh(load/C) where exact friction sticks: O(ε) apart (measured
    // 3e-9 rad of 2.5e-3)
    assert!((e - s).abs() < 1e-4 * s, "exact {e:e}, tanh {s:e}");
}

/// A unit inertia `θ̈ = T + h` with an impact end stop at `θ = 0` (upper 1, no restitution):
/// the inputs and outputs of a spec's `end_stop` element, `h` its holding torque
/// `theta_stop_torque`.
struct Slider;

impl Model for Slider {
    fn name(&self) -> &str {
        "slider"
    }
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        3
    }
    fn state_name(&self, i: usize) -> &str {
        ["theta", "theta_dot"][i]
    }
    fn input_name(&self, i: usize) -> &str {
        ["T", "theta_stop_torque"][i]
    }
    fn output_name(&self, i: usize) -> &str {
        ["theta_stop_lower", "theta_stop_upper", "theta_restitution"][i]
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.5, 0.0]
    }
    fn rhs(&self, _: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = u[0] + u[1];
    }
    fn outputs(&self, _: f64, _: &[f64], _: &[f64], y: &mut [f64]) {
        y.copy_from_slice(&[0.0, 1.0, 0.0]);
    }
    fn energy(&self, _: f64, x: &[f64], _: &[f64]) -> f64 {
        0.5 * x[1] * x[1]
    }
}

struct SliderFactory;

impl PlantFactory for SliderFactory {
    fn model_name(&self) -> &str {
        "slider"
    }
    fn param_names(&self) -> &[&str] {
        &[]
    }
    fn default_params(&self) -> Vec<f64> {
        Vec::new()
    }
    fn nonlinear(&self, _: &[f64]) -> Result<Box<dyn Model + Send>, LinearPlantError> {
        Ok(Box::new(Slider))
    }
    fn linear(
        &self,
        _: &[f64],
        x0: &[f64],
        u0: &[f64],
        scheduled: &[usize],
    ) -> Result<LinearPlant, LinearPlantError> {
        LinearPlant::linearize(&Slider, x0, u0, scheduled)
    }
}

const SLIDER: &str = r#"{
  "name": "slider_drop",
  "model": "slider",
  "duration": 2.0,
  "sample_time": 0.01,
  "integrator": { "method": "dopri5", "rtol": 1e-10, "atol": 1e-12 },
  "inputs": { "T": -1.0 },
  "summary": { "signals": [{ "signal": "theta_at_stop" }] }
}"#;

#[test]
fn a_scenario_with_an_impact_end_stop_reports_the_closed_form_time_at_the_stop() {
    // θ = 0.5 − t²/2 reaches the stop at t = 1 s and, without restitution, rests there
    let scenario = Scenario::from_json(SLIDER, Path::new("slider.json")).unwrap();
    let prepared = Prepared::new(&scenario, Path::new("."), &SliderFactory, None).unwrap();
    let run = prepared.run(None, None).unwrap();
    let stops = &run.summary.stops;
    assert_eq!(stops.len(), 1);
    assert_eq!(stops[0].coordinate, "theta");
    assert!((stops[0].lower - 1.0).abs() < 1e-9, "{stops:?}");
    assert_eq!(stops[0].upper, 0.0);
    let metrics = run.summary.metrics();
    let names: Vec<&str> = metrics.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, prepared.metric_names());
    assert_eq!(names.last(), Some(&"theta.time_at_stops"));
    assert!(
        run.summary
            .to_string()
            .contains("theta            at its end stops for 1.000 s")
    );
    let traj = &run.run.trajectory;
    assert_eq!(traj.column("theta_at_stop").unwrap().last(), Some(&-1.0));
    assert_eq!(traj.final_state().unwrap()[0], 0.0);
}

#[test]
fn a_hybrid_plant_refuses_to_run_linearized_naming_the_field() {
    let mut scenario = Scenario::from_json(SLIDER, Path::new("slider.json")).unwrap();
    scenario.plant.kind = gimbalgen_sim::scenario::PlantKind::Linear;
    let err = Prepared::new(&scenario, Path::new("."), &SliderFactory, None)
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("plant.kind") && err.contains("impact end stops on `theta`"),
        "{err}"
    );
}

#[test]
fn a_stop_condition_on_a_hybrid_plant_is_located_beside_its_events() {
    // θ = 0.5 − t²/2 falls below 0.25 at t = √0.5 s, before the stop is reached
    let text = SLIDER.replace(r#""summary""#, r#""stop_when": "theta < 0.25", "summary""#);
    let scenario = Scenario::from_json(&text, Path::new("slider.json")).unwrap();
    let prepared = Prepared::new(&scenario, Path::new("."), &SliderFactory, None).unwrap();
    let run = prepared.run(None, None).unwrap();
    let t = run.run.stopped_at.unwrap();
    assert!((t - 0.5f64.sqrt()).abs() < 1e-9, "{t}");
    assert_eq!(run.summary.stops[0].lower, 0.0);
}
