//! The committed `spec.schema.json` is what the types generate.

use std::path::Path;

#[test]
fn committed_schema_matches_the_types() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("spec.schema.json");
    let generated = gimbalgen_spec::json_schema();
    if std::env::var_os("GIMBALGEN_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write spec.schema.json");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{} is stale or missing: the spec types changed. Regenerate it with\n    \
         GIMBALGEN_BLESS=1 cargo test -p gimbalgen-spec --test schema\nand commit it.",
        path.display()
    );
}

#[test]
fn schema_describes_every_top_level_field() {
    let schema: serde_json::Value = serde_json::from_str(&gimbalgen_spec::json_schema()).unwrap();
    let properties = schema["properties"]
        .as_object()
        .expect("Spec has properties");
    for field in [
        "$schema",
        "name",
        "doc",
        "units",
        "gravity",
        "parameters",
        "inputs",
        "base",
        "bodies",
        "forces",
        "outputs",
        "speeds",
        "states",
    ] {
        assert!(properties.contains_key(field), "schema lacks `{field}`");
    }
    assert_eq!(schema["required"], serde_json::json!(["name", "bodies"]));
}
