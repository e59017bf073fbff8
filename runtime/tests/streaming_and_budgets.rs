//! `simulate_into` hands over the samples `simulate` keeps, keeps those before a failure, stops
//! at a sink's error; `max_steps` stops a run naming the budget; a non-finite output stops a
//! run naming the output and the time.

use gimbalgen_runtime::{
    Method, Model, SimError, SimOptions, StiffFailure, simulate, simulate_into, zero_input,
};
use gimbalgen_test_support::models::{Decay, NanAfter, Oscillator};

/// One recorded sample.
type Row = (f64, Vec<f64>, Vec<f64>, Vec<f64>);

fn collect<M: Model>(model: &M, x0: &[f64], opts: &SimOptions) -> (Vec<Row>, Result<(), SimError>) {
    let mut rows = Vec::new();
    let result = simulate_into(model, x0, &zero_input, opts, |t, x, u, y| {
        rows.push((t, x.to_vec(), u.to_vec(), y.to_vec()));
        Ok::<_, SimError>(())
    });
    (rows, result)
}

#[test]
fn simulate_into_hands_over_exactly_the_samples_simulate_keeps() {
    let model = Oscillator { omega: 2.0 };
    let methods = [
        Method::rk4(0.01),
        Method::dopri5(1e-9, 1e-11),
        Method::rosenbrock(1e-7, 1e-9),
    ];
    for method in methods {
        for opts in [
            SimOptions::new(0.0, 2.0, method).with_output_interval(0.05),
            SimOptions::new(0.0, 2.0, method),
        ] {
            let traj = simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap();
            let (rows, result) = collect(&model, &[1.0, 0.0], &opts);
            result.unwrap();
            assert_eq!(rows.len(), traj.len(), "{opts:?}");
            for (j, (t, x, _, y)) in rows.iter().enumerate() {
                assert_eq!(*t, traj.t[j]);
                assert_eq!(*x, traj.x[j]);
                assert_eq!(*y, traj.y[j]);
                // The closed form x = cos 2t.
                assert!((x[0] - (2.0 * t).cos()).abs() < 1e-5, "{method:?} t = {t}");
            }
        }
    }
}

#[test]
fn after_a_failure_the_sink_has_every_sample_before_it() {
    let model = NanAfter {
        t_nan: 1.25,
        rate: 1.0,
    };
    let opts = SimOptions::new(0.0, 3.0, Method::rk4(0.01)).with_output_interval(0.1);
    let (rows, result) = collect(&model, &[0.0], &opts);
    let err = result.unwrap_err();
    assert!(matches!(err, SimError::NonFinite { .. }), "{err}");
    // Samples at 0, 0.1, ..., 1.2: theta = t exactly (up to rounding) before the NaN.
    assert_eq!(rows.len(), 13);
    for (t, x, _, _) in &rows {
        assert!((x[0] - t).abs() < 1e-12);
    }
}

#[test]
fn a_sink_error_stops_the_run() {
    #[derive(Debug, PartialEq)]
    enum Stop {
        Full,
        Sim,
    }
    impl From<SimError> for Stop {
        fn from(_: SimError) -> Self {
            Stop::Sim
        }
    }
    let model = Decay { rate: 1.0 };
    let opts = SimOptions::new(0.0, 10.0, Method::rk4(0.01)).with_output_interval(0.01);
    let mut seen = 0;
    let result = simulate_into(&model, &[1.0], &zero_input, &opts, |_, _, _, _| {
        seen += 1;
        if seen == 5 { Err(Stop::Full) } else { Ok(()) }
    });
    assert_eq!(result, Err(Stop::Full));
    assert_eq!(seen, 5);
}

#[test]
fn max_steps_stops_every_method_naming_the_budget() {
    let model = Oscillator { omega: 2.0 };
    for method in [
        Method::rk4(0.01),
        Method::dopri5(1e-10, 1e-12),
        Method::rosenbrock(1e-8, 1e-10),
    ] {
        let opts = SimOptions {
            max_steps: Some(20),
            ..SimOptions::new(0.0, 100.0, method).with_output_interval(0.1)
        };
        let err = simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap_err();
        match &err {
            SimError::TooManySteps { max_steps, time } => {
                assert_eq!(*max_steps, 20);
                assert!(*time > 0.0 && *time < 100.0);
            }
            SimError::StiffStepFailed {
                reason: StiffFailure::TooManySteps { max_steps },
                ..
            } => assert_eq!(*max_steps, 20),
            other => panic!("{method:?}: {other}"),
        }
        assert!(err.to_string().contains("max_steps"), "{err}");
        // A budget large enough lets the same run finish.
        let opts = SimOptions {
            max_steps: Some(1_000_000),
            ..opts
        };
        simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap();
    }
}

/// `x' = -x` from 1, with the output `sqrt(x - 0.5)`: NaN from `t = ln 2` on.
struct SqrtOutput;

impl Model for SqrtOutput {
    fn name(&self) -> &str {
        "sqrt_output"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, _: usize) -> &str {
        unreachable!("no inputs")
    }
    fn output_name(&self, _: usize) -> &str {
        "root"
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], xdot: &mut [f64]) {
        xdot[0] = -x[0];
    }
    fn outputs(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = (x[0] - 0.5).sqrt();
    }
    fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
        0.0
    }
}

#[test]
fn a_non_finite_output_stops_the_run_naming_the_output_and_the_time() {
    let opts = SimOptions::new(0.0, 3.0, Method::dopri5(1e-10, 1e-12)).with_output_interval(0.01);
    let (rows, result) = collect(&SqrtOutput, &[1.0], &opts);
    let err = result.unwrap_err();
    let SimError::NonFinite { time, name, value } = &err else {
        panic!("{err}");
    };
    assert_eq!(name, "output root");
    assert!(value.is_nan());
    // The first sample after ln 2 = 0.693...
    assert!((time - 0.7).abs() < 1e-12, "{time}");
    assert_eq!(rows.len(), 70);
    assert!(
        err.to_string()
            .starts_with("output `root` became NaN at t = 0.7"),
        "{err}"
    );
}
