//! `gimbalgen fmu`'s refusals, before any build: a hybrid spec (its modes switch at events the
//! FMU does not have) with the smooth alternatives named, an output that is not a `.fmu`, a
//! tolerance that is not one, and a source tree without the crates to build against. The FMUs
//! themselves are checked with FMPy in tests/fmu_fmpy.rs.

mod common;

use common::{gimbalgen, spec, temp_dir};

#[test]
fn a_hybrid_spec_is_refused_naming_the_element_and_the_smooth_alternative() {
    let dir = temp_dir("fmu-hybrid");
    let spec = spec("micom_mirror_stick_slip").display().to_string();
    let run = gimbalgen(&dir, ["fmu", &spec, "-o", "m.fmu"]).failed();
    assert!(
        run.stderr.contains("micom_mirror_stick_slip.json: forces["),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("stick-slip"), "{}", run.stderr);
    assert!(run.stderr.contains("micom_mirror.json"), "{}", run.stderr);
    assert!(run.stderr.contains("gimbalgen simulate"), "{}", run.stderr);
    assert!(!dir.join("m.fmu").exists());
    // among several specs too, before any is built
    let smooth = common::spec("simple_pendulum").display().to_string();
    let run = gimbalgen(&dir, ["fmu", &smooth, &spec, "--out-dir", "fmus"]).failed();
    assert!(run.stderr.contains("stick-slip"), "{}", run.stderr);
    assert!(!dir.join("fmus").exists());
}

#[test]
fn several_specs_go_into_a_folder_each_under_its_own_name() {
    let dir = temp_dir("fmu-several");
    let a = spec("simple_pendulum").display().to_string();
    let b = spec("double_pendulum").display().to_string();
    let run = gimbalgen(&dir, ["fmu", &a, &b, "-o", "m.fmu"]).failed();
    assert!(
        run.stderr.contains("2 specs were given") && run.stderr.contains("--out-dir"),
        "{}",
        run.stderr
    );
    let run = gimbalgen(&dir, ["fmu", &a, &a, "--out-dir", "fmus"]).failed();
    assert!(
        run.stderr.contains("both name the model `simple_pendulum`"),
        "{}",
        run.stderr
    );
    assert!(!dir.join("fmus").exists() && !dir.join("m.fmu").exists());
}

#[test]
fn bad_options_are_refused_before_anything_is_built() {
    let dir = temp_dir("fmu-options");
    let spec = spec("simple_pendulum").display().to_string();
    let run = gimbalgen(&dir, ["fmu", &spec, "-o", "pendulum.zip"]).failed();
    assert!(run.stderr.contains("ends in .fmu"), "{}", run.stderr);
    let run = gimbalgen(&dir, ["fmu", &spec, "--rtol", "0"]).failed();
    assert!(run.stderr.contains("--rtol 0"), "{}", run.stderr);
    let run = gimbalgen(&dir, ["fmu", &spec, "--source-dir", "."]).failed();
    assert!(
        run.stderr.contains("give the tree with --source-dir"),
        "{}",
        run.stderr
    );
    assert!(!dir.join("out").exists() || std::fs::read_dir(dir.join("out")).unwrap().count() == 0);
}
