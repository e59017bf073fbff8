//! The integrators against closed-form solutions: convergence orders of RK4, Dopri5's step and
//! dense output, its accuracy at tight tolerances, and its step-control bookkeeping.

use gimbalgen_runtime::{
    Dopri5, Dopri5Options, Dopri5Settings, Rk4, SimError, Stepper, zero_input,
};
use gimbalgen_test_support::models::{Decay, Oscillator, Riccati};

/// RK4 error at t = 10 of the unit oscillator from (1, 0) with step `h`.
fn rk4_error(h: f64) -> f64 {
    let model = Oscillator { omega: 1.0 };
    let mut rk4 = Rk4::new(&model, 0.0, &[1.0, 0.0], &zero_input, h).unwrap();
    let steps = (10.0 / h).round() as usize;
    for k in 1..=steps {
        rk4.step_to(k as f64 * h).unwrap();
    }
    assert_eq!(rk4.t(), 10.0);
    let x = rk4.x();
    ((x[0] - 10f64.cos()).powi(2) + (x[1] + 10f64.sin()).powi(2)).sqrt()
}

#[test]
fn rk4_global_error_shrinks_sixteenfold_when_the_step_halves() {
    let (e1, e2, e3) = (rk4_error(0.1), rk4_error(0.05), rk4_error(0.025));
    for ratio in [e1 / e2, e2 / e3] {
        assert!(
            (15.0..17.0).contains(&ratio),
            "ratio {ratio} ({e1:e}, {e2:e}, {e3:e})"
        );
    }
}

#[test]
fn rk4_counts_four_evaluations_per_step() {
    let model = Decay { rate: 1.0 };
    let mut rk4 = Rk4::new(&model, 0.0, &[1.0], &zero_input, 0.1).unwrap();
    for k in 1..=7 {
        rk4.step_to(0.1 * k as f64).unwrap();
    }
    assert_eq!(rk4.stats().accepted, 7);
    assert_eq!(rk4.stats().rhs_evaluations, 28);
}

/// A day into a run, a 1 ms sample interval is known only to ~2e-8 of itself: it must still
/// be one RK4 step of 1 ms, not two (the one-day run made 469 M rhs calls instead of 346 M).
#[test]
fn rk4_takes_one_step_per_interval_at_large_times() {
    let model = Decay { rate: 1.0 };
    let h = 0.001;
    let t0 = 86_400.0;
    let mut rk4 = Rk4::new(&model, t0, &[1.0], &zero_input, h).unwrap();
    for k in 1..=1000 {
        // As simulate drives it: the next sample time is the stop time, then steps up to it.
        rk4.set_stop_time(t0 + k as f64 * h).unwrap();
        while !rk4.is_finished() {
            rk4.step().unwrap();
        }
    }
    assert_eq!(rk4.stats().accepted, 1000);
    let exact = (-1.0_f64).exp();
    assert!(
        (rk4.x()[0] - exact).abs() < 1e-12,
        "{} vs {exact}",
        rk4.x()[0]
    );
}

#[test]
fn rk4_rejects_a_step_that_does_not_move_forward() {
    let model = Decay { rate: 1.0 };
    let mut rk4 = Rk4::new(&model, 1.0, &[1.0], &zero_input, 0.1).unwrap();
    for t_next in [1.0, 0.5, f64::NAN, f64::INFINITY] {
        let err = rk4.step_to(t_next).unwrap_err();
        assert!(
            matches!(
                err,
                SimError::InvalidOption {
                    option: "t_next",
                    ..
                }
            ),
            "{err}"
        );
    }
    assert_eq!((rk4.t(), rk4.x()), (1.0, &[1.0][..]));
}

/// One Dopri5 step of length `h` on the unit oscillator from (1, 0), with tolerances so loose
/// that it is accepted as tried.
fn one_dopri5_step(model: &Oscillator, h: f64) -> Dopri5<'_, Oscillator> {
    let opts = Dopri5Options::new(1.0, 1.0).with_initial_step(h);
    let mut dp = Dopri5::new(model, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    dp.step().unwrap();
    assert_eq!(dp.stats().rejected, 0);
    assert_eq!(dp.last_step(), (0.0, h));
    dp
}

#[test]
fn dopri5_local_error_is_of_sixth_order_in_the_step() {
    // A method of order 5 has local error O(h⁶): halving h divides it by 64.
    let model = Oscillator { omega: 1.0 };
    let local_error = |h: f64| (one_dopri5_step(&model, h).x()[0] - h.cos()).abs();
    let (e1, e2) = (local_error(0.2), local_error(0.1));
    let ratio = e1 / e2;
    assert!(
        (55.0..72.0).contains(&ratio),
        "ratio {ratio} ({e1:e}, {e2:e})"
    );
}

#[test]
fn dopri5_dense_output_is_of_fourth_order_within_a_step() {
    // The order-4 continuous extension has local error O(h⁵) inside the step (ratio 32 when
    // h halves), on a nonlinear problem, x' = -x², x = 1/(1 + t).
    let opts = |h: f64| Dopri5Options::new(1.0, 1.0).with_initial_step(h);
    for theta in [0.3, 0.5, 0.8] {
        let mid_error = |h: f64| {
            let mut dp = Dopri5::new(&Riccati, 0.0, &[1.0], &zero_input, &opts(h)).unwrap();
            dp.step().unwrap();
            assert_eq!(dp.last_step(), (0.0, h));
            let mut x = [0.0];
            dp.interpolate(theta * h, &mut x).unwrap();
            (x[0] - 1.0 / (1.0 + theta * h)).abs()
        };
        let (e1, e2, e3) = (mid_error(0.1), mid_error(0.05), mid_error(0.025));
        for ratio in [e1 / e2, e2 / e3] {
            assert!(
                (28.0..36.0).contains(&ratio),
                "theta {theta}: ratio {ratio} ({e1:e}, {e2:e}, {e3:e})"
            );
        }
    }
}

#[test]
fn dopri5_dense_output_reproduces_both_ends_of_the_step() {
    let model = Oscillator { omega: 1.0 };
    let dp = one_dopri5_step(&model, 0.3);
    let mut x = [0.0; 2];
    dp.interpolate(0.0, &mut x).unwrap();
    assert_eq!(x, [1.0, 0.0]);
    dp.interpolate(0.3 * (1.0 - 1e-15), &mut x).unwrap();
    for (a, b) in x.iter().zip(dp.x()) {
        assert!((a - b).abs() < 1e-14, "{a} vs {b}");
    }
}

#[test]
fn dopri5_at_rtol_1e_10_matches_cos_and_sin_to_1e_9() {
    let model = Oscillator { omega: 1.0 };
    let opts = Dopri5Options::new(1e-10, 1e-10).with_t_end(20.0);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    let mut worst_step: f64 = 0.0;
    let mut worst_dense: f64 = 0.0;
    let mut x = [0.0; 2];
    while !dp.is_finished() {
        dp.step().unwrap();
        let t = dp.t();
        worst_step = worst_step
            .max((dp.x()[0] - t.cos()).abs())
            .max((dp.x()[1] + t.sin()).abs());
        let (a, b) = dp.last_step();
        for theta in [0.25, 0.5, 0.75] {
            let s = a + theta * (b - a);
            dp.interpolate(s, &mut x).unwrap();
            worst_dense = worst_dense
                .max((x[0] - s.cos()).abs())
                .max((x[1] + s.sin()).abs());
        }
    }
    assert_eq!(dp.t(), 20.0);
    assert!(worst_step < 1e-9, "step error {worst_step:e}");
    assert!(worst_dense < 1e-9, "dense error {worst_dense:e}");
}

#[test]
fn dopri5_error_falls_with_the_tolerance() {
    let model = Decay { rate: 2.0 };
    let error_at = |tol: f64| {
        let opts = Dopri5Options::new(tol, tol * 1e-3).with_t_end(3.0);
        let mut dp = Dopri5::new(&model, 0.0, &[1.0], &zero_input, &opts).unwrap();
        while !dp.is_finished() {
            dp.step().unwrap();
        }
        let exact = (-6.0f64).exp();
        ((dp.x()[0] - exact) / exact).abs()
    };
    let (loose, tight) = (error_at(1e-5), error_at(1e-9));
    assert!(loose < 1e-4, "loose {loose:e}");
    assert!(tight < 1e-8, "tight {tight:e}");
    assert!(tight < loose / 100.0, "loose {loose:e}, tight {tight:e}");
}

#[test]
fn dopri5_shares_the_last_stage_with_the_next_step() {
    // First same as last: 6 new evaluations per attempt, plus f(t0) and one for the first step.
    let model = Oscillator { omega: 3.0 };
    let opts = Dopri5Options::new(1e-7, 1e-9).with_t_end(5.0);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    while !dp.is_finished() {
        dp.step().unwrap();
    }
    let s = dp.stats();
    assert!(s.accepted > 10);
    assert_eq!(s.rhs_evaluations, 2 + 6 * (s.accepted + s.rejected));
}

#[test]
fn dopri5_rejects_a_too_long_first_step_and_recovers() {
    let model = Oscillator { omega: 1.0 };
    let opts = Dopri5Options::new(1e-8, 1e-8)
        .with_initial_step(2.0)
        .with_t_end(4.0);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    while !dp.is_finished() {
        dp.step().unwrap();
    }
    assert!(dp.stats().rejected >= 1);
    assert!((dp.x()[0] - 4f64.cos()).abs() < 1e-7);
}

#[test]
fn dopri5_never_exceeds_max_step_and_lands_on_t_end() {
    let model = Decay { rate: 0.1 };
    let opts = Dopri5Options::new(1e-3, 1e-6)
        .with_max_step(0.07)
        .with_t_end(1.0);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0], &zero_input, &opts).unwrap();
    while !dp.is_finished() {
        dp.step().unwrap();
        let (a, b) = dp.last_step();
        assert!(b - a <= 0.07 + 1e-15, "step {}", b - a);
    }
    assert_eq!(dp.t(), 1.0);
    assert!(dp.stats().accepted >= 15);
}

#[test]
fn dopri5_initial_step_selection_gives_an_accepted_first_step() {
    let model = Oscillator { omega: 10.0 };
    let opts = Dopri5Options::new(1e-9, 1e-12).with_t_end(1.0);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    let h0 = dp.next_step_size();
    // A period is 0.63 s; hinit aims at a step the tolerance allows, well below it.
    assert!(h0 > 1e-6 && h0 < 0.05, "h0 = {h0}");
    dp.step().unwrap();
    assert_eq!(dp.stats().rejected, 0);
}

#[test]
fn dopri5_stops_with_an_error_when_the_step_budget_runs_out() {
    let model = Oscillator { omega: 1.0 };
    let opts = Dopri5Options::new(1e-10, 1e-10)
        .with_t_end(100.0)
        .with_max_steps(20);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0, 0.0], &zero_input, &opts).unwrap();
    let err = loop {
        if let Err(e) = dp.step() {
            break e;
        }
    };
    match &err {
        SimError::TooManySteps { max_steps, time } => {
            assert_eq!(*max_steps, 20);
            assert!(*time > 0.0 && *time < 100.0);
        }
        other => panic!("expected TooManySteps, got {other}"),
    }
    assert!(err.to_string().contains("maximum of 20 steps"), "{err}");
}

#[test]
fn dopri5_refuses_to_step_past_its_end_or_interpolate_outside_the_last_step() {
    let model = Decay { rate: 1.0 };
    let opts = Dopri5Options::new(1e-6, 1e-9).with_t_end(0.5);
    let mut dp = Dopri5::new(&model, 0.0, &[1.0], &zero_input, &opts).unwrap();
    let mut x = [0.0];
    assert!(matches!(
        dp.interpolate(0.1, &mut x),
        Err(SimError::OutsideLastStep { .. })
    ));
    while !dp.is_finished() {
        dp.step().unwrap();
    }
    assert_eq!(dp.step(), Err(SimError::Finished { t_end: 0.5 }));
    let (a, _) = dp.last_step();
    assert!(matches!(
        dp.interpolate(a - 0.01, &mut x),
        Err(SimError::OutsideLastStep { .. })
    ));
    assert!(matches!(
        dp.interpolate(0.5, &mut [0.0, 0.0]),
        Err(SimError::BufferLength {
            expected: 1,
            got: 2,
            ..
        })
    ));
}

#[test]
fn dopri5_rejects_bad_options_by_name() {
    let model = Decay { rate: 1.0 };
    let base = Dopri5Options::new(1e-6, 1e-9).with_t_end(1.0);
    let cases = [
        (
            "rtol",
            Dopri5Options {
                rtol: 0.0,
                ..base.clone()
            },
        ),
        (
            "rtol",
            Dopri5Options {
                rtol: f64::NAN,
                ..base.clone()
            },
        ),
        (
            "atol",
            Dopri5Options {
                atol: -1e-9,
                ..base.clone()
            },
        ),
        ("max_step", base.clone().with_max_step(0.0)),
        ("initial_step", base.clone().with_initial_step(-0.1)),
        ("max_steps", base.clone().with_max_steps(0)),
        (
            "safety",
            Dopri5Options {
                safety: 1.5,
                ..base.clone()
            },
        ),
        (
            "min_factor",
            Dopri5Options {
                min_factor: 0.0,
                ..base.clone()
            },
        ),
        (
            "max_factor",
            Dopri5Options {
                max_factor: 0.5,
                ..base.clone()
            },
        ),
        (
            "beta",
            Dopri5Options {
                method: Dopri5Settings { beta: 0.3 },
                ..base.clone()
            },
        ),
        ("t_end", base.clone().with_t_end(-1.0)),
    ];
    for (name, opts) in cases {
        match Dopri5::new(&model, 0.0, &[1.0], &zero_input, &opts) {
            Err(SimError::InvalidOption { option, .. }) => assert_eq!(option, name),
            Err(other) => panic!("{name}: expected InvalidOption, got {other}"),
            Ok(_) => panic!("{name}: accepted"),
        }
    }
}
