//! `simulate` against closed forms: sampling grids, inputs `u(t)` and feedback `u(t, x)`,
//! outputs and energy, non-finite values stopping the run, and invalid options.

use gimbalgen_runtime::{Method, SimError, SimOptions, simulate, zero_input};
use gimbalgen_test_support::models::{Decay, DoubleIntegrator, Forced, NanAfter, Oscillator};

#[test]
fn dopri5_samples_on_the_output_grid_through_dense_output() {
    let model = Decay { rate: 0.7 };
    let opts = SimOptions::new(0.5, 4.0, Method::dopri5(1e-10, 1e-12)).with_output_interval(0.25);
    let traj = simulate(&model, &[2.0], &zero_input, &opts).unwrap();
    assert_eq!(traj.len(), 15);
    for (j, (&t, x)) in traj.t.iter().zip(&traj.x).enumerate() {
        assert!((t - (0.5 + 0.25 * j as f64)).abs() < 1e-14, "t[{j}] = {t}");
        let exact = 2.0 * (-0.7 * (t - 0.5)).exp();
        assert!(
            ((x[0] - exact) / exact).abs() < 1e-9,
            "t = {t}: {} vs {exact}",
            x[0]
        );
    }
    assert_eq!(traj.final_time(), Some(4.0));
}

#[test]
fn dopri5_without_interval_samples_every_step_and_ends_at_t_end() {
    let model = Oscillator { omega: 2.0 };
    let opts = SimOptions::new(0.0, 3.0, Method::dopri5(1e-8, 1e-10));
    let traj = simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap();
    assert!(traj.len() > 20);
    assert_eq!(traj.t[0], 0.0);
    assert_eq!(traj.final_time(), Some(3.0));
    assert!(traj.t.windows(2).all(|w| w[1] > w[0]));
    let x = traj.final_state().unwrap();
    assert!((x[0] - 6f64.cos()).abs() < 1e-7);
    assert!((x[1] + 2.0 * 6f64.sin()).abs() < 1e-7);
}

#[test]
fn grid_that_does_not_divide_the_span_ends_with_a_sample_at_t_end() {
    let model = Decay { rate: 1.0 };
    for method in [Method::rk4(0.01), Method::dopri5(1e-9, 1e-12)] {
        let opts = SimOptions::new(0.0, 1.0, method).with_output_interval(0.3);
        let traj = simulate(&model, &[1.0], &zero_input, &opts).unwrap();
        assert_eq!(traj.len(), 5, "{method:?}");
        assert_eq!(traj.t[4], 1.0);
        assert!((traj.t[3] - 0.9).abs() < 1e-15);
        assert!((traj.x[4][0] - (-1f64).exp()).abs() < 1e-9, "{method:?}");
    }
}

#[test]
fn rk4_shortens_its_step_to_fit_the_output_interval() {
    // Step 0.03 does not divide the interval 0.1: four steps of 0.025 per interval instead.
    let model = Oscillator { omega: 1.0 };
    let opts = SimOptions::new(0.0, 2.0, Method::rk4(0.03)).with_output_interval(0.1);
    let traj = simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap();
    assert_eq!(traj.len(), 21);
    // The same as RK4 with step 0.025 sampled every fourth step.
    let fine = simulate(
        &model,
        &[1.0, 0.0],
        &zero_input,
        &SimOptions::new(0.0, 2.0, Method::rk4(0.025)),
    )
    .unwrap();
    assert_eq!(fine.len(), 81);
    for j in 0..traj.len() {
        assert!((traj.t[j] - fine.t[4 * j]).abs() < 1e-15);
        for i in 0..2 {
            assert!(
                (traj.x[j][i] - fine.x[4 * j][i]).abs() < 1e-14,
                "t = {}",
                traj.t[j]
            );
        }
    }
    let coarse = simulate(
        &model,
        &[1.0, 0.0],
        &zero_input,
        &SimOptions::new(0.0, 2.1, Method::rk4(0.03)),
    )
    .unwrap();
    assert!(
        (coarse.x[50][0] - traj.x[15][0]).abs() > 1e-10,
        "step 0.03 was not shortened"
    );
}

#[test]
fn rk4_without_interval_records_every_step() {
    let model = Decay { rate: 1.0 };
    let opts = SimOptions::new(0.0, 1.0, Method::rk4(0.1));
    let traj = simulate(&model, &[1.0], &zero_input, &opts).unwrap();
    assert_eq!(traj.len(), 11);
    for (k, (&t, x)) in traj.t.iter().zip(&traj.x).enumerate() {
        assert!((t - 0.1 * k as f64).abs() < 1e-15);
        // One RK4 step multiplies by the 4th-order Taylor polynomial of exp(-h).
        let h: f64 = 0.1;
        let growth = 1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0;
        assert!((x[0] - growth.powi(k as i32)).abs() < 1e-15);
    }
}

#[test]
fn forced_system_follows_the_closed_form_under_a_time_input() {
    let model = Forced { a: 1.5 };
    let omega = 3.0;
    let input = |t: f64, _x: &[f64], u: &mut [f64]| u[0] = (omega * t).sin();
    for method in [Method::rk4(1e-3), Method::dopri5(1e-10, 1e-12)] {
        let opts = SimOptions::new(0.0, 5.0, method).with_output_interval(0.05);
        let traj = simulate(&model, &[0.4], &input, &opts).unwrap();
        for j in 0..traj.len() {
            let t = traj.t[j];
            let exact = model.exact_under_sine(0.4, omega, t);
            assert!((traj.x[j][0] - exact).abs() < 1e-9, "{method:?} t = {t}");
            assert_eq!(traj.u[j][0], (omega * t).sin());
            assert_eq!(traj.y[j][0], traj.x[j][0] + traj.u[j][0]);
        }
        assert_eq!(
            traj.column("force").unwrap(),
            traj.u.iter().map(|u| u[0]).collect::<Vec<_>>()
        );
    }
}

#[test]
fn feedback_input_sees_the_state_at_every_evaluation() {
    // x'' = -x - 2x' is critically damped: x = (x0 + (v0 + x0)·t)·e^{-t}.
    let model = DoubleIntegrator { mass: 1.0 };
    let law = |_t: f64, x: &[f64], u: &mut [f64]| u[0] = -x[0] - 2.0 * x[1];
    let (x0, v0) = (1.0, 0.5);
    for method in [Method::rk4(1e-3), Method::dopri5(1e-10, 1e-12)] {
        let opts = SimOptions::new(0.0, 6.0, method).with_output_interval(0.1);
        let traj = simulate(&model, &[x0, v0], &law, &opts).unwrap();
        for j in 0..traj.len() {
            let t = traj.t[j];
            let exact = (x0 + (v0 + x0) * t) * (-t).exp();
            assert!((traj.x[j][0] - exact).abs() < 1e-9, "{method:?} t = {t}");
            let recorded = traj.u[j][0];
            assert_eq!(recorded, -traj.x[j][0] - 2.0 * traj.x[j][1]);
        }
    }
}

#[test]
fn energy_of_the_oscillator_is_conserved_along_the_trajectory() {
    let model = Oscillator { omega: 1.3 };
    let opts = SimOptions::new(0.0, 10.0, Method::dopri5(1e-11, 1e-13));
    let traj = simulate(&model, &[0.2, 0.7], &zero_input, &opts).unwrap();
    let energy = traj.energy(&model).unwrap();
    let e0 = 0.5 * 0.7 * 0.7 + 0.5 * 1.3 * 1.3 * 0.2 * 0.2;
    assert_eq!(energy.len(), traj.len());
    for e in energy {
        assert!(((e - e0) / e0).abs() < 1e-9, "{e} vs {e0}");
    }
    assert!(matches!(
        traj.energy(&Decay { rate: 1.0 }),
        Err(SimError::ModelMismatch { .. })
    ));
}

#[test]
fn trajectory_columns_are_found_by_name() {
    let model = Oscillator { omega: 1.0 };
    let opts = SimOptions::new(0.0, 1.0, Method::rk4(0.5));
    let traj = simulate(&model, &[1.0, 0.0], &zero_input, &opts).unwrap();
    assert_eq!(traj.model, "oscillator");
    assert_eq!(
        traj.signal_names().collect::<Vec<_>>(),
        ["t", "x", "v", "position"]
    );
    assert_eq!(traj.column("t").unwrap(), [0.0, 0.5, 1.0]);
    assert_eq!(traj.column("position"), traj.column("x"));
    assert_eq!(traj.column("v").unwrap()[0], 0.0);
    assert_eq!(traj.column("omega"), None);
}

#[test]
fn empty_time_span_gives_the_initial_sample_only() {
    let model = Decay { rate: 1.0 };
    for method in [Method::rk4(0.1), Method::default()] {
        let opts = SimOptions::new(2.0, 2.0, method).with_output_interval(0.5);
        let traj = simulate(&model, &[3.0], &zero_input, &opts).unwrap();
        assert_eq!(
            (traj.t.clone(), traj.x.clone()),
            (vec![2.0], vec![vec![3.0]])
        );
    }
}

#[test]
fn nan_derivative_stops_the_run_naming_the_derivative_and_the_time() {
    let model = NanAfter {
        t_nan: 1.25,
        rate: 1.0,
    };
    let cases = [
        (Method::rk4(0.1), 0.1),
        (Method::dopri5(1e-8, 1e-10), 1e-9),
        (
            Method::Dopri5 {
                rtol: 1e-6,
                atol: 1e-6,
                max_step: 0.5,
            },
            1e-9,
        ),
    ];
    for (method, within) in cases {
        let opts = SimOptions::new(0.0, 3.0, method);
        let err = simulate(&model, &[0.0], &zero_input, &opts).unwrap_err();
        let SimError::NonFinite { time, name, value } = &err else {
            panic!("{method:?}: expected NonFinite, got {err}");
        };
        assert_eq!(name, "d/dt theta");
        assert!(value.is_nan());
        assert!(
            *time >= 1.25 && *time <= 1.25 + within,
            "{method:?}: stopped at {time}"
        );
        let message = err.to_string();
        assert!(
            message.contains("`d/dt theta` became NaN at t = 1.25"),
            "{message}"
        );
        assert!(message.contains("check the spec's parameters and the step size"));
    }
}

#[test]
fn overflowing_state_stops_the_run_naming_the_state() {
    // theta' = 1e308 from theta = 1.7e308: the next state overflows to infinity.
    let model = NanAfter {
        t_nan: f64::INFINITY,
        rate: 1e308,
    };
    let opts = SimOptions::new(0.0, 1.0, Method::rk4(0.5));
    let err = simulate(&model, &[1.7e308], &zero_input, &opts).unwrap_err();
    match &err {
        SimError::NonFinite { name, value, time } => {
            assert_eq!(name, "theta");
            assert_eq!(*value, f64::INFINITY);
            assert!(*time > 0.0 && *time <= 0.5);
        }
        other => panic!("expected NonFinite, got {other}"),
    }
    assert!(
        err.to_string()
            .starts_with("state `theta` became inf at t = "),
        "{err}"
    );
}

#[test]
fn non_finite_initial_state_is_reported_at_t0() {
    let model = Oscillator { omega: 1.0 };
    let opts = SimOptions::new(0.5, 1.0, Method::default());
    let err = simulate(&model, &[0.0, f64::NAN], &zero_input, &opts).unwrap_err();
    let SimError::NonFinite { time, name, .. } = &err else {
        panic!("expected NonFinite, got {err}");
    };
    assert_eq!((*time, name.as_str()), (0.5, "v"));
    assert!(
        err.to_string()
            .contains("state `v` became NaN at t = 0.5 s"),
        "{err}"
    );
}

#[test]
fn non_finite_input_is_reported_by_input_name() {
    let model = Forced { a: 1.0 };
    let input =
        |t: f64, _x: &[f64], u: &mut [f64]| u[0] = if t > 0.5 { f64::INFINITY } else { 1.0 };
    let opts = SimOptions::new(0.0, 1.0, Method::rk4(0.1));
    let err = simulate(&model, &[0.0], &input, &opts).unwrap_err();
    let SimError::NonFinite { time, name, value } = &err else {
        panic!("expected NonFinite, got {err}");
    };
    assert_eq!((name.as_str(), *value), ("input force", f64::INFINITY));
    assert!(*time > 0.5 && *time <= 0.6);
    assert!(
        err.to_string().contains("input `force` became inf"),
        "{err}"
    );
    assert!(
        err.to_string().contains("check the input function"),
        "{err}"
    );
}

#[test]
fn invalid_options_are_errors_that_name_the_option() {
    let model = Decay { rate: 1.0 };
    let ok = SimOptions::new(0.0, 1.0, Method::default());
    let dopri5 = |rtol, atol, max_step| Method::Dopri5 {
        rtol,
        atol,
        max_step,
    };
    let cases = [
        ("t_end", SimOptions { t_end: -1.0, ..ok }),
        (
            "t_end",
            SimOptions {
                t_end: f64::INFINITY,
                ..ok
            },
        ),
        ("t0", SimOptions { t0: f64::NAN, ..ok }),
        (
            "step",
            SimOptions {
                method: Method::rk4(0.0),
                ..ok
            },
        ),
        (
            "step",
            SimOptions {
                method: Method::rk4(-0.1),
                ..ok
            },
        ),
        (
            "step",
            SimOptions {
                method: Method::rk4(f64::NAN),
                ..ok
            },
        ),
        (
            "step",
            SimOptions {
                method: Method::rk4(1e-12),
                ..ok
            },
        ),
        (
            "rtol",
            SimOptions {
                method: dopri5(0.0, 1e-9, 1.0),
                ..ok
            },
        ),
        (
            "rtol",
            SimOptions {
                method: dopri5(-1e-6, 1e-9, 1.0),
                ..ok
            },
        ),
        (
            "atol",
            SimOptions {
                method: dopri5(1e-6, 0.0, 1.0),
                ..ok
            },
        ),
        (
            "max_step",
            SimOptions {
                method: dopri5(1e-6, 1e-9, 0.0),
                ..ok
            },
        ),
        (
            "max_step",
            SimOptions {
                method: dopri5(1e-6, 1e-9, f64::NAN),
                ..ok
            },
        ),
        ("output_interval", ok.with_output_interval(0.0)),
        ("output_interval", ok.with_output_interval(f64::NAN)),
        ("output_interval", ok.with_output_interval(1e-12)),
    ];
    for (name, opts) in cases {
        match simulate(&model, &[1.0], &zero_input, &opts) {
            Err(err @ SimError::InvalidOption { option, .. }) => {
                assert_eq!(option, name, "{opts:?}");
                assert!(err.to_string().contains(name), "{err}");
            }
            Err(other) => panic!("{opts:?}: expected InvalidOption, got {other}"),
            Ok(_) => panic!("{opts:?}: accepted"),
        }
    }
}

#[test]
fn wrong_initial_state_length_names_the_states() {
    let model = Oscillator { omega: 1.0 };
    let err = simulate(&model, &[1.0], &zero_input, &SimOptions::default()).unwrap_err();
    assert_eq!(
        err,
        SimError::StateLength {
            model: "oscillator".into(),
            expected: 2,
            got: 1,
            names: "x, v".into(),
        }
    );
    assert_eq!(
        err.to_string(),
        "the initial state has 1 entries but model `oscillator` has 2 states (x, v); give one \
         value per state"
    );
}
