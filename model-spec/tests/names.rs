//! The spec views the code generator uses: coordinates in tree order with their motion, name
//! lookup, declarations, speeds and the state order, parents, axis directions.

use gimbalgen_spec::{Axis, Motion, NameRef, Spec, from_str};

fn spec() -> Spec {
    let text = r#"{
      "name": "views",
      "parameters": [{ "name": "EL0", "value": 0.3 }],
      "inputs": [{ "name": "w" }],
      "bodies": [
        { "name": "yaw", "parent": "base", "mass": 1, "inertia": { "xx": 1, "yy": 1, "zz": 1 },
          "joint": { "type": "revolute", "axis": "-z",
                     "coordinate": { "name": "psi", "prescribed": { "position": "w*t", "rate": "w", "acceleration": "0" } } } },
        { "name": "tip", "parent": "yaw", "mass": 1, "inertia": { "xx": 1, "yy": 1, "zz": 1 },
          "joint": { "type": "gimbal", "axes": ["x", [0, 3, 4], "z"],
                     "coordinates": [{ "name": "el", "locked": "EL0" }, { "name": "a", "initial": 0.25 }, "b"] } },
        { "name": "pad", "parent": "tip", "joint": { "type": "fixed" } }
      ],
      "outputs": [{ "name": "y", "value": "a_dot + b" }]
    }"#;
    from_str(text, "views.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn coordinates_come_in_tree_order_with_their_motion() {
    let spec = spec();
    let coordinates = spec.coordinates();
    let summary: Vec<(&str, usize, usize)> = coordinates
        .iter()
        .map(|c| (c.name, c.body, c.index_in_joint))
        .collect();
    assert_eq!(
        summary,
        [("psi", 0, 0), ("el", 1, 0), ("a", 1, 1), ("b", 1, 2)]
    );
    assert!(matches!(coordinates[0].motion, Motion::Prescribed(p) if p.rate.text() == "w"));
    assert!(matches!(coordinates[1].motion, Motion::Locked(angle) if angle.text() == "EL0"));
    assert_eq!(coordinates[2].motion, Motion::Free);
    assert_eq!(coordinates[2].initial, 0.25);
    assert_eq!(coordinates[3].initial, 0.0);
    assert_eq!(coordinates[2].rate_name(), "a_dot");
    assert_eq!(coordinates[2].axis, &Axis::Vector([0.0, 3.0, 4.0]));
}

#[test]
fn lookup_name_resolves_every_kind_of_name() {
    let spec = spec();
    for (name, expected) in [
        ("t", Some(NameRef::Time)),
        ("g", Some(NameRef::Gravity)),
        ("EL0", Some(NameRef::Parameter(0))),
        ("w", Some(NameRef::Input(0))),
        ("psi", Some(NameRef::Coordinate(0))),
        ("b", Some(NameRef::Coordinate(3))),
        ("a_dot", Some(NameRef::Rate(2))),
        ("tip", Some(NameRef::Body(1))),
        ("y", Some(NameRef::Output(0))),
        ("nothing", None),
        ("w_dot", None),
    ] {
        assert_eq!(spec.lookup_name(name), expected, "{name}");
    }
}

#[test]
fn declarations_name_their_fields() {
    let spec = spec();
    let paths: Vec<(&str, String)> = spec
        .declarations()
        .into_iter()
        .map(|d| (d.name, d.path))
        .collect();
    let expected = [
        ("EL0", "parameters[0].name"),
        ("w", "inputs[0].name"),
        ("yaw", "bodies[0].name"),
        ("psi", "bodies[0].joint.coordinate.name"),
        ("tip", "bodies[1].name"),
        ("el", "bodies[1].joint.coordinates[0].name"),
        ("a", "bodies[1].joint.coordinates[1].name"),
        ("b", "bodies[1].joint.coordinates[2]"),
        ("pad", "bodies[2].name"),
        ("y", "outputs[0].name"),
    ];
    let expected: Vec<(&str, String)> = expected.iter().map(|(n, p)| (*n, p.to_string())).collect();
    assert_eq!(paths, expected);
}

#[test]
fn parents_index_the_body_list() {
    let spec = spec();
    assert_eq!(spec.parent_index(0), None);
    assert_eq!(spec.parent_index(1), Some(0));
    assert_eq!(spec.parent_index(2), Some(1));
    assert_eq!(spec.parent_index(9), None);
    assert_eq!(spec.body_index("pad"), Some(2));
}

#[test]
fn axis_directions_are_unit_vectors() {
    assert_eq!(Axis::Named("-z".into()).direction(), Some([0.0, 0.0, -1.0]));
    assert_eq!(
        Axis::Vector([0.0, 3.0, 4.0]).direction(),
        Some([0.0, 0.6, 0.8])
    );
    assert_eq!(Axis::Vector([0.0; 3]).direction(), None);
    assert_eq!(Axis::Named("w".into()).direction(), None);
}

#[test]
fn joint_axes_and_coordinates_pair_up() {
    let spec = spec();
    for body in &spec.bodies {
        assert_eq!(
            body.joint.axes().len(),
            body.joint.coordinates().len(),
            "{}",
            body.name
        );
    }
    assert!(spec.bodies[2].joint.axes().is_empty());
}

/// A gondola with an instrument whose rate gyro measures two of the speeds, and Dahl friction
/// in both forms.
fn instrument() -> Spec {
    let text = include_str!("data/instrument_rates.json");
    from_str(text, "instrument_rates.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn declarations_include_dahl_states_and_speeds() {
    let spec = instrument();
    let declared: Vec<(&str, String, NameRef)> = spec
        .declarations()
        .into_iter()
        .map(|d| (d.name, d.path, d.what))
        .collect();
    let tail: Vec<(&str, &str, NameRef)> = declared[8..]
        .iter()
        .map(|(n, p, w)| (*n, p.as_str(), *w))
        .collect();
    assert_eq!(
        tail,
        [
            ("T_az", "forces[0].state", NameRef::DahlState(0)),
            ("T_el", "forces[1].state", NameRef::DahlState(1)),
            ("gyro_x", "outputs[0].name", NameRef::Output(0)),
            ("bearing", "outputs[1].name", NameRef::Output(1)),
            ("w_az", "speeds[0].name", NameRef::Speed(0)),
            ("w_p1", "speeds[1].name", NameRef::Speed(1)),
            ("w_p2", "speeds[2].name", NameRef::Speed(2)),
        ]
    );
}

#[test]
fn state_order_is_the_given_one_and_only_nonlinear_dahl_has_a_state() {
    let spec = instrument();
    assert!(spec.is_nonlinear_dahl(0));
    assert!(!spec.is_nonlinear_dahl(1));
    assert!(!spec.is_nonlinear_dahl(2));
    assert!(!spec.is_nonlinear_dahl(7));
    assert_eq!(spec.auxiliary_states(), [(0, "T_az")]);
    assert_eq!(spec.speed_names(), ["w_az", "w_p1", "w_p2"]);
    assert_eq!(
        spec.state_names(),
        ["w_az", "w_p1", "w_p2", "az", "el", "roll", "T_az"]
    );
    assert_eq!(
        spec.default_state_order(),
        ["az", "el", "roll", "w_az", "w_p1", "w_p2", "T_az"]
    );
    assert_eq!(spec.lookup_name("w_p2"), Some(NameRef::Speed(2)));
    assert_eq!(spec.lookup_name("T_el"), Some(NameRef::DahlState(1)));
    assert_eq!(spec.lookup_name("roll_dot"), Some(NameRef::Rate(2)));
    assert_eq!(spec.lookup_name("w_p1_dot"), None);
}
