//! The JSON Schemas of scenario and sweep files, generated from their serde types as the model
//! spec's is: `scenarios/scenario.schema.json` and `scenarios/sweep.schema.json` are these
//! texts, and a test fails when they differ (or when a shipped file does not validate).

/// The JSON Schema of a scenario file ([`crate::scenario::Scenario`]) as pretty-printed JSON
/// text ending in a newline.
pub fn scenario_schema() -> String {
    let schema = schemars::schema_for!(crate::scenario::Scenario);
    format!("{:#}\n", schema.as_value())
}

/// The JSON Schema of a sweep file ([`crate::sweep::SweepSpec`]) as pretty-printed JSON text
/// ending in a newline.
pub fn sweep_schema() -> String {
    let schema = schemars::schema_for!(crate::sweep::SweepSpec);
    format!("{:#}\n", schema.as_value())
}

/// The top-level fields of a scenario file.
pub fn scenario_fields() -> Vec<String> {
    let schema = schemars::schema_for!(crate::scenario::Scenario);
    schema
        .get("properties")
        .and_then(|p| p.as_object())
        .map(|p| p.keys().cloned().collect())
        .unwrap_or_default()
}
