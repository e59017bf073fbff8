//! The emitted equations against closed forms from outside the code: the textbook double
//! pendulum, the accelerated-pivot pendulum's equilibrium, the rate gyro's steady angle.

use gimbalgen_models::{double_pendulum as dp, pivot_accel_pendulum as pivot, rate_gyro as gyro};
use gimbalgen_test_support::Rng;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
}

/// Planar double pendulum in relative angles (Spong's form): link 2 hinged at the end of link 1,
/// both about the same axis, inertias about the centres of mass.
#[test]
fn double_pendulum_mass_matrix_and_forcing_equal_the_textbook_form() {
    let p = dp::Params::default();
    let g = 9.80665;
    let mut rng = Rng::new(42);
    for _ in 0..100 {
        let x = [0, 1, 2, 3].map(|_| rng.uniform(-3.0, 3.0));
        let u = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let (q1, q2, w1, w2) = (x[0], x[1], x[2], x[3]);
        let mut m = [[0.0; 2]; 2];
        let mut f = [0.0; 2];
        dp::mass_matrix(0.0, &x, &u, &p, &mut m);
        dp::forcing(0.0, &x, &u, &p, &mut f);

        let c2 = q2.cos();
        let m11 = p.I1
            + p.I2
            + p.m1 * p.lc1.powi(2)
            + p.m2 * (p.l1.powi(2) + p.lc2.powi(2) + 2.0 * p.l1 * p.lc2 * c2);
        let m12 = p.I2 + p.m2 * (p.lc2.powi(2) + p.l1 * p.lc2 * c2);
        let m22 = p.I2 + p.m2 * p.lc2.powi(2);
        let h = p.m2 * p.l1 * p.lc2 * q2.sin();
        let g1 = (p.m1 * p.lc1 + p.m2 * p.l1) * g * q1.sin() + p.m2 * p.lc2 * g * (q1 + q2).sin();
        let g2 = p.m2 * p.lc2 * g * (q1 + q2).sin();
        let f1 = u[0] + h * (2.0 * w1 * w2 + w2 * w2) - g1;
        let f2 = u[1] - h * w1 * w1 - g2;

        for (got, want) in [
            (m[0][0], m11),
            (m[0][1], m12),
            (m[1][0], m12),
            (m[1][1], m22),
            (f[0], f1),
            (f[1], f2),
        ] {
            assert!(rel(got, want) < 1e-12, "{got} vs {want} at x = {x:?}");
        }
    }
}

/// A pendulum whose pivot accelerates horizontally at `a` hangs at `atan(a/g)` from the vertical.
#[test]
fn accelerated_pivot_pendulum_is_at_rest_at_atan_a_over_g() {
    let p = pivot::Params::default();
    for a in [0.5, 2.0, -3.0, 9.0] {
        let theta = (a / 9.80665f64).atan();
        let mut xdot = [0.0; 2];
        pivot::rhs(0.0, &[theta, 0.0], &[a], &p, &mut xdot);
        assert!(
            xdot[1].abs() < 1e-12,
            "a = {a}: θ̈ = {} at θ = atan(a/g)",
            xdot[1]
        );
        // and it is a restoring equilibrium: displaced, it accelerates back
        pivot::rhs(0.0, &[theta + 1e-3, 0.0], &[a], &p, &mut xdot);
        assert!(xdot[1] < 0.0);
    }
}

/// A single-axis rate gyro on a base turning at a constant rate Ω: the gyroscopic torque H·Ω is
/// balanced by the restraint, so the gimbal rests at H·Ω/K (small angles; H = rotor spin momentum).
#[test]
fn rate_gyro_steady_angle_is_h_omega_over_k() {
    let p = gyro::Params::default();
    let h = 2e-5 * p.spin; // rotor inertia about its spin axis × spin rate
    let omega = 1e-3 * p.K / h; // gives a steady angle near 1e-3 rad
    let expected = h * omega / p.K;
    // Steady state: find β with β̈(β, β̇ = 0) = 0 by Newton's method on the emitted rhs.
    let accel = |beta: f64| {
        let mut xdot = [0.0; 2];
        gyro::rhs(0.0, &[beta, 0.0], &[omega], &p, &mut xdot);
        xdot[1]
    };
    let mut beta = 0.0;
    for _ in 0..20 {
        let d = (accel(beta + 1e-7) - accel(beta - 1e-7)) / 2e-7;
        beta -= accel(beta) / d;
    }
    assert!(
        rel(beta.abs(), expected) < 1e-5,
        "steady angle {beta} vs H·Ω/K = {expected}"
    );
}
