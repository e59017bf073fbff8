//! `simulate_ensemble` against independent scalar runs: every member of an ensemble of the
//! balloon model (its own parameters, initial state and inputs; seven members, so the last
//! group of four has a spare lane) ends where the runtime's own RK4 stepper takes it with the
//! same step, through the generated batched right-hand side and through the lane-by-lane
//! fallback of a family without one; a member that blows up fails alone.

use gimbalgen_models::balloon_pointing as balloon;
use gimbalgen_runtime::{Model, ModelFamily, ParamError, Rk4, SimError, Stepper};
use gimbalgen_sim::ensemble::EnsembleError;
use gimbalgen_sim::{EnsembleMember, EnsembleOptions, simulate_ensemble};
use gimbalgen_test_support::Rng;

/// The balloon family without its batched right-hand side (the default `instantiate_lanes`).
struct ScalarOnly;

impl ModelFamily for ScalarOnly {
    fn name(&self) -> &'static str {
        balloon::Family.name()
    }
    fn spec_file(&self) -> &'static str {
        balloon::Family.spec_file()
    }
    fn spec_digest(&self) -> &'static str {
        balloon::Family.spec_digest()
    }
    fn param_names(&self) -> &'static [&'static str] {
        balloon::Family.param_names()
    }
    fn param_units(&self) -> &'static [&'static str] {
        balloon::Family.param_units()
    }
    fn default_params(&self) -> Vec<f64> {
        balloon::Family.default_params()
    }
    fn instantiate(&self, params: &[f64]) -> Result<Box<dyn Model + Send + Sync>, ParamError> {
        balloon::Family.instantiate(params)
    }
}

/// Seven members: the cable length and the payload's roll inertia up to ±5 % off, its pitch
/// and yaw inertias (kept equal, so the triangle inequality holds) drawn from the Monte Carlo's
/// range, small random states and torques.
fn members() -> Vec<EnsembleMember> {
    let mut rng = Rng::new(2026);
    let names = balloon::PARAM_NAMES;
    (0..7)
        .map(|_| {
            let mut params = balloon::Params::DEFAULT.to_array().to_vec();
            let pitch_yaw = rng.uniform(1795.0, 1865.0);
            for (p, name) in params.iter_mut().zip(names) {
                match name {
                    "LC" | "IP11" => *p *= 1.0 + rng.uniform(-0.05, 0.05),
                    "IP22" | "IP33" => *p = pitch_yaw,
                    _ => {}
                }
            }
            let x0 = (0..balloon::N_STATES)
                .map(|_| rng.uniform(-0.01, 0.01))
                .collect();
            let u = (0..balloon::N_INPUTS)
                .map(|_| rng.uniform(-1.0, 1.0))
                .collect();
            EnsembleMember { params, x0, u }
        })
        .collect()
}

/// Member `m`'s final state by the runtime's RK4 stepper over `opts`.
fn scalar_run(m: &EnsembleMember, opts: &EnsembleOptions) -> Vec<f64> {
    let model = balloon::Family.instantiate(&m.params).unwrap();
    let u = m.u.clone();
    let input = move |_t: f64, _x: &[f64], out: &mut [f64]| out.copy_from_slice(&u);
    let mut rk4 = Rk4::new(&*model, opts.t0, &m.x0, &input, opts.step).unwrap();
    rk4.set_stop_time(opts.t_end).unwrap();
    while !rk4.is_finished() {
        rk4.step().unwrap();
    }
    rk4.x().to_vec()
}

const OPTS: EnsembleOptions = EnsembleOptions {
    t0: 0.0,
    t_end: 2.0,
    step: 0.01,
    record_every: 50,
};

#[test]
fn every_member_ends_where_its_own_scalar_rk4_run_ends() {
    let members = members();
    for family in [&balloon::Family as &dyn ModelFamily, &ScalarOnly] {
        let runs = simulate_ensemble(family, &members, &OPTS).unwrap();
        assert_eq!(runs.len(), members.len());
        for (k, (run, m)) in runs.iter().zip(&members).enumerate() {
            assert!(run.failure.is_none(), "member {k}: {:?}", run.failure);
            assert_eq!(run.t, [0.0, 0.5, 1.0, 1.5, 2.0], "member {k}");
            assert_eq!(run.x[0], m.x0);
            let want = scalar_run(m, &OPTS);
            let got = run.x.last().unwrap();
            let scale = want.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            assert!(scale > 1e-4, "member {k} moved: {want:?}");
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-12 * scale,
                    "member {k}, state {}: {g} ensemble, {w} scalar ({})",
                    balloon::STATE_NAMES[i],
                    family.name()
                );
            }
        }
        // the members differ: the ensemble is not one run copied
        assert_ne!(runs[0].x.last(), runs[6].x.last());
    }
}

#[test]
fn a_member_that_blows_up_fails_alone() {
    let mut members = members();
    members[1].x0[0] = 1e300;
    let runs = simulate_ensemble(&balloon::Family, &members, &OPTS).unwrap();
    let failure = runs[1].failure.as_ref().expect("member 1 fails");
    assert!(matches!(failure, SimError::NonFinite { .. }), "{failure}");
    assert!(runs[1].x.len() < runs[0].x.len());
    for k in [0, 2, 3, 4] {
        assert!(runs[k].failure.is_none(), "member {k}");
        assert_eq!(runs[k].x.last().unwrap(), &scalar_run(&members[k], &OPTS));
    }
}

#[test]
fn bad_members_and_options_are_refused_with_the_member_named() {
    let mut members = members();
    members[5].x0.pop();
    let err = simulate_ensemble(&balloon::Family, &members, &OPTS).unwrap_err();
    assert!(
        matches!(err, EnsembleError::Member { member: 5, .. }),
        "{err}"
    );
    let mut members = self::members();
    members[6].params.push(1.0);
    let err = simulate_ensemble(&balloon::Family, &members, &OPTS).unwrap_err();
    assert!(err.to_string().starts_with("ensemble member 6:"), "{err}");
    let bad = EnsembleOptions { step: 0.0, ..OPTS };
    let err = simulate_ensemble(&balloon::Family, &self::members(), &bad).unwrap_err();
    assert!(matches!(err, EnsembleError::Options(_)), "{err}");
}
