//! Impact end stops (the `end_stop` element with a restitution, run by `EndStops`, through the
//! evaluator) against the closed form of a pendulum bouncing on a stop at the bottom of its
//! swing; the contact model's energy; and bad stick–slip and end-stop specs rejected with the
//! field path.

mod common;

use common::{evaluated, wheel};
use gimbalgen_runtime::{EventOptions, Method, Model, SimOptions, simulate_events, zero_input};
use gimbalgen_sim::hybrid::{EndStops, Stop};
use std::f64::consts::PI;

/// A point pendulum (l = 1 m, g = 9.80665 m/s²) released from `theta0` with `stop` force
/// elements on `theta`.
fn pendulum(theta0: f64, stop: &str) -> String {
    format!(
        r#"{{
  "name": "pendulum",
  "units": {{ "system": "si" }},
  "gravity": ["0", "0", "-g"],
  "bodies": [
    {{
      "name": "bob",
      "parent": "base",
      "joint": {{ "type": "revolute", "axis": "y", "coordinate": {{ "name": "theta", "initial": {theta0} }} }},
      "mass": 1.0,
      "com": ["0", "0", "-1"]
    }}
  ],
  "forces": [ {stop} ]
}}"#
    )
}

/// The complete elliptic integral of the first kind `K(k)`, by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

#[test]
fn a_pendulum_bounces_on_its_end_stop_with_the_restitution_ratio_at_closed_form_times() {
    let (theta0, e) = (1.0f64, 0.5);
    let stop = format!(
        r#"{{ "type": "end_stop", "coordinate": "theta", "limits": [0.0, 3.0], "restitution": {e} }}"#
    );
    let plant = evaluated(&pendulum(theta0, &stop));
    let omega0 = 9.80665f64.sqrt();
    // From the bottom a swing of amplitude A (sin(A/2) = k) returns after half its period,
    // 2 K(k)/ω₀; the first impact is a quarter period after the release. An impact at speed
    // 2 ω₀ k leaves at e times that: the next swing has k·e.
    let mut k = (theta0 / 2.0).sin();
    let mut t = elliptic_k(k) / omega0;
    let mut expected = Vec::new();
    for _ in 0..5 {
        expected.push((t, -2.0 * omega0 * k));
        k *= e;
        t += 2.0 * elliptic_k(k) / omega0;
    }
    for (name, method, tol) in [
        ("Dormand–Prince", Method::dopri5(1e-13, 1e-15), 1e-10),
        ("RODAS", Method::rosenbrock(1e-10, 1e-13), 1e-7),
    ] {
        let stops = EndStops::new(&plant, 1e-9).unwrap();
        let t_end = expected[4].0 + 0.01;
        let opts = SimOptions::new(0.0, t_end, method);
        let x0 = plant.initial_state();
        let run = simulate_events(
            &stops,
            &x0,
            &zero_input,
            &opts,
            &stops,
            &EventOptions::default(),
        )
        .unwrap();
        let impacts = stops.impacts();
        assert_eq!(impacts.len(), 5, "{name}: {impacts:?}");
        for (n, (impact, (t, v))) in impacts.iter().zip(&expected).enumerate() {
            assert!(
                (impact.t - t).abs() < tol,
                "{name}: impact {n} at {} s, closed form {t} s",
                impact.t
            );
            assert!(
                (impact.before - v).abs() < tol * 10.0,
                "{name}: impact {n} at {} rad/s, closed form {v}",
                impact.before
            );
            assert!(
                (impact.after / impact.before + e).abs() < 1e-10,
                "{name}: rebound {} of {}",
                impact.after,
                impact.before
            );
        }
        for pair in impacts.windows(2) {
            let ratio = pair[1].before / pair[0].before;
            assert!(
                (ratio - e).abs() < tol,
                "{name}: speed ratio {ratio} per impact, e = {e}"
            );
        }
        assert_eq!(run.fired.len(), 5, "{name}");
        // the pendulum never passes the stop
        assert!(
            run.trajectory
                .column("theta")
                .unwrap()
                .iter()
                .all(|q| *q >= -1e-12)
        );
        assert_eq!(stops.modes(), [Stop::Free]);
    }
}

#[test]
fn a_pendulum_with_no_restitution_comes_to_rest_at_its_stop_and_the_time_there_is_counted() {
    let stop = r#"{ "type": "end_stop", "coordinate": "theta", "limits": [0.0, 3.0], "restitution": 0.0 }"#;
    let plant = evaluated(&pendulum(1.0, stop));
    let stops = EndStops::new(&plant, 0.0).unwrap();
    let opts = SimOptions::new(0.0, 2.0, Method::dopri5(1e-12, 1e-14)).with_output_interval(0.01);
    let run = simulate_events(
        &stops,
        &plant.initial_state(),
        &zero_input,
        &opts,
        &stops,
        &EventOptions::default(),
    )
    .unwrap();
    let t_hit = elliptic_k((0.5f64).sin()) / 9.80665f64.sqrt();
    assert_eq!(run.fired.len(), 1);
    assert!((run.fired[0].t - t_hit).abs() < 1e-10);
    assert_eq!(stops.modes(), [Stop::Lower]);
    let at = stops.time_at_stops(2.0);
    assert!((at[0].lower - (2.0 - t_hit)).abs() < 1e-10, "{at:?}");
    assert_eq!(at[0].upper, 0.0);
    // at rest: exactly at the stop, and the at-stop output says so
    let traj = &run.trajectory;
    let last = traj.final_state().unwrap();
    assert_eq!((last[0], last[1]), (0.0, 0.0));
    assert_eq!(traj.column("theta_at_stop").unwrap().last(), Some(&-1.0));
}

#[test]
fn a_stiff_contact_stop_returns_the_pendulum_with_the_energy_it_hit_with() {
    let stop =
        r#"{ "type": "end_stop", "coordinate": "theta", "limits": [0.0, 3.0], "stiffness": 1e5 }"#;
    let plant = evaluated(&pendulum(1.0, stop));
    let opts = SimOptions::new(0.0, 1.0, Method::dopri5(1e-10, 1e-12));
    let traj =
        gimbalgen_runtime::simulate(&plant, &plant.initial_state(), &zero_input, &opts).unwrap();
    let energy = traj.energy(&plant).unwrap();
    let drift = energy
        .iter()
        .map(|e| (e - energy[0]).abs())
        .fold(0.0, f64::max);
    assert!(drift < 1e-6 * energy[0].abs(), "energy drift {drift}");
    let theta = traj.column("theta").unwrap();
    let deepest = theta.iter().copied().fold(f64::INFINITY, f64::min);
    // penetration ~ v / sqrt(k): small, but the contact did bounce it back up
    assert!(deepest < 0.0 && deepest > -0.02, "{deepest}");
    assert!(theta.last().unwrap() > &0.5);
}

/// The validation message of a spec, which must fail.
fn rejection(json: &str) -> String {
    match gimbalgen_spec::from_str(json, "bad.json") {
        Err(e) => e.to_string(),
        Ok(spec) => panic!("`{}` was accepted", spec.name),
    }
}

#[test]
fn bad_stick_slip_and_end_stop_specs_are_rejected_with_the_field_path() {
    let below = r#"{ "type": "stick_slip", "coordinate": "theta", "static": 0.2, "kinetic": 0.3 }"#;
    let e = rejection(&wheel(0.1, 0.0, below));
    assert!(
        e.contains("forces[2].static") && e.contains("below the kinetic"),
        "{e}"
    );
    let negative =
        r#"{ "type": "stick_slip", "coordinate": "theta", "static": 0.2, "kinetic": -0.1 }"#;
    let e = rejection(&wheel(0.1, 0.0, negative));
    assert!(e.contains("forces[2].kinetic"), "{e}");
    let crossed = r#"{ "type": "end_stop", "coordinate": "theta", "limits": [0.5, -0.5], "restitution": 0.5 }"#;
    let e = rejection(&pendulum(0.0, crossed));
    assert!(
        e.contains("forces[0].limits") && e.contains("below the upper"),
        "{e}"
    );
    let bouncy = r#"{ "type": "end_stop", "coordinate": "theta", "limits": [-0.5, 0.5], "restitution": 1.5 }"#;
    let e = rejection(&pendulum(0.0, bouncy));
    assert!(
        e.contains("forces[0].restitution") && e.contains("[0, 1]"),
        "{e}"
    );
    let both = r#"{ "type": "end_stop", "coordinate": "theta", "limits": [-0.5, 0.5], "restitution": 0.5, "stiffness": 10 }"#;
    let e = rejection(&pendulum(0.0, both));
    assert!(
        e.contains("forces[0].restitution") && e.contains("not both"),
        "{e}"
    );
    let typo = r#"{ "type": "end_stop", "coordinate": "thet", "limits": [-0.5, 0.5], "restitution": 0.5 }"#;
    let e = rejection(&pendulum(0.0, typo));
    assert!(
        e.contains("forces[0].coordinate") && e.contains("theta"),
        "{e}"
    );
}
