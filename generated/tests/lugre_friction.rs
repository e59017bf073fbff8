//! LuGre friction (Canudas de Wit, Olsson, Åström and Lischinsky, IEEE TAC 40(3), 1995) on
//! the shipped `lugre_wheel` against the paper's closed forms, with the paper's example
//! parameters in their rotational analogue (σ0 = 1e5 N m/rad, σ1 = √1e5 N m s/rad, σ2 = 0.4
//! N m s/rad, F_c = 1 N m, F_s = 1.5 N m, v_s = 1e-3 rad/s, unit inertia):
//!
//! * steady sliding at a constant rate v: `z_ss = g(v) sgn(v) / σ0`, friction
//!   `F_ss = g(v) sgn(v) + σ2 v` (the Stribeck curve), `g(v) = F_c + (F_s - F_c) e^{-(v/v_s)²}`;
//! * presliding: while the rate stays far below v_s, `g ≈ F_s` and along a motion of one sense
//!   `dz/dθ = 1 ∓ σ0 z / F_s`, so from rest at `z = 0` a torque `A < F_c` held still settles
//!   at `σ0 z = A`, `θ = -(F_s/σ0) ln(1 - A/F_s)`, and a torque `A sin ωt` traces a closed loop
//!   of displacement amplitude `(F_s/σ0) artanh(A/F_s)` (both ≈ A/σ0 for A ≪ F_s) whose
//!   branches are `1 ± σ0 z/F_s = (1 ± σ0 z_turn/F_s) e^{±σ0 (θ - θ_turn)/F_s}`;
//! * dissipativity (the paper's Property 3): `F v - d/dt(σ0 z²/2) ≥ 0` when `σ1 |v| ≤ 4 g(v)`;
//! * the exact Jacobians, generated and evaluated, against finite differences of the rhs.

use gimbalgen_codegen::Evaluator;
use gimbalgen_models::lugre_wheel as m;
use gimbalgen_runtime::{Method, SimOptions, Trajectory, simulate};
use gimbalgen_test_support::Rng;

const THETA: usize = 0;
const RATE: usize = 1;
const Z: usize = 2;

/// σ1 of the spec (the formula parameter `sqrt(sigma0)`).
fn sigma1(p: &m::Params) -> f64 {
    p.sigma0.sqrt()
}

/// The paper's Stribeck function `g(v) = F_c + (F_s - F_c) exp(-(v/v_s)²)`.
fn curve(p: &m::Params, v: f64) -> f64 {
    p.Fc + (p.Fs - p.Fc) * (-(v / p.vs).powi(2)).exp()
}

/// The steady-state friction `F_ss(v) = g(v) sgn(v) + σ2 v`.
fn steady_friction(p: &m::Params, v: f64) -> f64 {
    curve(p, v) * v.signum() + p.sigma2 * v
}

/// The friction torque and `ż` at state `x` from the generated rhs: with no drive torque
/// `J θ̈ = -F`.
fn friction_and_rate(p: &m::Params, x: &[f64; m::N_STATES]) -> (f64, f64) {
    let mut xdot = [0.0; m::N_STATES];
    m::rhs(0.0, x, &[0.0], p, &mut xdot);
    (-p.J * xdot[RATE], xdot[Z])
}

fn run(
    sys: &m::System,
    t_end: f64,
    input: impl Fn(f64, &[f64]) -> f64 + Sync,
    method: Method,
) -> Trajectory {
    let input = move |t: f64, x: &[f64], u: &mut [f64]| u[0] = input(t, x);
    let opts = SimOptions {
        output_interval: Some(1e-3),
        ..SimOptions::new(0.0, t_end, method)
    };
    simulate(sys, &m::INITIAL_STATE, &input, &opts).unwrap()
}

/// Rates from 1e-6 to 0.1 rad/s, both senses.
fn rates() -> Vec<f64> {
    let mut out = Vec::new();
    for k in 0..=50 {
        let v = 10f64.powf(-6.0 + 5.0 * f64::from(k) / 50.0);
        out.extend([v, -v]);
    }
    out
}

#[test]
fn lugre_steady_state_friction_is_the_stribeck_curve() {
    let p = m::Params::default();
    for v in rates() {
        let z_ss = curve(&p, v) * v.signum() / p.sigma0;
        let x = [0.3, v, z_ss];
        let (f, zdot) = friction_and_rate(&p, &x);
        assert!(
            zdot.abs() <= 1e-12 * v.abs(),
            "ż = {zdot:e} at the steady deflection for v = {v:e}"
        );
        let want = steady_friction(&p, v);
        assert!(
            (f - want).abs() <= 1e-10 * want.abs(),
            "friction {f} vs F_ss({v:e}) = {want}"
        );
        // the spec's `friction` output, written out as a formula, is the same torque
        let mut y = [0.0; m::N_OUTPUTS];
        m::outputs(0.0, &x, &[0.0], &p, &mut y);
        assert!(
            (y[0] - want).abs() <= 1e-10 * want.abs(),
            "{} vs {want}",
            y[0]
        );
    }
    // the curve falls from F_s at breakaway to F_c in fast sliding, then rises by σ2 v
    assert!((steady_friction(&p, 1e-7) - p.Fs).abs() < 1e-6);
    assert!((steady_friction(&p, 0.1) - (p.Fc + 0.04)).abs() < 1e-12);
}

/// The wheel held at a constant rate v* by a stiff rate loop `τ = F_ss(v*) + K (v* - v)` slides
/// into the steady state: its rate is v*, its deflection `z_ss`, and its friction `F_ss(v*)`
/// (the fixed point of the loop has `τ = F` only where the friction is the Stribeck curve).
#[test]
fn lugre_simulated_sliding_at_constant_rate_converges_to_the_stribeck_curve() {
    let sys = m::System::default();
    let p = sys.params;
    let k = 2e3;
    for v_star in [2e-4, -5e-4, 1e-3, 2e-3, -3e-3, 1e-2] {
        let traj = run(
            &sys,
            10.0,
            move |_t, x| steady_friction(&p, v_star) + k * (v_star - x[RATE]),
            Method::dopri5(1e-10, 1e-14),
        );
        let last = traj.final_state().unwrap();
        let z_ss = curve(&p, v_star) * v_star.signum() / p.sigma0;
        assert!(
            (last[RATE] - v_star).abs() <= 1e-10 * v_star.abs(),
            "rate {} vs {v_star}",
            last[RATE]
        );
        assert!(
            (last[Z] - z_ss).abs() <= 1e-10 * z_ss.abs(),
            "z {} vs z_ss {z_ss}",
            last[Z]
        );
        let f = traj.y.last().unwrap()[0];
        let want = steady_friction(&p, v_star);
        assert!(
            (f - want).abs() <= 1e-10 * want.abs(),
            "v* = {v_star}: friction {f} vs F_ss = {want}"
        );
    }
}

/// A torque ramped smoothly to A = F_c/2 and held: the wheel turns only by the elastic bristle
/// deflection, `θ = -(F_s/σ0) ln(1 - A/F_s)` (≈ 1.22 A/σ0), and stays there.
#[test]
fn lugre_presliding_under_a_held_torque_below_coulomb_stops_at_the_bristle_deflection() {
    let sys = m::System::default();
    let p = sys.params;
    let (a, ramp) = (0.5 * p.Fc, 4.0);
    let traj = run(
        &sys,
        20.0,
        move |t, _x| {
            if t < ramp {
                0.5 * a * (1.0 - (std::f64::consts::PI * t / ramp).cos())
            } else {
                a
            }
        },
        Method::dopri5(1e-10, 1e-16),
    );
    let want = -(p.Fs / p.sigma0) * (1.0 - a / p.Fs).ln();
    let last = traj.final_state().unwrap();
    assert!(
        (last[THETA] - want).abs() <= 2e-5 * want,
        "θ = {:e} vs the presliding closed form {want:e}",
        last[THETA]
    );
    assert!(
        (last[Z] - a / p.sigma0).abs() <= 1e-9 * a / p.sigma0,
        "σ0 z = {} vs A = {a}",
        p.sigma0 * last[Z]
    );
    let order = last[THETA] / (a / p.sigma0);
    assert!((1.0..1.25).contains(&order), "θ σ0 / A = {order}");
    // it does not slide off: after the ramp the angle never moves by more than 1e-4 of itself
    for (t, x) in traj.t.iter().zip(&traj.x) {
        if *t > ramp + 2.0 {
            assert!(
                (x[THETA] - last[THETA]).abs() <= 1e-4 * want,
                "θ({t}) = {:e} creeps from {:e}",
                x[THETA],
                last[THETA]
            );
        }
    }
}

/// A periodic torque `A sin ωt` below breakaway traces a closed presliding hysteresis loop:
/// displacement amplitude `(F_s/σ0) artanh(A/F_s)` (≈ A/σ0), branches following the closed
/// form in the (θ, z) plane, and no drift from one period to the next.
#[test]
fn lugre_periodic_torque_below_breakaway_traces_a_closed_presliding_loop() {
    let sys = m::System::default();
    let p = sys.params;
    let (a, period) = (0.5 * p.Fc, 10.0);
    let omega = 2.0 * std::f64::consts::PI / period;
    let traj = run(
        &sys,
        4.0 * period,
        move |t, _x| a * (omega * t).sin(),
        Method::dopri5(1e-10, 1e-16),
    );
    let in_period = |k: f64| {
        traj.t
            .iter()
            .zip(&traj.x)
            .filter(move |(t, _)| **t >= k * period && **t < (k + 1.0) * period)
            .map(|(_, x)| x)
    };
    let extent = |k: f64| {
        let (lo, hi) = in_period(k).fold((f64::MAX, f64::MIN), |(lo, hi), x| {
            (lo.min(x[THETA]), hi.max(x[THETA]))
        });
        ((hi - lo) / 2.0, (hi + lo) / 2.0)
    };
    let want = (p.Fs / p.sigma0) * (a / p.Fs).atanh();
    let (amplitude, centre) = extent(3.0);
    assert!(
        (amplitude - want).abs() <= 2e-5 * want,
        "displacement amplitude {amplitude:e} vs the closed form {want:e}"
    );
    let order = amplitude / (a / p.sigma0);
    assert!((1.0..1.05).contains(&order), "amplitude σ0 / A = {order}");
    let (amplitude2, centre2) = extent(2.0);
    assert!(
        (amplitude2 - amplitude).abs() <= 1e-9 * want && (centre2 - centre).abs() <= 1e-9 * want,
        "the loop moves: amplitude {amplitude2:e} → {amplitude:e}, centre {centre2:e} → {centre:e}"
    );
    // the descending branch from the top turning point (θ_t, z_t), where the rate is zero:
    // 1 + σ0 z/F_s = (1 + σ0 z_t/F_s) exp(σ0 (θ - θ_t)/F_s)
    let last: Vec<&Vec<f64>> = in_period(3.0).collect();
    let top = last
        .iter()
        .enumerate()
        .max_by(|a, b| a.1[THETA].total_cmp(&b.1[THETA]))
        .unwrap()
        .0;
    let bottom = last
        .iter()
        .enumerate()
        .min_by(|a, b| a.1[THETA].total_cmp(&b.1[THETA]))
        .unwrap()
        .0;
    let (theta_t, z_t) = (last[top][THETA], last[top][Z]);
    let k = p.sigma0 / p.Fs;
    let mut checked = 0;
    for x in last[top.min(bottom)..top.max(bottom)].iter() {
        let z = ((1.0 + k * z_t) * (k * (x[THETA] - theta_t)).exp() - 1.0) / k;
        assert!(
            (x[Z] - z).abs() <= 2e-6 * a / p.sigma0,
            "on the descending branch z = {:e}, closed form {z:e}",
            x[Z]
        );
        checked += 1;
    }
    assert!(checked > 1000, "{checked} samples on the branch");
}

/// The paper's Property 3: where `σ1 |v| ≤ 4 g(v)` the friction's power exceeds the rate of
/// the bristle energy `σ0 z²/2`, at random states of the invariant band `|z| ≤ F_s/σ0` and
/// along a stick–slip run; outside the condition the inequality can fail.
#[test]
fn lugre_friction_is_dissipative_where_sigma1_is_below_four_g_over_the_rate() {
    let mut p = m::Params::default();
    let dissipation = |p: &m::Params, x: &[f64; m::N_STATES]| {
        let (f, zdot) = friction_and_rate(p, x);
        f * x[RATE] - p.sigma0 * x[Z] * zdot
    };
    let band = p.Fs / p.sigma0;
    let v_max = 4.0 * p.Fc / sigma1(&p);
    let mut rng = Rng::new(14);
    for _ in 0..10_000 {
        let x = [0.0, rng.uniform(-v_max, v_max), rng.uniform(-band, band)];
        assert!(
            sigma1(&p) * x[RATE].abs() <= 4.0 * curve(&p, x[RATE]),
            "the condition holds at {x:?}"
        );
        let d = dissipation(&p, &x);
        assert!(d >= -1e-15, "dissipation {d:e} < 0 at {x:?}");
    }
    // beyond the condition: sliding at 0.05 rad/s with the bristles at the band's edge
    let x = [0.0, 0.05, band];
    assert!(sigma1(&p) * x[RATE] > 4.0 * curve(&p, x[RATE]));
    let d = dissipation(&p, &x);
    assert!(d < -0.2, "dissipation {d} at {x:?}");

    // a heavy wheel (J = 100) in stick–slip under 3 sin(2πt/2): rates stay below 4 F_c/σ1
    p.J = 100.0;
    let sys = m::System { params: p };
    let traj = run(
        &sys,
        6.0,
        |t, _x| 3.0 * (std::f64::consts::PI * t).sin(),
        Method::dopri5(1e-10, 1e-14),
    );
    let peak = traj.x.iter().map(|x| x[RATE].abs()).fold(0.0, f64::max);
    assert!(
        peak > 5.0 * p.vs && peak < v_max,
        "peak rate {peak} should slide past v_s and stay below {v_max}"
    );
    for x in &traj.x {
        let x: [f64; m::N_STATES] = x.as_slice().try_into().unwrap();
        assert!(dissipation(&p, &x) >= -1e-15, "at {x:?}");
    }
}

/// Central differences of the generated rhs in state `j`.
fn finite_difference(p: &m::Params, x: &[f64; m::N_STATES], j: usize, h: f64) -> [f64; 3] {
    let (mut xp, mut xm) = (*x, *x);
    xp[j] += h;
    xm[j] -= h;
    let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
    m::rhs(0.0, &xp, &[0.0], p, &mut fp);
    m::rhs(0.0, &xm, &[0.0], p, &mut fm);
    std::array::from_fn(|i| (fp[i] - fm[i]) / (2.0 * h))
}

#[test]
fn lugre_jacobians_equal_finite_differences_away_from_zero_rate() {
    let p = m::Params::default();
    let spec = gimbalgen_spec::load(std::path::Path::new(m::SPEC_FILE)).unwrap();
    let eval = Evaluator::from_spec(&spec).unwrap();
    let mut ws = eval.workspace();
    let band = p.Fs / p.sigma0;
    let mut rng = Rng::new(7);
    for _ in 0..300 {
        let speed = 10f64.powf(rng.uniform(-4.5, -1.0));
        let v = if rng.uniform(-1.0, 1.0) < 0.0 {
            -speed
        } else {
            speed
        };
        let x = [rng.uniform(-1.0, 1.0), v, rng.uniform(-band, band)];
        let mut a = [[0.0; 3]; 3];
        let mut b = [[0.0; 1]; 3];
        m::jacobians(0.0, &x, &[0.0], &p, &mut a, &mut b);
        let mut ea = [0.0; 9];
        let mut eb = [0.0; 3];
        eval.jacobians(0.0, &x, &[0.0], &mut ea, &mut eb, &mut ws);
        let steps = [1e-3, 1e-4 * speed.min(p.vs), 1e-4 * band];
        for (j, h) in steps.into_iter().enumerate() {
            let fd = finite_difference(&p, &x, j, h);
            for i in 0..3 {
                // entries of one row share a scale: the largest of the row
                let scale = a[i].iter().fold(0.0f64, |s, e| s.max(e.abs()));
                let tol = 1e-7 * scale.max(1e-300);
                assert!(
                    (a[i][j] - fd[i]).abs() <= tol,
                    "A[{i}][{j}] = {:e}, finite difference {:e} at {x:?}",
                    a[i][j],
                    fd[i]
                );
                assert!(
                    (ea[3 * i + j] - a[i][j]).abs() <= 1e-12 * scale,
                    "evaluator A[{i}][{j}] = {:e}, generated {:e}",
                    ea[3 * i + j],
                    a[i][j]
                );
            }
        }
        assert_eq!(b[RATE][0], 1.0 / p.J);
        assert_eq!(eb[RATE], 1.0 / p.J);
    }
}

/// At zero rate `|v|` has a kink; the Jacobian takes its slope as 0 there: `∂ż/∂v = 1` and
/// `∂ż/∂z = 0`, the mean of the one-sided slopes `1 ∓ σ0 z / F_s` (the presliding spring σ0
/// with damping σ1 + σ2), and the model lists the term in `NONSMOOTH`.
#[test]
fn lugre_jacobian_at_zero_rate_is_the_mean_of_the_one_sided_slopes() {
    let p = m::Params::default();
    assert!(
        m::NONSMOOTH
            .iter()
            .any(|s| s.contains("LuGre friction on `theta`"))
    );
    for z in [0.0, 0.4 / p.sigma0, -1.2 / p.sigma0] {
        let x = [0.0, 0.0, z];
        let mut a = [[0.0; 3]; 3];
        let mut b = [[0.0; 1]; 3];
        m::jacobians(0.0, &x, &[0.0], &p, &mut a, &mut b);
        let h = 1e-9;
        let (mut f0, mut fp, mut fm) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        m::rhs(0.0, &x, &[0.0], &p, &mut f0);
        m::rhs(0.0, &[0.0, h, z], &[0.0], &p, &mut fp);
        m::rhs(0.0, &[0.0, -h, z], &[0.0], &p, &mut fm);
        let right = (fp[Z] - f0[Z]) / h;
        let left = (f0[Z] - fm[Z]) / h;
        let kink = p.sigma0 * z / p.Fs;
        assert!((right - (1.0 - kink)).abs() < 1e-6, "right slope {right}");
        assert!((left - (1.0 + kink)).abs() < 1e-6, "left slope {left}");
        assert_eq!(a[Z][RATE], 1.0);
        assert!((a[Z][RATE] - (right + left) / 2.0).abs() < 1e-6);
        assert_eq!(a[Z][Z], 0.0);
        // the torque row: -(σ0 z + σ1 ż + σ2 v)/J linearized
        assert_eq!(a[RATE][Z], -p.sigma0 / p.J);
        assert!((a[RATE][RATE] + (sigma1(&p) + p.sigma2) / p.J).abs() < 1e-12);
    }
}
