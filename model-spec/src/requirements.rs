//! The physical requirements on parameter values, as data: a mass is not negative, an inertia
//! tensor is that of a rigid body, a friction's smoothing is positive, a value is finite, ...
//!
//! The validator lists one [`Requirement`] for every such check whose quantity depends only on
//! parameters ([`Resolved::requirements`](crate::Resolved::requirements)) and checks them at the
//! default values; the same list checks values from anywhere else (the command line, a
//! scenario, a sweep draw): the evaluator evaluates it, and the code generator emits it into
//! every generated module.

use crate::eval::eval_ast;
use crate::formula::parse_formula;
use crate::types::Scalar;
use crate::validate::{Tensor, short};

/// One physical requirement on quantities that depend only on parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Requirement {
    /// The field path in the spec the quantity stands at (`bodies[1].mass`).
    pub path: String,
    /// What must hold.
    pub rule: Rule,
}

/// What a [`Requirement`] requires.
#[derive(Debug, Clone, PartialEq)]
pub enum Rule {
    /// `value` is finite and at least `bound` (more than `bound` when `strict`).
    Bound {
        /// The quantity.
        value: Scalar,
        /// Its bound.
        bound: f64,
        /// Whether the quantity must exceed the bound (`>`) rather than reach it (`>=`).
        strict: bool,
        /// The rule as a sentence, for messages: "a mass must be >= 0 (0 makes a massless
        /// link)".
        statement: String,
    },
    /// The entries `xx, yy, zz, xy, xz, yz` are an inertia tensor a rigid body can have about
    /// its centre of mass: positive semidefinite, principal moments obeying the triangle
    /// inequality.
    Inertia([Scalar; 6]),
    /// `value` is a finite number.
    Finite(Scalar),
}

/// A broken [`Requirement`]: where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// The field path (an inertia problem names the entry to blame when there is one).
    pub path: String,
    /// What is wrong and what must hold.
    pub message: String,
}

/// The names of the entries of [`Rule::Inertia`], in order.
pub const INERTIA_ENTRIES: [&str; 6] = ["xx", "yy", "zz", "xy", "xz", "yz"];

impl Requirement {
    /// The quantities the rule constrains, in the order [`violation`](Self::violation) takes
    /// their values.
    pub fn scalars(&self) -> Vec<&Scalar> {
        match &self.rule {
            Rule::Bound { value, .. } | Rule::Finite(value) => vec![value],
            Rule::Inertia(entries) => entries.iter().collect(),
        }
    }

    /// Checks the rule given the values of its [`scalars`](Self::scalars); `None` when it
    /// holds.
    pub fn violation(&self, values: &[f64]) -> Option<Violation> {
        let at = |message: String| Some(self.at("", message));
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            let what = match &self.rule {
                Rule::Inertia(_) => "an entry of the inertia tensor",
                _ => "the value",
            };
            return at(format!("{what} is {v}; it must be a finite number"));
        }
        match &self.rule {
            Rule::Finite(_) => None,
            Rule::Bound {
                bound,
                strict,
                statement,
                ..
            } => {
                let v = values[0];
                let holds = if *strict { v > *bound } else { v >= *bound };
                (!holds).then(|| self.at("", format!("{statement}, got {}", short(v))))
            }
            Rule::Inertia(_) => {
                let [xx, yy, zz, xy, xz, yz] = values[..] else {
                    return at(format!("{} tensor entries given, not 6", values.len()));
                };
                let tensor = Tensor {
                    xx,
                    yy,
                    zz,
                    xy,
                    xz,
                    yz,
                };
                tensor
                    .check()
                    .err()
                    .map(|(field, message)| self.at(field, message))
            }
        }
    }

    /// Checks the rule with the parameter values `lookup` gives (by name, `g` included);
    /// a formula that cannot be evaluated is a violation naming why.
    pub fn check(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<(), Violation> {
        let mut values = Vec::new();
        for scalar in self.scalars() {
            let value = match scalar {
                Scalar::Number(v) => Ok(*v),
                Scalar::Formula(text) => parse_formula(text)
                    .map_err(|e| e.to_string())
                    .and_then(|ast| eval_ast(&ast, lookup)),
            };
            values.push(value.map_err(|message| self.at("", message))?);
        }
        self.violation(&values).map_or(Ok(()), Err)
    }

    /// A violation at this requirement's path, or at its entry `field`.
    fn at(&self, field: &str, message: String) -> Violation {
        let path = if field.is_empty() {
            self.path.clone()
        } else {
            format!("{}.{field}", self.path)
        };
        Violation { path, message }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bound(value: f64, bound: f64, strict: bool) -> Requirement {
        Requirement {
            path: "forces[0].smoothing".into(),
            rule: Rule::Bound {
                value: Scalar::Number(value),
                bound,
                strict,
                statement: "the smoothing must be > 0".into(),
            },
        }
    }

    fn inertia(entries: [f64; 6]) -> Requirement {
        Requirement {
            path: "bodies[0].inertia".into(),
            rule: Rule::Inertia(entries.map(Scalar::Number)),
        }
    }

    #[test]
    fn a_bound_holds_above_and_at_it_unless_strict() {
        assert_eq!(bound(0.01, 0.0, true).check(&|_| None), Ok(()));
        assert_eq!(bound(0.0, 0.0, false).check(&|_| None), Ok(()));
        let v = bound(0.0, 0.0, true).check(&|_| None).unwrap_err();
        assert_eq!(v.path, "forces[0].smoothing");
        assert_eq!(v.message, "the smoothing must be > 0, got 0");
        assert!(bound(-0.01, 0.0, false).check(&|_| None).is_err());
    }

    #[test]
    fn a_non_finite_value_breaks_every_rule() {
        let v = bound(f64::NAN, 0.0, false).violation(&[f64::NAN]).unwrap();
        assert!(v.message.contains("finite"), "{}", v.message);
        let finite = Requirement {
            path: "bodies[0].com[2]".into(),
            rule: Rule::Finite(Scalar::Formula("-sqrt(l)".into())),
        };
        assert_eq!(finite.check(&|_| Some(4.0)), Ok(()));
        assert!(finite.check(&|_| Some(-1.0)).is_err());
    }

    #[test]
    fn formulas_are_evaluated_with_the_values_given() {
        let r = Requirement {
            path: "bodies[1].mass".into(),
            rule: Rule::Bound {
                value: Scalar::Formula("m - 2".into()),
                bound: 0.0,
                strict: false,
                statement: "a mass must be >= 0".into(),
            },
        };
        assert_eq!(r.check(&|n| (n == "m").then_some(3.0)), Ok(()));
        let v = r.check(&|n| (n == "m").then_some(1.0)).unwrap_err();
        assert_eq!(v.message, "a mass must be >= 0, got -1");
        // A name without a value is a violation, not a pass.
        assert!(r.check(&|_| None).is_err());
    }

    #[test]
    fn inertia_tensors_of_bodies_pass_and_others_name_the_entry() {
        // A rod along z (xx = yy, zz = 0) and a box are rigid bodies.
        assert_eq!(
            inertia([1.0, 1.0, 0.0, 0.0, 0.0, 0.0]).check(&|_| None),
            Ok(())
        );
        assert_eq!(
            inertia([2.0, 3.0, 4.0, 0.1, 0.0, 0.0]).check(&|_| None),
            Ok(())
        );
        let v = inertia([0.08, -10.0, 0.008, 0.0, 0.0, 0.0])
            .check(&|_| None)
            .unwrap_err();
        assert_eq!(v.path, "bodies[0].inertia.yy");
        let v = inertia([1.0, 1.0, 3.0, 0.0, 0.0, 0.0])
            .check(&|_| None)
            .unwrap_err();
        assert_eq!(v.path, "bodies[0].inertia");
        assert!(v.message.contains("triangle inequality"), "{}", v.message);
    }
}
