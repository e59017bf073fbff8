//! Event location on closed-form models with every integrator: event times to tolerance, the
//! direction respected, a double crossing within one step found, a stop ending the run.

use gimbalgen_runtime::{
    Direction, EventOptions, Events, Method, Model, Response, SimOptions, simulate_events,
    zero_input,
};
use gimbalgen_test_support::models::Oscillator;
use std::cell::Cell;
use std::f64::consts::PI;

/// `g = x − level` in one direction, optionally stopping at the `stop_after`-th event.
struct Level {
    level: f64,
    direction: Direction,
    stop_after: Option<usize>,
    count: Cell<usize>,
}

impl Level {
    fn new(level: f64, direction: Direction) -> Self {
        Self {
            level,
            direction,
            stop_after: None,
            count: Cell::new(0),
        }
    }
}

impl Events for Level {
    fn n_events(&self) -> usize {
        1
    }
    fn direction(&self, _: usize) -> Direction {
        self.direction
    }
    fn event_name(&self, _: usize) -> String {
        format!("x = {}", self.level)
    }
    fn values(&self, _: f64, x: &[f64], _: &[f64], g: &mut [f64]) {
        g[0] = x[0] - self.level;
    }
    fn handle(&self, _: &[usize], _: f64, _: &mut [f64], _: &[f64]) -> Response {
        self.count.set(self.count.get() + 1);
        match self.stop_after {
            Some(n) if self.count.get() >= n => Response::Stop,
            _ => Response::Continue,
        }
    }
}

fn methods() -> [(&'static str, Method, f64); 3] {
    [
        ("Dormand–Prince", Method::dopri5(1e-12, 1e-14), 1e-10),
        ("RODAS", Method::rosenbrock(1e-10, 1e-13), 1e-7),
        ("RK4", Method::rk4(1e-3), 1e-10),
    ]
}

#[test]
fn each_integrator_locates_the_zero_crossings_of_cos_in_the_direction_asked() {
    let omega = 2.0;
    let model = Oscillator { omega };
    // x = cos ωt falls through zero at (π/2 + 2πn)/ω and rises at (3π/2 + 2πn)/ω
    for (direction, first) in [(Direction::Falling, 0.5), (Direction::Rising, 1.5)] {
        for (name, method, tol) in methods() {
            let events = Level::new(0.0, direction);
            let opts = SimOptions::new(0.0, 10.0, method);
            let run = simulate_events(
                &model,
                &[1.0, 0.0],
                &zero_input,
                &opts,
                &events,
                &EventOptions::default(),
            )
            .unwrap();
            assert_eq!(run.fired.len(), 3, "{name} {direction:?}: {:?}", run.fired);
            for (n, f) in run.fired.iter().enumerate() {
                let exact = (first + 2.0 * n as f64) * PI / omega;
                assert!(
                    (f.t - exact).abs() < tol,
                    "{name} {direction:?}: {} vs {exact}",
                    f.t
                );
                // the event time is the end of the bracket: already across zero
                assert!(f.t >= exact - 1e-12 - tol, "{name}");
            }
            assert!(!run.stopped);
            assert_eq!(run.trajectory.final_time(), Some(10.0));
        }
    }
}

#[test]
fn either_direction_fires_at_every_crossing() {
    let model = Oscillator { omega: 1.0 };
    let events = Level::new(0.5, Direction::Either);
    let opts = SimOptions::new(0.0, 8.0, Method::dopri5(1e-12, 1e-14));
    let run = simulate_events(
        &model,
        &[1.0, 0.0],
        &zero_input,
        &opts,
        &events,
        &EventOptions::default(),
    )
    .unwrap();
    // cos t = 1/2 at π/3, 5π/3, 7π/3
    let exact = [PI / 3.0, 5.0 * PI / 3.0, 7.0 * PI / 3.0];
    assert_eq!(run.fired.len(), 3, "{:?}", run.fired);
    for (f, e) in run.fired.iter().zip(exact) {
        assert!((f.t - e).abs() < 1e-10, "{} vs {e}", f.t);
    }
}

/// `ẋ = 1` from 0: `x = t`, which every method integrates exactly.
struct Clock;

impl Model for Clock {
    fn name(&self) -> &str {
        "clock"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        0
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, _: usize) -> &str {
        ""
    }
    fn output_name(&self, _: usize) -> &str {
        ""
    }
    fn rhs(&self, _: f64, _: &[f64], _: &[f64], xdot: &mut [f64]) {
        xdot[0] = 1.0;
    }
    fn outputs(&self, _: f64, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn energy(&self, _: f64, _: &[f64], _: &[f64]) -> f64 {
        0.0
    }
}

/// `g = (x − 0.9)(x − 1.2)`: negative only between 0.9 and 1.2.
struct Dip;

impl Events for Dip {
    fn n_events(&self) -> usize {
        1
    }
    fn direction(&self, _: usize) -> Direction {
        Direction::Either
    }
    fn event_name(&self, _: usize) -> String {
        "dip".into()
    }
    fn values(&self, _: f64, x: &[f64], _: &[f64], g: &mut [f64]) {
        g[0] = (x[0] - 0.9) * (x[0] - 1.2);
    }
    fn handle(&self, _: &[usize], _: f64, _: &mut [f64], _: &[f64]) -> Response {
        Response::Continue
    }
}

#[test]
fn a_double_crossing_within_one_step_is_found_where_the_checks_see_it() {
    // one RK4 step from 0.5 to 1.5 holds both roots; g is positive at both of its ends
    let opts = SimOptions::new(0.5, 1.5, Method::rk4(1.0));
    let run = |checks_per_step| {
        let eo = EventOptions {
            checks_per_step,
            ..EventOptions::default()
        };
        simulate_events(&Clock, &[0.5], &zero_input, &opts, &Dip, &eo).unwrap()
    };
    let found = run(4);
    let times: Vec<f64> = found.fired.iter().map(|f| f.t).collect();
    assert_eq!(times.len(), 2, "{times:?}");
    assert!(
        (times[0] - 0.9).abs() < 1e-12 && (times[1] - 1.2).abs() < 1e-12,
        "{times:?}"
    );
    // evaluated at the step's ends only, the dip is invisible
    assert!(run(1).fired.is_empty());
}

#[test]
fn a_stopping_event_ends_the_run_at_its_time() {
    let model = Oscillator { omega: 1.0 };
    let events = Level {
        stop_after: Some(2),
        ..Level::new(0.0, Direction::Either)
    };
    let opts = SimOptions::new(0.0, 10.0, Method::dopri5(1e-12, 1e-14)).with_output_interval(0.1);
    let run = simulate_events(
        &model,
        &[1.0, 0.0],
        &zero_input,
        &opts,
        &events,
        &EventOptions::default(),
    )
    .unwrap();
    assert!(run.stopped);
    let end = run.trajectory.final_time().unwrap();
    assert!((end - 1.5 * PI).abs() < 1e-10, "{end}");
    let x_end = run.trajectory.final_state().unwrap()[0];
    assert!(x_end.abs() < 1e-10);
    // the grid up to the stop (0 to 4.7 s), then the stop
    assert_eq!(run.trajectory.len(), 48 + 1);
}

#[test]
fn bad_event_options_are_rejected_by_name() {
    let model = Oscillator { omega: 1.0 };
    let opts = SimOptions::new(0.0, 1.0, Method::default());
    for (eo, name) in [
        (
            EventOptions {
                time_tolerance: 0.0,
                ..EventOptions::default()
            },
            "time_tolerance",
        ),
        (
            EventOptions {
                checks_per_step: 0,
                ..EventOptions::default()
            },
            "checks_per_step",
        ),
    ] {
        let e = simulate_events(
            &model,
            &[1.0, 0.0],
            &zero_input,
            &opts,
            &Level::new(0.0, Direction::Either),
            &eo,
        )
        .unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}
