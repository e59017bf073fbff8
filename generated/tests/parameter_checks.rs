//! Generated modules check parameter values with the spec's physical requirements: every
//! shipped model's defaults pass, `Family::instantiate` refuses values the spec validator would
//! refuse as defaults (naming the spec field and the parameters), and the emitted
//! `check_parameters` agrees with the evaluator's `check_params` (the validator's rules on the
//! same list) on random parameter values.

use gimbalgen_codegen::Evaluator;
use gimbalgen_models::double_pendulum as dp;
use gimbalgen_runtime::{ModelFamily, ParamError};
use gimbalgen_test_support::Rng;

#[test]
fn a_negative_moment_of_inertia_is_refused_naming_the_field_and_parameter() {
    let mut p = dp::Params::default();
    assert_eq!(dp::check_parameters(&p), Ok(()));
    p.I2 = -10.0;
    let e = dp::check_parameters(&p).unwrap_err();
    assert_eq!(e.path, "bodies[1].inertia.xx");
    assert_eq!(e.params, ["I2"]);
    let e = dp::Family.instantiate(&p.to_array()).err().unwrap();
    let ParamError::Invalid(e) = e else {
        panic!("{e}")
    };
    assert_eq!(
        e.to_string(),
        "bodies[1].inertia.xx: a moment of inertia must be >= 0 (model `double_pendulum`)"
    );
}

#[test]
fn a_negative_mass_and_a_broken_triangle_inequality_are_refused() {
    let p = dp::Params {
        m1: -1.0,
        ..dp::Params::default()
    };
    assert_eq!(dp::check_parameters(&p).unwrap_err().path, "bodies[0].mass");
    // A mass of 0 is a massless link, allowed.
    let p = dp::Params {
        m1: 0.0,
        ..dp::Params::default()
    };
    assert_eq!(dp::check_parameters(&p), Ok(()));
    // The balloon's gondola is nearly a disk: IG11 = 3425 against IG22 + IG33 = 3426.
    use gimbalgen_models::balloon_pointing as bp;
    let p = bp::Params {
        IG11: 3500.0,
        ..bp::Params::default()
    };
    let e = bp::check_parameters(&p).unwrap_err();
    assert_eq!(e.path, "bodies[2].inertia");
    assert!(e.requirement.contains("yy + zz >= xx"), "{e}");
    assert!(e.params.contains(&"IG11"), "{e:?}");
}

macro_rules! agree {
    ($m:ident, $rng:expr) => {{
        use gimbalgen_models::$m as m;
        let spec = gimbalgen_spec::load(std::path::Path::new(m::SPEC_FILE)).unwrap();
        let mut eval = Evaluator::from_spec(&spec).unwrap();
        let defaults = m::Params::default().to_array();
        assert_eq!(
            m::check_parameters(&m::Params::default()),
            Ok(()),
            "{}",
            m::NAME
        );
        assert_eq!(eval.check_params(), Ok(()), "{}", m::NAME);
        let (mut accepted, mut refused) = (0, 0);
        for k in 0..200 {
            // Each value scaled by a factor in [-0.3, 1.7] (signs flip, bounds cross), or
            // every other draw in [0.98, 1.02] (near the defaults, where tight bounds, like a
            // disk's moments, are still crossed now and then).
            let (low, high) = if k % 2 == 0 {
                (-0.3, 1.7)
            } else {
                (0.98, 1.02)
            };
            let values: [f64; m::N_PARAMS] =
                std::array::from_fn(|i| defaults[i] * $rng.uniform(low, high));
            eval.params = values.to_vec();
            let emitted = m::check_parameters(&m::Params::from_array(&values));
            let evaluated = eval.check_params();
            assert_eq!(
                emitted.is_ok(),
                evaluated.is_ok(),
                "{}: {values:?}: emitted {emitted:?}, evaluator {evaluated:?}",
                m::NAME
            );
            if let (Err(a), Err(b)) = (&emitted, &evaluated) {
                // Both blame the same quantity (an inertia entry or the tensor as a whole).
                let (a, b) = (a.path.as_ref(), b.path.as_str());
                let root = |p: &str| p.split(".inertia").next().unwrap_or(p).to_string();
                assert_eq!(root(a), root(b), "{}: {values:?}", m::NAME);
                refused += 1;
            } else {
                accepted += 1;
            }
        }
        (m::NAME, accepted, refused)
    }};
}

#[test]
fn emitted_checks_agree_with_the_evaluator_for_every_shipped_model() {
    let mut rng = Rng::new(12);
    let mut results = Vec::new();
    macro_rules! check {
        ($m:ident) => {
            results.push(agree!($m, rng))
        };
    }
    gimbalgen_models::for_each_model!(check);
    // Every model with a mass parameter gets draws of both kinds.
    let total_refused: usize = results.iter().map(|r| r.2).sum();
    let total_accepted: usize = results.iter().map(|r| r.1).sum();
    println!("{results:?}");
    assert!(total_refused > 200 && total_accepted > 100, "{results:?}");
}
