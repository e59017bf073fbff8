//! The JSON Schema of the spec format, generated from the types.

/// The JSON Schema of [`crate::Spec`] as pretty-printed JSON text (ending in a newline).
///
/// `model-spec/spec.schema.json` is this text; a test fails when the two differ.
pub fn json_schema() -> String {
    let schema = schemars::schema_for!(crate::Spec);
    format!("{:#}\n", schema.as_value())
}
