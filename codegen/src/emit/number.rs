//! Numbers as the report's printers write them: exactly, and short.

/// A number as text: integers without a fraction, others in Rust's shortest round-trip form
/// (`0.5`, `1e-7`), so that reading the text back gives the same value.
pub fn number(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// For a positive multiplier `c` whose reciprocal `k` is a short number written much shorter
/// (`1/32.2` is `0.031055900621118012`), `k`: printers write `x / 32.2` for `c * x`, which reads
/// as the spec wrote it.
pub fn short_reciprocal(c: f64) -> Option<f64> {
    if c <= 0.0 || !c.is_finite() {
        return None;
    }
    let text = number(1.0 / c);
    let back: f64 = text.parse().ok()?;
    (text.len() <= 8 && text.len() + 2 < number(c).len() && 1.0 / back == c).then_some(back)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_so_that_they_read_back_exactly() {
        for v in [2.0, -3.0, 0.5, 1e-7, 32.2, 1.0 / 32.2, 1e300] {
            assert_eq!(number(v).parse::<f64>().unwrap(), v, "{}", number(v));
        }
        assert_eq!(number(2.0), "2");
        assert_eq!(number(-0.25), "-0.25");
    }

    #[test]
    fn a_reciprocal_of_a_short_number_is_recognized() {
        assert_eq!(short_reciprocal(1.0 / 32.2), Some(32.2));
        assert_eq!(short_reciprocal(1.0 / 1.2e-5), Some(1.2e-5));
        // `0.5 * x` is as short as `x / 2`.
        assert_eq!(short_reciprocal(0.5), None);
        assert_eq!(short_reciprocal(0.123456789), None);
        assert_eq!(short_reciprocal(3.0), None);
    }
}
