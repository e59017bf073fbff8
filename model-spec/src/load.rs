//! Reading a spec: file → text → JSON → [`Spec`] → validated, with JSON errors as
//! `file:line:column: message`.

use std::io::Read;
use std::path::Path;

use crate::error::{Diagnostic, SpecError};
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
    let cannot = |message: String| SpecError {
        file: file.clone(),
        diagnostics: vec![Diagnostic::at("", message)],
    };
    let mut text = String::new();
    let read = std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SPEC_BYTES + 1).read_to_string(&mut text));
    match read {
        Err(e) => Err(cannot(format!("cannot read the spec file: {e}"))),
        Ok(n) if n as u64 > MAX_SPEC_BYTES => Err(cannot(format!(
            "the file is larger than {} MiB; a spec is a JSON text of a few kilobytes: is this \
             the right file?",
            MAX_SPEC_BYTES >> 20
        ))),
        Ok(_) => from_str(&text, &file),
    }
}

/// Parse and validate a spec from JSON text; `file` is used only in messages.
pub fn from_str(text: &str, file: &str) -> Result<Spec, SpecError> {
    if let Some(e) = direction_control(text, file) {
        return Err(e);
    }
    let spec: Spec = serde_json::from_str(text).map_err(|e| json_error(&e, file))?;
    validate(&spec, file)?;
    Ok(spec)
}

/// The first Unicode text-direction control (U+202A–U+202E, U+2066–U+2069) in `text`, as an
/// error at its line and column: invisible, it makes text read differently from what it is,
/// and rustc refuses it in the generated module's doc comments.
fn direction_control(text: &str, file: &str) -> Option<SpecError> {
    let (line, l) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.chars().any(|c| is_direction_control(&c)))?;
    let column = l.chars().take_while(|c| !is_direction_control(c)).count() + 1;
    let c = l.chars().find(is_direction_control)?;
    Some(SpecError {
        file: file.to_string(),
        diagnostics: vec![Diagnostic {
            path: String::new(),
            line_column: Some((line + 1, column)),
            message: format!(
                "the invisible text-direction control U+{:04X} is not allowed (it makes the text \
                 read differently from what it is); delete it",
                c as u32
            ),
        }],
    })
}

fn is_direction_control(c: &char) -> bool {
    matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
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
