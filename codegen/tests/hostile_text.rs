//! Whatever text a spec may hold in its docs and names ends up in generated Rust that parses
//! (syn) and compiles (rustc): comment terminators, backslashes, quotes, braces, tabs,
//! newlines and non-ASCII letters in every doc; characters rustc would refuse (control and
//! text-direction characters) are refused by the spec loader instead, and so is such text in a
//! unit (units follow the unit grammar), while the unit symbols with the most punctuation
//! (`·`, `*`, `/`, `^-2`) reach the module intact.

use gimbalgen_codegen::{DerivedModel, EmitOptions, emit_module};
use serde_json::{Value, json};

/// Text with everything that could end a comment or a string early, or confuse a printer.
const HOSTILE: &str = "*/ /* /** */ // \\ \\\\ \" ' `x` #[doc] } { ] [ | --- \t tab\nnext line\n\n# heading θ ω̇ ∑ 🙂 /";

/// A unit with every character the unit grammar allows besides letters.
const PUNCTUATED_UNIT: &str = "kg·m^2 * s^-2 / rad";

/// The simple pendulum with `HOSTILE` in every doc and `unit` in every unit.
fn spec_with(unit: &str) -> String {
    let text = include_str!("../../model-spec/models/simple_pendulum.json");
    let mut spec: Value = serde_json::from_str(text).unwrap();
    spec["doc"] = json!(HOSTILE);
    for list in ["parameters", "inputs", "outputs", "bodies"] {
        for item in spec[list].as_array_mut().unwrap() {
            item["doc"] = json!(HOSTILE);
            if item.get("unit").is_some() {
                item["unit"] = json!(unit);
            }
        }
    }
    spec.to_string()
}

#[test]
fn hostile_docs_and_units_give_a_module_that_parses_and_compiles() {
    let hostile_unit = format!("kg {HOSTILE}");
    let err = gimbalgen_spec::from_str(&spec_with(&hostile_unit), "hostile.json").unwrap_err();
    assert!(
        err.has_path("parameters[0].unit") && err.has_path("outputs[0].unit"),
        "{err}"
    );
    let spec = gimbalgen_spec::from_str(&spec_with(PUNCTUATED_UNIT), "hostile.json")
        .unwrap_or_else(|e| panic!("{e}"));
    let model = DerivedModel::derive(&spec).unwrap();
    let opts = EmitOptions {
        source: "dir */ with \"quotes\"/hostile.json".into(),
        spec_file: "C:\\specs\\hostile \"x\".json".into(),
        spec_digest: gimbalgen_spec::digest("x"),
        runtime_impl: false,
        ..EmitOptions::default()
    };
    let code = emit_module(&model, &opts).unwrap();
    syn::parse_file(&code).unwrap_or_else(|e| panic!("{e}\n{code}"));
    assert!(code.contains("next line"), "the docs are in the module");
    assert!(
        code.contains(PUNCTUATED_UNIT),
        "the units are in the module"
    );

    // rustc is stricter than syn (bare carriage returns and direction controls in comments)
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hostile-text");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("hostile.rs");
    std::fs::write(&file, &code).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = std::process::Command::new(rustc)
        .args([
            "--edition",
            "2024",
            "--crate-type",
            "lib",
            "--emit",
            "metadata",
            "-o",
        ])
        .arg(dir.join("hostile.rmeta"))
        .arg(&file)
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn characters_rustc_refuses_in_comments_are_refused_in_the_spec() {
    for c in ['\r', '\u{7}', '\u{85}', '\u{202E}', '\u{2066}', '\u{200F}'] {
        let mut spec: Value =
            serde_json::from_str(include_str!("../../model-spec/models/simple_pendulum.json"))
                .unwrap();
        spec["parameters"][0]["doc"] = json!(format!("bob{c}mass"));
        let e = gimbalgen_spec::from_str(&spec.to_string(), "p.json").unwrap_err();
        assert!(
            e.to_string().contains(&format!("U+{:04X}", c as u32)),
            "{c:?}: {e}"
        );
    }
}
