//! Every shipped model in `models/` loads and validates, and carries the names, values and
//! structure other crates' physics tests rely on.

use std::path::{Path, PathBuf};

use gimbalgen_spec::{JointKind, Motion, Spec, load, parameter_values};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

fn model(name: &str) -> Spec {
    let path = models_dir().join(format!("{name}.json"));
    load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn parameter(spec: &Spec, name: &str) -> f64 {
    let values = parameter_values(spec).unwrap();
    values
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no parameter {name}"))
        .1
}

#[test]
fn every_model_file_loads_and_validates() {
    let mut count = 0;
    for entry in std::fs::read_dir(models_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let spec = load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                path.file_stem().unwrap().to_str().unwrap(),
                spec.name,
                "a model's file is named after it"
            );
            parameter_values(&spec).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(
        count >= 5,
        "expected the five shipped models, found {count}"
    );
}

#[test]
fn simple_pendulum_has_the_documented_names() {
    let spec = model("simple_pendulum");
    assert_eq!(parameter(&spec, "m"), 1.0);
    assert_eq!(parameter(&spec, "l"), 1.0);
    assert_eq!(parameter(&spec, "g"), 9.80665);
    let coordinates = spec.coordinates();
    assert_eq!(coordinates.len(), 1);
    assert_eq!(
        (coordinates[0].name, coordinates[0].initial),
        ("theta", 0.5)
    );
    assert_eq!(spec.inputs[0].name, "tau");
    assert_eq!(spec.outputs[0].name, "x_bob");
}

#[test]
fn pivot_accel_pendulum_accelerates_its_base_along_x() {
    let spec = model("pivot_accel_pendulum");
    assert_eq!(parameter(&spec, "c"), 0.5);
    let acceleration = spec.base.acceleration.as_ref().unwrap();
    assert_eq!(acceleration[0].text(), "a_x");
    assert_eq!(spec.inputs.len(), 1);
    assert_eq!(spec.inputs[0].name, "a_x");
}

#[test]
fn double_pendulum_hangs_link2_from_the_end_of_link1() {
    let spec = model("double_pendulum");
    for (name, value) in [
        ("m1", 1.0),
        ("m2", 0.7),
        ("l1", 1.0),
        ("l2", 0.8),
        ("lc1", 0.55),
        ("lc2", 0.45),
        ("I1", 0.08),
        ("I2", 0.05),
    ] {
        assert_eq!(parameter(&spec, name), value, "{name}");
    }
    assert_eq!(spec.parent_index(1), Some(0));
    assert_eq!(spec.bodies[1].joint.offset[2].text(), "-l1");
    let names: Vec<&str> = spec.coordinates().iter().map(|c| c.name).collect();
    assert_eq!(names, ["theta1", "theta2"]);
}

#[test]
fn rate_gyro_prescribes_case_and_rotor_and_frees_the_gimbal() {
    let spec = model("rate_gyro");
    let coordinates = spec.coordinates();
    let motion: Vec<(&str, bool)> = coordinates
        .iter()
        .map(|c| (c.name, matches!(c.motion, Motion::Free)))
        .collect();
    assert_eq!(motion, [("psi", false), ("beta", true), ("phi", false)]);
    let Motion::Prescribed(spin) = coordinates[2].motion else {
        panic!("phi is prescribed")
    };
    assert_eq!(spin.rate.text(), "spin");
    // H Omega / K: the rotor's spin momentum is Iyy * spin = 2e-5 * 2000 = 0.04 N m s.
    let rotor = &spec.bodies[2];
    let iyy = match rotor.inertia.yy {
        gimbalgen_spec::Scalar::Number(v) => v,
        _ => panic!("rotor yy is a number"),
    };
    assert!((iyy * parameter(&spec, "spin") - 0.04).abs() < 1e-15);
    assert_eq!(parameter(&spec, "K"), 0.5);
    assert_eq!(parameter(&spec, "C"), 0.01);
    assert!(spec.gravity.is_none());
}

#[test]
fn gimbal_chain_has_every_joint_kind_and_no_dissipation() {
    let spec = model("gimbal_chain");
    assert!(spec.bodies.len() >= 5);
    let kinds: Vec<&str> = spec
        .bodies
        .iter()
        .map(|b| match b.joint.kind {
            JointKind::Revolute { .. } => "revolute",
            JointKind::Universal { .. } => "universal",
            JointKind::Gimbal { .. } => "gimbal",
            JointKind::Fixed => "fixed",
        })
        .collect();
    for kind in ["revolute", "universal", "gimbal", "fixed"] {
        assert!(kinds.contains(&kind), "no {kind} joint");
    }
    assert!(spec.forces.is_empty() && spec.inputs.is_empty());
    for c in spec.coordinates() {
        assert_eq!(c.motion, Motion::Free);
        assert!(
            (0.1..=0.6).contains(&c.initial),
            "{} starts at {}",
            c.name,
            c.initial
        );
    }
    let products = |b: &gimbalgen_spec::Body| {
        [&b.inertia.xy, &b.inertia.xz, &b.inertia.yz]
            .iter()
            .all(|p| p.text() != "0.0")
    };
    assert!(
        spec.bodies.iter().all(products),
        "every body has products of inertia"
    );
}
