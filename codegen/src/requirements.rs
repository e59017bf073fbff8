//! The spec's physical requirements on parameter values ([`Requirement`]) as expressions: the
//! quantities each constrains, the numeric parameters it depends on, and the scalar
//! conditions (`margin >= 0` or `> 0`) a generated module's `check_parameters` tests.
//!
//! The evaluator checks a requirement with [`Requirement::violation`] on the values of its
//! quantities, as the spec validator does at the defaults; generated code has only the
//! conditions. For an inertia tensor they are the principal minors of `2S = tr(I) E − 2I`
//! (the tensor's second-moment matrix, twice): `S` is positive semidefinite exactly when `I`
//! is and its principal moments obey the triangle inequality.

use gimbalgen_spec::{Requirement, Rule};

use crate::error::CodegenError;
use crate::expr::{Binary, Graph, Id, Node, Unary};
use crate::formulas::Scope;
use crate::layout::{Layout, VarKind};

/// A requirement with its quantities lowered.
#[derive(Debug, Clone)]
pub struct ParamRequirement {
    /// The requirement as the validator listed it.
    pub requirement: Requirement,
    /// The expressions of its quantities ([`Requirement::scalars`], in order).
    pub values: Vec<Id>,
    /// The numeric parameters (indices into the layout's) its quantities depend on.
    pub params: Vec<usize>,
    /// The conditions that make it hold, for generated code.
    pub conditions: Vec<Condition>,
}

/// One scalar condition of a requirement: `margin >= 0` (`> 0` when `strict`), and finite.
#[derive(Debug, Clone)]
pub struct Condition {
    /// The margin.
    pub margin: Id,
    /// Whether the margin must be positive rather than not negative.
    pub strict: bool,
    /// The field path to blame.
    pub path: String,
    /// What must hold, as a sentence.
    pub statement: String,
}

/// Lowers each requirement that parameter values can break, in the scope where the
/// parameters are defined.
pub fn lower(
    scope: &mut Scope,
    layout: &Layout,
    requirements: &[Requirement],
) -> Result<Vec<ParamRequirement>, CodegenError> {
    let mut out = Vec::with_capacity(requirements.len());
    for r in requirements {
        let values = r
            .scalars()
            .into_iter()
            .map(|s| scope.scalar(s, &r.path))
            .collect::<Result<Vec<Id>, _>>()?;
        let g = &mut scope.graph;
        let params = params_of(g, layout, &values);
        // Parameter values cannot break what does not depend on them, nor make a single
        // parameter, a finite number, non-finite.
        let bare = matches!(r.rule, Rule::Finite(_)) && matches!(g.node(values[0]), Node::Var(_));
        if params.is_empty() || bare {
            continue;
        }
        let conditions = conditions(g, r, &values);
        out.push(ParamRequirement {
            requirement: r.clone(),
            values,
            params,
            conditions,
        });
    }
    Ok(out)
}

/// The numeric parameters `roots` depend on, in layout order.
fn params_of(g: &Graph, layout: &Layout, roots: &[Id]) -> Vec<usize> {
    let mut params: Vec<usize> = g
        .reachable(roots)
        .into_iter()
        .filter_map(|id| match g.node(id) {
            Node::Var(v) => match layout.classify(v) {
                VarKind::Param(i) => Some(i),
                _ => None,
            },
            _ => None,
        })
        .collect();
    params.sort_unstable();
    params
}

/// The scalar conditions of requirement `r` whose quantities are `values`.
fn conditions(g: &mut Graph, r: &Requirement, values: &[Id]) -> Vec<Condition> {
    let condition = |margin, strict, field: &str, statement: String| Condition {
        margin,
        strict,
        path: if field.is_empty() {
            r.path.clone()
        } else {
            format!("{}.{field}", r.path)
        },
        statement,
    };
    match &r.rule {
        Rule::Bound {
            bound,
            strict,
            statement,
            ..
        } => {
            let b = g.constant(*bound);
            let margin = g.sub(values[0], b);
            vec![condition(margin, *strict, "", statement.clone())]
        }
        // |v| >= 0 holds for every finite v and fails for NaN and infinities.
        Rule::Finite(_) => {
            let margin = g.unary(Unary::Abs, values[0]);
            let statement = "the value must be a finite number".to_string();
            vec![condition(margin, false, "", statement)]
        }
        Rule::Inertia(_) => inertia(g, values)
            .into_iter()
            .map(|(margin, field, statement)| condition(margin, false, field, statement))
            .collect(),
    }
}

/// The moments not negative, then the principal minors of `2S` for the tensor entries `xx, yy,
/// zz, xy, xz, yz`, each with a
/// tolerance relative to the largest entry `s` (to its power: `4e-9 s`, `4e-8 s²`, `4e-7 s³`,
/// the validator's `1e-9` relative to the entries of `2S`, up to `3 s`).
fn inertia(g: &mut Graph, e: &[Id]) -> Vec<(Id, &'static str, String)> {
    let [xx, yy, zz, xy, xz, yz] = [e[0], e[1], e[2], e[3], e[4], e[5]];
    let nonzero: Vec<Id> = e.iter().copied().filter(|&v| !g.is_const(v, 0.0)).collect();
    let abs: Vec<Id> = nonzero.iter().map(|&v| g.unary(Unary::Abs, v)).collect();
    let zero = g.zero();
    let scale = abs
        .iter()
        .fold(None, |m, &a| {
            Some(m.map_or(a, |m| g.binary(Binary::Max, m, a)))
        })
        .unwrap_or(zero);
    // Entries of 2S are sums of up to three tensor entries: 3e-9 relative, rounded up.
    let tolerance = |g: &mut Graph, power: i32| {
        let p = g.powi(scale, power);
        let k = g.constant(10f64.powi(power - 10) * 4.0);
        g.mul(k, p)
    };
    let diagonal = |g: &mut Graph, a: Id, b: Id, c: Id| {
        let s = g.add(a, b);
        g.sub(s, c)
    };
    let d = [
        diagonal(g, yy, zz, xx),
        diagonal(g, xx, zz, yy),
        diagonal(g, xx, yy, zz),
    ];
    let two = g.constant(2.0);
    let p = [xy, xz, yz].map(|v| g.mul(two, v)); // -(2S) off the diagonal
    let mut out = Vec::new();
    let t1 = tolerance(g, 1);
    // Implied by the minors below, but the first thing to say about a negative moment.
    for (field, v) in [("xx", xx), ("yy", yy), ("zz", zz)] {
        let margin = g.add(v, t1);
        let statement = "a moment of inertia must be >= 0".to_string();
        out.push((margin, field, statement));
    }
    for (k, (a, b, c)) in [("yy", "zz", "xx"), ("xx", "zz", "yy"), ("xx", "yy", "zz")]
        .into_iter()
        .enumerate()
    {
        let margin = g.add(d[k], t1);
        let statement = format!(
            "the principal moments must obey the triangle inequality, {a} + {b} >= {c} about \
             the centre of mass"
        );
        out.push((margin, "", statement));
    }
    let t2 = tolerance(g, 2);
    for (field, i, j, pk) in [("xy", 0, 1, 0), ("xz", 0, 2, 1), ("yz", 1, 2, 2)] {
        let dd = g.mul(d[i], d[j]);
        let pp = g.powi(p[pk], 2);
        let minor = g.sub(dd, pp);
        let margin = g.add(minor, t2);
        let statement = format!(
            "the product of inertia {field} is bounded by the moments about its two axes \
             (4 {field}^2 <= the product of the two triangle sums)"
        );
        out.push((margin, field, statement));
    }
    // det(2S) = d0 d1 d2 - d0 p2² - d1 p1² - d2 p0² - 2 p0 p1 p2 (with -p off the diagonal).
    let d012 = {
        let d01 = g.mul(d[0], d[1]);
        g.mul(d01, d[2])
    };
    let mut terms = vec![d012];
    for (dk, pk) in [(0, 2), (1, 1), (2, 0)] {
        let sq = g.powi(p[pk], 2);
        let t = g.mul(d[dk], sq);
        terms.push(g.neg(t));
    }
    let p012 = {
        let p01 = g.mul(p[0], p[1]);
        let p = g.mul(p01, p[2]);
        g.mul(two, p)
    };
    terms.push(g.neg(p012));
    let det = g.sum(&terms);
    let t3 = tolerance(g, 3);
    let margin = g.add(det, t3);
    let statement = "the inertia tensor must be one a rigid body has about its centre of mass \
                     (positive semidefinite, principal moments obeying the triangle inequality)"
        .to_string();
    out.push((margin, "", statement));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Tape;
    use gimbalgen_spec::Scalar;
    use gimbalgen_test_support::Rng;

    /// Whether every condition of an inertia requirement holds for `entries`.
    fn conditions_hold(entries: [f64; 6]) -> bool {
        let mut g = Graph::new();
        let values: Vec<Id> = entries.iter().map(|&v| g.constant(v)).collect();
        let margins: Vec<(Id, bool)> = inertia(&mut g, &values)
            .into_iter()
            .map(|(m, ..)| (m, false))
            .collect();
        let ids: Vec<Id> = margins.iter().map(|m| m.0).collect();
        let tape = Tape::compile(&g, &ids);
        let mut out = vec![0.0; ids.len()];
        tape.eval(&[], &mut out, &mut tape.workspace());
        out.iter().all(|m| m.is_finite() && *m >= 0.0)
    }

    fn validator_accepts(entries: [f64; 6]) -> bool {
        let r = Requirement {
            path: "bodies[0].inertia".into(),
            rule: Rule::Inertia(entries.map(Scalar::Number)),
        };
        r.violation(&entries).is_none()
    }

    #[test]
    fn inertia_conditions_agree_with_the_validator_on_random_tensors() {
        let mut rng = Rng::new(12);
        let (mut accepted, mut rejected) = (0, 0);
        for _ in 0..20_000 {
            let mut e = [0.0; 6];
            for (k, v) in e.iter_mut().enumerate() {
                *v = if k < 3 {
                    rng.uniform(-1.0, 3.0)
                } else {
                    rng.uniform(-0.8, 0.8)
                };
            }
            let (ours, theirs) = (conditions_hold(e), validator_accepts(e));
            // Near the boundary the two tolerances may differ: compare where shifting every
            // moment by ±1e-6 (which moves the eigenvalues of I and S by that much) does not
            // change the validator's verdict.
            let shifted = |delta: f64| {
                let mut s = e;
                s[..3].iter_mut().for_each(|v| *v += delta);
                validator_accepts(s)
            };
            if shifted(1e-6) == shifted(-1e-6) {
                assert_eq!(ours, theirs, "{e:?}");
            }
            if theirs {
                accepted += 1;
            } else {
                rejected += 1;
            }
        }
        assert!(
            accepted > 1000 && rejected > 1000,
            "{accepted} / {rejected}"
        );
    }

    #[test]
    fn inertia_conditions_accept_bodies_and_reject_known_bad_tensors() {
        // A point mass, a rod along z, a flat plate (zz = xx + yy), a rotated box.
        assert!(conditions_hold([0.0; 6]));
        assert!(conditions_hold([1.0, 1.0, 0.0, 0.0, 0.0, 0.0]));
        assert!(conditions_hold([1.0, 2.0, 3.0, 0.0, 0.0, 0.0]));
        assert!(conditions_hold([1.5, 1.5, 2.5, -0.5, 0.0, 0.0]));
        // A negative moment, the triangle inequality broken, a product too large.
        assert!(!conditions_hold([0.08, -10.0, 0.008, 0.0, 0.0, 0.0]));
        assert!(!conditions_hold([1.0, 1.0, 3.0, 0.0, 0.0, 0.0]));
        assert!(!conditions_hold([1.0, 1.0, 1.5, 0.0, 0.0, 1.3]));
    }
}
