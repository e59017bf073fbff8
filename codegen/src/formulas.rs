//! Formula lowering: a spec's number or formula becomes an expression in the [`Graph`], its
//! names resolved through the names in scope where it stands.

use std::collections::HashMap;

use gimbalgen_spec::{Ast, BinOp, Func, Scalar, parse_formula};

use crate::error::CodegenError;
use crate::expr::{Binary, Graph, Id, Unary};
use crate::mechanics::spatial::V3;

/// The names in scope so far and the graph their expressions live in.
#[derive(Debug, Default)]
pub struct Scope {
    /// The graph.
    pub graph: Graph,
    /// Each name's expression.
    names: HashMap<String, Id>,
}

impl Scope {
    /// Makes `name` stand for `id` in the formulas lowered after this.
    pub fn define(&mut self, name: impl Into<String>, id: Id) {
        self.names.insert(name.into(), id);
    }

    /// The expression `name` stands for.
    pub fn get(&self, name: &str) -> Option<Id> {
        self.names.get(name).copied()
    }

    /// A number or formula as an expression; an error names `path`.
    pub fn scalar(&mut self, s: &Scalar, path: &str) -> Result<Id, CodegenError> {
        match s {
            Scalar::Number(v) => Ok(self.graph.constant(*v)),
            Scalar::Formula(text) => {
                let ast = parse_formula(text)
                    .map_err(|e| CodegenError::field(path.to_string(), e.to_string()))?;
                self.ast(&ast)
                    .map_err(|m| CodegenError::field(path.to_string(), m))
            }
        }
    }

    /// Three numbers or formulas; an error names `path[k]`.
    pub fn vec3(&mut self, v: &[Scalar; 3], path: &str) -> Result<V3, CodegenError> {
        Ok([
            self.scalar(&v[0], &format!("{path}[0]"))?,
            self.scalar(&v[1], &format!("{path}[1]"))?,
            self.scalar(&v[2], &format!("{path}[2]"))?,
        ])
    }

    /// `a op b` in the graph.
    fn binary(&mut self, op: BinOp, a: Id, b: Id) -> Id {
        let g = &mut self.graph;
        match op {
            BinOp::Add => g.add(a, b),
            BinOp::Sub => g.sub(a, b),
            BinOp::Mul => g.mul(a, b),
            BinOp::Div => g.div(a, b),
            BinOp::Pow => g.pow(a, b),
        }
    }

    /// A parsed formula as an expression.
    fn ast(&mut self, ast: &Ast) -> Result<Id, String> {
        // A flat sum or product in a loop, so its length costs no stack.
        if let Some((first, rest)) = ast.chain() {
            let mut lhs = self.ast(first)?;
            for (op, b) in rest {
                let rhs = self.ast(b)?;
                lhs = self.binary(op, lhs, rhs);
            }
            return Ok(lhs);
        }
        let g = &mut self.graph;
        Ok(match ast {
            Ast::Num(v) => g.constant(*v),
            Ast::Name(n) => *self
                .names
                .get(n)
                .ok_or_else(|| format!("`{n}` is not defined here"))?,
            Ast::Neg(a) => {
                let a = self.ast(a)?;
                self.graph.neg(a)
            }
            Ast::Binary(op, a, b) => {
                let (a, b) = (self.ast(a)?, self.ast(b)?);
                self.binary(*op, a, b)
            }
            Ast::Call(f, args) => {
                let args = args
                    .iter()
                    .map(|a| self.ast(a))
                    .collect::<Result<Vec<_>, _>>()?;
                if args.len() != f.arity() {
                    return Err(format!(
                        "{} takes {} argument(s), got {}",
                        f.name(),
                        f.arity(),
                        args.len()
                    ));
                }
                let g = &mut self.graph;
                let un = |g: &mut Graph, u: Unary| g.unary(u, args[0]);
                match f {
                    Func::Sin => un(g, Unary::Sin),
                    Func::Cos => un(g, Unary::Cos),
                    Func::Tan => un(g, Unary::Tan),
                    Func::Asin => un(g, Unary::Asin),
                    Func::Acos => un(g, Unary::Acos),
                    Func::Atan => un(g, Unary::Atan),
                    Func::Sqrt => un(g, Unary::Sqrt),
                    Func::Exp => un(g, Unary::Exp),
                    Func::Ln => un(g, Unary::Ln),
                    Func::Abs => un(g, Unary::Abs),
                    Func::Sign => un(g, Unary::Sign),
                    Func::Atan2 => g.binary(Binary::Atan2, args[0], args[1]),
                    Func::Min => g.binary(Binary::Min, args[0], args[1]),
                    Func::Max => g.binary(Binary::Max, args[0], args[1]),
                }
            }
        })
    }
}
