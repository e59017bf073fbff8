//! [`AxisLabels`]: how one axis prints its tick values, chosen from the ticks themselves so
//! that every label is short and exact: plain decimals for ordinary magnitudes, a common
//! multiplier (`×10⁻⁸`, shown once beside the axis title) for very small or very large ones,
//! and a common offset (`+ 1000`) when the ticks differ only far behind the decimal point.
//! Every tick reads `label × 10^exponent + offset`.

/// Labels of plain decimals are used while the largest tick magnitude is within
/// `10^PLAIN_MIN..10^(PLAIN_MAX + 1)`; outside, a multiplier `×10^exponent`.
const PLAIN_MIN: i32 = -2;
const PLAIN_MAX: i32 = 4;

/// An offset is taken out once the ticks would need more than this many significant digits.
const MAX_DIGITS: f64 = 6.0;

/// How an axis prints its ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisLabels {
    /// Every tick is `label × 10^exponent + offset`.
    pub exponent: i32,
    /// See `exponent`.
    pub offset: f64,
    /// Decimals of every label.
    pub decimals: usize,
}

impl AxisLabels {
    /// The labels for `ticks` (ascending, as the axis draws them) on an axis spanning `range`.
    pub fn for_ticks(ticks: &[f64], range: (f64, f64)) -> Self {
        let ticks: Vec<f64> = ticks.iter().copied().filter(|v| v.is_finite()).collect();
        let (lo, hi) = if range.0.is_finite() && range.1.is_finite() {
            (range.0.min(range.1), range.0.max(range.1))
        } else {
            (-1.0, 1.0)
        };
        let step = ticks
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() {
            step
        } else if hi > lo {
            hi - lo
        } else {
            lo.abs().max(1.0)
        };
        let largest = lo.abs().max(hi.abs());
        let offset = if largest / step > 10f64.powf(MAX_DIGITS) {
            // Round the middle to a power of ten above the span: the ticks then differ from
            // it by about the span.
            let q = 10f64.powf(((hi - lo).max(step)).log10().floor() + 1.0);
            let mid = 0.5 * (lo + hi);
            (mid / q).round() * q
        } else {
            0.0
        };
        let residual = ticks
            .iter()
            .map(|v| (v - offset).abs())
            .fold(0.0, f64::max)
            .max(step);
        let order = residual.log10().floor() as i32;
        let exponent = if (PLAIN_MIN..=PLAIN_MAX).contains(&order) {
            0
        } else {
            order
        };
        let unit = 10f64.powi(exponent);
        // The fewest decimals that write every tick exactly (to a millionth of a step).
        let scaled_step = step / unit;
        let decimals = (0..=12)
            .find(|&d| {
                let f = 10f64.powi(d);
                ticks.iter().all(|v| {
                    let x = (v - offset) / unit * f;
                    (x - x.round()).abs() <= 1e-6 * scaled_step * f
                })
            })
            .unwrap_or(12) as usize;
        Self {
            exponent,
            offset,
            decimals,
        }
    }

    /// The label of the tick at `v`.
    pub fn label(&self, v: f64) -> String {
        let x = (v - self.offset) / 10f64.powi(self.exponent);
        let d = self.decimals;
        let text = format!("{x:.d$}");
        // No "-0" or "-0.0".
        if text.parse::<f64>() == Ok(0.0) {
            format!("{:.d$}", 0.0)
        } else {
            text
        }
    }

    /// What the axis title adds for the multiplier and the offset, e.g. `×10⁻⁸` or
    /// `×10⁻³ + 1000`; `None` for plain labels.
    pub fn annotation(&self) -> Option<String> {
        let mut parts = Vec::new();
        if self.exponent != 0 {
            parts.push(format!("×10{}", superscript(self.exponent)));
        }
        if self.offset != 0.0 {
            parts.push(format!(
                "{} {}",
                if self.offset < 0.0 { "−" } else { "+" },
                number(self.offset.abs())
            ));
        }
        (!parts.is_empty()).then(|| parts.join(" "))
    }
}

/// `n` in superscript digits: `⁻⁸`, `¹²`.
pub fn superscript(n: i32) -> String {
    let digits = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if n < 0 {
        out.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        out.push(digits[c.to_digit(10).unwrap_or(0) as usize]);
    }
    out
}

/// A number written briefly: its shortest exact form, in scientific notation when that is
/// over six characters and shorter.
fn number(v: f64) -> String {
    let plain = format!("{v}");
    let sci = format!("{v:e}");
    if plain.len() > 6 && sci.len() < plain.len() {
        sci
    } else {
        plain
    }
}

#[cfg(test)]
mod tests {
    use super::{AxisLabels, superscript};
    use plotters::coord::ranged1d::Ranged;
    use plotters::coord::types::RangedCoordf64;

    /// The ticks plotters draws on `lo..hi` with at most `n` labels.
    fn plotters_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        RangedCoordf64::from(lo..hi).key_points(n)
    }

    /// Every label reads back as its tick, and is at most `max_len` characters.
    fn check_round_trip(lo: f64, hi: f64, max_len: usize) -> AxisLabels {
        let ticks = plotters_ticks(lo, hi, 8);
        assert!(ticks.len() >= 2, "{ticks:?}");
        let labels = AxisLabels::for_ticks(&ticks, (lo, hi));
        let step = ticks[1] - ticks[0];
        for &t in &ticks {
            let text = labels.label(t);
            let back: f64 = text.parse().unwrap();
            let value = back * 10f64.powi(labels.exponent) + labels.offset;
            assert!(
                (value - t).abs() <= 1e-6 * step,
                "{lo}..{hi}: tick {t} labelled {text} reads {value} ({labels:?})"
            );
            assert!(text.chars().count() <= max_len, "{lo}..{hi}: {text}");
        }
        let texts: Vec<String> = ticks.iter().map(|&t| labels.label(t)).collect();
        let mut unique = texts.clone();
        unique.dedup();
        assert_eq!(unique, texts, "labels repeat");
        labels
    }

    #[test]
    fn tiny_values_get_a_multiplier_not_a_run_of_zeros() {
        // θ₂ of the balloon disturbance: up to 1.8e-8 rad.
        let labels = check_round_trip(-1e-9, 1.9e-8, 5);
        assert_eq!(labels.exponent, -8);
        assert_eq!(labels.annotation().as_deref(), Some("×10⁻⁸"));
        let ticks = plotters_ticks(-1e-9, 1.9e-8, 8);
        let texts: Vec<String> = ticks.iter().map(|&t| labels.label(t)).collect();
        assert!(texts.contains(&"1.0".to_string()), "{texts:?}");
        assert!(!texts.iter().any(|t| t.contains("000")), "{texts:?}");
    }

    #[test]
    fn ordinary_ranges_are_plain_decimals() {
        let labels = check_round_trip(-0.055, 0.055, 6);
        assert_eq!((labels.exponent, labels.offset), (0, 0.0));
        assert_eq!(labels.annotation(), None);
        assert_eq!(labels.label(0.02), "0.02");
        let t = check_round_trip(0.0, 15.0, 3);
        assert_eq!(t.label(4.0), "4");
        check_round_trip(-0.00055, 0.0026, 7);
        check_round_trip(-32.0, 21.0, 3);
    }

    #[test]
    fn large_values_and_narrow_ranges_far_from_zero() {
        let big = check_round_trip(0.0, 3.2e7, 4);
        assert_eq!(big.exponent, 7);
        // A span of 1e-6 around 1000: an offset, then a multiplier.
        let narrow = check_round_trip(1000.0 - 4e-7, 1000.0 + 6e-7, 6);
        assert_eq!(narrow.offset, 1000.0);
        assert_eq!(narrow.annotation().as_deref(), Some("×10⁻⁷ + 1000"));
        let negative = check_round_trip(-5.0e9 - 3.0, -5.0e9 + 2.0, 6);
        assert!(
            negative.annotation().unwrap().contains("− 5e9"),
            "{negative:?}"
        );
    }

    #[test]
    fn no_negative_zero_and_steps_of_a_quarter() {
        let labels = AxisLabels::for_ticks(&[-0.5, -0.25, -1e-17, 0.25, 0.5], (-0.6, 0.6));
        assert_eq!(labels.decimals, 2);
        assert_eq!(labels.label(-1e-17), "0.00");
        assert_eq!(labels.label(-0.25), "-0.25");
        // A single tick or none still labels something sensible.
        assert_eq!(AxisLabels::for_ticks(&[3.0], (2.5, 3.5)).label(3.0), "3");
        assert_eq!(AxisLabels::for_ticks(&[], (0.0, 0.0)).exponent, 0);
    }

    #[test]
    fn superscripts() {
        assert_eq!(superscript(-8), "⁻⁸");
        assert_eq!(superscript(12), "¹²");
    }
}
