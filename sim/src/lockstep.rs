//! Sampled closed loops in lockstep: [`LANES`] plants of one family, each with its own
//! parameters and controller, carried between the samples together by the sample-aligned RK4
//! steps ([`IntervalMethod::Rk4Aligned`]) with their right-hand sides in one batched call
//! ([`ModelLanes`]) — what a Monte Carlo sweep of plant parameters runs.
//!
//! Each lane does what [`simulate_sampled`](crate::simulate_sampled) does for it alone, in the
//! same order and with the same arithmetic: its controller runs at every sample on its own
//! measurement, its inputs are its own, its budget is charged alike; so a lane's run is its
//! scalar run exactly when the batched right-hand side is its model's `rhs` exactly (as a
//! generated module's is). A lane that fails (an input, output or state that stops being
//! finite, a used-up budget) fails alone with the error its scalar run gets; the others go on.

use crate::aligned::AlignedRk4Lanes;
use crate::control::Controller;
use crate::sample_loop::SampleLoop;
use crate::sampled::{Charge, IntervalMethod, SampledOptions, SampledRun, check_run, finite_state};
use gimbalgen_runtime::integrate::InputFn;
use gimbalgen_runtime::{LANES, Model, ModelLanes, NoEvents, SimError};

/// The sampled runs of `plants` (models of one family whose right-hand sides `batched`
/// evaluates together, lane `l` those of `plants[l]`, whose outputs and names the lane uses)
/// closed by `controllers`, each from `x0` with the exogenous inputs `exogenous`, over `opts`,
/// whose method must be [`IntervalMethod::Rk4Aligned`]; each lane's result is what
/// [`simulate_sampled`](crate::simulate_sampled) gives it.
pub(crate) fn simulate_sampled_lanes(
    batched: &dyn ModelLanes,
    plants: [&dyn Model; LANES],
    controllers: [&mut dyn Controller; LANES],
    x0: &[f64],
    exogenous: &InputFn<'_>,
    opts: &SampledOptions,
) -> [Result<SampledRun, SimError>; LANES] {
    let IntervalMethod::Rk4Aligned { steps_per_sample } = opts.method else {
        return std::array::from_fn(|_| {
            Err(SimError::InvalidOption {
                option: "integrator",
                value: "lockstep lanes".into(),
                reason: "runs in lockstep take the sample-aligned RK4 steps (rk4_aligned)".into(),
            })
        });
    };
    let mut xs: [Vec<f64>; LANES] = std::array::from_fn(|_| x0.to_vec());
    let mut l = 0;
    let mut states: [State<'_, '_>; LANES] = controllers.map(|controller| {
        let plant = plants[l];
        l += 1;
        // no events start, so the state stays x0
        let mut x = x0.to_vec();
        check_run(plant, x0, opts)
            .and_then(|()| SampleLoop::new(plant, controller, exogenous, opts, &mut x, &NoEvents))
            .map_or_else(State::Failed, |run| State::Running(Box::new(run)))
    });
    let (times, _) = opts.instants();
    let (n, m) = (plants[0].n_states(), plants[0].n_inputs());
    let mut rk4 = AlignedRk4Lanes::new(steps_per_sample, n, m);
    let mut charges: [Charge; LANES] = std::array::from_fn(|_| Charge::new(opts.budget));
    let mut evaluations = 0;
    for (k, &t) in times.iter().enumerate() {
        for (l, state) in states.iter_mut().enumerate() {
            if let State::Running(run) = state
                && let Err(e) = run.at(plants[l], k, &mut xs[l], &NoEvents)
            {
                *state = State::Failed(e);
            }
        }
        let Some(&t_next) = times.get(k + 1) else {
            break;
        };
        for (state, charge) in states.iter_mut().zip(&mut charges) {
            if let State::Running(_) = state
                && let Err(e) = charge.take(rk4.steps(), t)
            {
                *state = State::Failed(e);
            }
        }
        if states.iter().all(|s| matches!(s, State::Failed(_))) {
            break;
        }
        // a failed lane's inputs are left as they were: its state is no longer read
        let input = |l: usize, t: f64, x: &[f64], u: &mut [f64]| {
            if let State::Running(run) = &states[l] {
                run.inputs(t, x, u);
            }
        };
        rk4.advance(batched, (t, t_next), &mut xs, &input);
        evaluations += 4 * rk4.steps();
        for (l, state) in states.iter_mut().enumerate() {
            if let State::Running(_) = state
                && let Err(e) = finite_state(plants[l], t_next, &xs[l])
            {
                *state = State::Failed(e);
            }
        }
    }
    l = 0;
    states.map(|state| {
        l += 1;
        match state {
            State::Running(run) => Ok(run.finish(evaluations, charges[l - 1].steps, None)),
            State::Failed(e) => Err(e),
        }
    })
}

/// Where a lane's run is.
enum State<'c, 'e> {
    Running(Box<SampleLoop<'c, 'e>>),
    Failed(SimError),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Pid, PidLoop, PidLoops, SignalRef};
    use crate::profile::Profile;
    use crate::sampled::{Budget, simulate_sampled};

    /// `ẋ = a·x + u + d`, inputs `[u, d]`, output `x`.
    struct Growth(f64);

    impl Model for Growth {
        gimbalgen_test_support::model_signals!("growth", states: ["x"], inputs: ["u", "d"], outputs: ["y"]);
        fn rhs(&self, _t: f64, x: &[f64], u: &[f64], xdot: &mut [f64]) {
            xdot[0] = self.0 * x[0] + u[0] + u[1];
        }
        fn outputs(&self, _t: f64, x: &[f64], _u: &[f64], y: &mut [f64]) {
            y[0] = x[0];
        }
        fn energy(&self, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
            0.0
        }
    }

    /// The lanes of four [`Growth`] plants, each lane by its own `rhs`.
    struct Lanes([Growth; LANES]);

    impl ModelLanes for Lanes {
        fn rhs_lanes(
            &self,
            t: f64,
            x: &[[f64; LANES]],
            u: &[[f64; LANES]],
            dx: &mut [[f64; LANES]],
        ) {
            for (l, plant) in self.0.iter().enumerate() {
                let mut d = [0.0];
                plant.rhs(t, &[x[0][l]], &[u[0][l], u[1][l]], &mut d);
                dx[0][l] = d[0];
            }
        }
    }

    /// `u = k (1 − y)`.
    fn proportional(k: f64) -> PidLoops {
        PidLoops::new(vec![PidLoop {
            pid: Pid::new(k, 0.0, 0.0).unwrap(),
            measured: SignalRef::Output(0),
            rate: None,
            command: Profile::Constant(1.0),
            input: 0,
            input_name: "u".into(),
        }])
    }

    #[test]
    fn each_lane_runs_as_it_runs_alone_and_a_diverging_lane_fails_alone() {
        // lane 2 grows 1e4 per second under a weak loop: it overflows within the run
        let rates = [-1.0, 0.5, 1e4, -3.0];
        let gains = [2.0, 4.0, 1.0, 0.5];
        let opts = SampledOptions {
            t0: 0.0,
            t_end: 1.0,
            sample_time: 0.05,
            method: IntervalMethod::Rk4Aligned {
                steps_per_sample: 3,
            },
            budget: Budget::default(),
        };
        // a disturbance that changes between samples, which every stage of a step sees
        let exogenous = |t: f64, _x: &[f64], u: &mut [f64]| {
            u[0] = 0.0;
            u[1] = (7.0 * t).sin();
        };
        let x0 = [0.1];
        let plants = rates.map(Growth);
        let alone: Vec<_> = (plants.iter().zip(gains))
            .map(|(p, k)| simulate_sampled(p, &mut proportional(k), &x0, &exogenous, &opts, None))
            .collect();
        let mut controllers = gains.map(proportional);
        let batched = Lanes(rates.map(Growth));
        let together = simulate_sampled_lanes(
            &batched,
            std::array::from_fn(|l| &plants[l] as &dyn Model),
            controllers.each_mut().map(|c| c as &mut dyn Controller),
            &x0,
            &exogenous,
            &opts,
        );
        assert_eq!(together.as_slice(), alone.as_slice());
        assert!(matches!(&together[2], Err(SimError::NonFinite { name, .. }) if name == "x"));
        for l in [0, 1, 3] {
            let run = together[l].as_ref().unwrap();
            assert_eq!(run.trajectory.t.len(), 21);
            assert_eq!(run.rhs_evaluations, 20 * 3 * 4);
        }
    }

    #[test]
    fn a_used_up_budget_fails_every_lane_as_alone_and_other_methods_are_refused() {
        let mut opts = SampledOptions {
            t0: 0.0,
            t_end: 1.0,
            sample_time: 0.1,
            method: IntervalMethod::Rk4Aligned {
                steps_per_sample: 2,
            },
            budget: Budget {
                max_steps: Some(7),
                max_wall_s: None,
            },
        };
        let exogenous = |_: f64, _x: &[f64], u: &mut [f64]| u.fill(0.0);
        let plant = Growth(-1.0);
        let alone = simulate_sampled(
            &plant,
            &mut proportional(1.0),
            &[0.0],
            &exogenous,
            &opts,
            None,
        );
        assert!(matches!(
            alone,
            Err(SimError::TooManySteps { max_steps: 7, .. })
        ));
        let batched = Lanes([-1.0; LANES].map(Growth));
        let run = |opts: &SampledOptions| {
            let mut controllers: [PidLoops; LANES] = std::array::from_fn(|_| proportional(1.0));
            simulate_sampled_lanes(
                &batched,
                [&plant as &dyn Model; LANES],
                controllers.each_mut().map(|c| c as &mut dyn Controller),
                &[0.0],
                &exogenous,
                opts,
            )
        };
        assert!(run(&opts).iter().all(|r| *r == alone));
        opts.method = IntervalMethod::ExactZoh;
        assert!(
            run(&opts)
                .iter()
                .all(|r| matches!(r, Err(SimError::InvalidOption { .. })))
        );
    }
}
