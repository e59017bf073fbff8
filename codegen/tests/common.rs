//! Helpers shared by the codegen integration tests: the shipped specs and the deterministic
//! random source of `gimbalgen-test-support`.

use std::path::PathBuf;

/// Every shipped spec file, sorted.
pub fn shipped_specs() -> Vec<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models"));
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("model-spec/models exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    v.sort();
    v
}

/// The deterministic random source every test and bench shares.
pub use gimbalgen_test_support::Rng;
