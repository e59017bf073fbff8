//! The `unit` strings of parameters, inputs, speeds and outputs: each must parse by the unit
//! grammar and vocabulary of [`crate::units`].

use super::Checker;
use crate::units::parse_unit;

impl Checker<'_> {
    /// Every declared `unit` parses ([`parse_unit`]); an empty one is dimensionless.
    pub(super) fn unit_strings(&mut self) {
        let spec = self.spec;
        let fields = [
            (
                "parameters",
                spec.parameters.iter().map(|p| &p.unit).collect::<Vec<_>>(),
            ),
            ("inputs", spec.inputs.iter().map(|p| &p.unit).collect()),
            ("speeds", spec.speeds.iter().map(|p| &p.unit).collect()),
            ("outputs", spec.outputs.iter().map(|p| &p.unit).collect()),
        ];
        for (list, units) in fields {
            for (i, unit) in units.into_iter().enumerate() {
                if let Err(e) = parse_unit(unit) {
                    self.report(format!("{list}[{i}].unit"), e.to_string());
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::from_str;

    const SPEC: &str = r#"{
        "name": "p",
        "parameters": [{ "name": "m", "value": 1.0, "unit": "kg" },
                       { "name": "l", "value": 1.0, "unit": "UNIT" }],
        "bodies": [{ "name": "bob", "parent": "base", "mass": "m", "com": [0, 0, "-l"],
                     "joint": { "type": "revolute", "axis": "y", "coordinate": "theta" } }]
    }"#;

    #[test]
    fn a_unit_outside_the_vocabulary_is_reported_at_its_field_and_line() {
        let err = from_str(&SPEC.replace("UNIT", "metre"), "p.json").unwrap_err();
        let text = err.to_string();
        assert!(
            text.starts_with(
                "p.json:4:61: parameters[1].unit: unknown unit `metre` (did you mean `m`?)"
            ),
            "{text}"
        );
        assert!(text.contains("known units: m, mm"), "{text}");
        let err = from_str(&SPEC.replace("UNIT", "kg m^2/"), "p.json").unwrap_err();
        assert!(err.has_path("parameters[1].unit"), "{err}");
    }

    #[test]
    fn every_unit_the_grammar_reads_passes() {
        for unit in [
            "m",
            "",
            "1",
            "N m s/rad",
            "slug ft^2",
            "ft lb/rad",
            "arcsec",
        ] {
            assert!(
                from_str(&SPEC.replace("UNIT", unit), "p.json").is_ok(),
                "{unit}"
            );
        }
    }
}
