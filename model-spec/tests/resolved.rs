//! The resolved view validation returns: coordinates with unit axes, parents, free
//! coordinates, speeds with their definitions, auxiliary states, the state order, the base
//! frame.

use gimbalgen_spec::{Motion, Spec, SpeedKind, StateRef, validate};

fn spec() -> Spec {
    let text = r#"{
      "name": "resolved",
      "inputs": [{ "name": "w" }, { "name": "V1" }, { "name": "V2" }, { "name": "V3" }],
      "base": { "frame": "yaw", "velocity": ["V1", "V2", "V3"], "acceleration": [0, 0, 0] },
      "bodies": [
        { "name": "yaw", "parent": "base", "mass": 1, "inertia": { "xx": 1, "yy": 1, "zz": 1 },
          "joint": { "type": "revolute", "axis": "-z",
                     "coordinate": { "name": "psi", "prescribed": { "position": "w*t", "rate": "w", "acceleration": "0" } } } },
        { "name": "tip", "parent": "yaw", "mass": 1, "inertia": { "xx": 1, "yy": 1, "zz": 1 },
          "joint": { "type": "universal", "axes": ["x", [0, 3, 4]],
                     "coordinates": [{ "name": "a", "initial": 0.25 }, "b"] } }
      ],
      "forces": [
        { "type": "damper", "coordinate": "a", "coefficient": 0.1 },
        { "type": "dahl", "coordinate": "b", "state": "T", "stiffness": 10, "breakaway": 1, "initial": 0.5 }
      ],
      "speeds": [
        { "name": "w_x", "body_rate": { "body": "tip", "axis": "x" } },
        { "name": "b_rate", "rate_of": "b" }
      ],
      "states": ["T", "w_x", "a", "b_rate", "b"]
    }"#;
    serde_json::from_str(text).unwrap()
}

#[test]
fn validation_resolves_coordinates_speeds_and_the_state_order() {
    let spec = spec();
    let r = validate(&spec, "resolved.json").unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = r.coordinates.iter().map(|c| c.info.name).collect();
    assert_eq!(names, ["psi", "a", "b"]);
    assert_eq!(r.coordinates[0].axis, [0.0, 0.0, -1.0]);
    assert_eq!(r.coordinates[2].axis, [0.0, 0.6, 0.8]);
    assert!(matches!(
        r.coordinates[0].info.motion,
        Motion::Prescribed(_)
    ));
    assert_eq!(r.parents, [None, Some(0)]);
    assert_eq!(r.free, [1, 2]);
    assert_eq!(
        r.speeds[0].kind,
        SpeedKind::BodyRate {
            body: 1,
            axis: [1.0, 0.0, 0.0]
        }
    );
    assert_eq!(r.speeds[1].kind, SpeedKind::RateOf(1));
    assert_eq!(
        r.speeds[1].declared.map(|s| s.name.as_str()),
        Some("b_rate")
    );
    assert_eq!(r.auxiliary.len(), 1);
    assert_eq!((r.auxiliary[0].force, r.auxiliary[0].name), (1, "T"));
    assert_eq!(r.auxiliary[0].initial, 0.5);
    assert_eq!(
        r.states,
        [
            StateRef::Auxiliary(0),
            StateRef::Speed(0),
            StateRef::Coordinate(0),
            StateRef::Speed(1),
            StateRef::Coordinate(1),
        ]
    );
    assert_eq!(r.position(StateRef::Coordinate(1)), 4);
    assert_eq!(r.coordinates[2].info.name, "b");
    assert_eq!(r.base_frame, Some(0));
}

#[test]
fn without_speeds_or_states_the_rates_and_the_natural_order_are_used() {
    let mut spec = spec();
    spec.speeds.clear();
    spec.states = None;
    let r = validate(&spec, "resolved.json").unwrap_or_else(|e| panic!("{e}"));
    let speeds: Vec<(&str, SpeedKind)> =
        r.speeds.iter().map(|s| (s.name.as_str(), s.kind)).collect();
    assert_eq!(
        speeds,
        [
            ("a_dot", SpeedKind::RateOf(0)),
            ("b_dot", SpeedKind::RateOf(1))
        ]
    );
    assert!(r.speeds.iter().all(|s| s.declared.is_none()));
    assert_eq!(
        r.states,
        [
            StateRef::Coordinate(0),
            StateRef::Coordinate(1),
            StateRef::Speed(0),
            StateRef::Speed(1),
            StateRef::Auxiliary(0),
        ]
    );
}
