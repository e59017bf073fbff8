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
