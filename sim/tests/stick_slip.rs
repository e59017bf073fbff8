//! Exact stick–slip friction (the `stick_slip` element run by the runtime's `StickSlip`
//! adapter, through the evaluator), against closed forms: breakaway under a ramped torque, the
//! classic stick–slip oscillator's limit cycle, and the tanh law's O(ε) approach to it.

mod common;

use common::{evaluated, wheel};
use gimbalgen_runtime::{
    Chain, Direction, EventOptions, EventTrajectory, Events, InputFn, Method, Model, Response,
    SimOptions, simulate_events,
};
use gimbalgen_sim::hybrid::{Mode, StickSlip};

const FRICTION: &str =
    r#"{ "type": "stick_slip", "coordinate": "theta", "static": 0.5, "kinetic": 0.3 }"#;

fn methods() -> [(&'static str, Method); 3] {
    [
        ("Dormand–Prince", Method::dopri5(1e-11, 1e-13)),
        ("RODAS", Method::rosenbrock(1e-9, 1e-12)),
        ("RK4", Method::rk4(1e-3)),
    ]
}

fn run(
    model: &dyn Model,
    events: &dyn Events,
    input: &InputFn<'_>,
    method: Method,
    t_end: f64,
) -> EventTrajectory {
    let opts = SimOptions::new(0.0, t_end, method);
    simulate_events(
        model,
        &model.initial_state(),
        input,
        &opts,
        events,
        &EventOptions::default(),
    )
    .expect("the run succeeds")
}

#[test]
fn a_body_under_a_ramped_torque_stays_exactly_still_until_breakaway() {
    let (j, rate, fs, fk) = (0.1, 0.2, 0.5, 0.3);
    let plant = evaluated(&wheel(j, 0.0, FRICTION));
    let t_b = fs / rate;
    for (name, method) in methods() {
        let hybrid = StickSlip::new(&plant).unwrap();
        let input = |t: f64, _: &[f64], u: &mut [f64]| {
            u[0] = rate * t;
            u[1] = 0.0;
        };
        let run = run(&hybrid, &hybrid, &input, method, 4.0);
        assert_eq!(run.fired.len(), 1, "{name}: {:?}", run.fired);
        let t_event = run.fired[0].t;
        assert!(
            (t_event - t_b).abs() < 1e-9,
            "{name}: breakaway at {t_event}, closed form {t_b}"
        );
        let traj = &run.trajectory;
        for (t, x) in traj.t.iter().zip(&traj.x) {
            if *t < t_event {
                assert!(
                    x[0] == 0.0 && x[1] == 0.0,
                    "{name}: moved before breakaway: {x:?} at {t}"
                );
            }
        }
        // J θ̈ = r t − F_k after breakaway, from rest at t_b
        let t = 4.0;
        let rate_exact = (rate * (t * t - t_b * t_b) / 2.0 - fk * (t - t_b)) / j;
        let angle_exact = (rate * ((t * t * t - t_b.powi(3)) / 3.0 - t_b * t_b * (t - t_b)) / 2.0
            - fk * (t - t_b).powi(2) / 2.0)
            / j;
        let x = traj.final_state().unwrap();
        assert!(
            (x[1] - rate_exact).abs() < 1e-8,
            "{name}: rate {} vs {rate_exact}",
            x[1]
        );
        assert!(
            (x[0] - angle_exact).abs() < 1e-8,
            "{name}: angle {} vs {angle_exact}",
            x[0]
        );
        assert_eq!(hybrid.modes(), [Mode::Forward], "{name}");
    }
}

/// The event at which a sliding wheel's rate peaks: its spring torque falls through the
/// kinetic friction torque.
struct PeakRate {
    spring: f64,
    drive_rate: f64,
    kinetic: f64,
    peaks: std::cell::RefCell<Vec<f64>>,
}

impl Events for PeakRate {
    fn n_events(&self) -> usize {
        1
    }
    fn direction(&self, _: usize) -> Direction {
        Direction::Falling
    }
    fn event_name(&self, _: usize) -> String {
        "peak rate".into()
    }
    fn values(&self, t: f64, x: &[f64], _: &[f64], g: &mut [f64]) {
        g[0] = self.spring * (self.drive_rate * t - x[0]) - self.kinetic;
    }
    fn handle(&self, _: &[usize], _: f64, x: &mut [f64], _: &[f64]) -> Response {
        self.peaks.borrow_mut().push(x[1]);
        Response::Continue
    }
}

#[test]
fn the_stick_slip_oscillator_runs_into_its_closed_form_limit_cycle() {
    // J θ̈ = k (w t − θ) − F: sticks until the spring torque reaches F_s, slides against F_k
    let (j, k, w, fs, fk): (f64, f64, f64, f64, f64) = (0.01, 1.0, 0.1, 0.5, 0.3);
    let omega = (k / j).sqrt();
    let slip = 2.0 / omega * (std::f64::consts::PI - (omega * (fs - fk) / (k * w)).atan());
    let stick = 2.0 * (fs - fk) / (k * w);
    let first = fs / (k * w);
    let r = (((fs - fk) / k).powi(2) + (w / omega).powi(2)).sqrt();
    let peak = w + r * omega;
    let plant = evaluated(&wheel(j, k, FRICTION));
    let input = |t: f64, _: &[f64], u: &mut [f64]| {
        u[0] = 0.0;
        u[1] = w * t;
    };
    for (name, method) in [
        ("Dormand–Prince", Method::dopri5(1e-12, 1e-14)),
        ("RODAS", Method::rosenbrock(1e-11, 1e-14)),
    ] {
        let hybrid = StickSlip::new(&plant).unwrap();
        let peaks = PeakRate {
            spring: k,
            drive_rate: w,
            kinetic: fk,
            peaks: Default::default(),
        };
        let run = run(&hybrid, &Chain(&hybrid, &peaks), &input, method, 22.0);
        // breakaway, peak, rest, per cycle
        let friction: Vec<f64> = run
            .fired
            .iter()
            .filter(|f| f.events.contains(&0))
            .map(|f| f.t)
            .collect();
        assert!(friction.len() >= 8, "{name}: {:?}", run.fired);
        for (c, pair) in friction.chunks_exact(2).enumerate() {
            let breakaway = first + c as f64 * (slip + stick);
            let rest = breakaway + slip;
            let rel = |got: f64, want: f64| (got - want).abs() / (slip + stick);
            assert!(
                rel(pair[0], breakaway) < 1e-8,
                "{name}: breakaway {c} at {} vs {breakaway}",
                pair[0]
            );
            assert!(
                rel(pair[1], rest) < 1e-8,
                "{name}: rest {c} at {} vs {rest}",
                pair[1]
            );
        }
        let periods: Vec<f64> = friction
            .windows(3)
            .step_by(2)
            .map(|p| p[2] - p[0])
            .collect();
        for p in &periods {
            assert!(
                (p - (slip + stick)).abs() / (slip + stick) < 1e-8,
                "{name}: period {p}"
            );
        }
        let peaks = peaks.peaks.borrow();
        assert_eq!(peaks.len(), friction.len() / 2, "{name}");
        for p in peaks.iter() {
            assert!(
                (p - peak).abs() / peak < 1e-8,
                "{name}: peak rate {p} vs {peak}"
            );
        }
        println!(
            "{name}: {} cycles, {} steps, period {:.12} s (closed form {:.12} s)",
            periods.len(),
            run.stats.accepted,
            periods[0],
            slip + stick
        );
    }
}

#[test]
fn with_equal_static_and_kinetic_friction_the_tanh_law_approaches_the_hybrid_one_as_eps() {
    // the wheel's spring dragged to and fro, 0.5 sin t: it sticks while the spring torque is
    // below F and slips otherwise; `−F tanh(θ̇/ε)` creeps through the stick phases at O(ε)
    let (j, k, f) = (0.01, 1.0, 0.3);
    let input = |t: f64, _: &[f64], u: &mut [f64]| {
        u[0] = 0.0;
        u[1] = 0.5 * t.sin();
    };
    let t_end = 12.0;
    let method = Method::rosenbrock(1e-9, 1e-12);
    let exact = r#"{ "type": "stick_slip", "coordinate": "theta", "static": 0.3, "kinetic": 0.3 }"#;
    let plant = evaluated(&wheel(j, k, exact));
    let hybrid = StickSlip::new(&plant).unwrap();
    let reference = run(&hybrid, &hybrid, &input, method, t_end);
    let theta = reference.trajectory.final_state().unwrap()[0];
    let hybrid_steps = reference.stats.accepted;
    let mut errors = Vec::new();
    for eps in [1e-3, 1e-4, 1e-5] {
        let coulomb = format!(
            r#"{{ "type": "coulomb", "coordinate": "theta", "torque": {f}, "smoothing": {eps} }}"#
        );
        let smooth = evaluated(&wheel(j, k, &coulomb));
        let run = run(&smooth, &gimbalgen_runtime::NoEvents, &input, method, t_end);
        let err = (run.trajectory.final_state().unwrap()[0] - theta).abs();
        println!(
            "ε = {eps:e}: |θ_tanh − θ_hybrid| = {err:.3e} rad ({:.2} ε), {} steps vs the hybrid's {hybrid_steps}",
            err / eps,
            run.stats.accepted
        );
        assert!(
            run.stats.accepted > 2 * hybrid_steps,
            "ε = {eps}: {} steps",
            run.stats.accepted
        );
        errors.push(err / eps);
    }
    // O(ε): the error over ε stays within a band as ε shrinks a hundredfold
    let (lo, hi) = errors
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), e| (l.min(*e), h.max(*e)));
    assert!(hi < 3.0 * lo && hi < 1e3, "error / ε = {errors:?}");
}
