//! Checking one formula where it stands: it parses, every name it uses is in scope there, it
//! does not divide by a constant zero, and (when it uses only parameters) its default value is
//! finite, which other parameter values must keep it (a [`Rule::Finite`] requirement).

use super::{Checker, short};
use crate::ast::{Ast, BinOp};
use crate::eval::eval_ast;
use crate::excerpt::excerpt;
use crate::formula::parse_formula;
use crate::names::NameRef;
use crate::requirements::{Requirement, Rule};
use crate::suggest::did_you_mean;
use crate::types::{Scalar, Spec};

/// Where a formula stands, which decides the names it may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Scope {
    /// The value of parameter `i`: `g` and the parameters before it.
    Parameter(usize),
    /// Fixed when the model is built (mass, centre of mass, inertia, joint offset, locked
    /// angle, gravity): parameters and `g`.
    Constant,
    /// Prescribed motion and base acceleration: parameters, inputs, `t`, `g`.
    Motion,
    /// Forces and outputs: parameters, inputs, coordinates, rates, speeds, nonlinear Dahl
    /// and LuGre states, `t`, `g`.
    State,
}

impl Scope {
    /// Whether a formula here may use a name that refers to `what` in `spec`.
    fn allows(self, what: NameRef, spec: &Spec) -> bool {
        match what {
            NameRef::Gravity => true,
            NameRef::Parameter(j) => match self {
                Scope::Parameter(i) => j < i,
                _ => true,
            },
            NameRef::Input(_) | NameRef::Time => matches!(self, Scope::Motion | Scope::State),
            NameRef::Coordinate(_) | NameRef::Rate(_) | NameRef::Speed(_) => self == Scope::State,
            NameRef::DahlState(i) => self == Scope::State && spec.is_nonlinear_dahl(i),
            NameRef::LugreState(_) => self == Scope::State,
            NameRef::Body(_) | NameRef::Output(_) => false,
        }
    }

    /// The rule, for messages.
    fn rule(self) -> &'static str {
        match self {
            Scope::Parameter(_) => {
                "a parameter's value may use only `g`, `pi` and the parameters declared before it"
            }
            Scope::Constant => {
                "this value is fixed when the model is built, so it may use only parameters, `g` \
                 and `pi`"
            }
            Scope::Motion => {
                "prescribed motion and base acceleration may use only parameters, inputs, `t`, \
                 `g` and `pi`"
            }
            Scope::State => {
                "forces and outputs may use parameters, inputs, coordinates, their rates \
                 `<coordinate>_dot`, speeds, the states of nonlinear Dahl and of LuGre \
                 frictions, `t`, `g` and `pi`"
            }
        }
    }

    /// Where an undeclared name could be declared, for messages.
    fn where_to_declare(self) -> &'static str {
        match self {
            Scope::Parameter(_) | Scope::Constant => "declare it in `parameters`",
            Scope::Motion => "declare it in `parameters` or `inputs`",
            Scope::State => {
                "declare it in `parameters` or `inputs`, or use a coordinate, its rate \
                 `<coordinate>_dot` or a speed"
            }
        }
    }
}

impl Checker<'_> {
    /// Check `value` at `path` in `scope`. Returns its default value when it uses only `g`
    /// and parameters (and is finite), else `None`.
    pub(super) fn value(&mut self, value: &Scalar, path: &str, scope: Scope) -> Option<f64> {
        let text = match value {
            Scalar::Number(v) if v.is_finite() => return Some(*v),
            Scalar::Number(v) => {
                self.report(path, format!("{v} is not a finite number"));
                return None;
            }
            Scalar::Formula(text) => text,
        };
        let ast = match parse_formula(text) {
            Ok(ast) => ast,
            Err(e) => {
                self.report(path, e.to_string());
                return None;
            }
        };
        // Check every name (not stopping at the first bad one) so all are reported.
        let mut names_ok = true;
        for name in ast.names() {
            names_ok &= self.check_name(name, text, path, scope);
        }
        if let Some(divisor) = zero_divisor(&ast) {
            self.report(
                path,
                format!(
                    "formula `{}` divides by zero: the divisor `{}` is always 0",
                    excerpt(text, 0),
                    excerpt(&divisor.to_string(), 0)
                ),
            );
            return None;
        }
        if !names_ok {
            return None;
        }
        // Evaluate only formulas of known parameter values; others depend on the state.
        let mut known = Vec::new();
        for name in ast.names() {
            match self.values.get(name) {
                Some(Some(v)) => known.push((name, *v)),
                _ => return None,
            }
        }
        let lookup = |name: &str| known.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
        let v = eval_ast(&ast, &lookup).ok()?;
        if v.is_finite() {
            // Other parameter values could make it non-finite.
            self.requirements.push(Requirement {
                path: path.to_string(),
                rule: Rule::Finite(value.clone()),
            });
            return Some(v);
        }
        let with = if known.is_empty() {
            String::new()
        } else {
            let values: Vec<String> = known
                .iter()
                .map(|(n, v)| format!("{n} = {}", short(*v)))
                .collect();
            format!(" (with {})", values.join(", "))
        };
        self.report(
            path,
            format!(
                "formula `{}` evaluates to {v} at the default parameter values{with}; check the \
                 formula and the values it uses",
                excerpt(text, 0)
            ),
        );
        None
    }

    /// Whether `name` may be used at `path`; reports why not.
    fn check_name(&mut self, name: &str, text: &str, path: &str, scope: Scope) -> bool {
        // a long formula is quoted around the name's first use
        let near = text
            .find(name)
            .map_or(0, |byte| text[..byte].chars().count());
        let text = &excerpt(text, near);
        let Some((what, declared_at)) = self.resolve(name) else {
            let candidates = self.names_in_scope(scope);
            let hint = did_you_mean(name, candidates.iter().map(String::as_str));
            self.report(
                path,
                format!(
                    "unknown name `{name}` in formula `{text}`{hint}; {}",
                    scope.where_to_declare()
                ),
            );
            return false;
        };
        if scope.allows(what, self.spec) {
            return true;
        }
        let at = declared_at.map(|p| format!(" ({p})")).unwrap_or_default();
        let message = match what {
            NameRef::Parameter(_) => format!(
                "formula `{text}` uses `{name}`, which is declared later{at}; {}: move `{name}` \
                 up",
                scope.rule()
            ),
            NameRef::DahlState(_) if scope == Scope::State => format!(
                "formula `{text}` uses `{name}`, which is the state of a linear Dahl friction{at}; \
                 the linear form has no state (its friction torque is `stiffness * \
                 <coordinate>`): write that, or make the friction `\"form\": \"nonlinear\"`"
            ),
            NameRef::Body(_) | NameRef::Output(_) => format!(
                "formula `{text}` uses `{name}`, which is {}{at}; formulas cannot use body or \
                 output names",
                kind_of(what)
            ),
            _ => format!(
                "formula `{text}` uses `{name}`, which is {}{at}; {}",
                kind_of(what),
                scope.rule()
            ),
        };
        self.report(path, message);
        false
    }

    /// The names a formula in `scope` may use, in file order (for suggestions).
    fn names_in_scope(&self, scope: Scope) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for d in &self.declarations {
            if scope.allows(d.what, self.spec) {
                out.push(d.name.to_string());
            }
            if let NameRef::Coordinate(k) = d.what
                && scope.allows(NameRef::Rate(k), self.spec)
            {
                out.push(format!("{}{}", d.name, crate::names::RATE_SUFFIX));
            }
        }
        out.push("g".into());
        if scope.allows(NameRef::Time, self.spec) {
            out.push("t".into());
        }
        out
    }
}

/// What a name refers to, for messages: "a parameter", "a speed", ...
pub(super) fn kind_of(what: NameRef) -> &'static str {
    match what {
        NameRef::Gravity => "the gravity constant",
        NameRef::Time => "time",
        NameRef::Parameter(_) => "a parameter",
        NameRef::Input(_) => "an input",
        NameRef::Coordinate(_) => "a coordinate",
        NameRef::Rate(_) => "a coordinate rate",
        NameRef::Speed(_) => "a speed",
        NameRef::DahlState(_) => "a Dahl friction state",
        NameRef::LugreState(_) => "a LuGre friction state",
        NameRef::Body(_) => "a body",
        NameRef::Output(_) => "an output",
    }
}

/// The first divisor in `ast` that uses no names and evaluates to zero.
fn zero_divisor(ast: &Ast) -> Option<&Ast> {
    let always_zero = |b: &Ast| b.names().is_empty() && eval_ast(b, &|_| None) == Ok(0.0);
    if let Some((first, rest)) = ast.chain() {
        if let Some((_, b)) = rest
            .iter()
            .find(|(op, b)| *op == BinOp::Div && always_zero(b))
        {
            return Some(b);
        }
        return zero_divisor(first).or_else(|| rest.iter().find_map(|(_, b)| zero_divisor(b)));
    }
    match ast {
        Ast::Num(_) | Ast::Name(_) => None,
        Ast::Neg(a) => zero_divisor(a),
        Ast::Binary(_, a, b) => zero_divisor(a).or_else(|| zero_divisor(b)),
        Ast::Call(_, args) => args.iter().find_map(zero_divisor),
    }
}
