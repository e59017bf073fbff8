//! Numeric evaluation of a formula's [`Ast`] with a caller-supplied name lookup.

use crate::ast::{Ast, BinOp, Func};

/// Evaluate an [`Ast`] numerically; `lookup` gives the value of each name (`None` is an error
/// naming the unknown name).
///
/// Arithmetic is plain IEEE: `1/0` is infinite and `sqrt(-1)` is NaN; callers that need finite
/// values check the result. `sign(0)` is 0.
///
/// ```
/// let ast = gimbalgen_spec::parse_formula("-l * sin(theta)").unwrap();
/// let value = gimbalgen_spec::eval_ast(&ast, &|name| match name {
///     "l" => Some(2.0),
///     "theta" => Some(std::f64::consts::FRAC_PI_2),
///     _ => None,
/// });
/// assert_eq!(value, Ok(-2.0));
/// ```
pub fn eval_ast(ast: &Ast, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, String> {
    if let Some((first, rest)) = ast.chain() {
        let mut value = eval_ast(first, lookup)?;
        for (op, b) in rest {
            value = apply(op, value, eval_ast(b, lookup)?);
        }
        return Ok(value);
    }
    match ast {
        Ast::Num(v) => Ok(*v),
        Ast::Name(name) => lookup(name).ok_or_else(|| format!("unknown name `{name}`")),
        Ast::Neg(a) => Ok(-eval_ast(a, lookup)?),
        Ast::Binary(op, a, b) => Ok(apply(*op, eval_ast(a, lookup)?, eval_ast(b, lookup)?)),
        Ast::Call(func, args) => {
            if args.len() != func.arity() {
                return Err(format!(
                    "`{}` takes {} argument(s), found {}",
                    func.name(),
                    func.arity(),
                    args.len()
                ));
            }
            let x = eval_ast(&args[0], lookup)?;
            let y = match args.get(1) {
                Some(arg) => eval_ast(arg, lookup)?,
                None => f64::NAN,
            };
            Ok(match func {
                Func::Sin => x.sin(),
                Func::Cos => x.cos(),
                Func::Tan => x.tan(),
                Func::Asin => x.asin(),
                Func::Acos => x.acos(),
                Func::Atan => x.atan(),
                Func::Atan2 => x.atan2(y),
                Func::Sqrt => x.sqrt(),
                Func::Exp => x.exp(),
                Func::Ln => x.ln(),
                Func::Abs => x.abs(),
                Func::Sign => sign(x),
                Func::Min => x.min(y),
                Func::Max => x.max(y),
            })
        }
    }
}

fn apply(op: BinOp, a: f64, b: f64) -> f64 {
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow => a.powf(b),
    }
}

/// -1, 0 or 1 (NaN stays NaN); unlike `f64::signum`, zero maps to zero.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_formula;

    fn eval(text: &str) -> f64 {
        let ast = parse_formula(text).unwrap();
        eval_ast(&ast, &|n| match n {
            "x" => Some(3.0),
            "y" => Some(-4.0),
            _ => None,
        })
        .unwrap()
    }

    #[test]
    fn precedence_gives_textbook_values() {
        assert_eq!(eval("-x^2"), -9.0);
        assert_eq!(eval("2^3^2"), 512.0);
        assert_eq!(eval("10-4-3"), 3.0);
        assert_eq!(eval("2*x+1"), 7.0);
        assert_eq!(eval("24/4/3"), 2.0);
        assert_eq!(eval("2^-1"), 0.5);
    }

    #[test]
    fn functions_match_std() {
        assert_eq!(eval("sqrt(x^2 + y^2)"), 5.0);
        assert_eq!(eval("atan2(y, x)"), (-4.0f64).atan2(3.0));
        assert_eq!(eval("min(x, y) + max(x, y)"), -1.0);
        assert_eq!(eval("abs(y)"), 4.0);
        assert_eq!(eval("sign(y) + sign(x) + sign(0)"), 0.0);
        assert_eq!(eval("ln(exp(2))"), 2.0);
        assert!((eval("sin(pi/6)") - 0.5).abs() < 1e-15);
        assert!((eval("cos(pi/3)") - 0.5).abs() < 1e-15);
        assert!((eval("tan(pi/4)") - 1.0).abs() < 1e-15);
        assert!((eval("asin(1) - pi/2")).abs() < 1e-15);
        assert!((eval("acos(0) - pi/2")).abs() < 1e-15);
        assert!((eval("atan(1) - pi/4")).abs() < 1e-15);
    }

    #[test]
    fn unknown_name_is_an_error_naming_it() {
        let ast = parse_formula("x + zeta").unwrap();
        let err = eval_ast(&ast, &|n| (n == "x").then_some(1.0)).unwrap_err();
        assert!(err.contains("`zeta`"), "{err}");
    }

    #[test]
    fn wrong_arity_in_a_hand_built_tree_is_an_error() {
        let ast = Ast::Call(Func::Atan2, vec![Ast::Num(1.0)]);
        assert!(eval_ast(&ast, &|_| None).is_err());
    }
}
