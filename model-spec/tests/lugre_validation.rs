//! A LuGre friction's numbers and state are checked: each rule broken on its own is rejected
//! with the field path and what is wrong; its state is a declared name, in the state order and
//! usable in formulas.

use gimbalgen_spec::{Force, NameRef, SpecError, from_str};
use serde_json::{Value, json};

/// A wheel on a bearing with a LuGre friction at `forces[1]` (the paper's numbers).
fn base() -> Value {
    json!({
        "name": "lugre_test",
        "parameters": [
            { "name": "sigma0", "value": 1e5 },
            { "name": "Fc", "value": 1.0 },
            { "name": "Fs", "value": 1.5 }
        ],
        "inputs": [{ "name": "tau" }],
        "bodies": [
            {
                "name": "wheel", "parent": "base",
                "joint": { "type": "revolute", "axis": "z", "coordinate": "theta" },
                "mass": 1, "inertia": { "xx": 1, "yy": 1, "zz": 1 }
            },
            {
                "name": "arm", "parent": "wheel",
                "joint": { "type": "revolute", "axis": "x", "coordinate": { "name": "held", "locked": 0 } },
                "mass": 1, "inertia": { "xx": 1, "yy": 1, "zz": 1 }
            }
        ],
        "forces": [
            { "type": "actuator", "coordinate": "theta", "torque": "tau" },
            {
                "type": "lugre", "coordinate": "theta", "state": "z",
                "stiffness": "sigma0", "micro_damping": "sqrt(sigma0)", "viscous": 0.4,
                "coulomb": "Fc", "static": "Fs", "stribeck": 0.001
            }
        ],
        "outputs": [{ "name": "bristle_torque", "value": "sigma0 * z" }]
    })
}

/// The base spec with `forces[1].<field>` set to `value`.
fn with(field: &str, value: Value) -> Value {
    let mut spec = base();
    spec["forces"][1][field] = value;
    spec
}

/// The spec is rejected with a problem at `path` whose message contains every one of `words`.
fn rejected(spec: &Value, path: &str, words: &[&str]) -> SpecError {
    let err = from_str(&spec.to_string(), "test.json").expect_err("the spec should be rejected");
    assert!(
        err.diagnostics
            .iter()
            .any(|d| d.path == path && words.iter().all(|w| d.message.contains(w))),
        "no message at {path} contains all of {words:?}; got:\n{err}"
    );
    assert!(
        err.to_string().contains(&format!("test.json: {path}: ")),
        "{err}"
    );
    err
}

fn accepted(spec: &Value) {
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn lugre_base_spec_is_valid_and_its_state_is_a_declared_auxiliary_state() {
    let spec = from_str(&base().to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec.lookup_name("z"), Some(NameRef::LugreState(1)));
    assert_eq!(spec.auxiliary_states(), [(1, "z")]);
    assert_eq!(spec.state_names(), ["theta", "theta_dot", "z"]);
    let Force::Lugre {
        exponent, initial, ..
    } = &spec.forces[1]
    else {
        panic!("forces[1] is a LuGre friction")
    };
    assert_eq!((*exponent, *initial), (2.0, None));
}

#[test]
fn lugre_static_torque_below_the_coulomb_torque_is_rejected() {
    rejected(
        &with("static", json!("0.5 * Fc")),
        "forces[1].static",
        &["F_s = 0.5", "below its Coulomb torque", "F_c = 1"],
    );
    accepted(&with("static", json!("Fc")));
}

#[test]
fn lugre_stiffness_must_be_positive() {
    rejected(
        &with("stiffness", json!(0)),
        "forces[1].stiffness",
        &["bristle stiffness σ0", "> 0", "got 0"],
    );
    rejected(
        &with("stiffness", json!("-sigma0")),
        "forces[1].stiffness",
        &["got -100000"],
    );
}

#[test]
fn lugre_stribeck_rate_must_be_positive() {
    rejected(
        &with("stribeck", json!(0)),
        "forces[1].stribeck",
        &["Stribeck rate v_s", "> 0", "got 0"],
    );
    rejected(
        &with("stribeck", json!(-1e-3)),
        "forces[1].stribeck",
        &["got -0.001"],
    );
}

#[test]
fn lugre_coulomb_torque_must_be_positive() {
    rejected(
        &with("coulomb", json!(0)),
        "forces[1].coulomb",
        &["Coulomb torque F_c", "> 0", "got 0"],
    );
}

#[test]
fn lugre_damping_and_viscous_terms_cannot_be_negative() {
    rejected(
        &with("micro_damping", json!(-1)),
        "forces[1].micro_damping",
        &["bristle damping σ1", "cannot be negative", "got -1"],
    );
    rejected(
        &with("viscous", json!("-0.1 * Fc")),
        "forces[1].viscous",
        &["viscous coefficient σ2", "cannot be negative"],
    );
    let mut spec = base();
    let lugre = spec["forces"][1].as_object_mut().unwrap();
    lugre.remove("micro_damping");
    lugre.remove("viscous");
    accepted(&spec);
}

#[test]
fn lugre_exponent_is_a_whole_number_from_1_to_16() {
    for bad in [json!(0), json!(1.5), json!(17), json!(-2)] {
        rejected(
            &with("exponent", bad),
            "forces[1].exponent",
            &["Stribeck exponent δ", "whole number from 1 to 16"],
        );
    }
    accepted(&with("exponent", json!(1)));
    accepted(&with("exponent", json!(16)));
}

#[test]
fn lugre_initial_deflection_is_inside_the_invariant_band() {
    rejected(
        &with("initial", json!(2e-5)),
        "forces[1].initial",
        &["2e-5 is outside the band", "F_s/σ0 = 1.5e-5"],
    );
    accepted(&with("initial", json!(-1.5e-5)));
}

#[test]
fn lugre_friction_acts_on_a_free_coordinate() {
    rejected(
        &with("coordinate", json!("held")),
        "forces[1].coordinate",
        &["LuGre friction on `held` has no effect", "locked"],
    );
    rejected(
        &with("coordinate", json!("thetta")),
        "forces[1].coordinate",
        &["unknown coordinate `thetta`", "did you mean `theta`?"],
    );
}

#[test]
fn lugre_state_name_is_a_declaration_and_a_state() {
    rejected(
        &with("state", json!("Fc")),
        "forces[1].state",
        &["duplicate name `Fc`", "LuGre state"],
    );
    let mut spec = base();
    spec["states"] = json!(["theta", "theta_dot"]);
    rejected(&spec, "states", &["`z`", "LuGre"]);
    spec["states"] = json!(["z", "theta", "theta_dot"]);
    accepted(&spec);
    // a formula that names it outside the state scope is rejected
    let mut spec = base();
    spec["parameters"][2]["value"] = json!("z");
    rejected(
        &spec,
        "parameters[2].value",
        &["`z`", "a LuGre friction state"],
    );
}

#[test]
fn lugre_fields_are_checked_by_name() {
    let mut spec = base();
    spec["forces"][1]["sigma0"] = json!(1);
    let err = from_str(&spec.to_string(), "test.json").expect_err("an unknown field");
    assert!(err.to_string().contains("unknown field `sigma0`"), "{err}");
}
