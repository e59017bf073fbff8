//! The emitted exact Jacobians against sixth-order central differences of the emitted
//! right-hand side and outputs (an independent path), and the linearized pendulum's ω² = g/l.

// Models without outputs or inputs make some of the macro's loops empty.
#![allow(clippy::reversed_empty_ranges)]

use gimbalgen_models::{double_pendulum as dp, simple_pendulum as pendulum};
use gimbalgen_test_support::Rng;

/// Sixth-order central differences of `f` along direction `k` of `z` at several steps; for each
/// component, the estimate where two neighbouring steps agree best (the step that balances
/// truncation against rounding differs per entry: the balloon's cable-pendulum directions curve
/// sharply, its other entries cancel large terms), with that disagreement as its uncertainty.
fn central<const N: usize, const M: usize>(
    f: &dyn Fn(&[f64; N]) -> [f64; M],
    z: &[f64; N],
    k: usize,
) -> [(f64, f64); M] {
    let estimate = |h: f64| {
        let h = h * 1f64.max(z[k].abs());
        let at = |s: f64| {
            let mut y = *z;
            y[k] += s * h;
            f(&y)
        };
        let (p1, m1, p2, m2, p3, m3) = (at(1.0), at(-1.0), at(2.0), at(-2.0), at(3.0), at(-3.0));
        std::array::from_fn::<f64, M, _>(|i| {
            (45.0 * (p1[i] - m1[i]) - 9.0 * (p2[i] - m2[i]) + (p3[i] - m3[i])) / (60.0 * h)
        })
    };
    let steps = [3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4];
    let d: Vec<[f64; M]> = steps.iter().map(|&h| estimate(h)).collect();
    std::array::from_fn(|i| {
        let best = (0..steps.len() - 1)
            .min_by(|&a, &b| {
                (d[a][i] - d[a + 1][i])
                    .abs()
                    .total_cmp(&(d[b][i] - d[b + 1][i]).abs())
            })
            .unwrap_or(0);
        (d[best + 1][i], (d[best][i] - d[best + 1][i]).abs())
    })
}

/// The exact entry equals the finite difference to 1e-8 relative, widened by the finite
/// difference's own uncertainty (a wrong entry misses by far more than either).
fn check(what: &str, exact: f64, (approx, uncertainty): (f64, f64), scale: f64) {
    let tol = 1e-8 * 1f64.max(exact.abs()).max(1e-3 * scale) + 2.0 * uncertainty;
    assert!(
        (exact - approx).abs() <= tol,
        "{what}: exact {exact} vs finite difference {approx}"
    );
}

macro_rules! check_model {
    ($m:ident, $rng:expr) => {{
        use gimbalgen_models::$m as m;
        let p = m::Params::default();
        for _ in 0..20 {
            let t = $rng.uniform(0.0, 2.0);
            let x: [f64; m::N_STATES] = std::array::from_fn(|_| $rng.uniform(-1.5, 1.5));
            let u: [f64; m::N_INPUTS] = std::array::from_fn(|_| $rng.uniform(-2.0, 2.0));
            let mut a = [[0.0; m::N_STATES]; m::N_STATES];
            let mut b = [[0.0; m::N_INPUTS]; m::N_STATES];
            m::jacobians(t, &x, &u, &p, &mut a, &mut b);
            let mut c = [[0.0; m::N_STATES]; m::N_OUTPUTS];
            let mut d = [[0.0; m::N_INPUTS]; m::N_OUTPUTS];
            m::output_jacobians(t, &x, &u, &p, &mut c, &mut d);
            let f_x = |y: &[f64; m::N_STATES]| {
                let mut o = [0.0; m::N_STATES];
                m::rhs(t, y, &u, &p, &mut o);
                o
            };
            let f_u = |v: &[f64; m::N_INPUTS]| {
                let mut o = [0.0; m::N_STATES];
                m::rhs(t, &x, v, &p, &mut o);
                o
            };
            let h_x = |y: &[f64; m::N_STATES]| {
                let mut o = [0.0; m::N_OUTPUTS];
                m::outputs(t, y, &u, &p, &mut o);
                o
            };
            let h_u = |v: &[f64; m::N_INPUTS]| {
                let mut o = [0.0; m::N_OUTPUTS];
                m::outputs(t, &x, v, &p, &mut o);
                o
            };
            let scale = f_x(&x).iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for j in 0..m::N_STATES {
                let col = central(&f_x, &x, j);
                for i in 0..m::N_STATES {
                    check(&format!("{} A[{i}][{j}]", m::NAME), a[i][j], col[i], scale);
                }
                let col = central(&h_x, &x, j);
                for i in 0..m::N_OUTPUTS {
                    check(&format!("{} C[{i}][{j}]", m::NAME), c[i][j], col[i], scale);
                }
            }
            for j in 0..m::N_INPUTS {
                let col = central(&f_u, &u, j);
                for i in 0..m::N_STATES {
                    check(&format!("{} B[{i}][{j}]", m::NAME), b[i][j], col[i], scale);
                }
                let col = central(&h_u, &u, j);
                for i in 0..m::N_OUTPUTS {
                    check(&format!("{} D[{i}][{j}]", m::NAME), d[i][j], col[i], scale);
                }
            }
            // the sparsity pattern lists every entry that is not zero here
            for (i, row) in a.iter().enumerate() {
                for (j, &v) in row.iter().enumerate() {
                    assert!(
                        v == 0.0 || m::A_SPARSITY.contains(&(i, j)),
                        "{} A[{i}][{j}] outside the pattern",
                        m::NAME
                    );
                }
            }
        }
    }};
}

#[test]
fn jacobians_of_every_shipped_model_equal_finite_differences() {
    let mut rng = Rng::new(99);
    macro_rules! check {
        ($m:ident) => {
            check_model!($m, rng)
        };
    }
    gimbalgen_models::for_each_model!(check);
}

#[test]
fn linearized_pendulum_oscillates_at_omega_squared_g_over_l() {
    let p = pendulum::Params::default();
    let mut a = [[0.0; 2]; 2];
    let mut b = [[0.0; 1]; 2];
    pendulum::jacobians(0.0, &[0.0, 0.0], &[0.0], &p, &mut a, &mut b);
    // A = [[0, 1], [-ω², 0]]: eigenvalues ±iω
    assert_eq!(a[0], [0.0, 1.0]);
    let omega2 = -a[1][0];
    assert!(
        (omega2 - 9.80665 / p.l).abs() < 1e-12 * omega2,
        "ω² = {omega2}"
    );
    assert_eq!(a[1][1], 0.0);
    // B: the torque enters as 1/(m l²)
    assert!((b[1][0] - 1.0 / (p.m * p.l * p.l)).abs() < 1e-12);
}

/// With nonzero speeds, the linearization must hold the velocity-dependent terms (Coriolis,
/// centrifugal) and no acceleration terms: SymPy's linearizer has leaked `q̈` terms into `A`
/// here. The exact A equals the finite difference of the right-hand side at such a point.
#[test]
fn linearization_at_nonzero_speeds_has_no_acceleration_terms() {
    let p = dp::Params::default();
    let x = [0.4, -0.7, 2.5, -1.8];
    let u = [0.3, -0.2];
    let mut a = [[0.0; 4]; 4];
    let mut b = [[0.0; 2]; 4];
    dp::jacobians(0.0, &x, &u, &p, &mut a, &mut b);
    let f = |y: &[f64; 4]| {
        let mut o = [0.0; 4];
        dp::rhs(0.0, y, &u, &p, &mut o);
        o
    };
    for j in 0..4 {
        let col = central(&f, &x, j);
        for (i, row) in a.iter().enumerate() {
            check(&format!("A[{i}][{j}]"), row[j], col[i], 1.0);
        }
    }
    // the speed columns of the acceleration rows are nonzero: Coriolis terms are present
    assert!(a[2][2] != 0.0 && a[3][2] != 0.0);
}
