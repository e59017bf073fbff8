//! The formula language through the public API: printing a parsed formula and parsing it again
//! gives the same tree, values match closed forms, errors say where and what.

use gimbalgen_spec::{Ast, BinOp, Func, eval_ast, parse_formula};

/// A deterministic xorshift generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// A random tree of the shapes the parser makes (non-negative literals, no `Neg(Num)` folding).
fn random_ast(rng: &mut Rng, depth: u32) -> Ast {
    let leaf = depth == 0 || rng.below(4) == 0;
    if leaf {
        return match rng.below(3) {
            0 => Ast::Num(rng.below(100) as f64 / 4.0),
            1 => Ast::Name(["x", "y", "theta_1", "_k"][rng.below(4) as usize].to_string()),
            _ => Ast::Num(std::f64::consts::PI),
        };
    }
    match rng.below(4) {
        0 => Ast::Neg(Box::new(random_ast(rng, depth - 1))),
        1 | 2 => {
            let op =
                [BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div, BinOp::Pow][rng.below(5) as usize];
            Ast::Binary(
                op,
                Box::new(random_ast(rng, depth - 1)),
                Box::new(random_ast(rng, depth - 1)),
            )
        }
        _ => {
            let (func, _) = Func::ALL[rng.below(Func::ALL.len() as u64) as usize];
            let args = (0..func.arity())
                .map(|_| random_ast(rng, depth - 1))
                .collect();
            Ast::Call(func, args)
        }
    }
}

#[test]
fn printed_formulas_parse_back_to_the_same_tree() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..3000 {
        let ast = random_ast(&mut rng, 6);
        let text = ast.to_string();
        let again = parse_formula(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert_eq!(again, ast, "{text}");
    }
}

#[test]
fn printing_uses_the_fewest_parentheses() {
    for (text, printed) in [
        ("(a - b) - c", "a - b - c"),
        ("a - (b - c)", "a - (b - c)"),
        ("(-x)^2", "(-x)^2"),
        ("-(x^2)", "-x^2"),
        ("2^(3^2)", "2^3^2"),
        ("(2^3)^2", "(2^3)^2"),
        ("a * (b / c)", "a * (b / c)"),
        ("atan2(y, x) * 0.5", "atan2(y, x) * 0.5"),
    ] {
        assert_eq!(parse_formula(text).unwrap().to_string(), printed, "{text}");
    }
}

fn value(text: &str, vars: &[(&str, f64)]) -> f64 {
    let ast = parse_formula(text).unwrap_or_else(|e| panic!("{e}"));
    eval_ast(&ast, &|n| {
        vars.iter().find(|(v, _)| *v == n).map(|(_, x)| *x)
    })
    .unwrap()
}

#[test]
fn pendulum_formulas_match_closed_forms() {
    let (m, l, g, theta) = (1.3, 0.7, 9.80665, 0.4);
    let vars = [("m", m), ("l", l), ("g", g), ("theta", theta)];
    let potential = value("-m * g * l * cos(theta)", &vars);
    assert_eq!(potential, -m * g * l * theta.cos());
    let period = value("2 * pi * sqrt(l / g)", &vars);
    assert_eq!(period, 2.0 * std::f64::consts::PI * (l / g).sqrt());
    let inertia = value("m * l^2 / 12 + m * (l / 2)^2", &vars);
    assert!((inertia - m * l * l / 3.0).abs() < 1e-15);
}

#[test]
fn names_are_listed_once_in_first_use_order() {
    let ast = parse_formula("b * a + sin(b) - t * a_dot").unwrap();
    assert_eq!(ast.names(), ["b", "a", "t", "a_dot"]);
}

#[test]
fn error_display_shows_message_column_and_formula() {
    let e = parse_formula("m * (l + 1").unwrap_err();
    assert_eq!(e.position, 10);
    assert_eq!(
        e.to_string(),
        "expected `)` to close the `(` at column 5, found the end of the formula at column 11 \
         of formula `m * (l + 1`"
    );
    let e = parse_formula("m $ l").unwrap_err();
    assert_eq!(e.position, 2);
    assert!(e.message.contains("unexpected character `$`"));
}

#[test]
fn every_function_is_known_with_its_arity() {
    for (func, name) in Func::ALL {
        assert_eq!(Func::from_name(name), Some(func));
        let args = vec!["x"; func.arity()].join(", ");
        let ast = parse_formula(&format!("{name}({args})")).unwrap();
        assert!(matches!(ast, Ast::Call(f, ref a) if f == func && a.len() == func.arity()));
    }
}
