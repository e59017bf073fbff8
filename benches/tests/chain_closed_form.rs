//! The 2-link chain against its Lagrangian worked out by hand: a vertical-axis turntable
//! (link 0, about z, its centre of mass on the axis) carrying a pendulum (link 1, about the
//! turntable's y axis, 0.5 m below it), each joint with a spring, a damper and a torque.

use gimbalgen_benches::chain_2;
use gimbalgen_test_support::Rng;

const G: f64 = 9.80665;
const K: f64 = 2.0;
const C: f64 = 0.1;

/// `[q0, q1, q0dot, q1dot]` → the same with accelerations, from
/// `T = ½ A(q1) q0dot² + ½ B q1dot²`, `V = -m1 g (0.5 + 0.3 cos q1) + ½ K (q0² + q1²)` with
/// `A = zz0 + (0.09 m1 + xx1) sin² q1 + zz1 cos² q1`, `B = 0.09 m1 + yy1`.
fn closed_form(x: &[f64; 4], u: &[f64; 2]) -> [f64; 4] {
    let (zz0, m1, xx1, yy1, zz1) = (0.010, 1.25, 0.021, 0.031, 0.0105);
    let [q0, q1, w0, w1] = *x;
    let (s, c) = q1.sin_cos();
    let a = zz0 + (0.09 * m1 + xx1) * s * s + zz1 * c * c;
    let da = 2.0 * s * c * (0.09 * m1 + xx1 - zz1);
    let b = 0.09 * m1 + yy1;
    let q0dd = (u[0] - K * q0 - C * w0 - da * w1 * w0) / a;
    let q1dd = (u[1] - K * q1 - C * w1 + 0.5 * da * w0 * w0 - 0.3 * m1 * G * s) / b;
    [w0, w1, q0dd, q1dd]
}

#[test]
fn chain_2_rhs_equals_the_hand_derived_lagrangian_at_random_states() {
    let p = chain_2::Params::default();
    let mut rng = Rng::new(11);
    for _ in 0..100 {
        let (x, u) = (rng.state::<4>(), rng.input::<2>());
        let mut xdot = [0.0; 4];
        chain_2::rhs(0.0, &x, &u, &p, &mut xdot);
        let want = closed_form(&x, &u);
        for i in 0..4 {
            let rel = (xdot[i] - want[i]).abs() / 1f64.max(want[i].abs());
            assert!(
                rel < 1e-12,
                "xdot[{i}] = {} but the closed form gives {} at x = {x:?}, u = {u:?}",
                xdot[i],
                want[i]
            );
        }
    }
}
