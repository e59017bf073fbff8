//! One test per validation rule: a spec breaking it is rejected, and the message names the
//! field path and says what is wrong.

use gimbalgen_spec::{
    Axis, BodyRate, DahlForm, Force, NameRef, Scalar, SpecError, from_str, parameter_values,
    validate,
};
use serde_json::{Value, json};

/// A valid spec that uses every feature, for the tests to break one rule at a time.
fn base() -> Value {
    json!({
        "name": "test_model",
        "parameters": [
            { "name": "m", "value": 1.0 },
            { "name": "l", "value": "2 * m" },
            { "name": "k", "value": 3 }
        ],
        "inputs": [{ "name": "u" }, { "name": "w" }],
        "gravity": ["0", "0", "-g"],
        "base": { "acceleration": ["w", "0", "0"] },
        "bodies": [
            {
                "name": "arm",
                "parent": "base",
                "joint": { "type": "revolute", "axis": "z", "coordinate": "q1" },
                "mass": "m",
                "com": [0.1, 0, 0],
                "inertia": { "xx": 0.01, "yy": 0.01, "zz": 0.01 }
            },
            {
                "name": "fork",
                "parent": "arm",
                "joint": {
                    "type": "universal",
                    "axes": ["x", "y"],
                    "coordinates": ["q2", { "name": "q3", "locked": "0.1 * l" }],
                    "offset": [0, 0, "-l"]
                },
                "mass": 1,
                "inertia": { "xx": 0.02, "yy": 0.02, "zz": 0.01, "xy": 0.001 }
            },
            {
                "name": "head",
                "parent": "fork",
                "joint": {
                    "type": "gimbal",
                    "axes": ["z", "y", [0.6, 0, 0.8]],
                    "coordinates": [
                        { "name": "q4", "prescribed": { "position": "u * t", "rate": "u", "acceleration": "0" } },
                        "q5",
                        { "name": "q6", "initial": 0.2 }
                    ]
                },
                "mass": 0.5,
                "com": [0, 0, -0.1],
                "inertia": { "xx": 0.001, "yy": 0.001, "zz": 0.001 }
            }
        ],
        "forces": [
            { "type": "spring", "coordinate": "q1", "stiffness": "k", "rest": 0.1 },
            { "type": "damper", "coordinate": "q2", "coefficient": 0.2 },
            { "type": "actuator", "coordinate": "q5", "torque": "u" },
            { "type": "generalized_force", "coordinate": "q6", "value": "-0.1 * q6_dot" },
            { "type": "body_torque", "body": "head", "torque": ["0", "0", "sin(t)"], "reaction": "fork" },
            { "type": "dahl", "coordinate": "q5", "state": "T_f", "stiffness": "k", "breakaway": 0.5, "initial": 0.1 },
            { "type": "dahl", "coordinate": "q2", "state": "T_lin", "stiffness": 2, "breakaway": "l", "form": "linear" }
        ],
        "outputs": [
            { "name": "y1", "value": "q1 + q5_dot" },
            { "name": "y2", "value": "w_y + T_f - 0.1 * w_arm" }
        ],
        "speeds": [
            { "name": "w_arm", "rate_of": "q1" },
            { "name": "w_y", "body_rate": { "body": "head", "axis": "y" } },
            { "name": "w_fork", "rate_of": "q2" },
            { "name": "w_n", "body_rate": { "body": "head", "axis": [0.6, 0, 0.8] }, "unit": "rad/s" }
        ],
        "states": ["q1", "w_arm", "q2", "w_fork", "q5", "q6", "w_y", "w_n", "T_f"]
    })
}

/// The base spec with the value at each JSON pointer set (an object key is added if missing).
fn with(edits: &[(&str, Value)]) -> Value {
    let mut spec = base();
    for (pointer, value) in edits {
        let (parent, key) = pointer.rsplit_once('/').expect("a pointer starts with /");
        let target = spec
            .pointer_mut(parent)
            .unwrap_or_else(|| panic!("no {parent} in the base spec"));
        match target {
            Value::Object(map) => {
                map.insert(key.to_string(), value.clone());
            }
            Value::Array(list) => list[key.parse::<usize>().expect("an index")] = value.clone(),
            _ => panic!("{parent} is neither an object nor an array"),
        }
    }
    spec
}

/// The spec is rejected with a problem at `path` whose message contains every one of `words`.
fn rejected(spec: &Value, path: &str, words: &[&str]) -> SpecError {
    let err = from_str(&spec.to_string(), "test.json").expect_err("the spec should be rejected");
    let at_path: Vec<&str> = err
        .diagnostics
        .iter()
        .filter(|d| d.path == path)
        .map(|d| d.message.as_str())
        .collect();
    assert!(
        !at_path.is_empty(),
        "no problem reported at `{path}`; got:\n{err}"
    );
    assert!(
        at_path.iter().any(|m| words.iter().all(|w| m.contains(w))),
        "no message at {path} contains all of {words:?}; got:\n{err}"
    );
    let shown = err.to_string();
    assert!(shown.contains(&format!("test.json: {path}: ")), "{shown}");
    err
}

#[test]
fn base_spec_is_valid() {
    from_str(&base().to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn model_name_must_be_snake_case() {
    rejected(
        &with(&[("/name", json!("Test Model"))]),
        "name",
        &["snake_case", "`test_model`"],
    );
    rejected(
        &with(&[("/name", json!("type"))]),
        "name",
        &["Rust keyword"],
    );
}

#[test]
fn duplicate_names_point_at_the_first_declaration() {
    let spec = with(&[("/inputs/1/name", json!("m"))]);
    rejected(
        &spec,
        "inputs[1].name",
        &["duplicate name `m`", "parameters[0].name"],
    );
    let spec = with(&[("/bodies/1/joint/coordinates/0", json!("arm"))]);
    rejected(
        &spec,
        "bodies[1].joint.coordinates[0]",
        &["duplicate name `arm`", "bodies[0].name"],
    );
}

#[test]
fn reserved_names_are_rejected() {
    for (name, why) in [
        ("t", "reserved"),
        ("g", "reserved"),
        ("pi", "reserved"),
        ("base", "reserved"),
    ] {
        rejected(
            &with(&[("/parameters/2/name", json!(name))]),
            "parameters[2].name",
            &[why],
        );
    }
    rejected(
        &with(&[("/parameters/2/name", json!("sin"))]),
        "parameters[2].name",
        &["function"],
    );
    rejected(
        &with(&[("/parameters/2/name", json!("fn"))]),
        "parameters[2].name",
        &["Rust keyword"],
    );
    rejected(
        &with(&[("/outputs/0/name", json!("q1_dot"))]),
        "outputs[0].name",
        &["rate of coordinate `q1`"],
    );
    rejected(
        &with(&[("/bodies/2/name", json!("base"))]),
        "bodies[2].name",
        &["reserved"],
    );
}

#[test]
fn names_must_be_identifiers() {
    rejected(
        &with(&[("/inputs/0/name", json!("2u"))]),
        "inputs[0].name",
        &["not a valid name"],
    );
    rejected(
        &with(&[("/bodies/0/joint/coordinate", json!("q-1"))]),
        "bodies[0].joint.coordinate",
        &["not a valid name"],
    );
}

#[test]
fn unknown_parent_suggests_a_body() {
    rejected(
        &with(&[("/bodies/1/parent", json!("armm"))]),
        "bodies[1].parent",
        &["unknown parent body `armm`", "did you mean `arm`?"],
    );
}

#[test]
fn parent_declared_later_says_which_to_move() {
    rejected(
        &with(&[("/bodies/1/parent", json!("head"))]),
        "bodies[1].parent",
        &["declared later (bodies[2])", "declare `head` before `fork`"],
    );
}

#[test]
fn parent_cycles_are_reported() {
    // arm -> head -> fork -> arm.
    let spec = with(&[("/bodies/0/parent", json!("head"))]);
    rejected(
        &spec,
        "bodies[0].parent",
        &["parent cycle `arm` -> `head` -> `fork` -> `arm`"],
    );
    let spec = with(&[("/bodies/0/parent", json!("arm"))]);
    rejected(&spec, "bodies[0].parent", &["its own parent"]);
}

#[test]
fn zero_length_axis_is_rejected() {
    let err = rejected(
        &with(&[("/bodies/0/joint/axis", json!([0, 0, 0]))]),
        "bodies[0].joint.axis",
        &["zero-length axis [0, 0, 0]", "\"z\" or [0, 0, 1]"],
    );
    assert_eq!(
        err.to_string(),
        "test.json: bodies[0].joint.axis: zero-length axis [0, 0, 0]; give a direction such as \
         \"z\" or [0, 0, 1]"
    );
    rejected(
        &with(&[("/bodies/2/joint/axes/2", json!([0.0, 0.0, 0.0]))]),
        "bodies[2].joint.axes[2]",
        &["zero-length"],
    );
}

#[test]
fn unknown_named_axis_lists_the_accepted_names() {
    rejected(
        &with(&[("/bodies/1/joint/axes/0", json!("X"))]),
        "bodies[1].joint.axes[0]",
        &["unknown axis \"X\"", "did you mean `x`?", "\"-z\""],
    );
}

#[test]
fn non_finite_axis_is_rejected() {
    let mut spec: gimbalgen_spec::Spec = serde_json::from_value(base()).unwrap();
    if let gimbalgen_spec::JointKind::Revolute { axis, .. } = &mut spec.bodies[0].joint.kind {
        *axis = Axis::Vector([f64::NAN, 0.0, 1.0]);
    }
    let err = validate(&spec, "test.json").unwrap_err();
    assert!(err.has_path("bodies[0].joint.axis"), "{err}");
}

#[test]
fn consecutive_parallel_free_axes_are_rejected() {
    let spec = with(&[("/bodies/2/joint/axes/2", json!("-y"))]);
    rejected(
        &spec,
        "bodies[2].joint.axes[2]",
        &["parallel to axes[1]", "`q5` and `q6`", "singular"],
    );
    // Parallel is fine when one of the two is prescribed or locked.
    let spec = with(&[("/bodies/2/joint/axes/1", json!("z"))]);
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn negative_mass_at_default_values_is_rejected() {
    rejected(
        &with(&[("/bodies/1/mass", json!("1 - 2 * l"))]),
        "bodies[1].mass",
        &["a mass must be >= 0", "got -3", "default parameter values"],
    );
}

#[test]
fn zero_mass_with_inertia_is_fine() {
    let spec = with(&[("/bodies/1/mass", json!(0))]);
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn product_of_inertia_too_large_names_that_entry() {
    rejected(
        &with(&[("/bodies/1/inertia/xy", json!(0.05))]),
        "bodies[1].inertia.xy",
        &[
            "not positive semidefinite",
            "|xy| = 0.05 exceeds sqrt(xx * yy) = 0.02",
        ],
    );
}

#[test]
fn negative_moment_of_inertia_names_that_entry() {
    rejected(
        &with(&[("/bodies/0/inertia/zz", json!("-0.01 * m"))]),
        "bodies[0].inertia.zz",
        &["negative moment of inertia -0.01"],
    );
}

#[test]
fn indefinite_tensor_with_admissible_pairs_is_rejected() {
    let spec = with(&[(
        "/bodies/0/inertia",
        json!({ "xx": 1, "yy": 1, "zz": 1, "xy": 0.9, "xz": -0.9, "yz": 0.9 }),
    )]);
    rejected(
        &spec,
        "bodies[0].inertia",
        &["not positive semidefinite", "principal moments"],
    );
}

#[test]
fn triangle_inequality_of_principal_moments_is_enforced() {
    let spec = with(&[(
        "/bodies/0/inertia",
        json!({ "xx": 0.01, "yy": 0.01, "zz": 0.03 }),
    )]);
    rejected(
        &spec,
        "bodies[0].inertia",
        &["triangle inequality", "0.01 + 0.01 < 0.03"],
    );
    // Products that hide the violation in the body axes are caught through the eigenvalues:
    // diag(1, 1, 2.2) rotated 45 degrees about x.
    let spec = with(&[(
        "/bodies/0/inertia",
        json!({ "xx": 1, "yy": 1.6, "zz": 1.6, "yz": -0.6 }),
    )]);
    rejected(&spec, "bodies[0].inertia", &["triangle inequality"]);
}

#[test]
fn unknown_name_suggests_the_closest_in_scope() {
    rejected(
        &with(&[("/outputs/0/value", json!("q1 + q55_dot"))]),
        "outputs[0].value",
        &["unknown name `q55_dot`", "did you mean `q5_dot`?"],
    );
    rejected(
        &with(&[("/bodies/0/mass", json!("mass"))]),
        "bodies[0].mass",
        &["unknown name `mass`", "declare it in `parameters`"],
    );
}

#[test]
fn parameter_may_use_only_earlier_parameters() {
    rejected(
        &with(&[("/parameters/0/value", json!("k / 3"))]),
        "parameters[0].value",
        &["`k`", "declared later (parameters[2].name)", "move `k` up"],
    );
}

#[test]
fn constant_values_may_not_use_inputs_coordinates_or_time() {
    rejected(
        &with(&[("/bodies/0/mass", json!("u"))]),
        "bodies[0].mass",
        &["`u`", "an input"],
    );
    rejected(
        &with(&[("/bodies/1/joint/offset/0", json!("q1"))]),
        "bodies[1].joint.offset[0]",
        &["a coordinate"],
    );
    rejected(
        &with(&[("/gravity/2", json!("-g * t"))]),
        "gravity[2]",
        &["time"],
    );
    rejected(
        &with(&[("/bodies/1/joint/coordinates/1/locked", json!("w"))]),
        "bodies[1].joint.coordinates[1].locked",
        &["an input"],
    );
}

#[test]
fn prescribed_motion_may_not_use_the_state() {
    rejected(
        &with(&[(
            "/bodies/2/joint/coordinates/0/prescribed/rate",
            json!("q1_dot"),
        )]),
        "bodies[2].joint.coordinates[0].prescribed.rate",
        &["a coordinate rate", "prescribed motion"],
    );
    rejected(
        &with(&[("/base/acceleration/1", json!("q5"))]),
        "base.acceleration[1]",
        &["a coordinate"],
    );
}

#[test]
fn base_frame_must_be_a_known_body_on_prescribed_joints() {
    rejected(
        &with(&[("/base/frame", json!("arms"))]),
        "base.frame",
        &["unknown body `arms`", "did you mean `arm`?"],
    );
    rejected(
        &with(&[("/base/frame", json!("fork"))]),
        "base.frame",
        &["turned by a free coordinate", "prescribed, locked or fixed"],
    );
}

#[test]
fn base_velocity_needs_a_frame_and_prescribed_formulas() {
    rejected(
        &with(&[("/base/velocity", json!(["w", "0", "0"]))]),
        "base.velocity",
        &["give `frame`"],
    );
    rejected(
        &with(&[
            ("/base/frame", json!("base")),
            ("/base/velocity", json!(["w", "q1", "0"])),
        ]),
        "base.velocity[1]",
        &["a coordinate"],
    );
}

#[test]
fn formulas_may_not_use_body_or_output_names() {
    rejected(
        &with(&[("/forces/0/stiffness", json!("arm"))]),
        "forces[0].stiffness",
        &["a body"],
    );
    rejected(
        &with(&[("/outputs/0/value", json!("2 * y1"))]),
        "outputs[0].value",
        &["an output"],
    );
}

#[test]
fn division_by_a_literal_zero_is_rejected() {
    rejected(
        &with(&[("/outputs/0/value", json!("q1 / 0"))]),
        "outputs[0].value",
        &["divides by zero"],
    );
    rejected(
        &with(&[("/forces/1/coefficient", json!("q2 / (1 - 1)"))]),
        "forces[1].coefficient",
        &["divides by zero", "the divisor `1 - 1` is always 0"],
    );
}

#[test]
fn formula_syntax_errors_give_the_column() {
    rejected(
        &with(&[("/bodies/0/mass", json!("sin(m"))]),
        "bodies[0].mass",
        &["expected `,` or `)`", "at column 6 of formula `sin(m`"],
    );
    rejected(
        &with(&[("/outputs/0/value", json!(""))]),
        "outputs[0].value",
        &["empty formula"],
    );
}

#[test]
fn non_finite_values_are_rejected() {
    rejected(
        &with(&[("/parameters/2/value", json!("exp(1000)"))]),
        "parameters[2].value",
        &["evaluates to inf"],
    );
    rejected(
        &with(&[("/bodies/0/com/1", json!("ln(m - 1)"))]),
        "bodies[0].com[1]",
        &["evaluates to -inf", "with m = 1"],
    );
    let mut spec: gimbalgen_spec::Spec = serde_json::from_value(base()).unwrap();
    spec.bodies[1].mass = Scalar::Number(f64::NAN);
    let err = validate(&spec, "test.json").unwrap_err();
    assert!(err.has_path("bodies[1].mass") && err.to_string().contains("not a finite number"));
    spec = serde_json::from_value(base()).unwrap();
    spec.units.g = Some(f64::INFINITY);
    assert!(
        validate(&spec, "test.json")
            .unwrap_err()
            .has_path("units.g")
    );
}

#[test]
fn gravity_constant_must_be_positive() {
    rejected(
        &with(&[("/units", json!({ "g": -9.8 }))]),
        "units.g",
        &["positive"],
    );
}

#[test]
fn prescribed_and_locked_at_once_is_rejected() {
    let spec = with(&[(
        "/bodies/1/joint/coordinates/1",
        json!({
            "name": "q3",
            "locked": 0.1,
            "prescribed": { "position": "t", "rate": "1", "acceleration": "0" }
        }),
    )]);
    rejected(
        &spec,
        "bodies[1].joint.coordinates[1]",
        &["both prescribed and locked"],
    );
}

#[test]
fn initial_value_of_a_prescribed_coordinate_is_rejected() {
    let spec = with(&[("/bodies/1/joint/coordinates/1/initial", json!(0.3))]);
    rejected(
        &spec,
        "bodies[1].joint.coordinates[1].initial",
        &["only to free coordinates", "locked"],
    );
}

#[test]
fn force_on_unknown_coordinate_suggests_one() {
    rejected(
        &with(&[("/forces/0/coordinate", json!("q7"))]),
        "forces[0].coordinate",
        &["unknown coordinate `q7`"],
    );
    rejected(
        &with(&[("/forces/0/coordinate", json!("qq1"))]),
        "forces[0].coordinate",
        &["did you mean `q1`?"],
    );
    rejected(
        &with(&[("/forces/2/coordinate", json!("head"))]),
        "forces[2].coordinate",
        &["`head` is a body, not a coordinate", "body_torque"],
    );
}

#[test]
fn force_on_locked_or_prescribed_coordinate_is_rejected() {
    rejected(
        &with(&[("/forces/0/coordinate", json!("q3"))]),
        "forces[0].coordinate",
        &["spring on `q3` has no effect", "locked"],
    );
    rejected(
        &with(&[("/forces/2/coordinate", json!("q4"))]),
        "forces[2].coordinate",
        &["actuator on `q4` has no effect", "prescribed"],
    );
}

#[test]
fn body_torque_needs_known_distinct_bodies() {
    rejected(
        &with(&[("/forces/4/body", json!("hed"))]),
        "forces[4].body",
        &["unknown body `hed`", "`head`"],
    );
    rejected(
        &with(&[("/forces/4/body", json!("base"))]),
        "forces[4].body",
        &["no effect"],
    );
    rejected(
        &with(&[("/forces/4/reaction", json!("head"))]),
        "forces[4].reaction",
        &["cancel"],
    );
    rejected(
        &with(&[("/forces/4/reaction", json!("bse"))]),
        "forces[4].reaction",
        &["did you mean `base`?"],
    );
}

#[test]
fn force_formulas_may_use_the_state() {
    let spec = with(&[(
        "/forces/2/torque",
        json!("u - 2 * q5_dot - k * sin(q1) + w * t"),
    )]);
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn zero_bodies_is_rejected() {
    let spec = json!({ "name": "empty", "bodies": [] });
    rejected(&spec, "bodies", &["no bodies"]);
}

#[test]
fn free_coordinate_moving_only_massless_bodies_is_rejected() {
    let spec = json!({
        "name": "ghost",
        "bodies": [{
            "name": "link",
            "parent": "base",
            "joint": { "type": "revolute", "axis": "z", "coordinate": "q" }
        }]
    });
    rejected(
        &spec,
        "bodies[0].joint.coordinate",
        &["moves only massless bodies", "singular"],
    );
}

#[test]
fn several_problems_are_reported_at_once() {
    let spec = with(&[
        ("/bodies/0/mass", json!(-1)),
        ("/bodies/0/joint/axis", json!("w")),
        ("/outputs/0/value", json!("nope")),
    ]);
    let err = from_str(&spec.to_string(), "test.json").unwrap_err();
    for path in ["bodies[0].mass", "bodies[0].joint.axis", "outputs[0].value"] {
        assert!(err.has_path(path), "missing {path} in:\n{err}");
    }
    assert_eq!(err.to_string().lines().count(), err.diagnostics.len());
}

#[test]
fn parameter_values_evaluates_formulas_in_order_after_g() {
    let spec = from_str(&base().to_string(), "test.json").unwrap();
    let values = parameter_values(&spec).unwrap();
    let expected = [("g", 9.80665), ("m", 1.0), ("l", 2.0), ("k", 3.0)];
    assert_eq!(values.len(), expected.len());
    for ((name, value), (want_name, want)) in values.iter().zip(expected) {
        assert_eq!((name.as_str(), *value), (want_name, want));
    }
}

#[test]
fn parameter_values_uses_the_unit_systems_gravity() {
    let spec: gimbalgen_spec::Spec = serde_json::from_value(with(&[
        ("/units", json!({ "system": "ft_slug_lb_s" })),
        ("/parameters/1/value", json!("g / 2")),
    ]))
    .unwrap();
    let values = parameter_values(&spec).unwrap();
    assert_eq!(values[0], ("g".to_string(), 32.174));
    assert_eq!(values[2], ("l".to_string(), 16.087));
}

#[test]
fn parameter_values_reports_bad_parameters() {
    let spec: gimbalgen_spec::Spec =
        serde_json::from_value(with(&[("/parameters/1/value", json!("2 * mm"))])).unwrap();
    let err = parameter_values(&spec).unwrap_err();
    assert!(err.has_path("parameters[1].value"), "{err}");
    assert!(
        err.to_string()
            .starts_with("parameters[1].value: unknown name `mm`"),
        "{err}"
    );
}

#[test]
fn spec_with_speeds_state_order_and_dahl_friction_loads() {
    let spec = from_str(&base().to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec.speeds[0].rate_of.as_deref(), Some("q1"));
    assert_eq!(
        spec.speeds[1].body_rate,
        Some(BodyRate {
            body: "head".into(),
            axis: Axis::Named("y".into())
        })
    );
    assert_eq!(spec.speeds[3].unit, "rad/s");
    assert_eq!(
        spec.speed_names(),
        ["w_arm", "w_y", "w_fork", "w_n"].map(String::from)
    );
    // The given order, and the default one: free coordinates, speeds, Dahl states.
    assert_eq!(
        spec.state_names(),
        [
            "q1", "w_arm", "q2", "w_fork", "q5", "q6", "w_y", "w_n", "T_f"
        ]
        .map(String::from)
    );
    assert_eq!(
        spec.default_state_order(),
        [
            "q1", "q2", "q5", "q6", "w_arm", "w_y", "w_fork", "w_n", "T_f"
        ]
        .map(String::from)
    );
    // Only the nonlinear Dahl friction has a state.
    assert_eq!(spec.auxiliary_states(), [(5, "T_f")]);
    let Force::Dahl {
        exponent,
        form,
        initial,
        ..
    } = &spec.forces[5]
    else {
        panic!("forces[5] is a Dahl friction")
    };
    assert_eq!(
        (exponent, *form, *initial),
        (&Scalar::Number(2.0), DahlForm::Nonlinear, Some(0.1))
    );
    assert!(matches!(
        spec.forces[6],
        Force::Dahl {
            form: DahlForm::Linear,
            ..
        }
    ));
    assert_eq!(spec.lookup_name("w_fork"), Some(NameRef::Speed(2)));
    assert_eq!(spec.lookup_name("T_f"), Some(NameRef::DahlState(5)));
    assert_eq!(spec.lookup_name("T_lin"), Some(NameRef::DahlState(6)));
    // The coordinate rates stay usable in formulas alongside the speeds.
    assert_eq!(spec.lookup_name("q5_dot"), Some(NameRef::Rate(4)));
}

#[test]
fn without_speeds_the_speeds_are_the_free_coordinate_rates() {
    let spec = with(&[
        ("/speeds", json!([])),
        (
            "/states",
            json!([
                "T_f", "q6_dot", "q5_dot", "q2_dot", "q1_dot", "q6", "q5", "q2", "q1"
            ]),
        ),
        ("/outputs/1/value", json!("q6_dot + T_f")),
    ]);
    let spec = from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        spec.speed_names(),
        ["q1_dot", "q2_dot", "q5_dot", "q6_dot"].map(String::from)
    );
    assert_eq!(spec.state_names()[..2], ["T_f", "q6_dot"].map(String::from));
    // Without `states` the order is the default.
    let spec = with(&[("/speeds", json!([])), ("/outputs/1/value", json!("T_f"))]);
    let mut spec: gimbalgen_spec::Spec = serde_json::from_value(spec).unwrap();
    spec.states = None;
    validate(&spec, "test.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        spec.state_names(),
        [
            "q1", "q2", "q5", "q6", "q1_dot", "q2_dot", "q5_dot", "q6_dot", "T_f"
        ]
        .map(String::from)
    );
}

#[test]
fn speeds_must_be_one_per_free_coordinate() {
    let three = json!([
        { "name": "w_arm", "rate_of": "q1" },
        { "name": "w_y", "body_rate": { "body": "head", "axis": "y" } },
        { "name": "w_fork", "rate_of": "q2" }
    ]);
    rejected(
        &with(&[("/speeds", three)]),
        "speeds",
        &[
            "3 speeds given",
            "4 free coordinates (`q1`, `q2`, `q5`, `q6`)",
            "exactly one speed per free coordinate",
            "omit `speeds`",
        ],
    );
    let mut five = base()["speeds"].clone();
    five.as_array_mut()
        .unwrap()
        .push(json!({ "name": "w_x", "body_rate": { "body": "head", "axis": "x" } }));
    rejected(
        &with(&[("/speeds", five)]),
        "speeds",
        &["5 speeds given", "4 free coordinates"],
    );
}

#[test]
fn speed_gives_exactly_one_of_rate_of_and_body_rate() {
    rejected(
        &with(&[("/speeds/0", json!({ "name": "w_arm" }))]),
        "speeds[0]",
        &["`w_arm` gives neither `rate_of` nor `body_rate`"],
    );
    rejected(
        &with(&[("/speeds/0/body_rate", json!({ "body": "arm", "axis": "z" }))]),
        "speeds[0]",
        &["gives both `rate_of` and `body_rate`", "remove the other"],
    );
}

#[test]
fn rate_of_names_a_free_coordinate() {
    rejected(
        &with(&[("/speeds/0/rate_of", json!("qq1"))]),
        "speeds[0].rate_of",
        &["unknown coordinate `qq1`", "did you mean `q1`?"],
    );
    rejected(
        &with(&[("/speeds/0/rate_of", json!("q3"))]),
        "speeds[0].rate_of",
        &["`q3` is locked", "names a free coordinate"],
    );
    rejected(
        &with(&[("/speeds/0/rate_of", json!("q4"))]),
        "speeds[0].rate_of",
        &["`q4` is prescribed"],
    );
    rejected(
        &with(&[("/speeds/0/rate_of", json!("arm"))]),
        "speeds[0].rate_of",
        &["`arm` is a body", "\"body_rate\": { \"body\": \"arm\""],
    );
    rejected(
        &with(&[("/speeds/0/rate_of", json!("q1_dot"))]),
        "speeds[0].rate_of",
        &["the rate of `q1`", "the coordinate itself: \"q1\""],
    );
}

#[test]
fn each_coordinate_rate_is_a_speed_at_most_once() {
    rejected(
        &with(&[("/speeds/2/rate_of", json!("q1"))]),
        "speeds[2].rate_of",
        &["already speeds[0] (`w_arm`)", "at most once"],
    );
}

#[test]
fn body_rate_names_a_body_a_free_coordinate_turns() {
    rejected(
        &with(&[("/speeds/1/body_rate/body", json!("base"))]),
        "speeds[1].body_rate.body",
        &["the base does not turn", "name a body"],
    );
    rejected(
        &with(&[("/speeds/1/body_rate/body", json!("hed"))]),
        "speeds[1].body_rate.body",
        &["unknown body `hed`", "did you mean `head`?"],
    );
    // With q1 locked no free coordinate turns the arm.
    let spec = with(&[
        (
            "/bodies/0/joint/coordinate",
            json!({ "name": "q1", "locked": 0 }),
        ),
        ("/speeds/1/body_rate/body", json!("arm")),
    ]);
    rejected(
        &spec,
        "speeds[1].body_rate.body",
        &[
            "no free coordinate turns `arm`",
            "fixed, locked or prescribed",
        ],
    );
}

#[test]
fn body_rate_axis_is_a_valid_axis() {
    rejected(
        &with(&[("/speeds/1/body_rate/axis", json!("Y"))]),
        "speeds[1].body_rate.axis",
        &["unknown axis \"Y\"", "did you mean `y`?"],
    );
    rejected(
        &with(&[("/speeds/1/body_rate/axis", json!([0, 0, 0]))]),
        "speeds[1].body_rate.axis",
        &["zero-length axis"],
    );
}

#[test]
fn body_rate_components_of_one_body_are_independent() {
    rejected(
        &with(&[("/speeds/3/body_rate/axis", json!([0, -2, 0]))]),
        "speeds[3].body_rate.axis",
        &[
            "parallel to that of speeds[1] (`w_y`)",
            "would not determine",
        ],
    );
    let head = |axis: Value| json!({ "body": "head", "axis": axis });
    let spec = with(&[
        (
            "/speeds/2",
            json!({ "name": "w_fork", "body_rate": head(json!([1, 1, 0])) }),
        ),
        ("/speeds/3/body_rate", head(json!("x"))),
    ]);
    rejected(
        &spec,
        "speeds[3].body_rate.axis",
        &["in the plane of the axes of speeds[1] (`w_y`) and speeds[2] (`w_fork`)"],
    );
    let spec = with(&[
        (
            "/speeds/0",
            json!({ "name": "w_arm", "body_rate": head(json!("x")) }),
        ),
        (
            "/speeds/2",
            json!({ "name": "w_fork", "body_rate": head(json!("z")) }),
        ),
        ("/speeds/3/body_rate", head(json!([1, 1, 1]))),
    ]);
    rejected(
        &spec,
        "speeds[3].body_rate.axis",
        &[
            "`head` already has three rate speeds",
            "only three components",
        ],
    );
}

#[test]
fn speed_and_dahl_state_names_are_declarations() {
    rejected(
        &with(&[("/speeds/0/name", json!("k"))]),
        "speeds[0].name",
        &["duplicate name `k`", "parameters[2].name"],
    );
    rejected(
        &with(&[("/speeds/0/name", json!("t"))]),
        "speeds[0].name",
        &["reserved"],
    );
    rejected(
        &with(&[("/speeds/0/name", json!("q1_dot"))]),
        "speeds[0].name",
        &["rate of coordinate `q1`"],
    );
    rejected(
        &with(&[("/forces/6/state", json!("T_f"))]),
        "forces[6].state",
        &["duplicate name `T_f`", "forces[5].state"],
    );
    rejected(
        &with(&[("/forces/5/state", json!("q5_dot"))]),
        "forces[5].state",
        &["rate of coordinate `q5`"],
    );
    rejected(
        &with(&[("/speeds/1/name", json!("T_f"))]),
        "speeds[1].name",
        &["duplicate name `T_f`", "forces[5].state"],
    );
}

#[test]
fn speeds_and_nonlinear_dahl_states_are_usable_only_with_the_state() {
    let spec = with(&[("/forces/2/torque", json!("u - 0.1 * w_fork - T_f"))]);
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
    rejected(
        &with(&[("/bodies/0/mass", json!("w_arm"))]),
        "bodies[0].mass",
        &["`w_arm`", "a speed (speeds[0].name)"],
    );
    rejected(
        &with(&[(
            "/bodies/2/joint/coordinates/0/prescribed/rate",
            json!("T_f"),
        )]),
        "bodies[2].joint.coordinates[0].prescribed.rate",
        &[
            "a Dahl friction state (forces[5].state)",
            "prescribed motion",
        ],
    );
    rejected(
        &with(&[("/outputs/1/value", json!("w_ar"))]),
        "outputs[1].value",
        &["unknown name `w_ar`", "did you mean `w_arm`?"],
    );
}

#[test]
fn linear_dahl_state_is_not_usable_in_formulas() {
    rejected(
        &with(&[("/outputs/1/value", json!("2 * T_lin"))]),
        "outputs[1].value",
        &[
            "state of a linear Dahl friction (forces[6].state)",
            "no state",
            "`stiffness * <coordinate>`",
        ],
    );
}

#[test]
fn states_must_list_every_state() {
    let spec = with(&[(
        "/states",
        json!(["q1", "w_arm", "q2", "w_fork", "q5", "w_y", "w_n"]),
    )]);
    rejected(
        &spec,
        "states",
        &[
            "missing states `q6`, `T_f`",
            "lists every state once",
            "`q1`, `q2`, `q5`, `q6`, `w_arm`, `w_y`, `w_fork`, `w_n`, `T_f`",
        ],
    );
}

#[test]
fn states_names_each_state_once() {
    let spec = with(&[("/states/8", json!("w_arm"))]);
    rejected(
        &spec,
        "states[8]",
        &["`w_arm` is listed twice (also states[1])"],
    );
    rejected(&spec, "states", &["missing state `T_f`"]);
}

#[test]
fn unknown_state_suggests_one() {
    rejected(
        &with(&[("/states/1", json!("w_amr"))]),
        "states[1]",
        &[
            "unknown state `w_amr`",
            "did you mean `w_arm`?",
            "the states are",
        ],
    );
}

#[test]
fn states_rejects_names_that_are_not_states() {
    for (name, why) in [
        ("q3", "`q3` is a locked coordinate, not a state"),
        ("q4", "`q4` is a prescribed coordinate"),
        (
            "q1_dot",
            "the model gives `speeds`, so the speeds are `w_arm`, `w_y`",
        ),
        ("q4_dot", "the rate of `q4`, which is not free"),
        (
            "T_lin",
            "linear Dahl friction forces[6], which has no state",
        ),
        ("m", "`m` is a parameter, not a state"),
        ("arm", "`arm` is a body, not a state"),
    ] {
        rejected(&with(&[("/states/8", json!(name))]), "states[8]", &[why]);
    }
    // Without `speeds` the rates are the speeds, and the speed names are gone.
    let spec = with(&[("/speeds", json!([])), ("/outputs/1/value", json!("T_f"))]);
    rejected(&spec, "states[1]", &["unknown state `w_arm`"]);
    rejected(&spec, "states", &["missing states `q1_dot`"]);
}

#[test]
fn dahl_friction_acts_on_a_free_coordinate() {
    rejected(
        &with(&[("/forces/5/coordinate", json!("q3"))]),
        "forces[5].coordinate",
        &["Dahl friction on `q3` has no effect", "locked"],
    );
    rejected(
        &with(&[("/forces/5/coordinate", json!("q55"))]),
        "forces[5].coordinate",
        &["unknown coordinate `q55`", "did you mean `q5`?"],
    );
}

#[test]
fn dahl_stiffness_and_breakaway_are_positive() {
    rejected(
        &with(&[("/forces/5/stiffness", json!("-k"))]),
        "forces[5].stiffness",
        &["rest stiffness", "> 0", "got -3"],
    );
    rejected(
        &with(&[("/forces/5/breakaway", json!(0))]),
        "forces[5].breakaway",
        &["breakaway torque", "> 0", "got 0"],
    );
    rejected(
        &with(&[("/forces/6/breakaway", json!("m - l"))]),
        "forces[6].breakaway",
        &["got -1"],
    );
}

#[test]
fn dahl_exponent_is_at_least_one() {
    rejected(
        &with(&[("/forces/5/exponent", json!("0.5 * m"))]),
        "forces[5].exponent",
        &["shape exponent must be >= 1", "got 0.5"],
    );
    let spec = with(&[("/forces/5/exponent", json!(1))]);
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn dahl_initial_torque_is_inside_the_breakaway_band() {
    rejected(
        &with(&[("/forces/5/initial", json!(0.5))]),
        "forces[5].initial",
        &[
            "0.5 is outside the breakaway band",
            "> |initial|",
            "got 0.5",
        ],
    );
    rejected(
        &with(&[("/forces/5/initial", json!(-0.7))]),
        "forces[5].initial",
        &["-0.7 is outside"],
    );
    let spec = with(&[("/forces/5/initial", json!(-0.49))]);
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
    let mut spec: gimbalgen_spec::Spec = serde_json::from_value(base()).unwrap();
    if let Force::Dahl { initial, .. } = &mut spec.forces[5] {
        *initial = Some(f64::NAN);
    }
    let err = validate(&spec, "test.json").unwrap_err();
    assert!(err.has_path("forces[5].initial"), "{err}");
    assert!(err.to_string().contains("not a finite number"), "{err}");
}

#[test]
fn dahl_initial_torque_applies_only_to_the_nonlinear_form() {
    rejected(
        &with(&[("/forces/6/initial", json!(0.1))]),
        "forces[6].initial",
        &["only to the nonlinear form", "remove `initial`"],
    );
}

/// The base spec with one more force element, at `forces[7]`.
fn with_force(force: Value) -> Value {
    let mut spec = base();
    spec["forces"]
        .as_array_mut()
        .expect("forces is a list")
        .push(force);
    spec
}

fn wire_drive(wheels: Value, segments: Value) -> Value {
    with_force(
        json!({ "type": "wire_drive", "wheels": wheels, "segments": segments, "pretension": 10 }),
    )
}

#[test]
fn a_valid_wire_drive_and_coulomb_friction_load() {
    let spec = wire_drive(
        json!([{ "coordinate": "q1", "radius": 0.02 }, { "coordinate": "q2", "radius": "0.04", "sense": -1 }]),
        json!(["k", 2e5]),
    );
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
    let spec = with_force(
        json!({ "type": "coulomb", "coordinate": "q1", "torque": 0.05, "smoothing": 0.01 }),
    );
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn wire_drive_needs_two_wheels_and_a_segment_per_wheel() {
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q1", "radius": 0.02 }]),
            json!(["k"]),
        ),
        "forces[7].wheels",
        &["at least two wheels"],
    );
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q1", "radius": 0.02 }, { "coordinate": "q2", "radius": 0.04 }]),
            json!(["k"]),
        ),
        "forces[7].segments",
        &[
            "1 segments for 2 wheels",
            "segments[k] running from wheel k to wheel k + 1",
        ],
    );
}

#[test]
fn wire_drive_wheel_sense_is_one_or_minus_one() {
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q1", "radius": 0.02 }, { "coordinate": "q2", "radius": 0.04, "sense": 2 }]),
            json!(["k", "k"]),
        ),
        "forces[7].wheels[1].sense",
        &["must be 1 or -1"],
    );
}

#[test]
fn wire_drive_wheels_and_coulomb_friction_need_free_coordinates() {
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q9", "radius": 0.02 }, { "coordinate": "q3", "radius": 0.04 }]),
            json!(["k", "k"]),
        ),
        "forces[7].wheels[0].coordinate",
        &["unknown coordinate `q9`"],
    );
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q1", "radius": 0.02 }, { "coordinate": "q3", "radius": 0.04 }]),
            json!(["k", "k"]),
        ),
        "forces[7].wheels[1].coordinate",
        &["locked"],
    );
    rejected(
        &with_force(json!({ "type": "coulomb", "coordinate": "q4", "torque": 0.05 })),
        "forces[7].coordinate",
        &["Coulomb friction on `q4` has no effect", "prescribed"],
    );
    rejected(
        &with_force(json!({ "type": "coulomb", "coordinate": "q1", "torque": "0.05 * nope" })),
        "forces[7].torque",
        &["unknown name `nope`"],
    );
}

#[test]
fn wire_drive_radius_must_be_positive_and_stiffness_not_negative() {
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q1", "radius": 0.0 }, { "coordinate": "q2", "radius": 0.04 }]),
            json!(["k", -1]),
        ),
        "forces[7].wheels[0].radius",
        &["radius must be positive"],
    );
    rejected(
        &wire_drive(
            json!([{ "coordinate": "q1", "radius": 0.02 }, { "coordinate": "q2", "radius": 0.04 }]),
            json!(["k", -1]),
        ),
        "forces[7].segments[1]",
        &["cannot be negative"],
    );
}

#[test]
fn wire_drive_damping_is_one_per_segment_and_not_negative() {
    let wheels =
        json!([{ "coordinate": "q1", "radius": 0.02 }, { "coordinate": "q2", "radius": 0.04 }]);
    let damped = |damping: Value| {
        let mut spec = wire_drive(wheels.clone(), json!(["k", "k"]));
        spec["forces"][7]["damping"] = damping;
        spec
    };
    from_str(&damped(json!([5.0, "2 * k"])).to_string(), "test.json")
        .unwrap_or_else(|e| panic!("{e}"));
    rejected(
        &damped(json!([5.0])),
        "forces[7].damping",
        &["1 damping values for 2 segments", "one per segment"],
    );
    rejected(
        &damped(json!([5.0, -0.1])),
        "forces[7].damping[1]",
        &["cannot be negative"],
    );
}

#[test]
fn a_damping_coefficient_cannot_be_negative() {
    rejected(
        &with_force(json!({ "type": "damper", "coordinate": "q1", "coefficient": "-2 * k" })),
        "forces[7].coefficient",
        &["damping coefficient cannot be negative", "got -6"],
    );
    let spec = with_force(json!({ "type": "damper", "coordinate": "q1", "coefficient": 0 }));
    from_str(&spec.to_string(), "test.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn coulomb_smoothing_must_be_positive_and_torque_not_negative() {
    for eps in [-0.01, 0.0] {
        rejected(
            &with_force(
                json!({ "type": "coulomb", "coordinate": "q1", "torque": 0.05, "smoothing": eps }),
            ),
            "forces[7].smoothing",
            &["must be > 0", "-C tanh(rate / smoothing)"],
        );
    }
    rejected(
        &with_force(json!({ "type": "coulomb", "coordinate": "q1", "torque": -0.05 })),
        "forces[7].torque",
        &["cannot be negative"],
    );
}
