//! Input files (specs, scenarios, sweeps) are read up to a stated size, a UTF-8 byte-order
//! mark is skipped, and a key given twice is an error at its line and column: never an
//! exhausted memory, a silently dropped value or "expected value at 1:1".

mod common;

use common::{gimbalgen, spec, temp_dir};
use std::path::Path;

/// The shipped scenario `name` with `edit` applied, written to `dir/file`.
fn scenario(dir: &Path, file: &str, name: &str, edit: impl Fn(String) -> String) -> String {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name);
    let text = edit(std::fs::read_to_string(shipped).unwrap());
    std::fs::write(dir.join(file), text).unwrap();
    file.to_string()
}

#[test]
fn a_scenario_key_given_twice_is_an_error_at_its_line_and_column() {
    let dir = temp_dir("dup-scenario");
    let file = scenario(&dir, "dup.json", "balloon_step.json", |s| {
        s.replace(
            "\"duration\": 15.0,",
            "\"parameters\": {\"LC\": 1, \"LC\": 2},\n  \"duration\": 15.0,",
        )
    });
    let run = gimbalgen(&dir, ["run", &file]).failed();
    assert!(
        run.stderr
            .starts_with("error: dup.json:9:30: duplicate key `LC` in `parameters`"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_sweep_key_given_twice_is_an_error_naming_the_field() {
    let dir = temp_dir("dup-sweep");
    let text = r#"{"scenario": "s.json", "grid": {"IP11": [1]}, "grid": {"IP11": [2]}}"#;
    std::fs::write(dir.join("sweep.json"), text).unwrap();
    let run = gimbalgen(&dir, ["sweep", "sweep.json"]).failed();
    assert!(
        run.stderr
            .starts_with("error: sweep.json:1:52: duplicate key `grid` at the top level"),
        "{}",
        run.stderr
    );
}

#[test]
fn oversized_scenario_and_sweep_files_are_refused_before_reading() {
    let dir = temp_dir("oversized");
    // sparse: the size is there, the bytes are not
    for name in ["big_scenario.json", "big_sweep.json"] {
        let f = std::fs::File::create(dir.join(name)).unwrap();
        f.set_len(3 << 30).unwrap();
    }
    let run = gimbalgen(&dir, ["run", "big_scenario.json"]).failed();
    assert!(
        run.stderr.contains(
            "big_scenario.json`: it has 3 GiB (3221225472 bytes); a scenario file may have at \
             most 1 MiB"
        ),
        "{}",
        run.stderr
    );
    let run = gimbalgen(&dir, ["sweep", "big_sweep.json"]).failed();
    assert!(
        run.stderr
            .contains("big_sweep.json`: it has 3 GiB (3221225472 bytes); a sweep file may"),
        "{}",
        run.stderr
    );
}

#[test]
fn an_endless_scenario_or_sweep_file_is_read_only_to_the_limit() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let dir = temp_dir("endless");
    for command in ["run", "sweep"] {
        let run = gimbalgen(&dir, [command, "/dev/zero"]).failed();
        assert!(
            run.stderr.contains("/dev/zero`: it has more than 1 MiB;"),
            "{}",
            run.stderr
        );
    }
    let run = gimbalgen(&dir, ["check", "/dev/zero"]).failed();
    assert!(
        run.stderr
            .contains("it has more than 16 MiB; a spec file may have at most 16 MiB"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let dir = temp_dir("bom");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    std::fs::write(dir.join("bom.json"), format!("\u{feff}{text}")).unwrap();
    let with = gimbalgen(&dir, ["check", "bom.json"]).ok();
    let without = gimbalgen(&dir, ["check", spec("simple_pendulum").to_str().unwrap()]).ok();
    let after_the_file_name = |s: &str| s.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(
        after_the_file_name(&with.stdout),
        after_the_file_name(&without.stdout)
    );
    // the compiled model's digest ignores the mark, so it is not reported stale
    gimbalgen(
        &dir,
        [
            "simulate",
            "bom.json",
            "--model",
            "simple_pendulum",
            "--duration",
            "0.1",
            "--plot",
            "p.svg",
        ],
    )
    .ok();
    let file = scenario(&dir, "bom_scenario.json", "balloon_step.json", |s| {
        format!(
            "\u{feff}{}",
            s.replace("\"duration\": 15.0", "\"duration\": -1")
        )
    });
    // past the mark, the file is read: the error is the duration's, not "expected value"
    let run = gimbalgen(&dir, ["run", &file]).failed();
    assert!(run.stderr.contains("duration"), "{}", run.stderr);
}

#[test]
fn an_escaped_control_character_in_a_spec_doc_fails_check_at_its_line() {
    let dir = temp_dir("control-doc");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let bad = text.replacen("\"bob mass\"", "\"bob \\u202e mass\"", 1);
    assert_ne!(bad, text);
    std::fs::write(dir.join("p.json"), bad).unwrap();
    let run = gimbalgen(&dir, ["check", "p.json"]).failed();
    assert!(
        run.stderr.starts_with("error: p.json:8:")
            && run.stderr.contains("U+202E")
            && run.stderr.contains("`parameters[0].doc`"),
        "{}",
        run.stderr
    );
}
