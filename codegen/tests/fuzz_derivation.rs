//! Fuzzes the whole path of a spec: mutants of the shipped specs (and one with speeds, a state
//! order and Dahl friction) go through the loader and validator; each distinct spec that
//! validates is derived (up to one in 100 inputs), and each derived model evaluated at its initial state (right-hand
//! side, mass matrix, outputs, energy, Jacobians). Every input must give a value or an error
//! naming the file, never a panic (`gimbalgen_test_support::fuzz`; `GIMBALGEN_FUZZ_INPUTS`
//! sets the number of inputs).

use std::collections::HashSet;
use std::hash::{DefaultHasher, Hash, Hasher};

use gimbalgen_codegen::{DerivedModel, Evaluator};
use gimbalgen_test_support::fuzz::{campaign, inputs_or};

/// The corpus: every shipped spec and the test spec with speeds and Dahl friction.
fn corpus() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.display().to_string(), text)
        })
        .collect();
    out.sort();
    out.push((
        "instrument_rates.json".into(),
        include_str!("../../model-spec/tests/data/instrument_rates.json").into(),
    ));
    out
}

/// Derives `spec` and evaluates everything at its initial state and zero inputs.
fn derive_and_evaluate(spec: &gimbalgen_spec::Spec) {
    let model = match DerivedModel::derive(spec) {
        Ok(model) => model,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let (ns, ni) = (model.layout.states.len(), model.layout.inputs.len());
    let x = model.layout.initial.clone();
    let u = vec![0.0; ni];
    let eval = Evaluator::new(model);
    let mut ws = eval.workspace();
    let mut xdot = vec![0.0; ns];
    eval.rhs(0.0, &x, &u, &mut xdot, &mut ws);
    let nq = eval.model.layout.n_speeds;
    let mut mass = vec![0.0; nq * nq];
    eval.mass_matrix(0.0, &x, &u, &mut mass, &mut ws);
    let mut y = vec![0.0; eval.model.outputs.len()];
    eval.outputs(0.0, &x, &u, &mut y, &mut ws);
    eval.energy(0.0, &x, &u, &mut ws);
    let (mut a, mut b) = (vec![0.0; ns * ns], vec![0.0; ns * ni]);
    eval.jacobians(0.0, &x, &u, &mut a, &mut b, &mut ws);
}

#[test]
fn mutated_specs_validate_derive_and_evaluate_without_panic() {
    let inputs = inputs_or(50_000);
    // derivation is the expensive part: each distinct valid spec once, one in 100 inputs at most
    let derivations = inputs / 100;
    let mut derived = HashSet::new();
    let mut valid = 0;
    let stats = campaign("specs through derivation", &corpus(), inputs, &mut |text| {
        match gimbalgen_spec::from_str(text, "fuzz.json") {
            Ok(spec) => {
                valid += 1;
                let mut h = DefaultHasher::new();
                serde_json::to_string(&spec).unwrap().hash(&mut h);
                if derived.len() < derivations && derived.insert(h.finish()) {
                    derive_and_evaluate(&spec);
                }
            }
            Err(e) => {
                let shown = e.to_string();
                assert!(shown.starts_with("fuzz.json"), "{shown}");
            }
        }
    });
    eprintln!("{valid} valid, {} derived", derived.len());
    assert_eq!(stats.inputs, inputs);
    assert_eq!(derived.len(), derivations, "too few mutants validate");
}
