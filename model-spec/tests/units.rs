//! Unit strings: every unit the shipped specs declare is in the vocabulary, means what its
//! definition says, and a unit outside it is an error at its field and line.

use std::path::Path;

use gimbalgen_spec::{conversion_factor, from_str, load, parse_unit};

#[test]
fn every_shipped_unit_parses_and_the_imperial_ones_have_their_si_values() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let spec = load(&entry.unwrap().path()).unwrap();
        let units = (spec.parameters.iter().map(|p| &p.unit))
            .chain(spec.inputs.iter().map(|i| &i.unit))
            .chain(spec.speeds.iter().map(|s| &s.unit))
            .chain(spec.outputs.iter().map(|o| &o.unit));
        for unit in units {
            parse_unit(unit).unwrap_or_else(|e| panic!("{}: {e}", spec.name));
            seen += 1;
        }
    }
    assert!(seen > 200, "only {seen} units");
    // NIST SP 811: 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N, 1 slug = 14.59390 kg.
    let slug = conversion_factor("slug", "kg").unwrap();
    assert!((slug - 14.593_902_937_206_364).abs() < 1e-12);
    let torque = conversion_factor("ft lb/rad", "N m/rad").unwrap();
    assert!((torque - 0.3048 * 4.448_221_615_260_5).abs() < 1e-15);
}

#[test]
fn a_misspelt_unit_in_a_shipped_spec_names_file_line_column_and_field() {
    let text = include_str!("../models/simple_pendulum.json").replace("\"N m\"", "\"N mm s/radd\"");
    let line = text.lines().position(|l| l.contains("radd")).unwrap() + 1;
    let column = text.lines().nth(line - 1).unwrap().find("\"N mm").unwrap() + 1;
    let err = from_str(&text, "pendulum.json").unwrap_err().to_string();
    let head = format!("pendulum.json:{line}:{column}: inputs[0].unit: unknown unit `radd` in ");
    assert!(err.starts_with(&head), "{err}");
    assert!(err.contains("did you mean `rad`?"), "{err}");
    assert!(err.contains("known units: m, mm, cm"), "{err}");
}
