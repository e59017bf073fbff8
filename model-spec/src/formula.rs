//! The formula parser: text such as `"0.5 * m * l^2"` to an [`Ast`], with errors that carry the
//! 0-based character position and say what was expected there.
//!
//! Grammar, loosest binding first:
//!
//! ```text
//! sum     = product (("+" | "-") product)*
//! product = unary (("*" | "/") unary)*
//! unary   = ("-" | "+") unary | power
//! power   = primary ("^" unary)?          right-associative: 2^3^2 = 2^(3^2), -x^2 = -(x^2)
//! primary = number | "pi" | name | function "(" sum ("," sum)* ")" | "(" sum ")"
//! ```

use std::fmt;

use crate::ast::{Ast, BinOp, Func};
use crate::excerpt::{excerpt, line_column};
use crate::suggest::closest;

/// Deepest nesting (parentheses, unary minus, function calls, exponents) a formula may have.
/// A flat sum or product (`a + b + c + …`) is one level however many terms it has: what walks
/// an [`Ast`] iterates over such chains ([`Ast::chain`]), so this bounds the recursion of the
/// parser and of every walker, and no input overflows the stack.
pub const MAX_DEPTH: usize = 200;

/// The most operators (`+ - * / ^`) a formula may have. It bounds the work a formula makes
/// downstream (its expression graph, the generated code) and the height of its [`Ast`].
pub const MAX_OPERATORS: usize = 10_000;

/// A formula that does not parse.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FormulaError {
    /// 0-based character (not byte) position in the formula where the problem is.
    pub position: usize,
    /// What is wrong and what was expected, e.g. ``expected `)` ``.
    pub message: String,
    /// The whole formula text.
    pub formula: String,
}

/// The message, the place (`column C`, or `line L column C` in a formula of several lines) and
/// the formula, quoted at most about 80 characters around the place.
impl fmt::Display for FormulaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let place = match line_column(&self.formula, self.position) {
            (1, column) => format!("column {column}"),
            (line, column) => format!("line {line} column {column}"),
        };
        write!(
            f,
            "{} at {place} of formula `{}`",
            self.message,
            excerpt(&self.formula, self.position)
        )
    }
}

impl std::error::Error for FormulaError {}

/// Parse a formula.
///
/// Errors carry the 0-based character position in `text` (shown 1-based as a column) and say
/// what was expected: an unmatched parenthesis, an unknown function, a wrong number of
/// arguments, an empty formula, or text left over after a complete expression.
pub fn parse_formula(text: &str) -> Result<Ast, FormulaError> {
    let tokens = lex(text)?;
    let operators = tokens
        .iter()
        .filter(|t| {
            matches!(
                t.kind,
                Tok::Plus | Tok::Minus | Tok::Star | Tok::Slash | Tok::Caret
            )
        })
        .count();
    let mut parser = Parser {
        text,
        tokens,
        next: 0,
    };
    if operators > MAX_OPERATORS {
        return Err(parser.error(
            0,
            &format!(
                "formula has {operators} operators, more than the {MAX_OPERATORS} a formula may \
                 have; shorten it (a long constant part can be a parameter of its own)"
            ),
        ));
    }
    if parser.peek().kind == Tok::End {
        return Err(parser.error(
            0,
            "empty formula; write a number or an expression such as `0.5 * l`",
        ));
    }
    let ast = parser.sum(0)?;
    let token = parser.peek().clone();
    match token.kind {
        Tok::End => Ok(ast),
        Tok::RParen => Err(parser.error(token.pos, "unmatched `)`")),
        Tok::Comma => Err(parser.error(token.pos, "unexpected `,` outside a function call")),
        _ => Err(parser.error(
            token.pos,
            &format!(
                "expected an operator (+ - * / ^) or the end of the formula, found {}{}",
                token.kind.describe(),
                match token.kind {
                    Tok::Num(_) | Tok::Name(_) | Tok::LParen => "; write `*` to multiply",
                    _ => "",
                }
            ),
        )),
    }
}

/// A token kind.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    End,
}

impl Tok {
    /// How the token reads in a message.
    fn describe(&self) -> String {
        match self {
            Tok::Num(v) => format!("the number `{v}`"),
            Tok::Name(n) => format!("the name `{n}`"),
            Tok::Plus => "`+`".into(),
            Tok::Minus => "`-`".into(),
            Tok::Star => "`*`".into(),
            Tok::Slash => "`/`".into(),
            Tok::Caret => "`^`".into(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::Comma => "`,`".into(),
            Tok::End => "the end of the formula".into(),
        }
    }
}

/// A token and the character position it starts at.
#[derive(Debug, Clone, PartialEq)]
struct Token {
    kind: Tok,
    pos: usize,
}

/// Split the text into tokens, ending with [`Tok::End`] at the position after the last character.
fn lex(text: &str) -> Result<Vec<Token>, FormulaError> {
    let chars: Vec<char> = text.chars().collect();
    let error = |pos: usize, message: String| FormulaError {
        position: pos,
        message,
        formula: text.to_string(),
    };
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        let single = match c {
            '+' => Some(Tok::Plus),
            '-' => Some(Tok::Minus),
            '*' => Some(Tok::Star),
            '/' => Some(Tok::Slash),
            '^' => Some(Tok::Caret),
            '(' => Some(Tok::LParen),
            ')' => Some(Tok::RParen),
            ',' => Some(Tok::Comma),
            _ => None,
        };
        if let Some(kind) = single {
            tokens.push(Token { kind, pos: start });
            i += 1;
        } else if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            let mantissa: String = chars[start..i].iter().collect();
            if mantissa == "." {
                return Err(error(start, "expected a digit before or after `.`".into()));
            }
            // An exponent only when digits follow (`2e` is the number 2 followed by a name).
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let literal: String = chars[start..i].iter().collect();
            let value: f64 = literal
                .parse()
                .map_err(|_| error(start, format!("`{literal}` is not a number")))?;
            if !value.is_finite() {
                return Err(error(
                    start,
                    format!("the number `{literal}` is too large for a 64-bit float"),
                ));
            }
            tokens.push(Token {
                kind: Tok::Num(value),
                pos: start,
            });
        } else if c.is_ascii_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let name: String = chars[start..i].iter().collect();
            tokens.push(Token {
                kind: Tok::Name(name),
                pos: start,
            });
        } else {
            return Err(error(
                start,
                format!(
                    "unexpected character `{c}`; formulas use numbers, names, + - * / ^, \
                     parentheses and function calls"
                ),
            ));
        }
    }
    tokens.push(Token {
        kind: Tok::End,
        pos: chars.len(),
    });
    Ok(tokens)
}

/// A recursive-descent parser over the tokens. Each rule takes the nesting depth it is at.
struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    next: usize,
}

impl Parser<'_> {
    fn peek(&self) -> &Token {
        // The token list always ends with `End`, and `advance` never moves past it.
        &self.tokens[self.next.min(self.tokens.len() - 1)]
    }

    fn advance(&mut self) -> Token {
        let token = self.peek().clone();
        if token.kind != Tok::End {
            self.next += 1;
        }
        token
    }

    fn error(&self, pos: usize, message: &str) -> FormulaError {
        FormulaError {
            position: pos,
            message: message.to_string(),
            formula: self.text.to_string(),
        }
    }

    /// Fail when the nesting depth passes [`MAX_DEPTH`].
    fn check_depth(&self, depth: usize, pos: usize) -> Result<(), FormulaError> {
        if depth > MAX_DEPTH {
            Err(self.error(
                pos,
                &format!(
                    "formula nested more than {MAX_DEPTH} levels deep (parentheses, unary \
                     minus, function calls, exponents); split it into parameters"
                ),
            ))
        } else {
            Ok(())
        }
    }

    fn binary(op: BinOp, lhs: Ast, rhs: Ast) -> Ast {
        Ast::Binary(op, Box::new(lhs), Box::new(rhs))
    }

    fn sum(&mut self, depth: usize) -> Result<Ast, FormulaError> {
        let mut lhs = self.product(depth)?;
        loop {
            let op = match self.peek().kind {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => return Ok(lhs),
            };
            self.advance();
            let rhs = self.product(depth)?;
            lhs = Self::binary(op, lhs, rhs);
        }
    }

    fn product(&mut self, depth: usize) -> Result<Ast, FormulaError> {
        let mut lhs = self.unary(depth)?;
        loop {
            let op = match self.peek().kind {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => return Ok(lhs),
            };
            self.advance();
            let rhs = self.unary(depth)?;
            lhs = Self::binary(op, lhs, rhs);
        }
    }

    fn unary(&mut self, depth: usize) -> Result<Ast, FormulaError> {
        let token = self.peek().clone();
        self.check_depth(depth, token.pos)?;
        match token.kind {
            Tok::Minus => {
                self.advance();
                let operand = self.unary(depth + 1)?;
                Ok(Ast::Neg(Box::new(operand)))
            }
            Tok::Plus => {
                self.advance();
                self.unary(depth + 1)
            }
            _ => self.power(depth),
        }
    }

    fn power(&mut self, depth: usize) -> Result<Ast, FormulaError> {
        let base = self.primary(depth)?;
        if self.peek().kind != Tok::Caret {
            return Ok(base);
        }
        self.advance();
        let exponent = self.unary(depth + 1)?;
        Ok(Self::binary(BinOp::Pow, base, exponent))
    }

    fn primary(&mut self, depth: usize) -> Result<Ast, FormulaError> {
        let token = self.advance();
        match token.kind {
            Tok::Num(v) => Ok(Ast::Num(v)),
            Tok::LParen => {
                let inner = self.sum(depth + 1)?;
                self.expect_close(token.pos, "`)`")?;
                Ok(inner)
            }
            Tok::Name(name) => {
                let called = self.peek().kind == Tok::LParen;
                match (Func::from_name(&name), called) {
                    (Some(func), true) => self.call(func, token.pos, depth),
                    (Some(func), false) => Err(self.error(
                        token.pos,
                        &format!("`{name}` is a function; call it as `{}`", usage(func)),
                    )),
                    (None, true) => Err(self.error(token.pos, &unknown_function(&name))),
                    (None, false) if name == "pi" => Ok(Ast::Num(std::f64::consts::PI)),
                    (None, false) => Ok(Ast::Name(name)),
                }
            }
            other => Err(self.error(
                token.pos,
                &format!(
                    "expected a number, a name, `(` or `-`, found {}",
                    other.describe()
                ),
            )),
        }
    }

    /// The arguments of a call, after its name; the next token is `(`.
    fn call(&mut self, func: Func, name_pos: usize, depth: usize) -> Result<Ast, FormulaError> {
        let open = self.advance().pos;
        let mut args = Vec::new();
        loop {
            let arg = self.sum(depth + 1)?;
            args.push(arg);
            if self.peek().kind == Tok::Comma {
                self.advance();
            } else {
                break;
            }
        }
        self.expect_close(open, "`,` or `)`")?;
        if args.len() != func.arity() {
            return Err(self.error(
                name_pos,
                &format!(
                    "`{}` takes {} argument{} (`{}`), found {}",
                    func.name(),
                    func.arity(),
                    if func.arity() == 1 { "" } else { "s" },
                    usage(func),
                    args.len()
                ),
            ));
        }
        Ok(Ast::Call(func, args))
    }

    /// Consume the `)` that closes the `(` at `open`.
    fn expect_close(&mut self, open: usize, expected: &str) -> Result<(), FormulaError> {
        let token = self.peek().clone();
        if token.kind == Tok::RParen {
            self.advance();
            Ok(())
        } else {
            Err(self.error(
                token.pos,
                &format!(
                    "expected {expected} to close the `(` at column {}, found {}",
                    open + 1,
                    token.kind.describe()
                ),
            ))
        }
    }
}

/// How a function is called, e.g. `atan2(y, x)`.
fn usage(func: Func) -> String {
    match func.arity() {
        1 => format!("{}(x)", func.name()),
        _ if func == Func::Atan2 => "atan2(y, x)".to_string(),
        _ => format!("{}(a, b)", func.name()),
    }
}

/// The message for a call of a function that does not exist.
fn unknown_function(name: &str) -> String {
    let all: Vec<&str> = Func::ALL.iter().map(|(_, n)| *n).collect();
    let hint = match closest(name, all.iter().copied()).first() {
        Some(best) => format!("did you mean `{best}`? "),
        None => String::new(),
    };
    format!(
        "unknown function `{name}`; {hint}the functions are {}",
        all.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(v: f64) -> Ast {
        Ast::Num(v)
    }
    fn name(n: &str) -> Ast {
        Ast::Name(n.to_string())
    }
    fn bin(op: BinOp, a: Ast, b: Ast) -> Ast {
        Ast::Binary(op, Box::new(a), Box::new(b))
    }
    fn neg(a: Ast) -> Ast {
        Ast::Neg(Box::new(a))
    }
    fn parse(text: &str) -> Ast {
        parse_formula(text).unwrap_or_else(|e| panic!("`{text}` should parse: {e}"))
    }
    fn error(text: &str) -> FormulaError {
        match parse_formula(text) {
            Ok(ast) => panic!("`{text}` should not parse, got {ast:?}"),
            Err(e) => e,
        }
    }

    #[test]
    fn unary_minus_binds_looser_than_power() {
        assert_eq!(parse("-x^2"), neg(bin(BinOp::Pow, name("x"), num(2.0))));
    }

    #[test]
    fn power_is_right_associative() {
        assert_eq!(
            parse("2^3^2"),
            bin(BinOp::Pow, num(2.0), bin(BinOp::Pow, num(3.0), num(2.0)))
        );
    }

    #[test]
    fn exponent_may_be_negated() {
        assert_eq!(parse("2^-x"), bin(BinOp::Pow, num(2.0), neg(name("x"))));
    }

    #[test]
    fn subtraction_and_division_are_left_associative() {
        assert_eq!(
            parse("a-b-c"),
            bin(BinOp::Sub, bin(BinOp::Sub, name("a"), name("b")), name("c"))
        );
        assert_eq!(
            parse("a/b/c"),
            bin(BinOp::Div, bin(BinOp::Div, name("a"), name("b")), name("c"))
        );
    }

    #[test]
    fn products_bind_tighter_than_sums() {
        assert_eq!(
            parse("a + b * c"),
            bin(BinOp::Add, name("a"), bin(BinOp::Mul, name("b"), name("c")))
        );
        assert_eq!(
            parse("(a + b) * c"),
            bin(BinOp::Mul, bin(BinOp::Add, name("a"), name("b")), name("c"))
        );
    }

    #[test]
    fn numbers_in_every_spelling() {
        for (text, value) in [
            ("1e-3", 1e-3),
            (".5", 0.5),
            ("2.", 2.0),
            ("1.5E+3", 1500.0),
            ("007", 7.0),
        ] {
            assert_eq!(parse(text), num(value), "{text}");
        }
    }

    #[test]
    fn pi_is_a_number() {
        assert_eq!(parse("pi"), num(std::f64::consts::PI));
    }

    #[test]
    fn calls_parse_their_arguments() {
        assert_eq!(
            parse("atan2(y, x + 1)"),
            Ast::Call(
                Func::Atan2,
                vec![name("y"), bin(BinOp::Add, name("x"), num(1.0))]
            )
        );
    }

    #[test]
    fn unclosed_call_reports_the_end_position() {
        let e = error("sin(x");
        assert_eq!(e.position, 5);
        assert!(e.message.contains("expected `,` or `)`"), "{e}");
        assert_eq!(
            e.to_string(),
            "expected `,` or `)` to close the `(` at column 4, found the end of the formula \
             at column 6 of formula `sin(x`"
        );
    }

    #[test]
    fn unknown_function_suggests_the_closest() {
        let e = error("2 * sine(x)");
        assert_eq!(e.position, 4);
        assert!(
            e.message
                .contains("unknown function `sine`; did you mean `sin`?"),
            "{e}"
        );
    }

    #[test]
    fn wrong_arity_names_the_function() {
        let e = error("atan2(y)");
        assert_eq!(e.position, 0);
        assert!(e.message.contains("`atan2` takes 2 arguments"), "{e}");
        let e = error("x + sqrt(1, 2)");
        assert_eq!(e.position, 4);
        assert!(e.message.contains("`sqrt` takes 1 argument"), "{e}");
    }

    #[test]
    fn empty_formula_is_rejected() {
        assert!(error("").message.contains("empty formula"));
        assert!(error("   ").message.contains("empty formula"));
    }

    #[test]
    fn trailing_garbage_is_rejected_at_its_position() {
        let e = error("2 x");
        assert_eq!(e.position, 2);
        assert!(e.message.contains("write `*` to multiply"), "{e}");
        let e = error("(a))");
        assert_eq!(e.position, 3);
        assert!(e.message.contains("unmatched `)`"), "{e}");
    }

    #[test]
    fn missing_operand_is_rejected() {
        let e = error("a +");
        assert_eq!(e.position, 3);
        assert!(e.message.contains("expected a number, a name"), "{e}");
        let e = error("a * * b");
        assert_eq!(e.position, 4);
    }

    #[test]
    fn positions_count_characters_not_bytes() {
        let e = error("θ + 1");
        assert_eq!(e.position, 0);
        let e = error("1 + θ");
        assert_eq!(e.position, 4);
    }

    #[test]
    fn function_name_without_call_is_rejected() {
        assert!(error("sin + 1").message.contains("call it as `sin(x)`"));
    }

    #[test]
    fn overflowing_number_is_rejected() {
        assert!(error("1e400").message.contains("too large"));
    }

    #[test]
    fn deep_nesting_is_rejected_not_overflowing_the_stack() {
        let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(error(&deep).message.contains("nested more than"));
        let minus = format!("{}x", "-".repeat(10_000));
        assert!(error(&minus).message.contains("nested more than"));
        let calls = format!(
            "{}x{}",
            "sin(".repeat(MAX_DEPTH + 1),
            ")".repeat(MAX_DEPTH + 1)
        );
        assert!(error(&calls).message.contains("nested more than"));
        let fine = format!(
            "{}x{}",
            "sin(".repeat(MAX_DEPTH - 1),
            ")".repeat(MAX_DEPTH - 1)
        );
        parse(&fine);
    }

    #[test]
    fn a_flat_sum_or_product_is_one_level_however_long() {
        let sum = vec!["x"; 201].join(" + ");
        parse(&sum);
        let long = vec!["x * y"; MAX_OPERATORS / 2].join(" - ");
        assert_eq!(parse(&long).to_string(), long);
        let too_long = vec!["x"; MAX_OPERATORS + 2].join(" + ");
        let e = error(&too_long);
        assert!(
            e.message.starts_with(&format!(
                "formula has {} operators, more than the {MAX_OPERATORS}",
                MAX_OPERATORS + 1
            )),
            "{e}"
        );
    }

    #[test]
    fn a_long_formula_is_quoted_around_the_error_only() {
        let text = format!("{} + (y * 2 + {}", vec!["x"; 5_000].join(" + "), "z");
        let e = error(&text).to_string();
        assert!(e.len() < 300, "{e}");
        assert!(
            e.starts_with(
                "expected `)` to close the `(` at column 20001, found the end of the \
                 formula at column 20011 of formula `…"
            ),
            "{e}"
        );
        assert!(e.ends_with("+ x + x + (y * 2 + z`"), "{e}");
        let lines = "a +\n b +\n (c";
        assert!(
            error(lines)
                .to_string()
                .contains("at line 3 column 4 of formula `a +")
        );
    }
}
