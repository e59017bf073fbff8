//! [`SpecError`]: every problem found in a spec, each naming its place (field path, or line and
//! column for JSON errors) and saying what to do.

use std::fmt;

/// One problem in a spec.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// Field path such as `bodies[2].inertia.xy`; empty for problems of the whole file (JSON
    /// syntax, unreadable file).
    pub path: String,
    /// 1-based line and column in the file, for JSON syntax and type errors.
    pub line_column: Option<(usize, usize)>,
    /// What is wrong and what to do about it.
    pub message: String,
}

impl Diagnostic {
    /// A problem at a field path.
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Self {
        Diagnostic {
            path: path.into(),
            line_column: None,
            message: message.into(),
        }
    }
}

/// Why a spec was rejected: the file and all the problems found in it.
///
/// Displayed one problem per line, as
/// `FILE: PATH: MESSAGE` (semantic problems) or `FILE:LINE:COLUMN: MESSAGE` (JSON problems).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct SpecError {
    /// The file name given to [`crate::load`] or [`crate::from_str`] (empty when none was).
    pub file: String,
    /// The problems, in the order of the file (at least one).
    pub diagnostics: Vec<Diagnostic>,
}

impl SpecError {
    /// Whether some problem is at exactly this field path.
    pub fn has_path(&self, path: &str) -> bool {
        self.diagnostics.iter().any(|d| d.path == path)
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            let mut place = self.file.clone();
            if let Some((line, column)) = d.line_column {
                if place.is_empty() {
                    place = format!("line {line} column {column}");
                } else {
                    place = format!("{place}:{line}:{column}");
                }
            }
            if !d.path.is_empty() {
                if !place.is_empty() {
                    place.push_str(": ");
                }
                place.push_str(&d.path);
            }
            if place.is_empty() {
                write!(f, "{}", d.message)?;
            } else {
                write!(f, "{place}: {}", d.message)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_puts_file_path_and_message_on_one_line_each() {
        let e = SpecError {
            file: "models/p.json".into(),
            diagnostics: vec![
                Diagnostic::at("bodies[0].mass", "negative mass -1"),
                Diagnostic {
                    path: String::new(),
                    line_column: Some((12, 5)),
                    message: "expected `,` or `}`".into(),
                },
            ],
        };
        assert_eq!(
            e.to_string(),
            "models/p.json: bodies[0].mass: negative mass -1\nmodels/p.json:12:5: expected `,` or `}`"
        );
    }

    #[test]
    fn display_without_file_starts_with_the_path() {
        let e = SpecError {
            file: String::new(),
            diagnostics: vec![Diagnostic::at("name", "bad")],
        };
        assert_eq!(e.to_string(), "name: bad");
    }
}
