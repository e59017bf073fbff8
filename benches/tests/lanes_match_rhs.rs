//! The batched right-hand side `rhs_lanes` of every model generated with it — each shipped
//! model that has it (`gimbalgen_models::LANES_MODELS`, `Emission::Tuned`: library sines lane by lane) and each benchmark chain
//! (`Emission::Fma`: on a CPU with FMA and AVX2 `rhs` runs `rhs_fma` and `rhs_lanes` its
//! fused copy with the vectorized `sin_lanes`, `cos_lanes`) — gives every lane exactly (bit for
//! bit) what the scalar `rhs` gives that lane's state, input and parameters; a NaN or an
//! infinity in one lane changes no other lane.

use gimbalgen_test_support::Rng;

/// Whether `a` and `b` are the same `f64` (any NaN equals any NaN).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Checks `rhs_lanes` of module `$m` against `rhs` lane by lane; lane 1 gets a NaN
/// state and lane 2 an infinite one when `$poison`.
macro_rules! check_lanes {
    ($m:path, $seed:expr, $poison:expr) => {{
        use $m as m;
        const L: usize = m::LANES;
        let mut rng = Rng::new($seed);
        let mut xs: [[f64; m::N_STATES]; L] = std::array::from_fn(|_| rng.state());
        let us: [[f64; m::N_INPUTS]; L] = std::array::from_fn(|_| rng.input());
        // each lane its own parameters: the defaults scaled by 1 + 1 % per lane
        let ps: [m::Params; L] = std::array::from_fn(|l| {
            let values = m::Params::DEFAULT
                .to_array()
                .map(|v| v * (1.0 + 0.01 * l as f64));
            m::Params::from_array(&values)
        });
        if $poison && m::N_STATES > 0 {
            xs[1][m::N_STATES - 1] = f64::NAN;
            xs[2][0] = f64::INFINITY;
        }
        let x: [[f64; L]; m::N_STATES] = std::array::from_fn(|i| std::array::from_fn(|l| xs[l][i]));
        let u: [[f64; L]; m::N_INPUTS] = std::array::from_fn(|i| std::array::from_fn(|l| us[l][i]));
        let t = 0.375;
        let mut batched = [[0.0; L]; m::N_STATES];
        m::rhs_lanes(t, &x, &u, &ps, &mut batched);
        for l in 0..L {
            let mut single = [0.0; m::N_STATES];
            m::rhs(t, &xs[l], &us[l], &ps[l], &mut single);
            for i in 0..m::N_STATES {
                assert!(
                    same(batched[i][l], single[i]),
                    "{} ({} lanes, poisoned {}): lane {l}, xdot[{i}] = {} batched, {} single",
                    m::NAME,
                    L,
                    $poison,
                    batched[i][l],
                    single[i]
                );
            }
            if $poison && l != 1 && l != 2 {
                assert!(
                    single.iter().all(|v| v.is_finite()),
                    "{}: lane {l}",
                    m::NAME
                );
            }
        }
        if $poison && m::N_STATES > 0 {
            assert!(
                (0..m::N_STATES).any(|i| !batched[i][1].is_finite()),
                "{}",
                m::NAME
            );
        }
    }};
}

/// Every check for module `$m`: clean and poisoned, two draws each.
macro_rules! check_model {
    ($m:path) => {{
        for seed in [11, 12] {
            check_lanes!($m, seed, false);
            check_lanes!($m, seed, true);
        }
        1
    }};
}

#[test]
fn every_shipped_models_lanes_equal_its_scalar_rhs_bit_for_bit() {
    check_model!(gimbalgen_models::balloon_pointing);
    check_model!(gimbalgen_models::balloon_pointing_dahl);
    // those two are the shipped models generated with lanes
    let with_lanes: Vec<&str> = gimbalgen_models::MODELS
        .iter()
        .filter(|f| {
            let defaults = f.default_params();
            f.instantiate_lanes([defaults.as_slice(); gimbalgen_runtime::LANES])
                .unwrap()
                .is_some()
        })
        .map(|f| f.name())
        .collect();
    assert_eq!(with_lanes, gimbalgen_models::LANES_MODELS);
}

#[test]
fn every_chains_lanes_equal_its_fused_scalar_rhs_bit_for_bit() {
    let mut checked = 0;
    macro_rules! chain {
        ($m:ident) => {
            checked += check_model!(gimbalgen_benches::$m)
        };
    }
    gimbalgen_benches::for_each_model!(chain);
    assert_eq!(checked, gimbalgen_benches::chain::CHAIN_SIZES.len());
}
