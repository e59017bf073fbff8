//! Bad input never panics: a spec with a JSON syntax error or a semantic error fails every
//! subcommand with status 1 and a message naming the line or field; so do bad command lines.

mod common;

use common::{gimbalgen, spec, temp_dir};
use std::path::Path;

/// A spec whose line 4 lacks a comma.
const SYNTAX_ERROR: &str = r#"{
  "name": "broken",
  "bodies": [
    { "name": "bob" "parent": "base" }
  ]
}
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

fn every_subcommand(spec: &str) -> [Vec<&str>; 4] {
    [
        vec!["check", spec],
        vec!["eval", spec],
        vec!["simulate", spec, "--duration", "0.1"],
        vec!["generate", spec, "-o", "x.rs"],
    ]
}

#[test]
fn a_json_syntax_error_fails_every_subcommand_naming_file_line_and_column() {
    let dir = temp_dir("errors-syntax");
    let file = write(&dir, "broken.json", SYNTAX_ERROR);
    for args in every_subcommand(&file) {
        let err = gimbalgen(&dir, &args).failed().stderr;
        assert!(
            err.starts_with(&format!("error: {file}:4:")),
            "{args:?}: {err}"
        );
    }
    assert!(!dir.join("x.rs").exists() && !dir.join("out").exists());
}

#[test]
fn a_semantic_error_names_the_field_path() {
    let dir = temp_dir("errors-semantic");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let bad = text.replace(r#""mass": "m""#, r#""mass": -1"#);
    assert_ne!(bad, text);
    let file = write(&dir, "negative_mass.json", &bad);
    for args in every_subcommand(&file) {
        let err = gimbalgen(&dir, &args).failed().stderr;
        assert!(err.contains("bodies[0].mass"), "{args:?}: {err}");
    }
}

#[test]
fn a_missing_spec_file_is_an_error_naming_it() {
    let dir = temp_dir("errors-missing");
    let err = gimbalgen(&dir, ["check", "nowhere.json"]).failed().stderr;
    assert!(
        err.contains("nowhere.json") && err.contains("cannot read"),
        "{err}"
    );
}

#[test]
fn setting_a_formula_parameter_says_to_set_what_it_uses() {
    let dir = temp_dir("errors-formula-param");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let with_formula = text.replace(
        r#"{ "name": "l", "value": 1.0"#,
        r#"{ "name": "half", "value": 0.5 }, { "name": "l", "value": "2 * half""#,
    );
    assert_ne!(with_formula, text);
    let file = write(&dir, "formula.json", &with_formula);
    let err = gimbalgen(&dir, ["eval", &file, "--param", "l=3"])
        .failed()
        .stderr;
    assert!(
        err.contains("parameter `l` is the formula `2 * half`"),
        "{err}"
    );
    gimbalgen(&dir, ["eval", &file, "--param", "half=1.5"]).ok();
}

#[test]
fn bad_command_lines_fail_with_status_1() {
    let dir = temp_dir("errors-usage");
    let path = spec("simple_pendulum");
    let path = path.to_str().unwrap();
    for args in [
        vec!["frobnicate"],
        vec!["simulate"],
        vec!["eval", path, "--state", "theta"],
        vec!["eval", path, "--state", "theta=l"],
        vec!["simulate", path, "--method", "euler"],
    ] {
        gimbalgen(&dir, &args).failed();
    }
}

#[test]
fn help_succeeds() {
    let dir = temp_dir("errors-help");
    let out = gimbalgen(&dir, ["simulate", "--help"]).ok().stdout;
    assert!(out.contains("--output-interval"), "{out}");
}
