//! Force elements (on a free coordinate, or a torque on a body) and outputs.

use super::Checker;
use super::formulas::Scope;
use crate::names::{Motion, NameRef};
use crate::suggest::did_you_mean;
use crate::types::{Force, Scalar};

impl Checker<'_> {
    /// `forces[i]`: what each acts on, and its formulas.
    pub(super) fn forces(&mut self) {
        let spec = self.spec;
        for (i, force) in spec.forces.iter().enumerate() {
            let path = |field: &str| format!("forces[{i}].{field}");
            let (kind, coordinate, formulas): (&str, &str, Vec<(&str, &Scalar)>) = match force {
                Force::Spring {
                    coordinate,
                    stiffness,
                    rest,
                } => (
                    "a spring",
                    coordinate,
                    vec![("stiffness", stiffness), ("rest", rest)],
                ),
                Force::Damper {
                    coordinate,
                    coefficient,
                } => ("a damper", coordinate, vec![("coefficient", coefficient)]),
                Force::Actuator { coordinate, torque } => {
                    ("an actuator", coordinate, vec![("torque", torque)])
                }
                Force::Dahl {
                    coordinate,
                    stiffness,
                    breakaway,
                    exponent,
                    ..
                } => (
                    "Dahl friction",
                    coordinate,
                    vec![
                        ("stiffness", stiffness),
                        ("breakaway", breakaway),
                        ("exponent", exponent),
                    ],
                ),
                Force::GeneralizedForce { coordinate, value } => {
                    ("a generalized force", coordinate, vec![("value", value)])
                }
                Force::BodyTorque {
                    body,
                    torque,
                    reaction,
                    ..
                } => {
                    self.torque_bodies(i, body, reaction.as_deref());
                    for (k, component) in torque.iter().enumerate() {
                        self.value(component, &path(&format!("torque[{k}]")), Scope::State);
                    }
                    continue;
                }
            };
            self.force_coordinate(&path("coordinate"), kind, coordinate);
            for (field, value) in formulas {
                self.value(value, &path(field), Scope::State);
            }
        }
    }

    /// The coordinate a spring, damper, actuator or generalized force acts on: it exists and
    /// is free.
    fn force_coordinate(&mut self, path: &str, kind: &str, name: &str) {
        let spec = self.spec;
        let coordinates = spec.coordinates();
        if let Some(c) = coordinates.iter().find(|c| c.name == name) {
            let why = match c.motion {
                Motion::Free => return,
                Motion::Locked(_) => "locked, so it never moves",
                Motion::Prescribed(_) => {
                    "prescribed: its motion is given, and what it takes to drive it is a \
                     reaction, not part of the equations of motion"
                }
            };
            self.report(
                path,
                format!(
                    "{kind} on `{name}` has no effect: `{name}` is {why}; remove the force or \
                     make `{name}` free"
                ),
            );
            return;
        }
        let message = match self.resolve(name) {
            Some((NameRef::Body(_), _)) => format!(
                "`{name}` is a body, not a coordinate; {kind} acts on a joint coordinate (a \
                 `body_torque` acts on a body)"
            ),
            _ => format!(
                "unknown coordinate `{name}`{}; {kind} acts on a coordinate named in a body's \
                 joint",
                did_you_mean(name, coordinates.iter().map(|c| c.name))
            ),
        };
        self.report(path, message);
    }

    /// The body of a `body_torque` and the body taking its reaction.
    fn torque_bodies(&mut self, i: usize, body: &str, reaction: Option<&str>) {
        let spec = self.spec;
        let names = || spec.bodies.iter().map(|b| b.name.as_str());
        if body == "base" {
            self.report(
                format!("forces[{i}].body"),
                "a torque on `base` has no effect: the base's motion is given; apply it to a body \
                 (and use `reaction: \"base\"` for the opposite torque)",
            );
        } else if spec.body_index(body).is_none() {
            self.report(
                format!("forces[{i}].body"),
                format!(
                    "unknown body `{body}`{}; name one of `bodies`",
                    did_you_mean(body, names())
                ),
            );
        }
        let Some(reaction) = reaction else { return };
        let path = format!("forces[{i}].reaction");
        if reaction == body {
            self.report(
                path,
                format!("the reaction is on `{body}` itself, so the two torques cancel; name another body or `base`"),
            );
        } else if reaction != "base" && spec.body_index(reaction).is_none() {
            let hint = did_you_mean(reaction, std::iter::once("base").chain(names()));
            self.report(
                path,
                format!("unknown body `{reaction}`{hint}; the reaction acts on `base` or one of `bodies`"),
            );
        }
    }

    /// `outputs[i].value`: formulas of the state, inputs, parameters and time.
    pub(super) fn outputs(&mut self) {
        let spec = self.spec;
        for (i, output) in spec.outputs.iter().enumerate() {
            self.value(&output.value, &format!("outputs[{i}].value"), Scope::State);
        }
    }
}
