//! The declared names: the model name is a snake_case Rust identifier; every other name is an
//! identifier formulas and generated code can use, not reserved, and declared once.

use super::Checker;
use crate::ast::Func;
use crate::names::{NameRef, RATE_SUFFIX, RESERVED_NAMES};

/// Rust keywords (strict and reserved): generated code uses the names as identifiers.
const RUST_KEYWORDS: [&str; 52] = [
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// Whether `name` is `[A-Za-z_][A-Za-z0-9_]*`.
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Whether `name` is lowercase words of letters and digits joined by single underscores.
fn is_snake_case(name: &str) -> bool {
    name.starts_with(|c: char| c.is_ascii_lowercase())
        && name.split('_').all(|word| {
            !word.is_empty()
                && word
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit())
        })
}

/// A snake_case spelling of `name` for the message.
fn snake_case_of(name: &str) -> String {
    let mut out = String::new();
    let mut previous_lower = false;
    for c in name.chars() {
        if c.is_ascii_uppercase() && previous_lower {
            out.push('_');
        }
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
        previous_lower = c.is_ascii_lowercase() || c.is_ascii_digit();
    }
    let trimmed = out
        .trim_matches('_')
        .trim_start_matches(|c: char| c.is_ascii_digit());
    let trimmed = trimmed.trim_start_matches('_');
    if trimmed.is_empty() {
        "my_model".to_string()
    } else {
        trimmed.to_string()
    }
}

impl Checker<'_> {
    /// `name`: a snake_case Rust identifier (it names the generated module).
    pub(super) fn model_name(&mut self) {
        let name = &self.spec.name;
        if !is_snake_case(name) || RUST_KEYWORDS.contains(&name.as_str()) {
            self.report(
                "name",
                format!(
                    "model name `{name}` is not a snake_case Rust identifier (it names the \
                     generated module): use lowercase letters, digits and single underscores, \
                     starting with a letter and not a Rust keyword, e.g. `{}`",
                    snake_case_of(name)
                ),
            );
        }
    }

    /// Collect every declaration, reporting bad, reserved and duplicate names.
    pub(super) fn declarations(&mut self) {
        let declarations = self.spec.declarations();
        let coordinates: Vec<&str> = declarations
            .iter()
            .filter(|d| matches!(d.what, NameRef::Coordinate(_)))
            .map(|d| d.name)
            .collect();
        for (i, d) in declarations.iter().enumerate() {
            let name = d.name;
            let problem = if !is_identifier(name) {
                Some(format!(
                    "`{name}` is not a valid name: use letters, digits and `_`, starting with a \
                     letter or `_`"
                ))
            } else if name == "_" {
                Some("`_` is not a usable name; choose a descriptive one".to_string())
            } else if RESERVED_NAMES.contains(&name) {
                Some(format!(
                    "`{name}` is reserved (`t` is time, `g` the gravity constant, `pi` the \
                     number, `base` the tree root); choose another name"
                ))
            } else if Func::from_name(name).is_some() {
                Some(format!(
                    "`{name}` is a function in formulas; choose another name"
                ))
            } else if RUST_KEYWORDS.contains(&name) {
                Some(format!(
                    "`{name}` is a Rust keyword and generated code uses names as identifiers; \
                     choose another name"
                ))
            } else if let Some(c) = name
                .strip_suffix(RATE_SUFFIX)
                .filter(|c| coordinates.contains(c))
            {
                Some(format!(
                    "`{name}` names the rate of coordinate `{c}` in formulas; choose another name"
                ))
            } else if let Some(&first) = self.first_declaration.get(name) {
                Some(format!(
                    "duplicate name `{name}`: already declared at {}; every parameter, input, \
                     body, coordinate, Dahl or LuGre state, output and speed needs its own name",
                    declarations[first].path
                ))
            } else {
                None
            };
            match problem {
                Some(message) => self.report(d.path.clone(), message),
                None => {
                    self.first_declaration.insert(name, i);
                }
            }
        }
        self.declarations = declarations;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_case_accepts_words_and_digits() {
        assert!(is_snake_case("double_pendulum"));
        assert!(is_snake_case("chain16"));
        assert!(!is_snake_case("DoublePendulum"));
        assert!(!is_snake_case("double__pendulum"));
        assert!(!is_snake_case("_x"));
        assert!(!is_snake_case("x_"));
        assert!(!is_snake_case("2x"));
        assert!(!is_snake_case(""));
    }

    #[test]
    fn snake_case_suggestion_is_itself_snake_case() {
        assert_eq!(snake_case_of("Double Pendulum"), "double_pendulum");
        assert_eq!(snake_case_of("rateGyro"), "rate_gyro");
        assert_eq!(snake_case_of("9lives"), "lives");
        assert_eq!(snake_case_of("!!"), "my_model");
        for name in ["Double Pendulum", "rateGyro", "9lives", "!!", "a--b", "X_Y"] {
            assert!(is_snake_case(&snake_case_of(name)), "{name}");
        }
    }

    #[test]
    fn identifiers_follow_the_formula_lexer() {
        assert!(is_identifier("theta_1"));
        assert!(is_identifier("_x"));
        assert!(!is_identifier("1x"));
        assert!(!is_identifier("θ"));
        assert!(!is_identifier("a-b"));
        assert!(!is_identifier(""));
    }
}
