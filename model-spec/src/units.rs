//! Unit strings: the vocabulary and grammar a spec's `unit` fields (and a scenario's display
//! units) are written in, parsed into a [`Unit`] (a scale to SI and a dimension), and the
//! conversion factor between two compatible units ([`conversion_factor`]).
//!
//! Grammar ([`UNIT_GRAMMAR`]): factors joined by a space, `*` or `·` (a product) or `/`
//! (divides by the one factor after it), each a symbol of [`SYMBOLS`] with an optional integer
//! power `^n`; `1` or the empty string is dimensionless. So `N m s/rad`, `kg m^2`, `ft/s^2`,
//! `slug ft^2`, `1/s`.
//!
//! Angles are a dimension of their own here (as in MATLAB's and Modelica's unit checks), so
//! `rad`, `deg` and `arcsec` convert into each other but not into a dimensionless `1`.

use crate::suggest::did_you_mean;

/// Dimension exponents of length, mass, time, angle, electric current.
type Dimension = [i8; 5];

const L: Dimension = [1, 0, 0, 0, 0];
const M: Dimension = [0, 1, 0, 0, 0];
const T: Dimension = [0, 0, 1, 0, 0];
const ANGLE: Dimension = [0, 0, 0, 1, 0];
const CURRENT: Dimension = [0, 0, 0, 0, 1];
const NONE: Dimension = [0; 5];
const FORCE: Dimension = [1, 1, -2, 0, 0];
const ENERGY: Dimension = [2, 1, -2, 0, 0];
const POWER: Dimension = [2, 1, -3, 0, 0];
const VOLTAGE: Dimension = [2, 1, -3, 0, -1];
const RESISTANCE: Dimension = [2, 1, -3, 0, -2];

/// One foot in metres.
const FOOT: f64 = 0.3048;
/// One pound-force in newtons.
const POUND_FORCE: f64 = 4.4482216152605;

/// The known unit symbols: `(symbol, value in SI units, what it is)`.
pub const SYMBOLS: &[(&str, f64, &str)] = &[
    ("m", 1.0, "metre"),
    ("mm", 1e-3, "millimetre"),
    ("cm", 1e-2, "centimetre"),
    ("km", 1e3, "kilometre"),
    ("um", 1e-6, "micrometre"),
    ("ft", FOOT, "foot"),
    ("in", 0.0254, "inch"),
    ("kg", 1.0, "kilogram"),
    ("slug", POUND_FORCE / FOOT, "slug (lb s^2/ft)"),
    ("s", 1.0, "second"),
    ("ms", 1e-3, "millisecond"),
    ("us", 1e-6, "microsecond"),
    ("min", 60.0, "minute"),
    ("h", 3600.0, "hour"),
    ("Hz", 1.0, "hertz (1/s)"),
    ("rad", 1.0, "radian"),
    ("mrad", 1e-3, "milliradian"),
    ("urad", 1e-6, "microradian"),
    ("deg", std::f64::consts::PI / 180.0, "degree"),
    ("arcmin", std::f64::consts::PI / 10_800.0, "arc minute"),
    ("arcsec", std::f64::consts::PI / 648_000.0, "arc second"),
    ("rev", std::f64::consts::TAU, "revolution"),
    ("N", 1.0, "newton"),
    ("mN", 1e-3, "millinewton"),
    ("lb", POUND_FORCE, "pound-force"),
    ("lbf", POUND_FORCE, "pound-force"),
    ("oz", POUND_FORCE / 16.0, "ounce-force"),
    ("J", 1.0, "joule"),
    ("W", 1.0, "watt"),
    ("A", 1.0, "ampere"),
    ("V", 1.0, "volt"),
    ("ohm", 1.0, "ohm"),
];

/// Names often written for a symbol, for the "did you mean" of an unknown one.
const ALIASES: &[(&str, &str)] = &[
    ("sec", "s"),
    ("second", "s"),
    ("seconds", "s"),
    ("meter", "m"),
    ("metre", "m"),
    ("meters", "m"),
    ("metres", "m"),
    ("feet", "ft"),
    ("degree", "deg"),
    ("degrees", "deg"),
    ("radian", "rad"),
    ("radians", "rad"),
    ("lbs", "lb"),
    ("Nm", "N m"),
    ("µm", "um"),
    ("µrad", "urad"),
    ("µs", "us"),
];

/// ` (did you mean `…`?)` for an unknown symbol: its alias, or the nearest symbols.
fn hint(symbol: &str) -> String {
    match ALIASES.iter().find(|(a, _)| *a == symbol) {
        Some((_, s)) => format!(" (did you mean `{s}`?)"),
        None => did_you_mean(symbol, SYMBOLS.iter().map(|(s, _, _)| *s)),
    }
}

/// The dimension of a symbol of [`SYMBOLS`].
fn dimension_of(symbol: &str) -> Dimension {
    match symbol {
        "m" | "mm" | "cm" | "km" | "um" | "ft" | "in" => L,
        "kg" | "slug" => M,
        "s" | "ms" | "us" | "min" | "h" => T,
        "Hz" => [0, 0, -1, 0, 0],
        "rad" | "mrad" | "urad" | "deg" | "arcmin" | "arcsec" | "rev" => ANGLE,
        "N" | "mN" | "lb" | "lbf" | "oz" => FORCE,
        "J" => ENERGY,
        "W" => POWER,
        "A" => CURRENT,
        "V" => VOLTAGE,
        "ohm" => RESISTANCE,
        _ => NONE,
    }
}

/// How unit strings are written, for messages.
pub const UNIT_GRAMMAR: &str = "a unit is symbols joined by a space, `*` or `·` (product) or \
    `/` (divides by the one symbol after it), each with an optional integer power `^n`, e.g. \
    `N m s/rad`, `kg m^2`, `ft/s^2`; `1` or empty is dimensionless";

/// A parsed unit: its value in SI units (with the radian for angles) and its dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// One of this unit in SI units (`deg` → π/180, `ft lb` → 0.3048 · 4.448…).
    pub scale: f64,
    dimension: Dimension,
}

impl Unit {
    /// Whether a value in this unit converts into `other` (same dimension).
    pub fn compatible(&self, other: &Unit) -> bool {
        self.dimension == other.dimension
    }
}

/// Why a unit string is not understood.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UnitError {
    /// A symbol not in the vocabulary.
    #[error("unknown unit `{symbol}`{within}{hint}; known units: {known}; {UNIT_GRAMMAR}")]
    UnknownSymbol {
        /// The whole unit string as `in ...` (quoted) when it is more than the symbol; else empty.
        within: String,
        /// The symbol not understood.
        symbol: String,
        /// ` (did you mean `…`?)` or empty.
        hint: String,
        /// The known symbols, comma separated.
        known: String,
    },
    /// The string does not follow the grammar (an empty factor, a bad power).
    #[error("cannot read the unit `{text}`: {problem}; {UNIT_GRAMMAR}")]
    Malformed {
        /// The whole unit string.
        text: String,
        /// What is wrong.
        problem: String,
    },
    /// Two units of different dimensions.
    #[error("`{from}` cannot be converted to `{to}`: they measure different quantities")]
    Incompatible {
        /// The unit converted from.
        from: String,
        /// The unit asked for.
        to: String,
    },
}

/// Parses `text` by the grammar of [`UNIT_GRAMMAR`].
pub fn parse_unit(text: &str) -> Result<Unit, UnitError> {
    let mut unit = Unit {
        scale: 1.0,
        dimension: NONE,
    };
    for (symbol, exponent) in factors(text)? {
        let scale = SYMBOLS
            .iter()
            .find(|(s, _, _)| *s == symbol)
            .map_or(1.0, |&(_, scale, _)| scale);
        unit.scale *= scale.powi(exponent);
        for (d, s) in unit.dimension.iter_mut().zip(dimension_of(symbol)) {
            *d += s * exponent as i8;
        }
    }
    Ok(unit)
}

/// The unit of `num` divided by `den`, written by the grammar with like symbols combined:
/// `quotient("rad", "s")` is `rad/s`, `quotient("rad/s", "s")` is `rad/s^2`,
/// `quotient("rad", "N m")` is `rad/N/m`, and `quotient("", "s")` is `1/s`. It names the unit of
/// a state's derivative (`d/dt θ` in `rad/s`) and of a transfer function's gain.
pub fn quotient(num: &str, den: &str) -> Result<String, UnitError> {
    let mut combined: Vec<(&str, i32)> = Vec::new();
    let inverted = factors(den)?.into_iter().map(|(s, p)| (s, -p));
    for (symbol, power) in factors(num)?.into_iter().chain(inverted) {
        match combined.iter_mut().find(|(s, _)| *s == symbol) {
            Some((_, p)) => *p += power,
            None => combined.push((symbol, power)),
        }
    }
    let written = |s: &str, p: i32| match p {
        1 => s.to_string(),
        p => format!("{s}^{p}"),
    };
    let above: Vec<String> = combined
        .iter()
        .filter(|(_, p)| *p > 0)
        .map(|&(s, p)| written(s, p))
        .collect();
    let below: String = combined
        .iter()
        .filter(|(_, p)| *p < 0)
        .map(|&(s, p)| format!("/{}", written(s, -p)))
        .collect();
    Ok(match (above.is_empty(), below.is_empty()) {
        (true, true) => String::new(),
        (true, false) => format!("1{below}"),
        _ => format!("{}{below}", above.join(" ")),
    })
}

/// The factors of `text` as (symbol, signed power) in written order, each symbol known; `1` and
/// the empty string have none.
fn factors(text: &str) -> Result<Vec<(&'static str, i32)>, UnitError> {
    let malformed = |problem: &str| UnitError::Malformed {
        text: text.to_string(),
        problem: problem.to_string(),
    };
    let mut out = Vec::new();
    let trimmed = text.trim();
    if trimmed.is_empty() || trimmed == "1" {
        return Ok(out);
    }
    // Split into (sign, factor) pairs: `/` makes the next factor's sign negative.
    let spaced = trimmed.replace(['*', '·'], " ").replace('/', " / ");
    let mut sign = 1i32;
    let mut expect_factor = true;
    for word in spaced.split_whitespace() {
        if word == "/" {
            if expect_factor {
                return Err(malformed("a `/` without a factor before it"));
            }
            sign = -1;
            expect_factor = true;
            continue;
        }
        let (symbol, power) = match word.split_once('^') {
            None => (word, 1i32),
            Some((s, p)) => {
                let p: i32 = p
                    .parse()
                    .ok()
                    .filter(|p: &i32| p.abs() <= 12 && *p != 0)
                    .ok_or_else(|| malformed(&format!("`^{p}` is not a power from -12 to 12")))?;
                (s, p)
            }
        };
        if symbol == "1" {
            if power != 1 {
                return Err(malformed("`1` takes no power"));
            }
        } else {
            let Some(&(known, _, _)) = SYMBOLS.iter().find(|(s, _, _)| *s == symbol) else {
                return Err(UnitError::UnknownSymbol {
                    within: if symbol == trimmed {
                        String::new()
                    } else {
                        format!(" in `{text}`")
                    },
                    symbol: symbol.to_string(),
                    hint: hint(symbol),
                    known: SYMBOLS
                        .iter()
                        .map(|(s, _, _)| *s)
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            };
            out.push((known, sign * power));
        }
        sign = 1;
        expect_factor = false;
    }
    if expect_factor {
        return Err(malformed("it ends in `/`"));
    }
    Ok(out)
}

/// The factor that turns a value in `from` into the same quantity in `to` (`rad` → `arcsec`:
/// 206264.806…); fails when either does not parse or they measure different quantities.
pub fn conversion_factor(from: &str, to: &str) -> Result<f64, UnitError> {
    let (a, b) = (parse_unit(from)?, parse_unit(to)?);
    if !a.compatible(&b) {
        return Err(UnitError::Incompatible {
            from: from.to_string(),
            to: to.to_string(),
        });
    }
    Ok(a.scale / b.scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs()
    }

    #[test]
    fn products_quotients_and_powers_multiply_out() {
        let u = parse_unit("N m s/rad").unwrap();
        assert_eq!(u.dimension, [2, 1, -1, -1, 0]);
        assert_eq!(parse_unit("kg m^2").unwrap().dimension, [2, 1, 0, 0, 0]);
        assert_eq!(parse_unit("m/s^2").unwrap(), parse_unit("m*s^-2").unwrap());
        assert_eq!(parse_unit("m/s/s").unwrap(), parse_unit("m s^-2").unwrap());
        assert!(
            parse_unit("N·m")
                .unwrap()
                .compatible(&parse_unit("J").unwrap())
        );
        assert_eq!(parse_unit("1/s").unwrap().dimension, [0, 0, -1, 0, 0]);
        assert_eq!(parse_unit("").unwrap().dimension, NONE);
        assert_eq!(parse_unit("1").unwrap().scale, 1.0);
    }

    #[test]
    fn imperial_units_convert_by_their_definitions() {
        // 1 slug ft^2 = (4.4482216152605 / 0.3048) kg · 0.3048² m² = 1.3558179483314 kg m^2
        assert!(close(
            conversion_factor("slug ft^2", "kg m^2").unwrap(),
            1.3558179483314004
        ));
        assert!(close(
            conversion_factor("ft lb", "N m").unwrap(),
            1.3558179483314004
        ));
        assert!(close(conversion_factor("ft/s^2", "m/s^2").unwrap(), 0.3048));
        assert!(close(conversion_factor("lb", "slug ft/s^2").unwrap(), 1.0));
    }

    #[test]
    fn angles_convert_into_each_other_but_not_into_lengths_or_numbers() {
        assert!(close(
            conversion_factor("rad", "arcsec").unwrap(),
            206_264.806_247_096_36
        ));
        assert!(close(conversion_factor("deg", "arcsec").unwrap(), 3600.0));
        assert!(close(
            conversion_factor("rad/s", "deg/s").unwrap(),
            57.295_779_513_082_32
        ));
        for (a, b) in [
            ("rad", "m"),
            ("rad", "1"),
            ("N m", "N m/rad"),
            ("Hz", "rad/s"),
        ] {
            let e = conversion_factor(a, b).unwrap_err();
            assert!(
                matches!(e, UnitError::Incompatible { .. }),
                "{a} → {b}: {e}"
            );
        }
    }

    #[test]
    fn an_unknown_symbol_is_named_with_a_suggestion_and_the_vocabulary() {
        let e = parse_unit("kg mm^2 / sec").unwrap_err().to_string();
        assert!(
            e.starts_with("unknown unit `sec` in `kg mm^2 / sec`"),
            "{e}"
        );
        assert!(e.contains("did you mean `s`"), "{e}");
        assert!(e.contains("arcsec") && e.contains("slug"), "{e}");
        let e = parse_unit("radd/s").unwrap_err().to_string();
        assert!(e.contains("did you mean `rad`"), "{e}");
        let e = parse_unit("Nm").unwrap_err().to_string();
        assert!(
            e.starts_with("unknown unit `Nm` (did you mean `N m`?)"),
            "{e}"
        );
    }

    #[test]
    fn a_quotient_is_written_by_the_grammar_and_means_the_division() {
        for (num, den, written) in [
            ("rad", "s", "rad/s"),
            ("rad/s", "s", "rad/s^2"),
            ("ft/s^2", "s", "ft/s^3"),
            ("", "s", "1/s"),
            ("1", "s", "1/s"),
            ("rad", "N m", "rad/N/m"),
            ("rad", "N m/rad", "rad^2/N/m"),
            ("N m", "N m", ""),
            ("kg m^2", "s", "kg m^2/s"),
        ] {
            let q = quotient(num, den).unwrap();
            assert_eq!(q, written, "{num} / ({den})");
            // What it means, by the parser: the scales and dimensions divide.
            let (a, b, c) = (
                parse_unit(num).unwrap(),
                parse_unit(den).unwrap(),
                parse_unit(&q).unwrap(),
            );
            assert!(close(c.scale, a.scale / b.scale), "{q}");
            let dims: Vec<i8> = a
                .dimension
                .iter()
                .zip(b.dimension)
                .map(|(x, y)| x - y)
                .collect();
            assert_eq!(c.dimension.to_vec(), dims, "{q}");
        }
        assert!(quotient("rad", "sec").is_err());
    }

    #[test]
    fn malformed_strings_say_what_is_wrong() {
        for bad in ["m/", "m^x", "m^0", "/ s", "m // s", "1^2"] {
            let e = parse_unit(bad).unwrap_err();
            assert!(matches!(e, UnitError::Malformed { .. }), "`{bad}` gave {e}");
        }
    }
}
