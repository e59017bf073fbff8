//! The sampled loop, profiles, linear plants and summaries against closed forms: a first-order
//! plant under sampled proportional control follows its exact discretization, exogenous inputs
//! act continuously between samples, a pendulum's linearization (with its pivot acceleration
//! scheduled into `A`) is its Taylor expansion, and step-response numbers of known responses.

use gimbalgen_runtime::{LinearPlant, LinearPlantError};
use gimbalgen_runtime::{Method, Model, SimError};
use gimbalgen_sim::control::{OpenLoop, Pid, PidLoop, PidLoops, SignalRef};
use gimbalgen_sim::profile::{Interval, Profile};
use gimbalgen_sim::summary::{SignalRequest, summarize};
use gimbalgen_sim::{
    Budget, IntervalMethod, SampledOptions, simulate_sampled, simulate_sampled_linear,
};

/// `ẋ = −a x + u + d`: inputs `[u, d]`, output `x`.
struct FirstOrder {
    a: f64,
}

impl Model for FirstOrder {
    fn name(&self) -> &str {
        "first_order"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, i: usize) -> &str {
        ["u", "d"][i]
    }
    fn output_name(&self, _: usize) -> &str {
        "y"
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = -self.a * x[0] + u[0] + u[1];
    }
    fn outputs(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = x[0];
    }
    fn energy(&self, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        0.5 * x[0] * x[0]
    }
    fn jacobians(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        a[0] = -self.a;
        b.copy_from_slice(&[1.0, 1.0]);
        true
    }
    fn output_jacobians(
        &self,
        _t: f64,
        _x: &[f64],
        _u: &[f64],
        c: &mut [f64],
        d: &mut [f64],
    ) -> bool {
        c[0] = 1.0;
        d.fill(0.0);
        true
    }
}

/// A proportional loop `u = k (r − x)` on input 0.
fn proportional(k: f64, r: f64) -> PidLoops {
    PidLoops::new(vec![PidLoop {
        pid: Pid::new(k, 0.0, 0.0).unwrap(),
        measured: SignalRef::Output(0),
        rate: None,
        command: Profile::Constant(r),
        input: 0,
        input_name: "u".into(),
    }])
}

fn options(t_end: f64, sample_time: f64, method: Method) -> SampledOptions {
    SampledOptions {
        t0: 0.0,
        t_end,
        sample_time,
        method: method.into(),
        budget: Budget::default(),
    }
}

#[test]
fn sampled_proportional_control_follows_the_exact_zero_order_hold_discretization() {
    let (a, k, r, dt) = (0.8, 3.0, 1.0, 0.2);
    let plant = FirstOrder { a };
    let no_disturbance = |_t: f64, _x: &[f64], u: &mut [f64]| u.fill(0.0);
    // x_{k+1} = φ x_k + γ u_k, φ = e^{−a T}, γ = (1 − φ)/a, u_k = k (r − x_k).
    let (phi, gamma) = ((-a * dt).exp(), (1.0 - (-a * dt).exp()) / a);
    for (method, tol) in [
        (Method::dopri5(1e-12, 1e-14), 1e-11),
        (Method::rk4(0.01), 1e-9),
    ] {
        let mut c = proportional(k, r);
        let run = simulate_sampled(
            &plant,
            &mut c,
            &[0.0],
            &no_disturbance,
            &options(4.0, dt, method),
            None,
        )
        .unwrap();
        let traj = &run.trajectory;
        assert_eq!(traj.len(), 21);
        let mut x = 0.0;
        for j in 0..traj.len() {
            assert!((traj.t[j] - dt * j as f64).abs() < 1e-14);
            assert!(
                (traj.x[j][0] - x).abs() < tol,
                "{method:?} sample {j}: {} vs {x}",
                traj.x[j][0]
            );
            let u = k * (r - x);
            // The recorded input is the command held over the coming interval.
            assert!((traj.u[j][0] - u).abs() < 10.0 * tol);
            x = phi * x + gamma * u;
        }
        // The controller's signals follow the plant's outputs: y, u_command, u_unlimited.
        assert_eq!(traj.output_names, ["y", "u_command", "u_unlimited"]);
        assert!(run.rhs_evaluations > 0);
    }
}

#[test]
fn the_exact_zero_order_hold_step_is_the_closed_form_discretization() {
    // The same loop on the plant's linearization about x = 0.5 (so f0 = −0.4 is nonzero and
    // the affine term is exercised), stepped by one matrix exponential: the closed form to
    // rounding, and no right-hand side is evaluated.
    let (a, k, r, dt) = (0.8, 3.0, 1.0, 0.2);
    let plant = LinearPlant::linearize(&FirstOrder { a }, &[0.5], &[0.0, 0.0], &[]).unwrap();
    let no_disturbance = |_t: f64, _x: &[f64], u: &mut [f64]| u.fill(0.0);
    let (phi, gamma) = ((-a * dt).exp(), (1.0 - (-a * dt).exp()) / a);
    let mut opts = options(4.0, dt, Method::default());
    opts.method = IntervalMethod::ExactZoh;
    let mut c = proportional(k, r);
    let run =
        simulate_sampled_linear(&plant, &mut c, &[0.0], &no_disturbance, &opts, None).unwrap();
    let traj = &run.trajectory;
    assert_eq!(traj.len(), 21);
    let mut x = 0.0;
    for j in 0..traj.len() {
        assert!(
            (traj.x[j][0] - x).abs() < 1e-14,
            "sample {j}: {} vs {x}",
            traj.x[j][0]
        );
        x = phi * x + gamma * k * (r - x);
    }
    assert_eq!(run.rhs_evaluations, 0);
    assert_eq!(run.step_attempts, 20);
    // A budget of fewer intervals stops it, naming the budget.
    opts.budget.max_steps = Some(5);
    let e =
        simulate_sampled_linear(&plant, &mut c, &[0.0], &no_disturbance, &opts, None).unwrap_err();
    assert!(
        matches!(e, SimError::TooManySteps { max_steps: 5, .. }),
        "{e}"
    );
}

#[test]
fn the_aligned_rk4_steps_are_the_closed_form_rk4_of_each_interval() {
    // ẋ = −a x + u with u held over a sample: s RK4 steps of h = T/s multiply the distance to
    // the interval's fixed point u/a by R(−a h)^s, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 (RK4's
    // stability polynomial, exact for a linear right-hand side).
    let (a, k, r, dt) = (0.8, 3.0, 1.0, 0.2);
    let no_disturbance = |_t: f64, _x: &[f64], u: &mut [f64]| u.fill(0.0);
    for steps in [1, 3] {
        let z = -a * dt / steps as f64;
        let amplification =
            (1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z.powi(4) / 24.0).powi(steps as i32);
        let mut opts = options(4.0, dt, Method::default());
        opts.method = IntervalMethod::Rk4Aligned {
            steps_per_sample: steps,
        };
        let mut c = proportional(k, r);
        let plant = FirstOrder { a };
        let run = simulate_sampled(&plant, &mut c, &[0.0], &no_disturbance, &opts, None).unwrap();
        let traj = &run.trajectory;
        assert_eq!(traj.len(), 21);
        let mut x = 0.0;
        for j in 0..traj.len() {
            assert!(
                (traj.x[j][0] - x).abs() < 1e-14,
                "{steps} steps, sample {j}: {} vs {x}",
                traj.x[j][0]
            );
            let fixed = k * (r - x) / a;
            x = fixed + amplification * (x - fixed);
        }
        assert_eq!(run.step_attempts, 20 * steps);
        assert_eq!(run.rhs_evaluations, 4 * 20 * steps);
        // A budget of fewer steps stops it, naming the budget.
        opts.budget.max_steps = Some(10);
        let e = simulate_sampled(&plant, &mut c, &[0.0], &no_disturbance, &opts, None).unwrap_err();
        assert!(
            matches!(e, SimError::TooManySteps { max_steps: 10, .. }),
            "{e}"
        );
    }
    // No steps, or absurdly many, are refused naming the option.
    for steps in [0, 2_000_000] {
        let mut opts = options(4.0, dt, Method::default());
        opts.method = IntervalMethod::Rk4Aligned {
            steps_per_sample: steps,
        };
        let e = opts.validate().unwrap_err().to_string();
        assert!(e.contains("steps_per_sample"), "{e}");
    }
}

#[test]
fn the_exact_step_refuses_inputs_that_change_between_samples_and_nonlinear_plants() {
    let plant = FirstOrder { a: 0.8 };
    let linear = LinearPlant::linearize(&plant, &[0.0], &[0.0, 0.0], &[]).unwrap();
    let mut opts = options(1.0, 0.25, Method::default());
    opts.method = IntervalMethod::ExactZoh;
    // A disturbance that ramps between samples: the message names it and what to do.
    let ramp = |t: f64, _x: &[f64], u: &mut [f64]| {
        u[0] = 0.0;
        u[1] = t;
    };
    let mut c = proportional(1.0, 0.0);
    let e = simulate_sampled_linear(&linear, &mut c, &[0.0], &ramp, &opts, None).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("input `d` changes between the samples at 0 s and 0.25 s"),
        "{text}"
    );
    assert!(text.contains("dopri5"), "{text}");
    // A step at a sample instant is held over every interval: accepted.
    let step = |t: f64, _x: &[f64], u: &mut [f64]| {
        u[0] = 0.0;
        u[1] = if t >= 0.5 { 1.0 } else { 0.0 };
    };
    simulate_sampled_linear(&linear, &mut c, &[0.0], &step, &opts, None).unwrap();
    // The generic loop has no matrices to step exactly.
    let e = simulate_sampled(&plant, &mut c, &[0.0], &step, &opts, None).unwrap_err();
    assert!(e.to_string().contains("needs a linear plant"), "{e}");
}

#[test]
fn exogenous_inputs_act_continuously_between_samples() {
    // ẋ = sin t with the control input held at zero: x = 1 − cos t at every sample, although
    // the controller runs only every 0.5 s.
    let plant = FirstOrder { a: 0.0 };
    let mut c = OpenLoop::new(vec![0], vec![Profile::Constant(0.0)]).unwrap();
    let sine = Profile::Sine {
        amplitude: 1.0,
        frequency: 1.0 / std::f64::consts::TAU,
        phase: 0.0,
        offset: 0.0,
    };
    let d = |t: f64, _x: &[f64], u: &mut [f64]| {
        u[0] = 0.0;
        u[1] = sine.value(t);
    };
    // 3.2 s is not a whole number of samples: the last record is at 3.2 s without a sample.
    let run = simulate_sampled(
        &plant,
        &mut c,
        &[0.0],
        &d,
        &options(3.2, 0.5, Method::default()),
        None,
    )
    .unwrap();
    let traj = &run.trajectory;
    assert_eq!(traj.t.len(), 8);
    assert_eq!(traj.final_time(), Some(3.2));
    for (t, x) in traj.t.iter().zip(&traj.x) {
        assert!((x[0] - (1.0 - t.cos())).abs() < 1e-7, "t = {t}: {}", x[0]);
    }
}

#[test]
fn a_sampled_run_reports_progress_and_rejects_bad_options() {
    let plant = FirstOrder { a: 1.0 };
    let zero = |_t: f64, _x: &[f64], u: &mut [f64]| u.fill(0.0);
    let mut reached = Vec::new();
    let mut progress = |t: f64| reached.push(t);
    let mut c = proportional(1.0, 1.0);
    simulate_sampled(
        &plant,
        &mut c,
        &[0.0],
        &zero,
        &options(1.0, 0.25, Method::default()),
        Some(&mut progress),
    )
    .unwrap();
    assert_eq!(reached, vec![0.25, 0.5, 0.75, 1.0]);
    let bad = simulate_sampled(
        &plant,
        &mut c,
        &[0.0],
        &zero,
        &options(1.0, 0.0, Method::default()),
        None,
    );
    assert!(
        matches!(
            bad,
            Err(SimError::InvalidOption {
                option: "sample_time",
                ..
            })
        ),
        "{bad:?}"
    );
    // 5e7 samples of 1 state, 2 inputs and 1 output: 5.2 GiB, refused before the run.
    let huge = simulate_sampled(
        &plant,
        &mut c,
        &[0.0],
        &zero,
        &options(5e4, 1e-3, Method::default()),
        None,
    );
    match huge {
        Err(
            e @ SimError::InvalidOption {
                option: "sample_time",
                ..
            },
        ) => {
            let text = e.to_string();
            assert!(
                text.contains("50000001 samples of `first_order`, 5.2 GiB"),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
    let mut wrong = OpenLoop::new(vec![5], vec![Profile::Constant(0.0)]).unwrap();
    let bad = simulate_sampled(
        &plant,
        &mut wrong,
        &[0.0],
        &zero,
        &options(1.0, 0.1, Method::default()),
        None,
    );
    assert!(matches!(
        bad,
        Err(SimError::InvalidOption {
            option: "controller channel",
            ..
        })
    ));
    let mut nan = OpenLoop::new(vec![0], vec![Profile::Constant(f64::NAN)]).unwrap();
    let bad = simulate_sampled(
        &plant,
        &mut nan,
        &[0.0],
        &zero,
        &options(1.0, 0.1, Method::default()),
        None,
    );
    assert!(matches!(bad, Err(SimError::NonFinite { .. })), "{bad:?}");
}

#[test]
fn profiles_take_their_closed_form_values() {
    let step = Profile::Step {
        at: 1.0,
        before: 2.0,
        after: 5.0,
    };
    assert_eq!([step.value(0.99), step.value(1.0)], [2.0, 5.0]);
    let ramp = Profile::Ramp {
        start: 1.0,
        slope: 2.0,
        initial: 1.0,
        end: 3.0,
    };
    assert_eq!(
        [ramp.value(0.0), ramp.value(2.0), ramp.value(9.0)],
        [1.0, 3.0, 5.0]
    );
    // The report's UCALC: U(7) = OMB0·T + 0.5·T²·OMB1 + OMGAB on [TOMB1, TOMB2], else 0.
    let (omb0, omb1, omgab) = (0.01, 0.002, 0.1);
    let spin = Profile::Intervals(vec![Interval {
        from: 2.0,
        to: 6.0,
        coefficients: vec![omgab, omb0, 0.5 * omb1],
    }]);
    assert_eq!(spin.value(1.9), 0.0);
    let t: f64 = 4.0;
    assert!((spin.value(t) - (omb0 * t + 0.5 * t * t * omb1 + omgab)).abs() < 1e-15);
    assert_eq!(spin.value(6.0001), 0.0);
    let table = Profile::PiecewiseLinear(vec![(0.0, 0.0), (1.0, 2.0), (3.0, -2.0)]);
    assert_eq!(
        [
            table.value(-1.0),
            table.value(0.5),
            table.value(2.0),
            table.value(5.0)
        ],
        [0.0, 1.0, 0.0, -2.0]
    );
    let combined = Profile::Sum(vec![
        Profile::Scaled {
            gain: 2.0,
            profile: Box::new(step.clone()),
        },
        Profile::Delayed {
            delay: 1.0,
            profile: Box::new(table.clone()),
        },
        Profile::Product(vec![Profile::Constant(3.0), ramp]),
    ]);
    assert_eq!(combined.value(2.0), 2.0 * 5.0 + 2.0 + 3.0 * 3.0);
    let bad = Profile::Sum(vec![
        Profile::Constant(1.0),
        Profile::Ramp {
            start: 2.0,
            slope: 1.0,
            initial: 0.0,
            end: 1.0,
        },
    ]);
    let e = bad.validate("inputs.a_B1").unwrap_err().to_string();
    assert!(e.contains("inputs.a_B1.sum[1].ramp.end"), "{e}");
}

#[test]
fn a_table_profile_reads_its_columns_from_csv() {
    let dir = std::env::temp_dir().join(format!("gimbalgen-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("motion.csv");
    std::fs::write(&path, "t,roll,pitch\n0,0,1\n2,4,1\n4,0,1\n").unwrap();
    let roll = Profile::from_csv(&path, "t", "roll").unwrap();
    assert_eq!(
        [roll.value(1.0), roll.value(3.0), roll.value(10.0)],
        [2.0, 2.0, 0.0]
    );
    let e = Profile::from_csv(&path, "t", "yaw")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no column `yaw`") && e.contains("roll, pitch"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_table_profile_skips_a_byte_order_mark_and_refuses_an_oversized_file() {
    let dir = std::env::temp_dir().join(format!("gimbalgen-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("excel.csv");
    std::fs::write(&path, "\u{feff}t,roll\n0,0\n2,4\n").unwrap();
    let roll = Profile::from_csv(&path, "t", "roll").unwrap();
    assert_eq!(roll.value(1.0), 2.0);
    let big = dir.join("big.csv");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(gimbalgen_sim::profile::MAX_TABLE_BYTES + 1)
        .unwrap();
    let e = Profile::from_csv(&big, "t", "roll")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("big.csv")
            && e.contains("(67108865 bytes); a profile table may have at most 64 MiB"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A pendulum on a vertically accelerated pivot, `θ̈ = −(g + a)/l sin θ + τ/(m l²)`; inputs
/// `[τ, a]`, output `θ`.
struct Pendulum {
    g: f64,
    l: f64,
    m: f64,
}

impl Model for Pendulum {
    fn name(&self) -> &str {
        "pendulum"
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
        ["tau", "a"][i]
    }
    fn output_name(&self, _: usize) -> &str {
        "theta"
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = x[1];
        xdot[1] = -(self.g + u[1]) / self.l * x[0].sin() + u[0] / (self.m * self.l * self.l);
    }
    fn outputs(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = x[0];
    }
    fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
        0.0
    }
    fn jacobians(&self, _t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        let (g, l, m) = (self.g, self.l, self.m);
        a.copy_from_slice(&[0.0, 1.0, -(g + u[1]) / l * x[0].cos(), 0.0]);
        b.copy_from_slice(&[0.0, 0.0, 1.0 / (m * l * l), -x[0].sin() / l]);
        true
    }
    fn output_jacobians(&self, _: f64, _: &[f64], _: &[f64], c: &mut [f64], d: &mut [f64]) -> bool {
        c.copy_from_slice(&[1.0, 0.0]);
        d.fill(0.0);
        true
    }
}

#[test]
fn a_linear_plant_is_the_taylor_expansion_with_the_scheduled_input_in_a() {
    let p = Pendulum {
        g: 9.81,
        l: 2.0,
        m: 3.0,
    };
    let (g, l, m) = (p.g, p.l, p.m);
    let (x0, u0) = ([0.3, 0.1], [0.5, 1.0]);
    let lin = LinearPlant::linearize(&p, &x0, &u0, &[1]).unwrap();
    // N = ∂A/∂a, exact up to rounding (A is affine in a).
    let n = &lin.scheduled()[0].1;
    let expected_n = [0.0, 0.0, -x0[0].cos() / l, 0.0];
    for (got, want) in n.iter().zip(expected_n) {
        assert!((got - want).abs() < 1e-14, "{n:?}");
    }
    // ẋ = f₀ + (A + Δa N) Δx + B Δu at a nearby point, against the formula by hand.
    let (x, u) = ([0.31, 0.12], [0.7, 1.5]);
    let mut f0 = [0.0; 2];
    p.rhs(0.0, &x0, &u0, &mut f0);
    let (dx, du) = ([x[0] - x0[0], x[1] - x0[1]], [u[0] - u0[0], u[1] - u0[1]]);
    let a10 = -(g + u[1]) / l * x0[0].cos(); // A + Δa·N, row 2, column 1
    let expected = [
        f0[0] + dx[1],
        f0[1] + a10 * dx[0] + du[0] / (m * l * l) - x0[0].sin() / l * du[1],
    ];
    let mut xdot = [0.0; 2];
    lin.rhs(0.0, &x, &u, &mut xdot);
    for i in 0..2 {
        assert!(
            (xdot[i] - expected[i]).abs() < 1e-14,
            "{i}: {} vs {}",
            xdot[i],
            expected[i]
        );
    }
    // The nonlinear right-hand side differs by second-order terms only.
    let mut exact = [0.0; 2];
    p.rhs(0.0, &x, &u, &mut exact);
    assert!((exact[1] - xdot[1]).abs() < 5.0 * (dx[0] * dx[0] + dx[0] * du[1].abs()));
    let mut a = [0.0; 4];
    assert!(lin.jacobian(0.0, &x, &u, &mut a));
    assert!((a[2] - a10).abs() < 1e-15);
}

/// `ẋ = u² x`: `A = u²` is not affine in `u`.
struct Quadratic;

impl Model for Quadratic {
    fn name(&self) -> &str {
        "quadratic"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        0
    }
    fn state_name(&self, _: usize) -> &str {
        "x"
    }
    fn input_name(&self, _: usize) -> &str {
        "u"
    }
    fn output_name(&self, _: usize) -> &str {
        ""
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
        xdot[0] = u[0] * u[0] * x[0];
    }
    fn outputs(&self, _t: f64, _x: &[f64], _u: &[f64], _y: &mut [f64]) {}
    fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
        0.0
    }
    fn jacobians(&self, _t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        a[0] = u[0] * u[0];
        b[0] = 2.0 * u[0] * x[0];
        true
    }
    /// No outputs: nothing to write.
    fn output_jacobians(&self, _: f64, _: &[f64], _: &[f64], _: &mut [f64], _: &mut [f64]) -> bool {
        true
    }
}

#[test]
fn a_model_without_exact_jacobians_has_no_linear_plant() {
    let decay = gimbalgen_test_support::models::Decay { rate: 1.0 };
    let e = LinearPlant::linearize(&decay, &[0.0], &[], &[]).unwrap_err();
    let model = "decay".to_string();
    assert_eq!(e, LinearPlantError::NoJacobians { model }, "{e}");
}

#[test]
fn scheduling_an_input_that_enters_a_nonlinearly_is_refused() {
    let e = LinearPlant::linearize(&Quadratic, &[1.0], &[2.0], &[0]).unwrap_err();
    assert!(matches!(e, LinearPlantError::NotAffine { .. }), "{e}");
    let e = LinearPlant::linearize(&Quadratic, &[1.0], &[2.0], &[3]).unwrap_err();
    assert!(
        matches!(e, LinearPlantError::UnknownInput { index: 3, .. }),
        "{e}"
    );
    let e = LinearPlant::linearize(&Quadratic, &[1.0, 2.0], &[2.0], &[]).unwrap_err();
    assert!(
        matches!(e, LinearPlantError::Size { what: "x0", .. }),
        "{e}"
    );
}

#[test]
fn step_response_numbers_equal_the_closed_forms() {
    // Second order, ζ = 0.3, ω_n = 2: overshoot e^{−πζ/√(1−ζ²)}, peak at π/ω_d.
    let (zeta, wn) = (0.3f64, 2.0f64);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let dt = 1e-4;
    let mut traj = gimbalgen_runtime::Trajectory {
        output_names: vec!["y".into(), "first".into()],
        input_names: vec!["u".into()],
        ..Default::default()
    };
    let tau = 0.5;
    let n = 100_000;
    for j in 0..=n {
        let t = j as f64 * dt;
        let y = 1.0
            - (-zeta * wn * t).exp()
                * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin());
        let first = 1.0 - (-t / tau).exp();
        let u = (t).sin().clamp(-0.5, 0.5);
        traj.t.push(t);
        traj.x.push(vec![]);
        traj.u.push(vec![u]);
        traj.y.push(vec![y, first]);
    }
    let requests = [
        SignalRequest::new("y", Some(1.0)),
        SignalRequest::new("first", Some(1.0)),
    ];
    let s = summarize(&traj, &requests, 0.02, &[(0, (-0.5, 0.5))]).unwrap();
    let overshoot = 100.0 * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    assert!(
        (s.signals[0].overshoot_percent - overshoot).abs() < 1e-4,
        "{}",
        s.signals[0].overshoot_percent
    );
    assert!((s.signals[0].peak_time - std::f64::consts::PI / wd).abs() < 2.0 * dt);
    // First order: within 2% from τ ln 50 on.
    let settle = s.signals[1].settling_time.unwrap();
    assert!((settle - tau * 50f64.ln()).abs() < 2.0 * dt, "{settle}");
    assert!(s.signals[1].overshoot_percent == 0.0);
    // |sin t| ≥ 0.5 on [π/6, 5π/6] and [7π/6, 11π/6] of each period 2π: 10 s hold one and a
    // half periods' worth, 2π, and then [2π + 7π/6, 10].
    let pi = std::f64::consts::PI;
    let expected = 2.0 * pi + (10.0 - 19.0 * pi / 6.0);
    assert!(
        (s.limits[0].time_at_limit - expected).abs() < 1e-3,
        "{}",
        s.limits[0].time_at_limit
    );
    assert!(summarize(&traj, &[SignalRequest::new("zz", None)], 0.02, &[]).is_err());
}
