//! The syntax tree of a formula (`"0.5 * LC"`, `"atan2(y, x)"`), as the parser returns it.

/// A parsed formula.
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A literal number (`pi` parses to one).
    Num(f64),
    /// A name: a parameter, coordinate, rate (`<coord>_dot`), input, `t` or `g`.
    Name(String),
    /// Unary minus.
    Neg(Box<Ast>),
    /// A binary operation.
    Binary(BinOp, Box<Ast>, Box<Ast>),
    /// A function call with its arguments.
    Call(Func, Vec<Ast>),
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^` (right-associative, binds tighter than unary minus: `-x^2 = -(x^2)`)
    Pow,
}

/// The functions a formula may call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    /// sine
    Sin,
    /// cosine
    Cos,
    /// tangent
    Tan,
    /// arcsine
    Asin,
    /// arccosine
    Acos,
    /// arctangent
    Atan,
    /// two-argument arctangent `atan2(y, x)`
    Atan2,
    /// square root
    Sqrt,
    /// exponential
    Exp,
    /// natural logarithm
    Ln,
    /// absolute value
    Abs,
    /// sign: -1, 0 or 1
    Sign,
    /// minimum of two
    Min,
    /// maximum of two
    Max,
}

impl Func {
    /// All functions with their formula names.
    pub const ALL: [(Func, &'static str); 14] = [
        (Func::Sin, "sin"),
        (Func::Cos, "cos"),
        (Func::Tan, "tan"),
        (Func::Asin, "asin"),
        (Func::Acos, "acos"),
        (Func::Atan, "atan"),
        (Func::Atan2, "atan2"),
        (Func::Sqrt, "sqrt"),
        (Func::Exp, "exp"),
        (Func::Ln, "ln"),
        (Func::Abs, "abs"),
        (Func::Sign, "sign"),
        (Func::Min, "min"),
        (Func::Max, "max"),
    ];

    /// The function called `name`, if any.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.iter().find(|(_, n)| *n == name).map(|(f, _)| *f)
    }

    /// Its formula name.
    pub fn name(self) -> &'static str {
        Func::ALL
            .iter()
            .find(|(f, _)| *f == self)
            .map(|(_, n)| *n)
            .unwrap_or("?")
    }

    /// How many arguments it takes.
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 | Func::Min | Func::Max => 2,
            _ => 1,
        }
    }
}

impl BinOp {
    /// The precedence level of a left-associative operator: 1 for `+ -`, 2 for `* /`; `None`
    /// for `^`.
    fn chain_level(self) -> Option<u8> {
        match self {
            BinOp::Add | BinOp::Sub => Some(1),
            BinOp::Mul | BinOp::Div => Some(2),
            BinOp::Pow => None,
        }
    }
}

impl Ast {
    /// A sum or product `a ∘ b ∘ c …` (left-associative operators of one precedence level) as
    /// its first operand and the operators and operands after it, in order; `None` for
    /// anything else. Found without recursion, so walkers that iterate over it use no stack
    /// for the length of a flat sum, only for real nesting ([`crate::MAX_DEPTH`]).
    ///
    /// ```
    /// use gimbalgen_spec::{Ast, BinOp, parse_formula};
    /// let ast = parse_formula("a - b * c + d").unwrap();
    /// let (first, rest) = ast.chain().unwrap();
    /// assert_eq!(first, &Ast::Name("a".into()));
    /// let ops: Vec<BinOp> = rest.iter().map(|(op, _)| *op).collect();
    /// assert_eq!(ops, [BinOp::Sub, BinOp::Add]);
    /// assert_eq!(rest[0].1.to_string(), "b * c");
    /// ```
    pub fn chain(&self) -> Option<(&Ast, Vec<(BinOp, &Ast)>)> {
        let Ast::Binary(op, ..) = self else {
            return None;
        };
        let level = op.chain_level()?;
        let mut rest = Vec::new();
        let mut node = self;
        loop {
            match node {
                Ast::Binary(op, a, b) if op.chain_level() == Some(level) => {
                    rest.push((*op, &**b));
                    node = a;
                }
                _ => break,
            }
        }
        rest.reverse();
        Some((node, rest))
    }

    /// Every name the formula uses, in first-use order, each once.
    pub fn names(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.collect_names(&mut out);
        out
    }

    fn collect_names<'a>(&'a self, out: &mut Vec<&'a str>) {
        if let Some((first, rest)) = self.chain() {
            first.collect_names(out);
            rest.iter().for_each(|(_, b)| b.collect_names(out));
            return;
        }
        match self {
            Ast::Num(_) => {}
            Ast::Name(n) => {
                if !out.contains(&n.as_str()) {
                    out.push(n);
                }
            }
            Ast::Neg(a) => a.collect_names(out),
            Ast::Binary(_, a, b) => {
                a.collect_names(out);
                b.collect_names(out);
            }
            Ast::Call(_, args) => args.iter().for_each(|a| a.collect_names(out)),
        }
    }
}

/// A number as formula text: integers without a fraction (`2`), others in the shortest form
/// that reads back exactly (`0.5`, `1e-5`).
struct Number(f64);

impl std::fmt::Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0.fract() == 0.0 && self.0.abs() < 1e15 {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:?}", self.0)
        }
    }
}

/// Binding strength of a node when printed: sums 1, products 2, unary minus 3, powers 4,
/// atoms 5.
fn precedence(ast: &Ast) -> u8 {
    match ast {
        Ast::Binary(BinOp::Add | BinOp::Sub, ..) => 1,
        Ast::Binary(BinOp::Mul | BinOp::Div, ..) => 2,
        Ast::Neg(_) => 3,
        Ast::Num(v) if v.is_sign_negative() => 3,
        Ast::Binary(BinOp::Pow, ..) => 4,
        Ast::Num(_) | Ast::Name(_) | Ast::Call(..) => 5,
    }
}

/// Print `ast`, in parentheses when it binds looser than `min`.
fn write_operand(f: &mut std::fmt::Formatter<'_>, ast: &Ast, min: u8) -> std::fmt::Result {
    if precedence(ast) < min {
        write!(f, "({ast})")
    } else {
        write!(f, "{ast}")
    }
}

/// Formula text with the fewest parentheses that parse back to the same tree
/// (`parse_formula(&ast.to_string()) == ast` for every tree the parser makes).
impl std::fmt::Display for Ast {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some((first, rest)) = self.chain() {
            // Left-associative: an equal-precedence right operand needs parentheses.
            let p = precedence(self);
            write_operand(f, first, p)?;
            for (op, b) in rest {
                let symbol = match op {
                    BinOp::Add => " + ",
                    BinOp::Sub => " - ",
                    BinOp::Mul => " * ",
                    _ => " / ",
                };
                write!(f, "{symbol}")?;
                write_operand(f, b, p + 1)?;
            }
            return Ok(());
        }
        match self {
            Ast::Num(v) if v.is_sign_negative() => write!(f, "-{}", Number(-v)),
            Ast::Num(v) => write!(f, "{}", Number(*v)),
            Ast::Name(n) => write!(f, "{n}"),
            Ast::Neg(a) => {
                write!(f, "-")?;
                write_operand(f, a, 3)
            }
            Ast::Binary(_, a, b) => {
                // `^`, right-associative; the exponent is parsed as a unary operand.
                write_operand(f, a, 5)?;
                write!(f, "^")?;
                write_operand(f, b, 3)
            }
            Ast::Call(func, args) => {
                write!(f, "{}(", func.name())?;
                for (i, arg) in args.iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{arg}")?;
                }
                write!(f, ")")
            }
        }
    }
}
