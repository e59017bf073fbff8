//! Reading a spec: file → text → JSON → [`Spec`] → validated, with JSON errors as
//! `file:line:column: message`.

use std::path::Path;

use crate::error::{Diagnostic, SpecError};
use crate::input::{describe_forbidden, is_forbidden, json_from_str, read_text, strip_bom};
use crate::types::Spec;
use crate::validate;

/// The largest spec file read (16 MiB): the shipped specs are a few kilobytes, the largest
/// (the MICOM mirror's) 30 KB, and a bound keeps `/dev/zero` or a wrong file from exhausting
/// the memory.
pub const MAX_SPEC_BYTES: u64 = 16 << 20;

/// Read, parse and validate the spec in `path`.
///
/// The error's display names the file; JSON syntax and type errors give line and column,
/// semantic errors the field path (see [`SpecError`]). A file over [`MAX_SPEC_BYTES`] is an
/// error, read no further.
pub fn load(path: &Path) -> Result<Spec, SpecError> {
    let file = path.display().to_string();
    match read_text(path, MAX_SPEC_BYTES, "a spec file") {
        Err(e) => Err(SpecError {
            file,
            diagnostics: vec![Diagnostic::at(
                "",
                format!("cannot read the spec file: {e}"),
            )],
        }),
        Ok(text) => from_str(&text, &file),
    }
}

/// Parse and validate a spec from JSON text; `file` is used only in messages. A leading UTF-8
/// byte-order mark is skipped; a key given twice in one object is an error.
pub fn from_str(text: &str, file: &str) -> Result<Spec, SpecError> {
    let text = strip_bom(text);
    if let Some(e) = forbidden_character(text, file) {
        return Err(e);
    }
    let spec: Spec = json_from_str(text).map_err(|e| json_error(&e, file))?;
    validate(&spec, file).map_err(|e| with_unit_positions(e, text))?;
    Ok(spec)
}

/// `e` with the line and column of every bad `unit` string added (its value in `text`): a unit
/// is free text a reader looks for in the file, not a formula with a name to search for.
fn with_unit_positions(mut e: SpecError, text: &str) -> SpecError {
    for d in &mut e.diagnostics {
        if d.path.ends_with(".unit") && d.line_column.is_none() {
            d.line_column = crate::locate::locate(text, &d.path);
        }
    }
    e
}

/// The first character [`is_forbidden`] in `text` (a control character other than tab,
/// newline and carriage return, or an invisible text-direction control), as an error at its
/// line and column. Escaped ones (`\u202e`) are found by [`json_from_str`].
fn forbidden_character(text: &str, file: &str) -> Option<SpecError> {
    let forbidden = |c: &char| *c != '\r' && is_forbidden(*c);
    let (line, l) = text
        .split('\n')
        .enumerate()
        .find(|(_, l)| l.chars().any(|c| forbidden(&c)))?;
    let column = l.chars().take_while(|c| !forbidden(c)).count() + 1;
    let c = l.chars().find(forbidden)?;
    Some(SpecError {
        file: file.to_string(),
        diagnostics: vec![Diagnostic {
            path: String::new(),
            line_column: Some((line + 1, column)),
            message: format!(
                "{} is not allowed (it is invisible or moves the cursor, and makes the text \
                 read differently from what it is); delete it",
                describe_forbidden(c)
            ),
        }],
    })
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
