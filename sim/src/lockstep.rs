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
            .map_or_else(State::Failed, State::Running)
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
    Running(SampleLoop<'c, 'e>),
    Failed(SimError),
}
