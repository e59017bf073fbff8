//! The generated modules, as the build wrote them into `OUT_DIR`, read like careful
//! hand-written code: no `usize`-suffixed literal, no `- -`, `+ -` or `* -`, every state,
//! input and parameter a function reads bound once by name at its top (`let tau1 = u[0];`), and
//! regenerating a module from its spec gives the same bytes.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use gimbalgen_codegen::{Builder, DerivedModel, EmitOptions, emit_module};

/// Where the build script wrote the modules.
const OUT_DIR: &str = env!("OUT_DIR");
/// The specs the build script generates (the path as `build.rs` spells it).
const SPECS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models");

/// Every generated module: its file name and text.
fn modules() -> Vec<(String, String)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(OUT_DIR)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs") && !p.ends_with("models.rs"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "the build wrote {files:?}");
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// The spec files, by module name.
fn specs() -> HashMap<String, PathBuf> {
    std::fs::read_dir(SPECS)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let spec = gimbalgen_spec::load(&p).unwrap();
            (spec.name, p)
        })
        .collect()
}

#[test]
fn no_suffixed_literal_and_no_doubled_sign() {
    for (file, text) in modules() {
        let bytes = text.as_bytes();
        for (at, _) in text.match_indices("usize") {
            assert!(
                at == 0 || !bytes[at - 1].is_ascii_digit(),
                "{file}: a `usize`-suffixed literal: {}",
                &text[at.saturating_sub(40)..at + 5]
            );
        }
        // prettyplease may break a line between the two signs
        let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
        for bad in ["- -", "+ -", "* -", "0f64"] {
            if let Some(at) = flat.find(bad) {
                panic!(
                    "{file}: `{bad}` in `{}`",
                    &flat[at.saturating_sub(60)..(at + 20).min(flat.len())]
                );
            }
        }
    }
}

#[test]
fn every_function_reads_states_inputs_and_parameters_through_named_bindings() {
    let specs = specs();
    for (file, text) in modules() {
        let module = file.trim_end_matches(".rs");
        let spec = gimbalgen_spec::load(&specs[module]).unwrap();
        let model = DerivedModel::derive(&spec).unwrap();
        let l = &model.layout;
        let named = |list: &mut Vec<(String, String)>, arr: &str, names: Vec<&str>| {
            for (i, n) in names.into_iter().enumerate() {
                list.push((format!("{arr}[{i}]"), n.to_string()));
            }
        };
        let mut sources = Vec::new();
        named(
            &mut sources,
            "x",
            l.states.iter().map(|s| s.name.as_str()).collect(),
        );
        named(
            &mut sources,
            "u",
            l.inputs.iter().map(|s| s.name.as_str()).collect(),
        );
        for p in &l.params {
            sources.push((format!("p.{}", p.name), p.name.clone()));
        }
        let mut bound = 0;
        for line in text.lines().map(str::trim) {
            for (src, name) in &sources {
                // `src` as a whole word: not `xdot[0]`, not `self.params`
                let hit = line.match_indices(src.as_str()).any(|(at, _)| {
                    let before = line[..at].chars().last();
                    let after = line[at + src.len()..].chars().next();
                    !before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '.')
                        && !after.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '[')
                });
                if !hit {
                    continue;
                }
                // The only place a variable is read: `let <name> = <src>;`, the name the
                // spec's (a Rust identifier, `_` appended when it would clash).
                // (`rhs_lanes` wraps its lanes' array: `let <name> = Lanes(<src>);`)
                let binding = line
                    .strip_prefix("let ")
                    .and_then(|r| {
                        r.strip_suffix(&format!(" = {src};"))
                            .or_else(|| r.strip_suffix(&format!(" = Lanes({src});")))
                    })
                    .unwrap_or_else(|| panic!("{file}: `{src}` read outside a binding: {line}"));
                assert!(
                    binding.trim_end_matches('_')
                        == name.replace(|c: char| !c.is_alphanumeric(), "_")
                        || binding.starts_with('_'),
                    "{file}: `{src}` is bound as `{binding}`, not as `{name}`"
                );
                bound += 1;
            }
        }
        assert!(bound > 0, "{file} binds nothing");
    }
}

#[test]
fn regenerating_a_module_is_byte_identical() {
    let dir = std::env::temp_dir().join(format!("gimbalgen-style-{}", std::process::id()));
    let made = Builder::new()
        .spec_dir(SPECS)
        .lanes_for(gimbalgen_models::LANES_MODELS)
        .out_dir(&dir)
        .cargo_output(false)
        .generate()
        .unwrap();
    assert!(made.len() >= 8);
    for m in &made {
        let built = Path::new(OUT_DIR).join(format!("{}.rs", m.module));
        assert!(
            std::fs::read(&m.file).unwrap() == std::fs::read(&built).unwrap(),
            "{}: regenerated module differs from {}",
            m.module,
            built.display()
        );
        let json = |d: &Path| std::fs::read(d.join(format!("{}.linearization.json", m.module)));
        assert!(json(&dir).unwrap() == json(Path::new(OUT_DIR)).unwrap());
        // The same spec emitted twice in one process gives the same text.
        let spec = gimbalgen_spec::load(&m.spec).unwrap();
        let opts = EmitOptions::default();
        let once = emit_module(&DerivedModel::derive(&spec).unwrap(), &opts).unwrap();
        let twice = emit_module(&DerivedModel::derive(&spec).unwrap(), &opts).unwrap();
        assert_eq!(once, twice, "{}", m.module);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
