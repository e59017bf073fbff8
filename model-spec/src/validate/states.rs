//! The state order: `states`, when given, lists every state once — the free coordinates, the
//! speeds (or the rates `<coordinate>_dot` without `speeds`) and the states of the nonlinear
//! Dahl and the LuGre frictions — in any order.

use std::collections::HashMap;

use super::Checker;
use super::formulas::kind_of;
use crate::names::{Motion, NameRef};
use crate::suggest::did_you_mean;

impl Checker<'_> {
    /// `states`: a permutation of the state names.
    pub(super) fn states(&mut self) {
        let spec = self.spec;
        let Some(states) = &spec.states else { return };
        let expected = spec.default_state_order();
        let mut listed: HashMap<&str, usize> = HashMap::new();
        for (i, name) in states.iter().enumerate() {
            let path = format!("states[{i}]");
            if !expected.contains(name) {
                let message = self.not_a_state(name, &expected);
                self.report(path, message);
            } else if let Some(first) = listed.get(name.as_str()) {
                self.report(
                    path,
                    format!(
                        "`{name}` is listed twice (also states[{first}]); list each state once"
                    ),
                );
            } else {
                listed.insert(name, i);
            }
        }
        let missing: Vec<String> = expected
            .iter()
            .filter(|e| !listed.contains_key(e.as_str()))
            .map(|e| format!("`{e}`"))
            .collect();
        if !missing.is_empty() {
            self.report(
                "states",
                format!(
                    "missing state{} {}: `states` lists every state once, in the order wanted; \
                     the states are {}",
                    if missing.len() == 1 { "" } else { "s" },
                    missing.join(", "),
                    describe(&expected)
                ),
            );
        }
    }

    /// Why `name` is not a state, for `states[i]`.
    fn not_a_state(&self, name: &str, expected: &[String]) -> String {
        let spec = self.spec;
        let coordinates = spec.coordinates();
        let why = match self.resolve(name) {
            Some((NameRef::Coordinate(k), _)) => {
                let motion = match coordinates[k].motion {
                    Motion::Locked(_) => "locked",
                    _ => "prescribed",
                };
                format!("`{name}` is a {motion} coordinate, not a state")
            }
            Some((NameRef::Rate(k), _)) if coordinates[k].motion == Motion::Free => format!(
                "`{name}` is not a state: the model gives `speeds`, so the speeds are {}",
                quoted(&spec.speed_names())
            ),
            Some((NameRef::Rate(k), _)) => format!(
                "`{name}` is the rate of `{}`, which is not free, so it is not a state",
                coordinates[k].name
            ),
            Some((NameRef::DahlState(f), _)) => format!(
                "`{name}` belongs to the linear Dahl friction forces[{f}], which has no state; \
                 remove it, or make that friction `\"form\": \"nonlinear\"`"
            ),
            Some((what, _)) => format!("`{name}` is {}, not a state", kind_of(what)),
            None => format!(
                "unknown state `{name}`{}",
                did_you_mean(name, expected.iter().map(String::as_str))
            ),
        };
        format!("{why}; the states are {}", describe(expected))
    }
}

/// The state names, quoted, with what they are.
fn describe(expected: &[String]) -> String {
    format!(
        "{} (the free coordinates, the speeds, the states of nonlinear Dahl and of LuGre \
         frictions)",
        quoted(expected)
    )
}

fn quoted(names: &[String]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    quoted.join(", ")
}
