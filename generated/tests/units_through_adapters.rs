//! Every path that wraps a model or builds a trajectory keeps the spec's units: the linear
//! plant, the state-feedback wrapper, the plot decimator, and a scenario's sampled loop (whose
//! controller signals get the units of what they command).

use gimbalgen_models::{balloon_pointing as bp, simple_pendulum as sp};
use gimbalgen_runtime::{
    LinearPlant, Method, Model, SimOptions, StateFeedback, Trajectory, simulate,
};
use gimbalgen_sim::output::decimate::Decimator;
use gimbalgen_sim::plant_factory::GeneratedPlants;
use gimbalgen_sim::scenario::{PlantKind, Prepared, Scenario};
use std::path::Path;

/// The units of `model` as `(states, inputs, outputs)`.
fn units(model: &dyn Model) -> [Vec<String>; 3] {
    let list = |n: usize, f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>();
    [
        list(model.n_states(), &|i| model.state_unit(i).into()),
        list(model.n_inputs(), &|i| model.input_unit(i).into()),
        list(model.n_outputs(), &|i| model.output_unit(i).into()),
    ]
}

#[test]
fn the_linear_plant_reports_the_units_of_the_model_it_linearizes() {
    let model = bp::System::default();
    let x0 = model.initial_state();
    let plant = LinearPlant::linearize(&model, &x0, &[0.0; bp::N_INPUTS], &[]).unwrap();
    assert_eq!(units(&plant), units(&model));
    // balloon_pointing.json declares them; the generated constants are the truth.
    assert_eq!(units(&plant)[1], bp::INPUT_UNITS.map(String::from).to_vec());
    assert_eq!(Trajectory::new(&plant).unit("T_A"), Some("ft lb"));
    assert_eq!(Trajectory::new(&plant).unit("theta_1"), Some("rad"));
}

#[test]
fn a_state_feedback_run_keeps_state_output_and_restored_input_units() {
    let model = sp::System::default();
    let ff = |_t: f64, u: &mut [f64]| u.fill(0.0);
    let closed = StateFeedback::new(&model, &ff, vec![-1.0, -0.5]).unwrap();
    let opts = SimOptions::new(0.0, 0.5, Method::default()).with_output_interval(0.1);
    let mut traj = simulate(&closed, &[0.1, 0.0], &|_, _, _| {}, &opts).unwrap();
    closed.restore_inputs(&mut traj);
    assert_eq!(traj.unit("theta"), Some("rad"));
    assert_eq!(traj.unit("theta_dot"), Some("rad/s"));
    assert_eq!(traj.unit("x_bob"), Some("m"));
    assert_eq!(traj.unit("tau"), Some("N m"));
}

#[test]
fn the_decimated_copy_of_a_run_keeps_its_units() {
    let model = sp::System::default();
    let mut d = Decimator::new(&model, 0.0, 1.0, 1);
    for k in 0..10 {
        d.push(f64::from(k) / 10.0, &[0.0, 0.0], &[0.0], &[0.0]);
    }
    let traj = d.finish();
    assert_eq!(traj.len(), 2, "decimated to one column");
    assert_eq!(traj.unit("x_bob"), Some("m"));
    assert_eq!(traj.unit("tau"), Some("N m"));
}

#[test]
fn a_scenario_run_carries_plant_and_controller_signal_units_on_both_plants() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let scenario = Scenario::load(&dir.join("balloon_step.json")).unwrap();
    let f = GeneratedPlants(&bp::Family);
    for kind in [PlantKind::Nonlinear, PlantKind::Linear] {
        let prepared = Prepared::new(&scenario, &dir, &f, Some(kind)).unwrap();
        let traj = prepared.run(None, None).unwrap().run.trajectory;
        for (signal, unit) in [
            ("theta_P1", "rad"),
            ("T_A", "ft lb"),
            ("theta_1", "rad"),
            ("theta_com_1", "rad"),
            ("integrator_2", "rad s"),
            ("T_P3", "ft lb"),
        ] {
            assert_eq!(traj.unit(signal), Some(unit), "{signal} on {kind:?}");
        }
        assert_eq!(traj.output_units.len(), traj.output_names.len());
    }
}
