//! The chain family's emitted code: its op counts (the 16-link `rhs` under 4,200, below
//! CasADi's 4,620 operations for the symbolic articulated-body algorithm on the same chain),
//! its values against the evaluator tape of the same spec, and the default emission against
//! the emission before tuning (`baseline`).

use gimbalgen_benches::chain::{CHAIN_SIZES, chain_name, chain_spec_json};
use gimbalgen_benches::{Family, ModelInfo, ModelVisitor, chain_16, models, visit_models};
use gimbalgen_codegen::DerivedModel;
use gimbalgen_test_support::Rng;

/// CasADi's operation count for the articulated-body `rhs` of the 16-link chain.
const CASADI_CHAIN_16_OPS: usize = 4620;

#[test]
fn chain_16_rhs_has_fewer_operations_than_casadi_aba() {
    let mut chain_16_ops = None;
    for n in CHAIN_SIZES {
        let name = chain_name(n);
        let spec = gimbalgen_spec::from_str(&chain_spec_json(n), &format!("{name}.json"))
            .unwrap_or_else(|e| panic!("the chain spec is invalid: {e}"));
        let ops = DerivedModel::derive(&spec)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .rhs_ops();
        println!("{name}: rhs {ops}");
        let generated = models()
            .into_iter()
            .find(|m| m.name == name)
            .unwrap_or_else(|| panic!("{name} was not generated"));
        assert_eq!(
            generated.rhs_ops,
            ops.total(),
            "{name}: the emitted count differs from a fresh derivation"
        );
        if n == 16 {
            chain_16_ops = Some(ops.total());
        }
    }
    let ops =
        chain_16_ops.unwrap_or_else(|| panic!("16 is not among the chain sizes {CHAIN_SIZES:?}"));
    assert_eq!(ops, chain_16::RHS_OPS, "chain_16's emitted count");
    assert!(
        ops < 4200,
        "chain_16 rhs has {ops} operations; it must stay under 4200 (CasADi: {CASADI_CHAIN_16_OPS})"
    );
}

/// Compares each chain's emitted `rhs` with its tape at random states.
struct AgainstTape {
    states: usize,
    checked: Vec<&'static str>,
}

impl ModelVisitor for AgainstTape {
    fn visit<const NS: usize, const NI: usize>(
        &mut self,
        model: &ModelInfo,
        rhs: impl Fn(f64, &[f64; NS], &[f64; NI], &mut [f64; NS]),
    ) {
        if model.family == Family::Shipped {
            return;
        }
        let eval = model
            .evaluator()
            .unwrap_or_else(|e| panic!("{}: {e}", model.name));
        let mut ws = eval.workspace();
        let mut rng = Rng::new(2024);
        for _ in 0..self.states {
            let (t, x, u) = (rng.uniform(0.0, 10.0), rng.state::<NS>(), rng.input::<NI>());
            let (mut emitted, mut tape) = ([0.0; NS], [0.0; NS]);
            rhs(t, &x, &u, &mut emitted);
            eval.rhs(t, &x, &u, &mut tape, &mut ws);
            for (i, (a, b)) in emitted.iter().zip(&tape).enumerate() {
                let rel = (a - b).abs() / 1f64.max(a.abs()).max(b.abs());
                assert!(
                    rel < 1e-12,
                    "{}: xdot[{i}] emitted {a} vs tape {b} at x = {x:?}, u = {u:?}",
                    model.name
                );
            }
        }
        self.checked.push(model.name);
    }
}

#[test]
fn emitted_chain_rhs_equals_the_evaluator_tape_at_random_states() {
    let mut check = AgainstTape {
        states: 20,
        checked: Vec::new(),
    };
    visit_models(&mut check);
    let mut want: Vec<String> = CHAIN_SIZES.iter().map(|&n| chain_name(n)).collect();
    want.sort();
    check.checked.sort();
    assert_eq!(check.checked, want, "every chain is checked");
}

/// The chains' emission (`Emission::Fma`: on x86-64 with FMA the fused variant, own sine/cosine)
/// and the baseline one compute the same `rhs`, to the rounding of the fused operations.
macro_rules! tuned_equals_baseline {
    ($m:ident) => {{
        use gimbalgen_benches::{baseline::$m as baseline, $m as tuned};
        let mut rng = Rng::new(99);
        for _ in 0..50 {
            let (x, u) = (
                rng.state::<{ tuned::N_STATES }>(),
                rng.input::<{ tuned::N_INPUTS }>(),
            );
            let (mut a, mut b) = ([0.0; tuned::N_STATES], [0.0; tuned::N_STATES]);
            tuned::rhs(0.5, &x, &u, &tuned::Params::default(), &mut a);
            baseline::rhs(0.5, &x, &u, &baseline::Params::default(), &mut b);
            for (i, (a, b)) in a.iter().zip(&b).enumerate() {
                let rel = (a - b).abs() / 1f64.max(a.abs()).max(b.abs());
                assert!(
                    rel < 1e-12,
                    "{}: xdot[{i}] tuned {a} vs baseline {b}",
                    tuned::NAME
                );
            }
        }
    }};
}

#[test]
fn tuned_chain_rhs_equals_the_baseline_emission() {
    tuned_equals_baseline!(chain_4);
    tuned_equals_baseline!(chain_16);
}
