//! `gimbalgen generate`: writes the emitted module, with or without the runtime's `Model`
//! implementation, the same bytes every time, and fails cleanly on an unwritable path.

mod common;

use common::{gimbalgen, spec, temp_dir};

#[test]
fn generate_writes_a_module_marked_do_not_edit() {
    let dir = temp_dir("generate-module");
    let path = spec("double_pendulum");
    let out = gimbalgen(
        &dir,
        ["generate", path.to_str().unwrap(), "-o", "src/models/dp.rs"],
    )
    .ok()
    .stdout;
    assert!(
        out.starts_with("wrote src/models/dp.rs: module `double_pendulum`"),
        "{out}"
    );
    let code = std::fs::read_to_string(dir.join("src/models/dp.rs")).unwrap();
    assert!(code.contains("Do not edit"));
    assert!(code.contains("pub fn rhs("));
    assert!(code.contains("impl gimbalgen_runtime::Model for System"));
    // the module records the spec it came from, as the build's modules do
    let digest = gimbalgen_spec::digest(&std::fs::read_to_string(&path).unwrap());
    assert!(code.contains(&format!("pub const SPEC_DIGEST: &str = \"{digest}\";")));
}

#[test]
fn generate_without_runtime_leaves_out_the_model_trait() {
    let dir = temp_dir("generate-no-runtime");
    let path = spec("simple_pendulum");
    gimbalgen(
        &dir,
        [
            "generate",
            path.to_str().unwrap(),
            "-o",
            "p.rs",
            "--no-runtime",
        ],
    )
    .ok();
    let code = std::fs::read_to_string(dir.join("p.rs")).unwrap();
    assert!(code.contains("Do not edit") && code.contains("pub fn rhs("));
    assert!(!code.contains("gimbalgen_runtime"));
}

#[test]
fn generating_twice_gives_identical_bytes() {
    let dir = temp_dir("generate-twice");
    let path = spec("gimbal_chain");
    let path = path.to_str().unwrap();
    gimbalgen(&dir, ["generate", path, "-o", "a.rs"]).ok();
    gimbalgen(&dir, ["generate", path, "-o", "b.rs"]).ok();
    assert_eq!(
        std::fs::read(dir.join("a.rs")).unwrap(),
        std::fs::read(dir.join("b.rs")).unwrap()
    );
}

#[test]
fn generate_to_an_unwritable_place_is_an_error_naming_it() {
    let dir = temp_dir("generate-unwritable");
    std::fs::write(dir.join("file"), "").unwrap();
    let path = spec("simple_pendulum");
    let err = gimbalgen(
        &dir,
        ["generate", path.to_str().unwrap(), "-o", "file/p.rs"],
    )
    .failed()
    .stderr;
    assert!(err.contains("cannot write `file"), "{err}");
}

/// Runs `gimbalgen ARGS` in `dir` under a 2 GB address-space limit (`ulimit -v`): status and
/// stderr.
fn gimbalgen_in_2_gb(dir: &std::path::Path, args: &str) -> (Option<i32>, String) {
    let out = std::process::Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg(format!(
            "ulimit -v 2000000 && exec '{}' {args}",
            env!("CARGO_BIN_EXE_gimbalgen")
        ))
        .output()
        .unwrap();
    (out.status.code(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn a_model_too_large_to_generate_stops_early_naming_its_size_and_what_to_do() {
    use gimbalgen_benches::chain::chain_spec_json;
    let dir = temp_dir("generate-too-large");
    // 56 links: past a limit of 100,000 with the linearization (the default 500,000 holds it
    // since the analytical Jacobians' solve is a loop from 24 links)
    std::fs::write(dir.join("chain_56.json"), chain_spec_json(56)).unwrap();
    let started = std::time::Instant::now();
    let (code, stderr) = gimbalgen_in_2_gb(
        &dir,
        "generate chain_56.json -o chain_56.rs --max-ops 100000",
    );
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr
            .starts_with("error: chain_56.json: model `chain_56`: the generated code would have ")
            && stderr.contains("of them the linearization), more than the limit of 100000")
            && stderr.contains("--no-linearization")
            && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(!dir.join("chain_56.rs").exists());
    assert!(started.elapsed().as_secs() < 120, "{:?}", started.elapsed());
    // a lower limit refuses a smaller model, and without its linearization it fits again
    std::fs::write(dir.join("chain_4.json"), chain_spec_json(4)).unwrap();
    let (code, stderr) = gimbalgen_in_2_gb(&dir, "generate chain_4.json -o c.rs --max-ops 1000");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("more than the limit of 1000"), "{stderr}");
    let (code, stderr) = gimbalgen_in_2_gb(
        &dir,
        "generate chain_4.json -o c.rs --max-ops 1000 --no-linearization",
    );
    assert_eq!(code, Some(0), "{stderr}");
    let code = std::fs::read_to_string(dir.join("c.rs")).unwrap();
    assert!(code.contains("pub fn rhs(") && !code.contains("pub fn jacobians("));
}
