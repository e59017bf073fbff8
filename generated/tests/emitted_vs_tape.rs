//! The second computation path: for every shipped model, the emitted Rust functions equal the
//! evaluator's tapes of the same derivation at 100 random states.

use gimbalgen_codegen::Evaluator;
use gimbalgen_test_support::Rng;

fn assert_close(what: &str, emitted: &[f64], tape: &[f64]) {
    for (i, (a, b)) in emitted.iter().zip(tape).enumerate() {
        let scale = 1f64.max(a.abs()).max(b.abs());
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "{what}[{i}]: emitted {a} vs tape {b}"
        );
    }
}

macro_rules! check_model {
    ($m:ident, $rng:expr) => {{
        use gimbalgen_models::$m as m;
        let spec = gimbalgen_spec::load(std::path::Path::new(m::SPEC_FILE)).unwrap();
        let eval = Evaluator::from_spec(&spec).unwrap();
        let p = m::Params::default();
        assert_eq!(eval.params, p.to_array().to_vec());
        let mut ws = eval.workspace();
        for _ in 0..100 {
            let t = $rng.uniform(0.0, 5.0);
            let x: [f64; m::N_STATES] = std::array::from_fn(|_| $rng.uniform(-2.0, 2.0));
            let u: [f64; m::N_INPUTS] = std::array::from_fn(|_| $rng.uniform(-3.0, 3.0));
            let mut a = [0.0; m::N_STATES];
            let mut b = [0.0; m::N_STATES];
            m::rhs(t, &x, &u, &p, &mut a);
            eval.rhs(t, &x, &u, &mut b, &mut ws);
            assert_close(concat!(stringify!($m), " rhs"), &a, &b);

            let mut mm = [[0.0; m::N_SPEEDS]; m::N_SPEEDS];
            let mut mt = vec![0.0; m::N_SPEEDS * m::N_SPEEDS];
            m::mass_matrix(t, &x, &u, &p, &mut mm);
            eval.mass_matrix(t, &x, &u, &mut mt, &mut ws);
            assert_close(
                concat!(stringify!($m), " mass_matrix"),
                mm.as_flattened(),
                &mt,
            );

            let mut fa = [0.0; m::N_SPEEDS];
            let mut fb = [0.0; m::N_SPEEDS];
            m::forcing(t, &x, &u, &p, &mut fa);
            eval.forcing(t, &x, &u, &mut fb, &mut ws);
            assert_close(concat!(stringify!($m), " forcing"), &fa, &fb);

            let mut ya = [0.0; m::N_OUTPUTS];
            let mut yb = [0.0; m::N_OUTPUTS];
            m::outputs(t, &x, &u, &p, &mut ya);
            eval.outputs(t, &x, &u, &mut yb, &mut ws);
            assert_close(concat!(stringify!($m), " outputs"), &ya, &yb);

            let ea = m::energy(t, &x, &u, &p);
            let eb = eval.energy(t, &x, &u, &mut ws);
            assert_close(concat!(stringify!($m), " energy"), &[ea], &[eb]);
        }
        stringify!($m)
    }};
}

#[test]
fn emitted_functions_equal_the_evaluator_tape_for_every_shipped_model() {
    let mut rng = Rng::new(7);
    let mut checked = Vec::new();
    macro_rules! check {
        ($m:ident) => {
            checked.push(check_model!($m, rng))
        };
    }
    gimbalgen_models::for_each_model!(check);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models");
    let mut shipped: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "json")
                .then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    shipped.sort();
    let mut checked: Vec<String> = checked.iter().map(|s| s.to_string()).collect();
    checked.sort();
    assert_eq!(
        checked, shipped,
        "every shipped model must be in the registry"
    );
}
