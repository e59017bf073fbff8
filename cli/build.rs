//! Lists the models `gimbalgen-models` compiles — one per spec in `model-spec/models/`, named
//! by the spec's `name` — so `simulate --model NAME` knows every one of them without a
//! hand-kept list. Writes `$OUT_DIR/compiled_models.rs`, a `compiled_models!(...)` call that
//! `src/compiled.rs` includes.
//!
//! A spec that does not parse is left out here: `gimbalgen-models` fails the build on it with
//! the validator's message.

use std::path::{Path, PathBuf};

fn main() {
    if let Err(message) = run() {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    println!("cargo::rerun-if-changed={}", dir.display());
    let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut specs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    specs.sort();
    let mut names = Vec::new();
    for path in specs {
        println!("cargo::rerun-if-changed={}", path.display());
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let Ok(spec) = serde_json::from_str::<serde_json::Value>(&text) else {
            continue;
        };
        if let Some(name) = spec.get("name").and_then(|n| n.as_str()) {
            if is_identifier(name) {
                names.push(name.to_string());
            }
        }
    }
    let out = PathBuf::from(std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?);
    let file = out.join("compiled_models.rs");
    let code = format!("compiled_models!({});\n", names.join(", "));
    std::fs::write(&file, code).map_err(|e| format!("{}: {e}", file.display()))
}

/// Whether `name` can be a module name (what the generator requires of model names).
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
