//! The balloon pointing model of report 000 against the report's own matrices, rebuilt from
//! its Appendix D listing (`fixtures::balloon_report`), and against conservation of energy.
//!
//! The generated linearization comes from the full nonlinear multibody derivation (nothing of
//! the report's small-angle algebra is typed in), so agreement is a real check of both. What
//! the comparison found: every entry of A = M⁻¹K and B = M⁻¹C agrees to 1e-9 with the listing
//! (and the printed azimuth-friction sign `T_A' = T_A + J_A θ_P1` is wrong, see the fixture's
//! notes; the listing's `-TFA` is what the physics gives).

mod fixtures;

use fixtures::balloon_report::{ReportParams, eigenvalues, report_model, report_state_space};
use gimbalgen_models::{balloon_pointing as bp, balloon_pointing_dahl as dahl};
use gimbalgen_runtime::{Method, Model, SimOptions, simulate, zero_input};

const NS: usize = bp::N_STATES;
const NI: usize = bp::N_INPUTS;

/// The generated A and B at the zero state with the nominal vertical balloon acceleration.
fn generated(ab1: f64) -> ([[f64; NS]; NS], [[f64; NI]; NS]) {
    let mut u = [0.0; NI];
    u[7] = ab1; // a_B1, the input after the report's seven
    let mut a = [[0.0; NS]; NS];
    let mut b = [[0.0; NI]; NS];
    bp::jacobians(0.0, &[0.0; NS], &u, &bp::Params::default(), &mut a, &mut b);
    (a, b)
}

/// `|x - y| <= 1e-9 max(|x|, |y|)`, or for entries that vanish, `1e-12` of the row's scale (a
/// floating-point cancellation of `cos² + sin²` products can leave 1e-14 where the listing has
/// an exact zero).
fn assert_entry(what: &str, x: f64, y: f64, row_scale: f64) {
    let tol = (1e-9 * x.abs().max(y.abs())).max(1e-12 * row_scale);
    assert!(
        (x - y).abs() <= tol,
        "{what}: generated {x:e}, report {y:e}"
    );
}

fn compare(ab1: f64) {
    let (a, b) = generated(ab1);
    let (ra, rb) = report_state_space(&ReportParams::default(), ab1).unwrap();
    for i in 0..16 {
        let scale = ra[i]
            .iter()
            .chain(rb[i].iter())
            .fold(0.0f64, |s, v| s.max(v.abs()));
        for j in 0..16 {
            let what = format!(
                "a_B1 = {ab1}: A[{}][{}] (d {}/d {})",
                i + 1,
                j + 1,
                bp::STATE_NAMES[i],
                bp::STATE_NAMES[j]
            );
            assert_entry(&what, a[i][j], ra[i][j], scale);
        }
        for j in 0..7 {
            let what = format!(
                "a_B1 = {ab1}: B[{}][{}] (d {}/d {})",
                i + 1,
                j + 1,
                bp::STATE_NAMES[i],
                bp::INPUT_NAMES[j]
            );
            assert_entry(&what, b[i][j], rb[i][j], scale);
        }
    }
}

#[test]
fn state_and_input_order_are_the_reports() {
    let report_inputs = [
        "T_A",
        "T_E",
        "T_R",
        "a_B2",
        "a_B3",
        "Omegadot_B1",
        "Omega_B1",
    ];
    assert_eq!(bp::STATE_NAMES, fixtures::balloon_report::STATE_NAMES);
    assert_eq!(&bp::INPUT_NAMES[..7], &report_inputs);
}

#[test]
fn a_and_b_at_rest_equal_the_reports_listing() {
    compare(0.0);
}

#[test]
fn a_and_b_with_a_nonzero_vertical_balloon_acceleration_equal_the_reports() {
    // the listing's time-varying columns 9, 10, 12, 13 (K29, K110, K79, K810, K712, K813)
    compare(3.0);
    compare(-12.5);
}

#[test]
fn eigenvalues_of_a_equal_those_of_the_reports_a() {
    let (a, _) = generated(0.0);
    let (ra, _) = report_state_space(&ReportParams::default(), 0.0).unwrap();
    let mut ours = eigenvalues(&a).unwrap();
    let mut theirs = eigenvalues(&ra).unwrap();
    let key = |e: &(f64, f64)| (e.1 * 1e6).round() as i64 * 1_000_000 + (e.0 * 1e6).round() as i64;
    ours.sort_by_key(key);
    theirs.sort_by_key(key);
    for (o, t) in ours.iter().zip(&theirs) {
        let scale = 1e-6f64.max(t.0.hypot(t.1));
        assert!(
            (o.0 - t.0).abs() <= 1e-7 * scale && (o.1 - t.1).abs() <= 1e-7 * scale,
            "eigenvalue {o:?} vs report {t:?}"
        );
    }
    // undamped: every mode is oscillatory or rigid
    assert!(ours.iter().all(|e| e.0.abs() < 1e-8 * (1.0 + e.1.abs())));
}

/// The generated descriptor form is Kane's (one row per generalized speed, the mass matrix in
/// speeds); the report writes force and moment balances. They are the same equations combined
/// by rows: `M_report = T M_kane`, `K_report = T K_kane`, `C_report = T C_kane`, with `T`:
/// rows 3–5 (instrument, eqs. 10a–c) and 9–16 (kinematics) are Kane's rows for ω_P1..3 and the
/// coordinates as they are; row 6 (gondola about G1) is Kane's Ω_G1 row; the force balances
/// (rows 1, 2) are the difference of the moments about the attach point (Kane's Ω_C rows) and
/// about the universal joint (Ω_G rows) divided by ℓ_C; the gondola rows 7, 8 (moments about
/// its centre of mass) are the joint moments shifted by ρ_G: `(1 + ρ_G/ℓ_C) Ω_G − (ρ_G/ℓ_C) Ω_C`.
#[test]
fn descriptor_form_equals_the_reports_m_and_k_after_its_row_combination() {
    let p = bp::Params::default();
    let mut m = [[0.0; NS]; NS];
    let mut k = [[0.0; NS]; NS];
    let mut c = [[0.0; NI]; NS];
    bp::descriptor(0.0, &[0.0; NS], &[0.0; NI], &p, &mut m, &mut k, &mut c);
    let r = report_model(&ReportParams::default(), 0.0);
    let (lc, rg) = (p.LC, p.RG);
    let mut t = [[0.0; NS]; NS];
    // (row, [(Kane row, factor)]), 1-based like the report
    let rows: [(usize, &[(usize, f64)]); 8] = [
        (1, &[(5, 1.0 / lc), (2, -1.0 / lc)]),
        (2, &[(1, 1.0 / lc), (4, -1.0 / lc)]),
        (3, &[(6, 1.0)]),
        (4, &[(7, 1.0)]),
        (5, &[(8, 1.0)]),
        (6, &[(3, 1.0)]),
        (7, &[(4, 1.0 + rg / lc), (1, -rg / lc)]),
        (8, &[(5, 1.0 + rg / lc), (2, -rg / lc)]),
    ];
    for (row, terms) in rows {
        for &(col, f) in terms {
            t[row - 1][col - 1] = f;
        }
    }
    for (i, row) in t.iter_mut().enumerate().skip(8) {
        row[i] = 1.0;
    }
    let combine =
        |x: &[[f64; NS]; NS], i: usize, j: usize| (0..NS).map(|q| t[i][q] * x[q][j]).sum::<f64>();
    let combine_c = |i: usize, j: usize| (0..NS).map(|q| t[i][q] * c[q][j]).sum::<f64>();
    // index loops: each entry combines rows of several matrices
    #[allow(clippy::needless_range_loop)]
    for i in 0..NS {
        let scale_m = r.m[i].iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let scale_k = r.k[i]
            .iter()
            .chain(r.c[i].iter())
            .fold(0.0f64, |s, v| s.max(v.abs()));
        for j in 0..NS {
            assert_entry(
                &format!("M[{}][{}]", i + 1, j + 1),
                combine(&m, i, j),
                r.m[i][j],
                scale_m,
            );
            assert_entry(
                &format!("K[{}][{}]", i + 1, j + 1),
                combine(&k, i, j),
                r.k[i][j],
                scale_k,
            );
        }
        for (j, &report) in r.c[i].iter().enumerate() {
            assert_entry(
                &format!("C[{}][{}]", i + 1, j + 1),
                combine_c(i, j),
                report,
                scale_k,
            );
        }
    }
}

#[test]
fn zero_state_and_zero_input_is_an_equilibrium_of_the_nonlinear_model() {
    let mut xdot = [0.0; NS];
    bp::rhs(
        0.0,
        &[0.0; NS],
        &[0.0; NI],
        &bp::Params::default(),
        &mut xdot,
    );
    assert!(xdot.iter().all(|v| v.abs() < 1e-12), "{xdot:?}");
    let mut xdot = [0.0; dahl::N_STATES];
    dahl::rhs(
        0.0,
        &[0.0; dahl::N_STATES],
        &[0.0; NI],
        &dahl::Params::default(),
        &mut xdot,
    );
    assert!(xdot.iter().all(|v| v.abs() < 1e-12), "{xdot:?}");
}

#[test]
fn released_from_a_5_degree_cable_angle_energy_is_conserved_over_100_s() {
    // friction off (J_A = 0), motor torques zero; cable torsion and flex pivots are springs
    let mut sys = bp::System::default();
    sys.params.TFA = 0.0;
    let mut x0 = [0.0; NS];
    x0[8] = 5f64.to_radians(); // theta_C2
    let opts = SimOptions::new(0.0, 100.0, Method::dopri5(1e-11, 1e-13)).with_output_interval(0.5);
    let traj = simulate(&sys, &x0, &zero_input, &opts).unwrap();
    let u = [0.0; NI];
    let e0 = sys.energy(0.0, &x0, &u);
    let swing = traj.x.iter().map(|x| x[8].abs()).fold(0.0f64, f64::max);
    assert!(swing > 4f64.to_radians(), "the cable should swing");
    let drift = traj
        .x
        .iter()
        .map(|x| (sys.energy(0.0, x, &u) - e0).abs())
        .fold(0.0f64, f64::max);
    assert!(drift < 1e-8 * e0.abs(), "energy drift {drift:e} of {e0:e}");
}

/// The full Dahl model linearized at rest is the report's spring: the 17-state A has the
/// 16-state A's eigenvalues and one more at zero (the friction state's integrator).
#[test]
fn dahl_friction_linearizes_to_the_reports_spring() {
    let mut a = [[0.0; dahl::N_STATES]; dahl::N_STATES];
    let mut b = [[0.0; NI]; dahl::N_STATES];
    dahl::jacobians(
        0.0,
        &[0.0; dahl::N_STATES],
        &[0.0; NI],
        &dahl::Params::default(),
        &mut a,
        &mut b,
    );
    let p = dahl::Params::default();
    // dT/dt = J_A θ̇_P1 at rest, and T acts as -T on the azimuth axis
    let theta_p1_rate_row = {
        let mut xdot = [0.0; dahl::N_STATES];
        let mut x = [0.0; dahl::N_STATES];
        x[5] = 1e-3; // omega_P1 turns the azimuth gimbal
        dahl::rhs(0.0, &x, &[0.0; NI], &p, &mut xdot);
        xdot[13] / 1e-3
    };
    assert!((a[16][5] - p.TFA * theta_p1_rate_row).abs() < 1e-9 * p.TFA);
    let (a16, _) = generated(0.0);
    let mut ev17 = eigenvalues(&a).unwrap();
    let ev16 = eigenvalues(&a16).unwrap();
    for e in &ev16 {
        let k = ev17
            .iter()
            .position(|f| (f.0 - e.0).abs() + (f.1 - e.1).abs() < 1e-6 * (1.0 + e.1.abs()))
            .unwrap_or_else(|| {
                panic!("eigenvalue {e:?} of the spring model missing from the Dahl model")
            });
        ev17.remove(k);
    }
    assert_eq!(ev17.len(), 1);
    assert!(
        ev17[0].0.abs() < 1e-9 && ev17[0].1.abs() < 1e-9,
        "left over: {ev17:?}"
    );
}

/// Beyond the small-motion limit the Dahl torque saturates at the Coulomb torque T_fo: a motor
/// torque well above it drives the azimuth one way, and the square law `dT/dθ = σ (1 - T/T_fo)²`
/// integrates to `T = T_fo σ θ / (T_fo + σ θ)` along the travel θ = θ_P1.
#[test]
fn dahl_friction_follows_its_closed_form_and_saturates_at_the_coulomb_torque() {
    let sys = dahl::System::default();
    let t_a = 4.0 * sys.params.TFO;
    let input = move |_t: f64, _x: &[f64], u: &mut [f64]| {
        u.fill(0.0);
        u[0] = t_a;
    };
    let opts = SimOptions::new(0.0, 20.0, Method::dopri5(1e-9, 1e-12));
    let traj = simulate(&sys, &[0.0; dahl::N_STATES], &input, &opts).unwrap();
    let last = traj.final_state().unwrap();
    let (tc, sigma) = (sys.params.TFO, sys.params.TFA);
    for x in &traj.x {
        let theta = x[13];
        let expected = tc * sigma * theta / (tc + sigma * theta);
        assert!(
            (x[16] - expected).abs() < 1e-6 * tc,
            "T_fA = {} at θ_P1 = {theta}, closed form {expected}",
            x[16]
        );
    }
    assert!(
        last[13] > 5.0,
        "the azimuth should turn far: theta_P1 = {}",
        last[13]
    );
    assert!(
        last[16] > 0.98 * tc && last[16] < tc,
        "friction torque {} vs T_fo = {tc}",
        last[16]
    );
}
