//! Validation of a parsed spec: names, the body tree, joints, physical admissibility at the
//! default parameter values, force elements, speeds and the state order, and every formula
//! against the names in scope where it stands.
//! Every problem found is reported, each with its field path and what to do.

mod bodies;
mod declarations;
mod forces;
mod formulas;
mod inertia;
mod lugre;
mod speeds;
mod states;
mod unit_strings;

pub(crate) use inertia::Tensor;

use std::collections::HashMap;

use crate::error::{Diagnostic, SpecError};
use crate::names::{Declaration, NameRef};
use crate::requirements::{Requirement, Rule};
use crate::resolved::Resolved;
use crate::suggest::did_you_mean;
use crate::types::Spec;

/// Check a parsed spec; `file` is used only in messages.
///
/// Reports every problem found (unknown or duplicate names, a bad body tree, zero or unknown
/// axes, negative mass, a non-physical inertia tensor, formulas that do not parse, use names
/// not in scope or divide by a literal zero, contradictory coordinate motions, forces on
/// unknown or non-free coordinates, Dahl or LuGre friction numbers out of range, speeds that do not
/// match the free coordinates, a state order that is not a permutation of the states, ...),
/// each naming its field path.
///
/// A spec that passes comes back [`Resolved`]: the coordinates, speeds and state order as
/// validation established them, and the physical requirements on parameter values it checked
/// at the defaults ([`Requirement`]), for the code generator to consume.
pub fn validate<'a>(spec: &'a Spec, file: &str) -> Result<Resolved<'a>, SpecError> {
    let mut checker = Checker::new(spec);
    checker.model_name();
    checker.units();
    checker.declarations();
    checker.parameters();
    checker.gravity_and_base();
    checker.bodies();
    checker.forces();
    checker.outputs();
    checker.speeds();
    checker.states();
    checker.unit_strings();
    let requirements = std::mem::take(&mut checker.requirements);
    checker.finish(file)?;
    let mut resolved = Resolved::of_valid(spec);
    resolved.requirements = requirements;
    Ok(resolved)
}

/// Default values of all parameters in declaration order, formulas evaluated, with the gravity
/// constant first as `("g", value)`.
///
/// Fails, like [`validate`], when a parameter formula does not parse, uses a name it may not,
/// or evaluates to a non-finite value, or when names clash. The error names no file.
pub fn parameter_values(spec: &Spec) -> Result<Vec<(String, f64)>, SpecError> {
    let mut checker = Checker::new(spec);
    checker.units();
    checker.declarations();
    let values = checker.parameters();
    checker.finish("")?;
    Ok(values)
}

/// The state of one validation run: the spec, the problems found so far, the declared names and
/// the parameter values known so far.
pub(crate) struct Checker<'a> {
    spec: &'a Spec,
    diagnostics: Vec<Diagnostic>,
    /// Every declaration, in file order.
    declarations: Vec<Declaration<'a>>,
    /// Name → index into `declarations` of its first declaration.
    first_declaration: HashMap<&'a str, usize>,
    /// Default values of `g` and the parameters checked so far; `None` for a parameter whose
    /// value could not be computed (already reported, so formulas using it stay quiet).
    values: HashMap<&'a str, Option<f64>>,
    /// The physical requirements on parameter values found so far.
    requirements: Vec<Requirement>,
}

impl<'a> Checker<'a> {
    fn new(spec: &'a Spec) -> Self {
        Checker {
            spec,
            diagnostics: Vec::new(),
            declarations: Vec::new(),
            first_declaration: HashMap::new(),
            values: HashMap::new(),
            requirements: Vec::new(),
        }
    }

    /// Record a problem.
    fn report(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.diagnostics.push(Diagnostic::at(path, message));
    }

    /// Record the requirement `rule` on the quantity at `path` (whose formulas use only
    /// parameters and `g`) and check it at the default parameter values.
    fn require(&mut self, path: String, rule: Rule) {
        // The rule requires finite values, so a finiteness requirement on the same quantity
        // (or on an entry of it) adds nothing.
        let entry = format!("{path}.");
        self.requirements.retain(|r| {
            !matches!(r.rule, Rule::Finite(_)) || (r.path != path && !r.path.starts_with(&entry))
        });
        let requirement = Requirement { path, rule };
        let values = &self.values;
        let lookup = |name: &str| values.get(name).copied().flatten();
        if let Err(v) = requirement.check(&lookup) {
            self.report(
                v.path,
                format!("{} (at the default parameter values)", v.message),
            );
        }
        self.requirements.push(requirement);
    }

    fn finish(self, file: &str) -> Result<(), SpecError> {
        if self.diagnostics.is_empty() {
            Ok(())
        } else {
            Err(SpecError {
                file: file.to_string(),
                diagnostics: self.diagnostics,
            })
        }
    }

    /// What a name refers to, with the path of its declaration (`t`, `g` and rates have none).
    fn resolve(&self, name: &str) -> Option<(NameRef, Option<&str>)> {
        match name {
            "t" => return Some((NameRef::Time, None)),
            "g" => return Some((NameRef::Gravity, None)),
            _ => {}
        }
        if let Some(&i) = self.first_declaration.get(name) {
            let d = &self.declarations[i];
            return Some((d.what, Some(d.path.as_str())));
        }
        let coordinate = name.strip_suffix(crate::names::RATE_SUFFIX)?;
        let &i = self.first_declaration.get(coordinate)?;
        match self.declarations[i].what {
            NameRef::Coordinate(k) => Some((NameRef::Rate(k), None)),
            _ => None,
        }
    }

    /// `units.g`: a positive finite number when given. Records the value of `g`.
    fn units(&mut self) {
        let g = self.spec.units.gravity_constant();
        if !g.is_finite() || g <= 0.0 {
            self.report(
                "units.g",
                format!(
                    "the gravity constant must be a positive finite number, got {g}; the \
                     direction of gravity goes in `gravity`, e.g. [\"0\", \"0\", \"-g\"]"
                ),
            );
            self.values.insert("g", None);
        } else {
            self.values.insert("g", Some(g));
        }
    }

    /// Every parameter's value in order; returns `("g", g)` and the values that could be
    /// computed.
    fn parameters(&mut self) -> Vec<(String, f64)> {
        let spec = self.spec;
        let mut out = Vec::new();
        if let Some(Some(g)) = self.values.get("g") {
            out.push(("g".to_string(), *g));
        }
        for (i, p) in spec.parameters.iter().enumerate() {
            let value = self.value(
                &p.value,
                &format!("parameters[{i}].value"),
                formulas::Scope::Parameter(i),
            );
            if let Some(v) = value {
                out.push((p.name.clone(), v));
            }
            // A duplicate keeps the first value; the duplicate itself is reported.
            self.values.entry(p.name.as_str()).or_insert(value);
        }
        out
    }

    /// `gravity` (fixed at build time) and the base's motion (`base.acceleration`, `velocity`,
    /// `frame`).
    fn gravity_and_base(&mut self) {
        let spec = self.spec;
        if let Some(gravity) = &spec.gravity {
            for (k, component) in gravity.iter().enumerate() {
                self.value(
                    component,
                    &format!("gravity[{k}]"),
                    formulas::Scope::Constant,
                );
            }
        }
        let base = &spec.base;
        for (field, vector) in [
            ("acceleration", &base.acceleration),
            ("velocity", &base.velocity),
        ] {
            for (k, component) in vector.iter().flatten().enumerate() {
                self.value(
                    component,
                    &format!("base.{field}[{k}]"),
                    formulas::Scope::Motion,
                );
            }
        }
        match &base.frame {
            None if base.velocity.is_some() => self.report(
                "base.velocity",
                "a velocity in base axes adds nothing (the base axes do not turn): give `frame`, \
                 the prescribed body whose axes the velocity is in, or remove `velocity`",
            ),
            None => {}
            Some(frame) => self.base_frame(frame),
        }
    }

    /// `base.frame`: a body moved by prescribed, locked or fixed joints only.
    fn base_frame(&mut self, frame: &str) {
        let spec = self.spec;
        if frame == "base" {
            return;
        }
        let Some(body) = spec.body_index(frame) else {
            let hint = did_you_mean(frame, spec.bodies.iter().map(|b| b.name.as_str()));
            self.report(
                "base.frame",
                format!("unknown body `{frame}`{hint}; the frame is `base` or one of `bodies`"),
            );
            return;
        };
        if speeds::turned_by_free_coordinate(spec, body) == Some(true) {
            self.report(
                "base.frame",
                format!(
                    "body `{frame}` is turned by a free coordinate, so its axes are not known \
                     before the motion is; name a body on prescribed, locked or fixed joints \
                     (the vehicle), or `base`"
                ),
            );
        }
    }
}

/// A number in a message: at most six significant digits.
pub(crate) fn short(v: f64) -> String {
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    if rounded == 0.0 || (1e-4..1e7).contains(&rounded.abs()) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers_keep_six_digits() {
        assert_eq!(short(0.0), "0");
        assert_eq!(short(-2.5), "-2.5");
        assert_eq!(short(0.019712345678), "0.0197123");
        assert_eq!(short(2e-6), "2e-6");
        assert_eq!(short(1.0 / 3.0), "0.333333");
        assert_eq!(short(f64::INFINITY), "inf");
    }
}
