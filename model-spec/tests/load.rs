//! Reading specs: JSON syntax and shape errors carry file, line and column and say what shapes
//! are accepted; files that cannot be read are named; what is read serializes back unchanged.

use std::path::Path;

use gimbalgen_spec::{SpecError, from_str, load};

const PENDULUM: &str = r#"{
  "name": "p",
  "parameters": [{ "name": "l", "value": 1 }],
  "bodies": [
    {
      "name": "bob",
      "parent": "base",
      "joint": { "type": "revolute", "axis": "y", "coordinate": "theta" },
      "mass": 1,
      "com": [0, 0, "-l"]
    }
  ]
}"#;

fn json_error(text: &str) -> SpecError {
    let err = from_str(text, "p.json").expect_err("should be rejected");
    assert_eq!(err.diagnostics.len(), 1, "{err}");
    assert!(err.diagnostics[0].line_column.is_some(), "{err}");
    err
}

#[test]
fn pendulum_text_is_valid() {
    from_str(PENDULUM, "p.json").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn syntax_error_gives_file_line_and_column() {
    let text = PENDULUM.replace("\"mass\": 1,", "\"mass\": 1");
    let err = json_error(&text);
    assert_eq!(err.diagnostics[0].line_column, Some((10, 7)));
    let shown = err.to_string();
    assert!(
        shown.starts_with("p.json:10:7: expected `,` or `}`"),
        "{shown}"
    );
    assert!(
        !shown.contains("at line"),
        "line and column are not repeated: {shown}"
    );
}

#[test]
fn truncated_file_says_it_ends_early() {
    let err = json_error(&PENDULUM[..60]);
    assert!(err.to_string().contains("ends early"), "{err}");
}

#[test]
fn scalar_of_the_wrong_type_lists_the_accepted_shapes() {
    let err = json_error(&PENDULUM.replace("\"mass\": 1", "\"mass\": true"));
    assert!(
        err.to_string().starts_with(
            "p.json:9:18: invalid type: boolean `true`, expected a number or a formula string"
        ),
        "{err}"
    );
}

#[test]
fn axis_of_the_wrong_shape_lists_the_accepted_shapes() {
    let err = json_error(&PENDULUM.replace("\"axis\": \"y\"", "\"axis\": [0, 1]"));
    assert!(
        err.to_string()
            .contains("expected an axis: \"x\", \"y\", \"z\""),
        "{err}"
    );
    let err = json_error(&PENDULUM.replace("\"axis\": \"y\"", "\"axis\": [0, 1, 0, 0]"));
    assert!(err.to_string().contains("three numbers"), "{err}");
    let err = json_error(&PENDULUM.replace("\"axis\": \"y\"", "\"axis\": {}"));
    assert!(err.to_string().contains("expected an axis"), "{err}");
}

#[test]
fn coordinate_of_the_wrong_shape_lists_the_accepted_shapes() {
    let err = json_error(&PENDULUM.replace("\"coordinate\": \"theta\"", "\"coordinate\": 3"));
    assert!(
        err.to_string()
            .contains("expected a coordinate: a name such as \"theta\" (free), or an object"),
        "{err}"
    );
}

#[test]
fn coordinate_object_errors_are_precise() {
    let text = PENDULUM.replace(
        "\"coordinate\": \"theta\"",
        "\"coordinate\": { \"name\": \"theta\", \"lock\": 1 }",
    );
    let err = json_error(&text);
    assert!(err.to_string().contains("unknown field `lock`"), "{err}");
    assert!(
        err.to_string().contains("`locked`"),
        "lists the fields: {err}"
    );
    let text = PENDULUM.replace(
        "\"coordinate\": \"theta\"",
        "\"coordinate\": { \"initial\": 1 }",
    );
    assert!(
        json_error(&text)
            .to_string()
            .contains("missing field `name`")
    );
}

#[test]
fn unknown_fields_are_rejected_with_the_known_ones() {
    let err = json_error(&PENDULUM.replace("\"mass\": 1,", "\"mass\": 1, \"colour\": \"red\","));
    assert!(
        err.to_string()
            .contains("unknown field `colour`, expected one of `name`, `parent`, `joint`"),
        "{err}"
    );
}

#[test]
fn joint_without_type_is_rejected() {
    let err = json_error(&PENDULUM.replace("\"type\": \"revolute\", ", ""));
    assert!(
        err.to_string()
            .contains("a joint needs `type`: one of `revolute`, `universal`, `gimbal`, `fixed`"),
        "{err}"
    );
}

#[test]
fn joint_of_unknown_type_lists_the_types() {
    let err = json_error(&PENDULUM.replace("revolute", "prismatic"));
    assert!(err.to_string().contains("unknown variant `prismatic`, expected one of `revolute`, `universal`, `gimbal`, `fixed`"), "{err}");
}

#[test]
fn joint_fields_must_match_its_type() {
    let err = json_error(&PENDULUM.replace("\"axis\": \"y\"", "\"axes\": [\"y\"]"));
    assert!(
        err.to_string()
            .contains("a revolute joint takes one `axis` and one `coordinate`"),
        "{err}"
    );
    let universal = r#""type": "universal", "axes": ["x", "y", "z"], "coordinates": ["a", "b"]"#;
    let text = PENDULUM.replace(
        r#""type": "revolute", "axis": "y", "coordinate": "theta""#,
        universal,
    );
    let err = json_error(&text);
    assert!(
        err.to_string()
            .contains("2 of each, in rotation order; found 3 axes and 2 coordinates"),
        "{err}"
    );
    let text = PENDULUM.replace(
        r#""type": "revolute", "axis": "y", "coordinate": "theta""#,
        r#""type": "fixed", "axis": "y""#,
    );
    assert!(
        json_error(&text)
            .to_string()
            .contains("a fixed joint takes only `type` and `offset`")
    );
    let err = json_error(&PENDULUM.replace(", \"coordinate\": \"theta\"", ""));
    assert!(
        err.to_string()
            .contains("`axis` or `coordinate` is missing"),
        "{err}"
    );
}

#[test]
fn every_joint_kind_reads() {
    for joint in [
        r#"{ "type": "fixed", "offset": [0, 0, 1] }"#,
        r#"{ "type": "universal", "axes": ["x", [0, 1, 0]], "coordinates": ["a", { "name": "b" }] }"#,
        r#"{ "type": "gimbal", "axes": ["z", "y", "x"], "coordinates": ["a", "b", "c"] }"#,
    ] {
        let text = PENDULUM.replace(
            r#"{ "type": "revolute", "axis": "y", "coordinate": "theta" }"#,
            joint,
        );
        from_str(&text, "p.json").unwrap_or_else(|e| panic!("{joint}: {e}"));
    }
}

#[test]
fn number_too_large_for_f64_is_a_json_error() {
    let err = json_error(&PENDULUM.replace("\"mass\": 1", "\"mass\": 1e999"));
    assert!(err.to_string().contains("number out of range"), "{err}");
}

#[test]
fn schema_key_is_accepted() {
    let text = PENDULUM.replacen('{', "{ \"$schema\": \"../spec.schema.json\",", 1);
    let spec = from_str(&text, "p.json").unwrap();
    assert_eq!(spec.schema.as_deref(), Some("../spec.schema.json"));
}

#[test]
fn unreadable_file_is_named() {
    let err = load(Path::new("no/such/dir/model.json")).unwrap_err();
    let shown = err.to_string();
    assert!(
        shown.starts_with("no/such/dir/model.json: cannot read the spec file"),
        "{shown}"
    );
}

#[test]
fn load_names_the_file_in_semantic_errors() {
    let dir = std::env::temp_dir().join(format!("gimbalgen-spec-load-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.json");
    std::fs::write(
        &path,
        PENDULUM.replace("\"axis\": \"y\"", "\"axis\": [0, 0, 0]"),
    )
    .unwrap();
    let err = load(&path).unwrap_err();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        err.to_string().starts_with(&format!(
            "{}: bodies[0].joint.axis: zero-length axis",
            path.display()
        )),
        "{err}"
    );
}

#[test]
fn shipped_models_serialize_back_to_the_same_spec() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let spec = load(&path).unwrap_or_else(|e| panic!("{e}"));
        let text = serde_json::to_string_pretty(&spec).unwrap();
        let again = from_str(&text, "roundtrip.json").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(spec, again, "{}", path.display());
    }
}

#[test]
fn speeds_state_order_and_dahl_serialize_back_to_the_same_spec() {
    let text = include_str!("data/instrument_rates.json");
    let spec = from_str(text, "instrument_rates.json").unwrap_or_else(|e| panic!("{e}"));
    let again = serde_json::to_string_pretty(&spec).unwrap();
    let reread = from_str(&again, "roundtrip.json").unwrap_or_else(|e| panic!("{e}\n{again}"));
    assert_eq!(spec, reread);
}

#[test]
fn a_file_past_the_size_bound_is_an_error_read_no_further() {
    let dir = std::env::temp_dir().join(format!("gimbalgen-spec-size-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("huge.json");
    let bytes = gimbalgen_spec::MAX_SPEC_BYTES as usize + 1;
    std::fs::write(&path, " ".repeat(bytes)).unwrap();
    let e = gimbalgen_spec::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("huge.json")
            && e.contains("16.0 MiB (16777217 bytes); a spec file may have at most 16 MiB"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // an endless device stops at the bound too, instead of reading until memory runs out
    if std::path::Path::new("/dev/zero").exists() {
        let e = gimbalgen_spec::load(std::path::Path::new("/dev/zero")).unwrap_err();
        assert!(
            e.to_string()
                .contains("more than 16 MiB; a spec file may have at most 16 MiB"),
            "{e}"
        );
    }
}

#[test]
fn a_text_direction_control_is_an_error_at_its_line_and_column() {
    let text = "{\n  \"name\": \"p\",\n  \"doc\": \"abc\u{202E}def\"\n}";
    let e = gimbalgen_spec::from_str(text, "p.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("p.json:3:14: the invisible text-direction control U+202E"),
        "{e}"
    );
}

#[test]
fn an_escaped_control_character_is_an_error_naming_the_field_and_line() {
    let base = include_str!("../models/simple_pendulum.json");
    for (escape, code) in [
        ("\\u202e", "U+202E"),
        ("\\u0007", "U+0007"),
        ("\\r", "U+000D"),
    ] {
        let text = base.replacen("\"unit\": \"kg\"", &format!("\"unit\": \"k{escape}g\""), 1);
        assert_ne!(text, base);
        let e = gimbalgen_spec::from_str(&text, "p.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("p.json:") && e.contains(code) && e.contains("`parameters[0].unit`"),
            "{e}"
        );
    }
    // a raw C1 control (NEL) is reported at its own line and column
    let text = base.replacen("\"unit\": \"kg\"", "\"unit\": \"k\u{85}g\"", 1);
    let e = gimbalgen_spec::from_str(&text, "p.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("the invisible control character U+0085"), "{e}");
}

#[test]
fn a_byte_order_mark_is_skipped_and_a_key_twice_is_an_error() {
    let base = include_str!("../models/simple_pendulum.json");
    let spec = from_str(&format!("\u{feff}{base}"), "bom.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(spec, from_str(base, "p.json").unwrap());
    let twice = base.replacen("\"unit\": \"kg\"", "\"unit\": \"kg\", \"unit\": \"g\"", 1);
    let e = from_str(&twice, "p.json").unwrap_err().to_string();
    assert!(e.contains("duplicate key `unit` in `parameters[0]`"), "{e}");
}
