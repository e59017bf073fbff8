//! Sign folding of scheduled terms: negations and negative numbers move outwards through
//! products and quotients and are absorbed by the sums they meet (`a - (-b)` is `a + b`,
//! `a * -c + -d * b` is `-(a * c) - d * b`). Every rewrite is exact in floating point: negation
//! commutes with rounding, and `a - b` is `a + (-b)` by definition, so the folded term computes
//! bit for bit what the graph does (signed zeros included: `-a + -b` becomes `-a - b`, not
//! `-(a + b)`).

use super::schedule::Term;

/// `term` with its signs folded: no `x + -y`, `x - -y`, `--x`, `x * -y` or `-x + y`; a
/// negation left over sits on a number when the term has one in a product (`-2 * x`), else in
/// front (`-(a * b)`).
pub fn fold_signs(term: Term) -> Term {
    let (neg, mag) = fold(term);
    signed(neg, mag)
}

/// `(negative, magnitude)`: the term is `-magnitude` when `negative`.
fn fold(term: Term) -> (bool, Term) {
    let b = Box::new;
    match term {
        Term::Num(v) if v < 0.0 => (true, Term::Num(-v)),
        Term::Num(_) | Term::Var(_) | Term::Temp(_) => (false, term),
        Term::Neg(a) => {
            let (n, m) = fold(*a);
            (!n, m)
        }
        Term::Mul(a, c) => {
            let ((na, ma), (nc, mc)) = (fold(*a), fold(*c));
            (na != nc, Term::Mul(b(ma), b(mc)))
        }
        Term::Div(a, c) => {
            let ((na, ma), (nc, mc)) = (fold(*a), fold(*c));
            (na != nc, Term::Div(b(ma), b(mc)))
        }
        Term::Add(a, c) => {
            let ((na, ma), (nc, mc)) = (fold(*a), fold(*c));
            match (na, nc) {
                (false, false) => (false, Term::Add(b(ma), b(mc))),
                (false, true) => (false, Term::Sub(b(ma), b(mc))),
                // -a + b = b - a
                (true, false) => (false, Term::Sub(b(mc), b(ma))),
                // -a + -b = -a - b (not -(a + b), which differs in the sign of a zero sum)
                (true, true) => (false, Term::Sub(b(signed(true, ma)), b(mc))),
            }
        }
        Term::Sub(a, c) => {
            let ((na, ma), (nc, mc)) = (fold(*a), fold(*c));
            match (na, nc) {
                (false, false) => (false, Term::Sub(b(ma), b(mc))),
                (false, true) => (false, Term::Add(b(ma), b(mc))),
                (true, false) => (false, Term::Sub(b(signed(true, ma)), b(mc))),
                // -a - -b = b - a
                (true, true) => (false, Term::Sub(b(mc), b(ma))),
            }
        }
        // Through calls and powers the sign stays where it is.
        Term::Powi(a, n) => (false, Term::Powi(b(fold_signs(*a)), n)),
        Term::Unary(f, a) => (false, Term::Unary(f, b(fold_signs(*a)))),
        Term::Binary(f, a, c) => (false, Term::Binary(f, b(fold_signs(*a)), b(fold_signs(*c)))),
    }
}

/// `magnitude`, negated when `neg`: onto a number factor if the product has one, else `-m`.
fn signed(neg: bool, magnitude: Term) -> Term {
    if !neg {
        return magnitude;
    }
    match negate_factor(magnitude) {
        Ok(t) => t,
        Err(m) => Term::Neg(Box::new(m)),
    }
}

/// The product or quotient `t` with one number in it negated (`-(2 x)` is `-2 x`, `-(x 2)` is
/// `-2 x`, `-(x (y / 2))` is `x (y / -2)`), or `t` back when it has none: the number a folded sign came from is always found, so folding never
/// adds a negation to the code. Numerators and factors are tried before divisors.
fn negate_factor(t: Term) -> Result<Term, Term> {
    let b = Box::new;
    match t {
        Term::Num(v) => Ok(Term::Num(-v)),
        Term::Mul(a, c) => match negate_factor(*a) {
            Ok(a) => Ok(Term::Mul(b(a), c)),
            Err(a) => match *c {
                // x * k = k * x (multiplication commutes exactly)
                Term::Num(k) => Ok(Term::Mul(b(Term::Num(-k)), b(a))),
                c => match negate_factor(c) {
                    Ok(c) => Ok(Term::Mul(b(a), b(c))),
                    Err(c) => Err(Term::Mul(b(a), b(c))),
                },
            },
        },
        Term::Div(a, c) => match negate_factor(*a) {
            Ok(a) => Ok(Term::Div(b(a), c)),
            Err(a) => match negate_factor(*c) {
                Ok(c) => Ok(Term::Div(b(a), b(c))),
                Err(c) => Err(Term::Div(b(a), b(c))),
            },
        },
        t => Err(t),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(i: u32) -> Box<Term> {
        Box::new(Term::Var(i))
    }
    fn n(x: f64) -> Box<Term> {
        Box::new(Term::Num(x))
    }
    fn neg(t: Box<Term>) -> Box<Term> {
        Box::new(Term::Neg(t))
    }

    #[test]
    fn subtracting_a_negative_adds() {
        let t = Term::Sub(v(1), Box::new(Term::Mul(n(-9.80665), v(2))));
        assert_eq!(
            fold_signs(t),
            Term::Add(v(1), Box::new(Term::Mul(n(9.80665), v(2))))
        );
    }

    #[test]
    fn a_sum_of_negative_products_becomes_a_difference() {
        // a * -c + -d * b
        let t = Term::Add(
            Box::new(Term::Mul(v(1), neg(v(3)))),
            Box::new(Term::Mul(neg(v(4)), v(2))),
        );
        let want = Term::Sub(
            Box::new(Term::Neg(Box::new(Term::Mul(v(1), v(3))))),
            Box::new(Term::Mul(v(4), v(2))),
        );
        assert_eq!(fold_signs(t), want);
    }

    #[test]
    fn a_leftover_sign_goes_onto_a_number() {
        let t = Term::Mul(v(1), n(-2.0));
        assert_eq!(fold_signs(t), Term::Mul(n(-2.0), v(1)));
        let t = Term::Neg(Box::new(Term::Div(n(3.0), v(1))));
        assert_eq!(fold_signs(t), Term::Div(n(-3.0), v(1)));
        assert_eq!(fold_signs(Term::Neg(neg(v(1)))), Term::Var(1));
    }

    #[test]
    fn folded_terms_compute_the_same_bits() {
        fn eval(t: &Term, x: &[f64]) -> f64 {
            match t {
                Term::Num(v) => *v,
                Term::Var(i) => x[*i as usize],
                Term::Temp(_) => unreachable!(),
                Term::Add(a, b) => eval(a, x) + eval(b, x),
                Term::Sub(a, b) => eval(a, x) - eval(b, x),
                Term::Mul(a, b) => eval(a, x) * eval(b, x),
                Term::Div(a, b) => eval(a, x) / eval(b, x),
                Term::Neg(a) => -eval(a, x),
                _ => unreachable!(),
            }
        }
        let terms = [
            Term::Add(neg(v(0)), neg(v(1))),
            Term::Sub(neg(v(0)), v(1)),
            Term::Sub(neg(v(0)), neg(v(1))),
            Term::Add(neg(v(0)), v(1)),
            Term::Add(
                Box::new(Term::Mul(v(0), n(-3.0))),
                Box::new(Term::Div(neg(v(1)), v(0))),
            ),
        ];
        for t in terms {
            let f = fold_signs(t.clone());
            for x in [
                [0.0, 0.0],
                [-0.0, 0.0],
                [0.0, -0.0],
                [1.5, -2.25],
                [-0.1, 0.3],
            ] {
                assert_eq!(
                    eval(&t, &x).to_bits(),
                    eval(&f, &x).to_bits(),
                    "{t:?} at {x:?}"
                );
            }
        }
    }
}
