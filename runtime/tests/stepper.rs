//! The `Stepper` trait on the harmonic oscillator `x'' = -4x`, whose solution from `(1, 0)`
//! is `x = cos 2t`, `v = -2 sin 2t`: every stepper driven as `&mut dyn Stepper` lands on its stop
//! time, the stop time moves (to the next sample, say), the dense output of each method meets
//! the closed form within a step, and RK4's interpolant is of order 3.

use gimbalgen_runtime::{
    Dopri5, Dopri5Options, Method, Rk4, Rosenbrock, RosenbrockOptions, SimError, Stepper,
    zero_input,
};
use gimbalgen_test_support::models::{NanAfter, Oscillator};

const OSCILLATOR: Oscillator = Oscillator { omega: 2.0 };

/// The closed form at `t`.
fn exact(t: f64) -> [f64; 2] {
    [(2.0 * t).cos(), -2.0 * (2.0 * t).sin()]
}

/// The largest state error against the closed form at `t`.
fn error(t: f64, x: &[f64]) -> f64 {
    let e = exact(t);
    (x[0] - e[0]).abs().max((x[1] - e[1]).abs())
}

/// Each method, with the state error it reaches over a few seconds.
fn methods() -> [(Method, f64); 3] {
    [
        (Method::rk4(1e-3), 1e-10),
        (Method::dopri5(1e-10, 1e-12), 1e-8),
        (Method::rosenbrock(1e-8, 1e-10), 1e-7),
    ]
}

/// Steps to the stop time, checking every step stays within it; returns the steps taken.
fn run_to_stop(stepper: &mut dyn Stepper) -> usize {
    let mut steps = 0;
    while !stepper.is_finished() {
        let before = stepper.t();
        stepper.step().unwrap();
        steps += 1;
        assert_eq!(stepper.last_step(), (before, stepper.t()));
        assert!(stepper.t() <= stepper.stop_time());
    }
    steps
}

#[test]
fn every_stepper_lands_on_its_stop_time_through_dyn_stepper() {
    for (method, tol) in methods() {
        let mut stepper = method
            .stepper(&OSCILLATOR, 0.0, &[1.0, 0.0], &zero_input, 2.0, None)
            .unwrap();
        assert_eq!((stepper.t(), stepper.stop_time()), (0.0, 2.0));
        let steps = run_to_stop(stepper.as_mut());
        assert_eq!(stepper.t(), 2.0, "{method:?}");
        assert!(
            error(2.0, stepper.x()) < tol,
            "{method:?}: {:?}",
            stepper.x()
        );
        let stats = stepper.stats();
        assert_eq!(stats.accepted, steps, "{method:?}");
        assert!(stats.rhs_evaluations >= 4 * steps, "{method:?}: {stats:?}");
        assert!(stepper.next_step_size() > 0.0);
        let err = stepper.step().unwrap_err();
        assert!(matches!(err, SimError::Finished { t_end: 2.0 }), "{err}");
    }
}

#[test]
fn rk4_takes_equal_steps_of_at_most_its_step_to_the_stop_time() {
    let mut rk4 = Rk4::new(&OSCILLATOR, 0.0, &[1.0, 0.0], &zero_input, 0.3).unwrap();
    assert_eq!(
        (rk4.stop_time(), rk4.next_step_size()),
        (f64::INFINITY, 0.3)
    );
    rk4.step().unwrap();
    assert_eq!(rk4.t(), 0.3);
    // 0.7 s left: three equal steps of 0.2333… s, the last exactly on 1 s
    rk4.set_stop_time(1.0).unwrap();
    assert_eq!(run_to_stop(&mut rk4), 3);
    assert_eq!(rk4.t(), 1.0);
    let (a, b) = rk4.last_step();
    assert!((b - a - 0.7 / 3.0).abs() < 1e-12);
    assert_eq!(rk4.stats().accepted, 4);
    assert_eq!(rk4.stats().rhs_evaluations, 16);
    // step_to respects the stop time too
    let err = rk4.step_to(1.1).unwrap_err();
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

#[test]
fn moving_the_stop_time_continues_each_stepper_to_the_new_one() {
    let x0 = [1.0, 0.0];
    let rk4 = Rk4::new(&OSCILLATOR, 0.0, &x0, &zero_input, 1e-3).unwrap();
    let dp_opts = Dopri5Options::new(1e-10, 1e-12).with_t_end(0.25);
    let dp = Dopri5::new(&OSCILLATOR, 0.0, &x0, &zero_input, &dp_opts).unwrap();
    let rb_opts = RosenbrockOptions::new(1e-8, 1e-10).with_t_end(0.25);
    let rb = Rosenbrock::new(&OSCILLATOR, 0.0, &x0, &zero_input, &rb_opts).unwrap();
    let mut steppers: [(Box<dyn Stepper + '_>, f64); 3] = [
        (Box::new(rk4), 1e-10),
        (Box::new(dp), 1e-8),
        (Box::new(rb), 1e-7),
    ];
    for (stepper, tol) in &mut steppers {
        // samples every 0.25 s, as a controller's would be
        for k in 1..=8 {
            let t_sample = 0.25 * k as f64;
            stepper.set_stop_time(t_sample).unwrap();
            run_to_stop(stepper.as_mut());
            assert_eq!(stepper.t(), t_sample);
            assert!(error(t_sample, stepper.x()) < *tol, "at {t_sample}");
        }
        // a stop time before the current time, or not a time, is refused and changes nothing
        for bad in [1.5, f64::NAN] {
            let err = stepper.set_stop_time(bad).unwrap_err();
            assert!(
                matches!(
                    err,
                    SimError::InvalidOption {
                        option: "t_stop",
                        ..
                    }
                ),
                "{err}"
            );
        }
        assert_eq!(stepper.stop_time(), 2.0);
        assert!(stepper.is_finished());
        // the stop time can be the current time
        stepper.set_stop_time(2.0).unwrap();
    }
}

#[test]
fn an_adaptive_stepper_started_at_its_stop_time_chooses_its_first_step_when_it_moves() {
    let x0 = [1.0, 0.0];
    let opts = Dopri5Options::new(1e-10, 1e-12).with_t_end(0.0);
    let mut dp = Dopri5::new(&OSCILLATOR, 0.0, &x0, &zero_input, &opts).unwrap();
    let opts = RosenbrockOptions::new(1e-8, 1e-10).with_t_end(0.0);
    let mut rb = Rosenbrock::new(&OSCILLATOR, 0.0, &x0, &zero_input, &opts).unwrap();
    for (stepper, tol) in [(&mut dp as &mut dyn Stepper, 1e-8), (&mut rb, 1e-7)] {
        assert!(stepper.is_finished());
        stepper.set_stop_time(1.0).unwrap();
        assert!(stepper.next_step_size() > 0.0);
        run_to_stop(stepper);
        assert!(error(1.0, stepper.x()) < tol);
    }
}

#[test]
fn dense_output_meets_the_closed_form_within_every_step() {
    // the interpolants' errors (order 4 for Dopri5, 3 for Rosenbrock and RK4) with the
    // methods' own on these steps
    let cases = [
        (Method::rk4(0.05), 2e-5),
        (Method::dopri5(1e-9, 1e-12), 1e-8),
        (Method::rosenbrock(1e-8, 1e-10), 1e-7),
    ];
    for (method, tol) in cases {
        let mut stepper = method
            .stepper(&OSCILLATOR, 0.0, &[1.0, 0.0], &zero_input, 3.0, None)
            .unwrap();
        let mut x = [0.0; 2];
        // before the first step only the start can be asked for
        stepper.interpolate(0.0, &mut x).unwrap();
        assert_eq!(x, [1.0, 0.0]);
        assert!(stepper.interpolate(0.01, &mut x).is_err());
        let mut worst: f64 = 0.0;
        while !stepper.is_finished() {
            stepper.step().unwrap();
            let (a, b) = stepper.last_step();
            for i in 0..=10 {
                let t = a + (b - a) * i as f64 / 10.0;
                stepper.interpolate(t, &mut x).unwrap();
                worst = worst.max(error(t, &x));
            }
            stepper.interpolate(b, &mut x).unwrap();
            assert_eq!(x, stepper.x());
            let outside = stepper.interpolate(a - 0.5 * (b - a), &mut x).unwrap_err();
            assert!(
                matches!(outside, SimError::OutsideLastStep { .. }),
                "{outside}"
            );
        }
        assert!(
            worst < tol,
            "{method:?}: worst interpolation error {worst:e}"
        );
        let short = stepper.interpolate(3.0, &mut [0.0]).unwrap_err();
        assert!(matches!(short, SimError::BufferLength { .. }), "{short}");
    }
}

/// The largest error of RK4's interpolant within one step of length `h` from `(1, 0)`.
fn rk4_interpolation_error(h: f64) -> f64 {
    let mut rk4 = Rk4::new(&OSCILLATOR, 0.0, &[1.0, 0.0], &zero_input, h).unwrap();
    rk4.step().unwrap();
    let mut x = [0.0; 2];
    (1..10)
        .map(|i| {
            let t = h * i as f64 / 10.0;
            rk4.interpolate(t, &mut x).unwrap();
            error(t, &x)
        })
        .fold(0.0, f64::max)
}

#[test]
fn rk4_interpolant_is_of_order_three() {
    // an error of O(h⁴) within the step: halving the step divides it by 16
    let errors = [0.2, 0.1, 0.05, 0.025].map(rk4_interpolation_error);
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((15.0..17.0).contains(&ratio), "ratio {ratio} ({errors:?})");
    }
}

#[test]
fn rk4_after_a_failed_step_stays_put_with_no_step_to_interpolate_in() {
    let model = NanAfter {
        rate: 1.0,
        t_nan: 0.15,
    };
    let mut rk4 = Rk4::new(&model, 0.0, &[0.0], &zero_input, 0.1).unwrap();
    rk4.step().unwrap();
    let err = rk4.step().unwrap_err();
    assert!(matches!(err, SimError::NonFinite { .. }), "{err}");
    assert_eq!(rk4.t(), 0.1);
    assert_eq!(rk4.last_step(), (0.1, 0.1));
    let mut x = [0.0];
    rk4.interpolate(0.1, &mut x).unwrap();
    assert_eq!(x[0], rk4.x()[0]);
    assert!(rk4.interpolate(0.05, &mut x).is_err());
}
