// The sine and cosine of the FMA variants (`rhs_fma`, `outputs_fma`, and lane by lane the FMA
// copy of `rhs_lanes`): the printer copies this file's items into a generated module that has
// such a variant (through `include_str!`; the items named `*_lanes` only into one with
// `rhs_lanes`), and codegen compiles it as a module so that its tests check the values against
// `f64::sin` and `f64::cos`, and the lanes against the scalar functions.

/// `sin x` for the FMA variants: inlined there, so that `f64::mul_add` is one instruction and
/// the reduction is shared with [`cos_fma`] of the same angle (what `sin_cos` would do). The
/// angle is reduced by a three-part π/2 (Cody and Waite) and the fdlibm kernel polynomials
/// are evaluated by Horner's rule: within 1 ulp of `f64::sin` for `|x| < 1e5` (absolute error
/// below 1e-16 where the sine is near zero); other
/// angles go to `f64::sin`.
#[inline(always)]
fn sin_fma(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin();
    }
    let (s, c, n) = quadrant_fma(x);
    let v = if n & 1 == 0 { s } else { c };
    if n & 2 == 0 { v } else { -v }
}

/// `cos x` for the FMA variants, as [`sin_fma`].
#[inline(always)]
fn cos_fma(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.cos();
    }
    let (s, c, n) = quadrant_fma(x);
    let v = if n & 1 == 0 { c } else { s };
    if (n + 1) & 2 == 0 { v } else { -v }
}

/// `x = n π/2 + r` with `|r| <= π/4`: `(sin r, cos r, n mod 4)`, for `|x| < 1e5`.
#[inline(always)]
#[allow(clippy::approx_constant)]
fn quadrant_fma(x: f64) -> (f64, f64, u64) {
    // 1.5 * 2^52 rounds to an integer, ties to even
    const ROUND: f64 = 6755399441055744.0;
    // π/2 in three parts of 33 bits each (fdlibm's pio2_1, pio2_2, pio2_3): `k * P1` and
    // `k * P2` are exact for `|k| < 2^20`.
    const P1: f64 = 1.570_796_326_734_125_6;
    const P2: f64 = 6.077_100_506_303_966e-11;
    const P3: f64 = 2.022_266_248_711_166_5e-21;
    // `n + ROUND` (an integer in [2^52, 2^53): its last bits are `n mod 4`) and `k = n`
    let kr = f64::mul_add(x, std::f64::consts::FRAC_2_PI, ROUND);
    let k = kr - ROUND;
    // `r + y` is the reduced angle, `y` the rounding error of `r`
    let (r1, w) = (f64::mul_add(-k, P1, x), k * P2);
    let r = r1 - w;
    let y = f64::mul_add(-k, P3, (r1 - r) - w);
    let z = r * r;
    // fdlibm's __kernel_sin and __kernel_cos on [-π/4, π/4]
    let ps = f64::mul_add(
        z,
        f64::mul_add(
            z,
            f64::mul_add(
                z,
                f64::mul_add(z, 1.589_690_995_211_55e-10, -2.505_076_025_340_686_3e-8),
                2.755_731_370_707_006_8e-6,
            ),
            -1.984_126_982_985_795e-4,
        ),
        8.333_333_333_322_49e-3,
    );
    let v = z * r;
    // fdlibm's `r - ((z * (y / 2 - v * ps) - y) - v * S1)`, with S1 = -1.666...e-1
    let s = r - ((z * (0.5 * y - v * ps) - y) + v * 1.666_666_666_666_663_2e-1);
    let pc = f64::mul_add(
        z,
        f64::mul_add(
            z,
            f64::mul_add(
                z,
                f64::mul_add(
                    z,
                    f64::mul_add(z, -1.135_964_755_778_819_5e-11, 2.087_572_321_298_175e-9),
                    -2.755_731_435_139_066_3e-7,
                ),
                2.480_158_728_947_673e-5,
            ),
            -1.388_888_888_887_411e-3,
        ),
        4.166_666_666_666_66e-2,
    );
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + (z * (z * pc) - r * y));
    (s, c, kr.to_bits() & 3)
}

/// [`sin_fma`] of every lane, for the FMA copy of `rhs_lanes`: the same operations lane by
/// lane, so each lane is bit for bit [`sin_fma`] of it, with the quadrant picked by bit
/// operations instead of branches so that LLVM computes the lanes together in vector registers.
/// (Plain loops of `#[inline(always)]` functions: `array::map` of this much code stays a
/// call, compiled without the caller's FMA.)
#[inline(always)]
fn sin_lanes<const L: usize>(x: [f64; L]) -> [f64; L] {
    let mut v = [0.0; L];
    for (v, &a) in v.iter_mut().zip(&x) {
        let (s, c, n) = quadrant_fma(a);
        *v = pick_lanes(s, c, n);
    }
    beyond_lanes(x, v, f64::sin)
}

/// [`cos_fma`] of every lane, as [`sin_lanes`]: `cos x = sin(x + π/2)`, one quadrant on.
#[inline(always)]
fn cos_lanes<const L: usize>(x: [f64; L]) -> [f64; L] {
    let mut v = [0.0; L];
    for (v, &a) in v.iter_mut().zip(&x) {
        let (s, c, n) = quadrant_fma(a);
        *v = pick_lanes(s, c, n + 1);
    }
    beyond_lanes(x, v, f64::cos)
}

/// `s` for an even quadrant `n`, `c` for an odd one, negated in quadrants 2 and 3 (what
/// [`sin_fma`] picks), without a branch.
#[inline(always)]
fn pick_lanes(s: f64, c: f64, n: u64) -> f64 {
    let odd = 0u64.wrapping_sub(n & 1);
    let v = (s.to_bits() & !odd) | (c.to_bits() & odd);
    f64::from_bits(v ^ ((n & 2) << 62))
}

/// `v`, with the lanes whose `x` is outside the kernels' range (`|x| >= 1e5`, or NaN) set to
/// `f(x)` as [`sin_fma`] and [`cos_fma`] do; one vector test when every lane is inside.
#[inline(always)]
fn beyond_lanes<const L: usize>(x: [f64; L], mut v: [f64; L], f: fn(f64) -> f64) -> [f64; L] {
    // (one vector comparison: `<` is false for NaN)
    let mut inside = true;
    for a in x {
        inside &= a.abs() < 1e5;
    }
    if !inside {
        for (v, &a) in v.iter_mut().zip(&x) {
            if a.is_nan() || a.abs() >= 1e5 {
                *v = call_lanes(f, a);
            }
        }
    }
    v
}

/// `f(x)` out of line and marked cold, so that the lanes' registers stay in place on the path
/// that does not call it.
#[cold]
#[inline(never)]
fn call_lanes(f: fn(f64) -> f64, x: f64) -> f64 {
    f(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units in the last place between `a` and `b`.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn sine_and_cosine_agree_with_the_library_to_an_ulp_in_every_quadrant() {
        let mut worst = 0;
        let mut x = -40.0;
        while x < 40.0 {
            for (fast, exact) in [(sin_fma(x), x.sin()), (cos_fma(x), x.cos())] {
                // near a zero of the function the error is absolute
                if exact.abs() > 1e-3 {
                    worst = worst.max(ulps(fast, exact));
                } else {
                    assert!((fast - exact).abs() < 1e-16, "{x}: {fast} vs {exact}");
                }
            }
            x += 0.000_731;
        }
        assert!(worst <= 1, "{worst} ulps");
        assert_lanes_are_the_scalar_functions(-40.0, 0.000_731, 80.0 / 0.000_731);
        for x in [
            1e4 + 0.3,
            -9.9e4,
            1e5,
            1e300,
            f64::INFINITY,
            f64::NAN,
            0.0,
            -0.0,
        ] {
            let (s, c) = (sin_fma(x), cos_fma(x));
            assert!(s == x.sin() || (s.is_nan() && x.sin().is_nan()) || ulps(s, x.sin()) <= 1);
            assert!(c == x.cos() || (c.is_nan() && x.cos().is_nan()) || ulps(c, x.cos()) <= 1);
        }
    }

    /// `sin_lanes` and `cos_lanes` of `count` angles from `start` on, step `step`, four lanes
    /// at a time, are bit for bit `sin_fma` and `cos_fma` of each lane.
    fn assert_lanes_are_the_scalar_functions(start: f64, step: f64, count: f64) {
        let (mut x, end) = (start, start + step * count);
        while x < end {
            let a = [x, x + step, -x * 1.7, x * 3.1];
            let (s, c) = (sin_lanes(a), cos_lanes(a));
            for l in 0..4 {
                let (ws, wc) = (sin_fma(a[l]), cos_fma(a[l]));
                assert!(
                    s[l].to_bits() == ws.to_bits() || s[l].is_nan() && ws.is_nan(),
                    "sin {}",
                    a[l]
                );
                assert!(
                    c[l].to_bits() == wc.to_bits() || c[l].is_nan() && wc.is_nan(),
                    "cos {}",
                    a[l]
                );
            }
            x += 4.0 * step;
        }
    }

    #[test]
    fn lanes_are_the_scalar_functions_bit_for_bit_in_and_beyond_the_kernels_range() {
        let specials = [
            1e5,
            -1e5,
            1e300,
            f64::INFINITY,
            f64::NAN,
            0.0,
            -0.0,
            99_999.9,
        ];
        for (i, &odd) in specials.iter().enumerate() {
            // one lane beyond the range among lanes inside it, and all four beyond
            let a = [0.3, odd, -2.0, 7.5];
            let b = [odd, specials[(i + 1) % specials.len()], odd, -odd];
            for a in [a, b] {
                let (s, c) = (sin_lanes(a), cos_lanes(a));
                for l in 0..4 {
                    let (ws, wc) = (sin_fma(a[l]), cos_fma(a[l]));
                    assert!(s[l].to_bits() == ws.to_bits() || s[l].is_nan() && ws.is_nan());
                    assert!(c[l].to_bits() == wc.to_bits() || c[l].is_nan() && wc.is_nan());
                }
            }
        }
        assert_lanes_are_the_scalar_functions(-1e5 + 0.5, 13.37, 15_000.0);
    }
}
