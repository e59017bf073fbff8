//! The hash-consed expression DAG: an arena of [`Node`]s where identical subexpressions are one
//! node, built through simplifying constructors (constant folding, the cheap identities,
//! canonical operand order for `+` and `*`).

use std::collections::HashMap;
use std::collections::hash_map::Entry;

use rustc_hash::FxHashMap;

/// Handle of a node in a [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(u32);

impl Id {
    /// Index of the node in the arena (nodes only refer to lower indices).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Functions of one argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unary {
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
    /// square root
    Sqrt,
    /// exponential
    Exp,
    /// natural logarithm
    Ln,
    /// absolute value
    Abs,
    /// sign (-1, 0, 1; `sign(0) = 0`)
    Sign,
    /// hyperbolic tangent (smooth friction)
    Tanh,
}

impl Unary {
    /// Applies the function to a number.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Unary::Sin => x.sin(),
            Unary::Cos => x.cos(),
            Unary::Tan => x.tan(),
            Unary::Asin => x.asin(),
            Unary::Acos => x.acos(),
            Unary::Atan => x.atan(),
            Unary::Sqrt => x.sqrt(),
            Unary::Exp => x.exp(),
            Unary::Ln => x.ln(),
            Unary::Abs => x.abs(),
            Unary::Sign => sign(x),
            Unary::Tanh => x.tanh(),
        }
    }

    /// Its name in formulas (as the spec's parser reads it), which is also the name of the
    /// `f64` method that computes it, except for `sign` (`f64::signum(0.0)` is 1: the emitter
    /// writes a helper).
    pub fn name(self) -> &'static str {
        match self {
            Unary::Sin => "sin",
            Unary::Cos => "cos",
            Unary::Tan => "tan",
            Unary::Asin => "asin",
            Unary::Acos => "acos",
            Unary::Atan => "atan",
            Unary::Sqrt => "sqrt",
            Unary::Exp => "exp",
            Unary::Ln => "ln",
            Unary::Abs => "abs",
            Unary::Sign => "sign",
            Unary::Tanh => "tanh",
        }
    }
}

/// `sign` with `sign(0) = 0` (unlike `f64::signum`).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x
    }
}

/// Functions of two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Binary {
    /// `atan2(y, x)`
    Atan2,
    /// minimum
    Min,
    /// maximum
    Max,
}

impl Binary {
    /// Applies the function to numbers.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Binary::Atan2 => a.atan2(b),
            Binary::Min => a.min(b),
            Binary::Max => a.max(b),
        }
    }
}

/// One node of the graph. Operands always have lower ids than the node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, stored as the bits of an `f64` (`-0.0` is stored as `0.0`).
    Const(u64),
    /// A variable: an index into the caller's variable layout.
    Var(u32),
    /// `a + b`, operands in id order.
    Add(Id, Id),
    /// `a - b`
    Sub(Id, Id),
    /// `a * b`, operands in id order.
    Mul(Id, Id),
    /// `a / b`
    Div(Id, Id),
    /// `-a`
    Neg(Id),
    /// `a^n` for an integer `n` other than 0 and 1.
    Powi(Id, i32),
    /// A function of one argument.
    Unary(Unary, Id),
    /// A function of two arguments.
    Binary(Binary, Id, Id),
}

/// The arena. Build expressions with its constructor methods; each returns the id of an existing
/// node when an identical one is already there.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    // Fx hashing: a node is a few integers, and interning is the hottest path of a derivation.
    index: FxHashMap<Node, Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the graph has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    fn intern(&mut self, node: Node) -> Id {
        // One probe of the table, found or not: interning is what a derivation spends its time on.
        let next = Id(self.nodes.len() as u32);
        match self.index.entry(node) {
            Entry::Occupied(e) => *e.get(),
            Entry::Vacant(e) => {
                e.insert(next);
                self.nodes.push(node);
                next
            }
        }
    }

    /// A constant.
    pub fn constant(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// The constant 0.
    pub fn zero(&mut self) -> Id {
        self.constant(0.0)
    }

    /// The constant 1.
    pub fn one(&mut self) -> Id {
        self.constant(1.0)
    }

    /// Variable number `index`.
    pub fn var(&mut self, index: u32) -> Id {
        self.intern(Node::Var(index))
    }

    /// The value of a constant node, if `id` is one.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// True when `id` is the constant `v`.
    pub fn is_const(&self, id: Id, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    /// `a + b`
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), _) => return b,
            (_, Some(0.0)) => return a,
            _ => {}
        }
        if let Node::Neg(x) = self.node(b) {
            return self.sub(a, x);
        }
        if let Node::Neg(x) = self.node(a) {
            return self.sub(b, x);
        }
        if a == b {
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a - b`
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (Some(0.0), _) => return self.neg(b),
            (_, Some(0.0)) => return a,
            _ => {}
        }
        if a == b {
            return self.zero();
        }
        if let Node::Neg(x) = self.node(b) {
            return self.add(a, x);
        }
        if let Node::Neg(x) = self.node(a) {
            let s = self.add(x, b);
            return self.neg(s);
        }
        self.intern(Node::Sub(a, b))
    }

    /// `-a`
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(bits) => self.constant(-f64::from_bits(bits)),
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `a * b`
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(c), _) => return self.scale(c, b),
            (_, Some(c)) => return self.scale(c, a),
            _ => {}
        }
        if let Node::Neg(x) = self.node(a) {
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Node::Neg(y) = self.node(b) {
            let p = self.mul(a, y);
            return self.neg(p);
        }
        if a == b {
            return self.powi(a, 2);
        }
        // `a * (1 / a)` is 1, as `a / a` is (the articulated-body recursion makes these).
        if self.is_reciprocal(a, b) || self.is_reciprocal(b, a) {
            return self.one();
        }
        self.intern(Node::Mul(a, b))
    }

    /// `c * x` for a constant `c`: folds `0`, `1`, `-1` and nested constant factors.
    fn scale(&mut self, c: f64, x: Id) -> Id {
        if c == 0.0 {
            return self.zero();
        }
        if c == 1.0 {
            return x;
        }
        if c == -1.0 {
            return self.neg(x);
        }
        match self.node(x) {
            Node::Neg(y) => self.scale(-c, y),
            Node::Mul(p, q) => {
                if let Some(k) = self.as_const(p) {
                    return self.scale(c * k, q);
                }
                if let Some(k) = self.as_const(q) {
                    return self.scale(c * k, p);
                }
                let k = self.constant(c);
                self.intern(Node::Mul(k.min(x), k.max(x)))
            }
            _ => {
                let k = self.constant(c);
                self.intern(Node::Mul(k.min(x), k.max(x)))
            }
        }
    }

    /// `a / b`
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let Some(y) = self.as_const(b) {
            if let Some(x) = self.as_const(a) {
                if y != 0.0 {
                    return self.constant(x / y);
                }
            } else if y == 1.0 {
                return a;
            } else if y == -1.0 {
                return self.neg(a);
            } else if y != 0.0 {
                return self.scale(1.0 / y, a);
            }
        }
        if self.is_const(a, 0.0) && !self.is_const(b, 0.0) {
            return a;
        }
        if a == b {
            return self.one();
        }
        if let Node::Neg(x) = self.node(a) {
            let q = self.div(x, b);
            return self.neg(q);
        }
        self.intern(Node::Div(a, b))
    }

    /// Whether `r` is the node `1 / x`.
    fn is_reciprocal(&self, r: Id, x: Id) -> bool {
        matches!(self.node(r), Node::Div(one, d) if d == x && self.is_const(one, 1.0))
    }

    /// `a^n` for an integer `n`.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        if n == 0 {
            return self.one();
        }
        if n == 1 {
            return a;
        }
        if let Some(x) = self.as_const(a) {
            return self.constant(x.powi(n));
        }
        if n == -1 {
            let one = self.one();
            return self.div(one, a);
        }
        match self.node(a) {
            Node::Powi(x, m) => self.powi(x, m * n),
            Node::Neg(x) if n % 2 == 0 => self.powi(x, n),
            _ => self.intern(Node::Powi(a, n)),
        }
    }

    /// `a^b` with a general exponent: integer constants become [`Graph::powi`], `0.5` a square
    /// root, anything else `exp(b ln a)`.
    pub fn pow(&mut self, a: Id, b: Id) -> Id {
        if let Some(e) = self.as_const(b) {
            if e.fract() == 0.0 && e.abs() <= 64.0 {
                return self.powi(a, e as i32);
            }
            if e == 0.5 {
                return self.unary(Unary::Sqrt, a);
            }
            if e == -0.5 {
                let s = self.unary(Unary::Sqrt, a);
                let one = self.one();
                return self.div(one, s);
            }
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x.powf(y));
        }
        let l = self.unary(Unary::Ln, a);
        let e = self.mul(b, l);
        self.unary(Unary::Exp, e)
    }

    /// A function of one argument, folded on constants and odd/even symmetry.
    pub fn unary(&mut self, f: Unary, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(f.apply(x));
        }
        if let Node::Neg(x) = self.node(a) {
            match f {
                Unary::Sin | Unary::Tan | Unary::Asin | Unary::Atan | Unary::Sign | Unary::Tanh => {
                    let y = self.unary(f, x);
                    return self.neg(y);
                }
                Unary::Cos | Unary::Abs => return self.unary(f, x),
                _ => {}
            }
        }
        self.intern(Node::Unary(f, a))
    }

    /// A function of two arguments, folded on constants.
    pub fn binary(&mut self, f: Binary, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(f.apply(x, y));
        }
        if a == b && f != Binary::Atan2 {
            return a;
        }
        self.intern(Node::Binary(f, a, b))
    }

    /// `sin(a)`
    pub fn sin(&mut self, a: Id) -> Id {
        self.unary(Unary::Sin, a)
    }

    /// `cos(a)`
    pub fn cos(&mut self, a: Id) -> Id {
        self.unary(Unary::Cos, a)
    }

    /// Sum of many terms (zeros vanish).
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let mut acc = self.zero();
        for &t in terms {
            acc = self.add(acc, t);
        }
        acc
    }

    /// `a*b + c*d + ...` for pairs, skipping zero products.
    pub fn dot(&mut self, pairs: &[(Id, Id)]) -> Id {
        let mut acc = self.zero();
        for &(a, b) in pairs {
            let p = self.mul(a, b);
            acc = self.add(acc, p);
        }
        acc
    }

    /// Evaluates one node given the values of its operands (used by the tape and by folding).
    pub fn eval_node(node: Node, vals: &dyn Fn(Id) -> f64, vars: &dyn Fn(u32) -> f64) -> f64 {
        match node {
            Node::Const(bits) => f64::from_bits(bits),
            Node::Var(i) => vars(i),
            Node::Add(a, b) => vals(a) + vals(b),
            Node::Sub(a, b) => vals(a) - vals(b),
            Node::Mul(a, b) => vals(a) * vals(b),
            Node::Div(a, b) => vals(a) / vals(b),
            Node::Neg(a) => -vals(a),
            Node::Powi(a, n) => vals(a).powi(n),
            Node::Unary(f, a) => f.apply(vals(a)),
            Node::Binary(f, a, b) => f.apply(vals(a), vals(b)),
        }
    }

    /// The operands of a node.
    pub fn operands(node: Node) -> impl Iterator<Item = Id> {
        let (a, b) = match node {
            Node::Const(_) | Node::Var(_) => (None, None),
            Node::Neg(a) | Node::Powi(a, _) | Node::Unary(_, a) => (Some(a), None),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Binary(_, a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    /// Every node reachable from `roots`, in increasing id order (a topological order).
    ///
    /// The work is proportional to the nodes visited (plus a bit per node of the graph when
    /// they are more than a few), so many small passes over a big graph (one derivative per
    /// matrix entry) stay cheap.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        const SMALL: usize = 64;
        let mut small: Vec<Id> = Vec::new();
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if small.contains(&id) {
                continue;
            }
            if small.len() == SMALL {
                return self.reachable_large(roots);
            }
            small.push(id);
            stack.extend(Graph::operands(self.node(id)));
        }
        small.sort_unstable();
        small
    }

    /// [`Graph::reachable`] with a bit per node of the graph for the visited set.
    fn reachable_large(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = vec![0u64; self.nodes.len().div_ceil(64)];
        let mut stack: Vec<Id> = roots.to_vec();
        let mut count = 0;
        while let Some(id) = stack.pop() {
            let (word, bit) = (id.index() / 64, 1u64 << (id.index() % 64));
            if seen[word] & bit != 0 {
                continue;
            }
            seen[word] |= bit;
            count += 1;
            stack.extend(Graph::operands(self.node(id)));
        }
        let mut out = Vec::with_capacity(count);
        for (w, &bits) in seen.iter().enumerate() {
            let mut bits = bits;
            while bits != 0 {
                out.push(Id((w * 64) as u32 + bits.trailing_zeros()));
                bits &= bits - 1;
            }
        }
        out
    }

    /// Replaces variables by expressions throughout `roots` (memoized over the DAG).
    pub fn substitute(&mut self, roots: &[Id], map: &HashMap<u32, Id>) -> Vec<Id> {
        let order = self.reachable(roots);
        // Indexed by id: operands come before their users, so each is filled when read.
        let mut new: Vec<Id> = vec![Id(u32::MAX); order.last().map_or(0, |l| l.index() + 1)];
        for id in order {
            let n = self.node(id);
            let r = |x: Id| new[x.index()];
            let out = match n {
                Node::Const(_) => id,
                Node::Var(v) => map.get(&v).copied().unwrap_or(id),
                Node::Add(a, b) => self.add(r(a), r(b)),
                Node::Sub(a, b) => self.sub(r(a), r(b)),
                Node::Mul(a, b) => self.mul(r(a), r(b)),
                Node::Div(a, b) => self.div(r(a), r(b)),
                Node::Neg(a) => self.neg(r(a)),
                Node::Powi(a, k) => self.powi(r(a), k),
                Node::Unary(f, a) => self.unary(f, r(a)),
                Node::Binary(f, a, b) => self.binary(f, r(a), r(b)),
            };
            new[id.index()] = out;
        }
        roots.iter().map(|r| new[r.index()]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b);
        let s1 = g.add(a, x);
        let s2 = g.add(x, b);
        assert_eq!(s1, s2);
    }

    #[test]
    fn cheap_identities_fold() {
        let mut g = Graph::new();
        let x = g.var(0);
        let (zero, one) = (g.zero(), g.one());
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.add(x, zero), x);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.sub(x, x), zero);
        assert_eq!(g.sin(zero), zero);
        assert_eq!(g.cos(zero), one);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let six = g.mul(two, three);
        assert!(g.is_const(six, 6.0));
        let sx = g.sin(nx);
        let s = g.sin(x);
        assert_eq!(sx, g.neg(s));
    }

    #[test]
    fn integer_powers_combine() {
        let mut g = Graph::new();
        let x = g.var(0);
        let x2 = g.mul(x, x);
        assert_eq!(g.node(x2), Node::Powi(x, 2));
        let x6 = g.powi(x2, 3);
        assert_eq!(g.node(x6), Node::Powi(x, 6));
    }

    #[test]
    fn nested_constant_factors_fold() {
        let mut g = Graph::new();
        let x = g.var(0);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let a = g.mul(two, x);
        let b = g.mul(three, a);
        let six = g.constant(6.0);
        assert_eq!(b, g.mul(six, x));
    }

    #[test]
    fn substitution_rebuilds_and_simplifies() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let e = g.mul(x, y);
        let zero = g.zero();
        let out = g.substitute(&[e], &HashMap::from([(1, zero)]));
        assert_eq!(out[0], zero);
    }
}
