//! The validator lists the physical requirements on parameter values it checks at the
//! defaults, so values from elsewhere can be checked by the same rules: the list names each
//! quantity's field, holds at every shipped model's defaults, and catches the values the
//! validator would reject as defaults.

use gimbalgen_spec::{Requirement, Rule, from_str, parameter_values, validate};
use std::collections::HashMap;

fn shipped(name: &str) -> gimbalgen_spec::Spec {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(format!("{name}.json"));
    gimbalgen_spec::load(&path).unwrap()
}

/// Checks `r` with the defaults of `spec` changed by `changes`.
fn check(
    spec: &gimbalgen_spec::Spec,
    r: &Requirement,
    changes: &[(&str, f64)],
) -> Result<(), String> {
    let mut values: HashMap<String, f64> = parameter_values(spec).unwrap().into_iter().collect();
    for (name, v) in changes {
        values.insert(name.to_string(), *v);
    }
    r.check(&|n| values.get(n).copied())
        .map_err(|v| format!("{}: {}", v.path, v.message))
}

#[test]
fn every_shipped_model_meets_its_requirements_at_the_defaults() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let spec = gimbalgen_spec::load(&path).unwrap();
        let resolved = validate(&spec, "").unwrap();
        for r in &resolved.requirements {
            assert_eq!(check(&spec, r, &[]), Ok(()), "{}", path.display());
            count += 1;
        }
    }
    assert!(count > 50, "{count}");
}

#[test]
fn the_double_pendulum_lists_its_masses_and_inertias() {
    let spec = shipped("double_pendulum");
    let resolved = validate(&spec, "").unwrap();
    let at = |path: &str| {
        resolved
            .requirements
            .iter()
            .find(|r| r.path == path)
            .unwrap_or_else(|| panic!("no requirement at {path}: {:?}", resolved.requirements))
    };
    let inertia = at("bodies[1].inertia");
    assert!(matches!(inertia.rule, Rule::Inertia(_)), "{inertia:?}");
    assert_eq!(
        check(&spec, inertia, &[("I2", -10.0)]).unwrap_err(),
        "bodies[1].inertia.xx: negative moment of inertia -10; a moment about an axis is >= 0"
    );
    let mass = at("bodies[1].mass");
    assert_eq!(check(&spec, mass, &[("m2", 0.0)]), Ok(()));
    assert_eq!(
        check(&spec, mass, &[("m2", -0.5)]).unwrap_err(),
        "bodies[1].mass: a mass must be >= 0 (0 makes a massless link), got -0.5"
    );
    // A quantity with a rule has no separate finiteness requirement.
    let finite = |p: &str| {
        resolved
            .requirements
            .iter()
            .any(|r| matches!(r.rule, Rule::Finite(_)) && r.path.starts_with(p))
    };
    assert!(!finite("bodies[1].mass") && !finite("bodies[1].inertia"));
    assert!(finite("bodies[1].joint.offset[2]"));
}

#[test]
fn a_smoothing_rate_from_a_parameter_must_stay_positive() {
    let spec = from_str(
        r#"{
        "name": "c",
        "parameters": [{"name": "eps", "value": 0.01}, {"name": "C", "value": 0.2},
                       {"name": "k", "value": 2}],
        "bodies": [{"name": "b", "parent": "base", "mass": 1, "com": [0, 0, -1],
            "joint": {"type": "revolute", "axis": "y", "coordinate": "q"}}],
        "forces": [{"type": "coulomb", "coordinate": "q", "torque": "C", "smoothing": "eps"},
                   {"type": "spring", "coordinate": "q", "stiffness": "k", "rest": 0}]
    }"#,
        "c.json",
    )
    .unwrap();
    let resolved = validate(&spec, "").unwrap();
    let smoothing = resolved
        .requirements
        .iter()
        .find(|r| r.path == "forces[0].smoothing")
        .unwrap();
    for bad in [0.0, -0.01] {
        let e = check(&spec, smoothing, &[("eps", bad)]).unwrap_err();
        assert!(
            e.contains("must be > 0") && e.contains(&format!("got {bad}")),
            "{e}"
        );
    }
    let torque = resolved
        .requirements
        .iter()
        .find(|r| r.path == "forces[0].torque")
        .unwrap();
    assert!(check(&spec, torque, &[("C", -0.2)]).is_err());
    assert_eq!(check(&spec, torque, &[("C", 0.0)]), Ok(()));
}
