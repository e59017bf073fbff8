//! Reading a spec: file → text → JSON → [`Spec`] → validated, with JSON errors as
//! `file:line:column: message`.

use std::path::Path;

use crate::error::{Diagnostic, SpecError};
use crate::types::Spec;
use crate::validate;

/// Read, parse and validate the spec in `path`.
///
/// The error's display names the file; JSON syntax and type errors give line and column,
/// semantic errors the field path (see [`SpecError`]).
pub fn load(path: &Path) -> Result<Spec, SpecError> {
    let file = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => from_str(&text, &file),
        Err(e) => Err(SpecError {
            file,
            diagnostics: vec![Diagnostic::at(
                "",
                format!("cannot read the spec file: {e}"),
            )],
        }),
    }
}

/// Parse and validate a spec from JSON text; `file` is used only in messages.
pub fn from_str(text: &str, file: &str) -> Result<Spec, SpecError> {
    let spec: Spec = serde_json::from_str(text).map_err(|e| json_error(&e, file))?;
    validate(&spec, file)?;
    Ok(spec)
}

/// A serde_json error as a diagnostic with its line and column split off the message.
fn json_error(e: &serde_json::Error, file: &str) -> SpecError {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    let hint = match e.classify() {
        serde_json::error::Category::Eof => "; the file ends early: close every `{` and `[`",
        serde_json::error::Category::Syntax => "; the file is not valid JSON there",
        _ => "",
    };
    SpecError {
        file: file.to_string(),
        diagnostics: vec![Diagnostic {
            path: String::new(),
            line_column: (e.line() > 0).then_some((e.line(), e.column())),
            message: format!("{message}{hint}"),
        }],
    }
}
