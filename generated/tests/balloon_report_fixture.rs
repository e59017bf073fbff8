//! The balloon report's reference model (`fixtures::balloon_report`) on its own: its linear
//! algebra against matrices with known eigenvalues and solutions, and the rebuilt listing
//! model against truths from outside it — the kinematic rows of eqs. (18)–(20) and
//! (29)–(33), the frequencies of an independent Lagrangian of the report's system (and, with
//! the springs removed, of the closed-form double pendulum and cable torsion mode), the
//! static deflections under constant inputs, and co-rotation during a balloon spin-up.
//!
//! Run with `--nocapture` to see the A and B patterns and the eigenvalues.

mod fixtures;

use fixtures::balloon_report::{
    INPUT_NAMES, LinAlgError, Mat16, N_INPUTS, N_STATES, ReportParams, STATE_NAMES, eigenvalues,
    inverse, mat_mul, mat_vec, report_model, report_state_space, solve,
};
use gimbalgen_test_support::Rng;

/// The largest distance between each expected eigenvalue and its nearest not yet matched
/// computed one (greedy matching; the lists must have equal length).
fn worst_match(computed: &[(f64, f64)], expected: &[(f64, f64)]) -> f64 {
    assert_eq!(computed.len(), expected.len(), "eigenvalue counts differ");
    let mut used = vec![false; computed.len()];
    let mut worst = 0.0f64;
    for &(er, ei) in expected {
        let (best, dist) = computed
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, &(cr, ci))| (i, (cr - er).hypot(ci - ei)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("an unmatched eigenvalue is left");
        used[best] = true;
        worst = worst.max(dist);
    }
    worst
}

/// The monic polynomial with the given roots (conjugate pairs given once, as `im > 0`),
/// coefficients from the highest power down, leading 1 included.
fn poly_from_roots(real: &[f64], pairs: &[(f64, f64)]) -> Vec<f64> {
    let mut p = vec![1.0];
    let mut times = |factor: &[f64]| {
        let mut out = vec![0.0; p.len() + factor.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in factor.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        p = out;
    };
    for &r in real {
        times(&[1.0, -r]);
    }
    for &(re, im) in pairs {
        times(&[1.0, -2.0 * re, re * re + im * im]);
    }
    p
}

/// The companion matrix of a monic polynomial of degree `N` (coefficients highest first).
fn companion<const N: usize>(poly: &[f64]) -> [[f64; N]; N] {
    assert_eq!(poly.len(), N + 1);
    let mut c = [[0.0; N]; N];
    for j in 0..N {
        c[0][j] = -poly[j + 1];
    }
    for i in 1..N {
        c[i][i - 1] = 1.0;
    }
    c
}

#[test]
fn companion_matrix_eigenvalues_are_the_polynomial_roots() {
    let real = [1.0, -2.0, 3.5];
    let pairs = [(-0.5, 2.0), (0.25, 0.75)];
    let a: [[f64; 7]; 7] = companion(&poly_from_roots(&real, &pairs));
    let mut expected: Vec<(f64, f64)> = real.iter().map(|&r| (r, 0.0)).collect();
    for &(re, im) in &pairs {
        expected.extend([(re, im), (re, -im)]);
    }
    let computed = eigenvalues(&a).unwrap();
    let err = worst_match(&computed, &expected);
    assert!(err < 1e-10, "companion roots off by {err:e}: {computed:?}");
}

#[test]
fn cyclic_shift_eigenvalues_are_the_sixteenth_roots_of_unity() {
    // Companion of λ¹⁶ − 1: a permutation matrix, on which unshifted QR stalls, so this needs
    // the exceptional shifts.
    let mut poly = vec![0.0; 17];
    poly[0] = 1.0;
    poly[16] = -1.0;
    let a: Mat16 = companion(&poly);
    let expected: Vec<(f64, f64)> = (0..16)
        .map(|k| {
            let phi = std::f64::consts::TAU * k as f64 / 16.0;
            (phi.cos(), phi.sin())
        })
        .collect();
    let computed = eigenvalues(&a).unwrap();
    let err = worst_match(&computed, &expected);
    assert!(err < 1e-12, "roots of unity off by {err:e}: {computed:?}");
}

#[test]
fn similar_block_rotation_matrix_has_the_rotation_eigenvalues() {
    // D = diag(r_k·R(φ_k)), eigenvalues r_k·e^{±iφ_k}; A = S D S⁻¹ with a dense random S.
    let mut d = [[0.0; 16]; 16];
    let mut expected = Vec::new();
    for k in 0..8 {
        let r = 0.5 + 0.3 * k as f64;
        let phi = 0.2 + 0.37 * k as f64;
        let (c, s) = (r * phi.cos(), r * phi.sin());
        d[2 * k][2 * k] = c;
        d[2 * k][2 * k + 1] = -s;
        d[2 * k + 1][2 * k] = s;
        d[2 * k + 1][2 * k + 1] = c;
        expected.extend([(c, s), (c, -s)]);
    }
    let mut rng = Rng::new(7);
    let mut s = [[0.0; 16]; 16];
    for (i, row) in s.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = rng.uniform(-1.0, 1.0) + if i == j { 4.0 } else { 0.0 };
        }
    }
    let a = mat_mul(&mat_mul(&s, &d), &inverse(&s).unwrap());
    let computed = eigenvalues(&a).unwrap();
    let err = worst_match(&computed, &expected);
    assert!(
        err < 1e-11,
        "rotation eigenvalues off by {err:e}: {computed:?}"
    );
}

#[test]
fn triangular_matrix_eigenvalues_are_its_diagonal() {
    let mut rng = Rng::new(11);
    let mut a = [[0.0; 6]; 6];
    let diag = [-3.0, -1.5, 0.0, 0.25, 2.0, 7.0];
    for i in 0..6 {
        a[i][i] = diag[i];
        for v in a[i].iter_mut().skip(i + 1) {
            *v = rng.uniform(-2.0, 2.0);
        }
    }
    let computed = eigenvalues(&a).unwrap();
    let expected: Vec<(f64, f64)> = diag.iter().map(|&v| (v, 0.0)).collect();
    let err = worst_match(&computed, &expected);
    assert!(err < 1e-12, "diagonal off by {err:e}: {computed:?}");
}

#[test]
fn solve_recovers_a_known_solution_and_rejects_a_singular_matrix() {
    let mut rng = Rng::new(3);
    let mut m = [[0.0; 16]; 16];
    for row in m.iter_mut() {
        for v in row.iter_mut() {
            *v = rng.uniform(-1.0, 1.0);
        }
    }
    // Zero leading pivot: partial pivoting must swap rows.
    m[0][0] = 0.0;
    let x: [[f64; 2]; 16] = std::array::from_fn(|i| [i as f64 - 7.5, (i as f64).sin()]);
    let b = mat_mul(&m, &x);
    let got = solve(&m, &b).unwrap();
    for i in 0..16 {
        for j in 0..2 {
            assert!(
                (got[i][j] - x[i][j]).abs() < 1e-11,
                "x[{i}][{j}] = {}",
                got[i][j]
            );
        }
    }
    let mut singular = m;
    singular[5] = singular[2];
    assert!(matches!(
        inverse(&singular),
        Err(LinAlgError::Singular { .. })
    ));
}

#[test]
fn report_mass_matrix_is_invertible_and_its_inverse_leaves_the_kinematic_rows_alone() {
    let model = report_model(&ReportParams::default(), 0.0);
    let z = inverse(&model.m).unwrap();
    let zm = mat_mul(&z, &model.m);
    for (i, row) in zm.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((v - want).abs() < 1e-12, "(Z·M)[{i}][{j}] = {v}");
        }
    }
    // M = diag(M₁₁, I₈): Z's rows and columns 9..16 are those of the identity.
    for (i, row) in z.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if i >= 8 || j >= 8 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert_eq!(v, want, "Z[{i}][{j}]");
            }
        }
    }
}

#[test]
fn state_matrices_solve_the_descriptor_form_on_random_vectors() {
    let p = ReportParams::default();
    let mut rng = Rng::new(2024);
    for ab1 in [0.0, 3.0, -5.0] {
        let model = report_model(&p, ab1);
        let (a, b) = report_state_space(&p, ab1).unwrap();
        for _ in 0..20 {
            let x: [f64; N_STATES] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let u: [f64; N_INPUTS] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            // A·x against M⁻¹(K·x) by an independent solve.
            let ax = mat_vec(&a, &x);
            let kx = mat_vec(&model.k, &x).map(|v| [v]);
            let direct = solve(&model.m, &kx).unwrap();
            // M·(A·x) = K·x and M·(B·u) = C·u, by multiplication alone.
            let m_ax = mat_vec(&model.m, &ax);
            let m_bu = mat_vec(&model.m, &mat_vec(&b, &u));
            let cu = mat_vec(&model.c, &u);
            let scale = 1.0 + ax.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..N_STATES {
                assert!((ax[i] - direct[i][0]).abs() < 1e-12 * scale, "row {i}");
                let tol = 1e-10 * (1.0 + kx[i][0].abs());
                assert!((m_ax[i] - kx[i][0]).abs() < tol, "M·A·x row {i}");
                assert!(
                    (m_bu[i] - cu[i]).abs() < 1e-10 * (1.0 + cu[i].abs()),
                    "M·B·u row {i}"
                );
            }
        }
    }
}

#[test]
fn kinematic_rows_are_eqs_18_to_20_and_29_to_33() {
    let p = ReportParams::default();
    let (a, b) = report_state_space(&p, 0.0).unwrap();
    let (ct, st) = (p.tce.cos(), p.tce.sin());
    // 1-based (row, col, value) of every nonzero entry of A and B in rows 9..16.
    let a_expected: [(usize, usize, f64); 16] = [
        (9, 1, 1.0),   // (29) θ̇_C2 = Ω_C2
        (10, 2, 1.0),  // (30) θ̇_C3 = Ω_C3
        (11, 3, 1.0),  // (31) θ̇_G1 = Ω_G1
        (12, 4, 1.0),  // (32) θ̇_G2 = Ω_G2
        (13, 5, 1.0),  // (33) θ̇_G3 = Ω_G3
        (14, 6, ct),   // (18) θ̇_P1 = ω_P1 cos θ_CE + ω_P3 sin θ_CE − Ω_G1 − Ω_B1
        (14, 8, st),   //
        (14, 3, -1.0), //
        (15, 7, 1.0),  // (19) θ̇_P2 = ω_P2 − Ω_G2 − Ω_C2
        (15, 4, -1.0), //
        (15, 1, -1.0), //
        (16, 6, -st),  // (20) θ̇_P3 = −ω_P1 sin θ_CE + ω_P3 cos θ_CE − Ω_G3 − Ω_C3
        (16, 8, ct),   //
        (16, 5, -1.0), //
        (16, 2, -1.0), //
        (0, 0, 0.0),   // (padding, skipped)
    ];
    let mut want_a = [[0.0; N_STATES]; N_STATES];
    for &(r, c, v) in a_expected.iter().filter(|e| e.0 > 0) {
        want_a[r - 1][c - 1] = v;
    }
    for r in 8..16 {
        assert_eq!(a[r], want_a[r], "A row {} ({})", r + 1, STATE_NAMES[r]);
        let mut want_b = [0.0; N_INPUTS];
        if r == 13 {
            want_b[6] = -1.0; // (18): − Ω_B1
        }
        assert_eq!(b[r], want_b, "B row {} ({})", r + 1, STATE_NAMES[r]);
    }
}

/// The nonzero pattern of a matrix, one string of `x` and `.` per row.
fn pattern<const C: usize>(m: &[[f64; C]; N_STATES]) -> Vec<String> {
    let max = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    m.iter()
        .map(|row| {
            row.iter()
                .map(|v| if v.abs() > 1e-14 * max { 'x' } else { '.' })
                .collect()
        })
        .collect()
}

#[test]
fn state_space_pattern_is_the_decoupled_planes_of_the_namelist_model() {
    // With all products of inertia zero, M₁₁ splits into the pitch pair (rows 2, 7 on
    // Ω_C2, Ω_G2), the yaw pair (rows 1, 8 on Ω_C3, Ω_G3), the gondola's yaw (row 6) and the
    // instrument's diagonal inertia (rows 3–5); A and B inherit exactly that pattern.
    let (a, b) = report_state_space(&ReportParams::default(), 0.0).unwrap();
    let want_a = [
        "........x..x..x.", // Ω̇_C2: θ_C2, θ_G2, θ_P2 (pitch pair)
        ".........x..x..x", // Ω̇_C3: θ_C3, θ_G3, θ_P3 (yaw pair)
        "..........x..x..", // Ω̇_G1: θ_G1 (cable torsion), θ_P1 (azimuth bearing)
        "........x..x..x.", // Ω̇_G2
        ".........x..x..x", // Ω̇_G3
        ".............x.x", // ω̇_P1: azimuth and roll springs through θ_CE
        "..............x.", // ω̇_P2: elevation pivot
        ".............x.x", // ω̇_P3
        "x...............", // θ̇_C2
        ".x..............", // θ̇_C3
        "..x.............", // θ̇_G1
        "...x............", // θ̇_G2
        "....x...........", // θ̇_G3
        "..x..x.x........", // θ̇_P1
        "x..x..x.........", // θ̇_P2
        ".x..xx.x........", // θ̇_P3
    ];
    let want_b = [
        ".x..x..", // T_E, a_B3
        "..xx...", // T_R, a_B2
        "x....x.", // T_A, Ω̇_B1
        ".x..x..", //
        "..xx...", //
        "x.x....", // T_A, T_R through θ_CE
        ".x.....", // T_E
        "x.x....", //
        ".......", ".......", ".......", ".......", ".......",
        "......x", // −Ω_B1 in θ̇_P1
        ".......", ".......",
    ];
    let (pa, pb) = (pattern(&a), pattern(&b));
    println!("nonzero pattern of A (columns {STATE_NAMES:?}):");
    for (i, row) in pa.iter().enumerate() {
        println!("  {row}  {}", STATE_NAMES[i]);
    }
    println!("nonzero pattern of B (columns {INPUT_NAMES:?}):");
    for (i, row) in pb.iter().enumerate() {
        println!("  {row}  {}", STATE_NAMES[i]);
    }
    assert_eq!(pa, want_a.map(String::from));
    assert_eq!(pb, want_b.map(String::from));
}

/// Frequencies² (rad²/s²) of the planar cable-and-gondola double pendulum from its own
/// Lagrangian, in absolute angles φ₁ (cable) and φ₂ (gondola): with `I` the gondola's inertia
/// about its centre of mass for the plane, g' = g + a_B(LS1),
/// `T = ½ m_G (ℓφ̇₁ + ρ_G φ̇₂)² + ½ m_P (ℓφ̇₁ + ρ_P φ̇₂)² + ½ I φ̇₂²`,
/// `V = ½ m_T g' ℓ φ₁² + ½ (m_G ρ_G + m_P ρ_P) g' φ₂²`; the instrument, pivoted at its own
/// centre of mass with no pivot springs, does not take part.
fn double_pendulum_omega2(p: &ReportParams, inertia: f64, ab1: f64) -> [f64; 2] {
    let (mg, mp, l, g) = (p.mg(), p.mp(), p.lc, p.g + ab1);
    let m11 = (mg + mp) * l * l;
    let m12 = (mg * p.rg + mp * p.rp) * l;
    let m22 = inertia + mg * p.rg * p.rg + mp * p.rp * p.rp;
    let k11 = (mg + mp) * g * l;
    let k22 = (mg * p.rg + mp * p.rp) * g;
    // det(K − w M) = 0: (m11 m22 − m12²) w² − (k11 m22 + k22 m11) w + k11 k22 = 0.
    let qa = m11 * m22 - m12 * m12;
    let qb = k11 * m22 + k22 * m11;
    let qc = k11 * k22;
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    [(qb - disc) / (2.0 * qa), (qb + disc) / (2.0 * qa)]
}

/// The namelist parameters with the cable torsion and all bearing springs removed.
fn springless() -> ReportParams {
    ReportParams {
        kgc: 0.0,
        tfa: 0.0,
        tfe: 0.0,
        tfr: 0.0,
        ..ReportParams::default()
    }
}

/// `±i√w` for each `w`, and `count` zeros.
fn oscillators(omega2: &[f64], zeros: usize) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); zeros];
    for &w in omega2 {
        out.extend([(0.0, w.sqrt()), (0.0, -w.sqrt())]);
    }
    out
}

#[test]
fn without_springs_the_model_is_two_double_pendulums_and_eight_rigid_modes() {
    // No cable torsion and no bearing springs: the instrument's three rotations and the
    // gondola's yaw are free (a double zero each), and the pitch (θ_C2, θ_G2) and yaw
    // (θ_C3, θ_G3) planes are each the double pendulum of the closed form.
    let p = springless();
    for ab1 in [0.0, 4.0, -6.0] {
        let (a, _) = report_state_space(&p, ab1).unwrap();
        let computed = eigenvalues(&a).unwrap();
        let [w1, w2] = double_pendulum_omega2(&p, p.ig[1][1], ab1);
        let [w3, w4] = double_pendulum_omega2(&p, p.ig[2][2], ab1);
        let expected = oscillators(&[w1, w2, w3, w4], 8);
        // The zeros are four 2×2 Jordan blocks: perturbed by √ε·‖A‖, so a looser bound.
        let err = worst_match(&computed, &expected);
        assert!(err < 1e-6, "ab1 = {ab1}: off by {err:e}: {computed:?}");
        // The oscillating ones are simple (or semisimple) and come out to rounding.
        for w in [w1, w2, w3, w4] {
            let near = computed
                .iter()
                .map(|&(re, im)| re.hypot(im - w.sqrt()))
                .fold(f64::INFINITY, f64::min);
            assert!(near < 1e-10 * w.sqrt(), "ω = {} off by {near:e}", w.sqrt());
        }
    }
}

#[test]
fn vertical_balloon_acceleration_scales_the_pendulum_frequencies_by_sqrt_1_plus_ab1_over_g() {
    // Every stiffness left without springs is a weight (W + m·a_B1) = m(g + a_B1).
    let p = springless();
    let ab1 = 5.0;
    let factor = (1.0 + ab1 / p.g).sqrt();
    let top = |ab1: f64| {
        let (a, _) = report_state_space(&p, ab1).unwrap();
        eigenvalues(&a)
            .unwrap()
            .iter()
            .fold(0.0f64, |s, e| s.max(e.1))
    };
    let (f0, f1) = (top(0.0), top(ab1));
    assert!((f1 / f0 - factor).abs() < 1e-10, "{f1} / {f0} vs {factor}");
}

#[test]
fn cable_torsion_alone_gives_the_gondola_yaw_mode_sqrt_kgc_over_ig11() {
    let p = ReportParams {
        kgc: 100.0,
        ..springless()
    };
    let (a, _) = report_state_space(&p, 0.0).unwrap();
    let computed = eigenvalues(&a).unwrap();
    let [w1, w2] = double_pendulum_omega2(&p, p.ig[1][1], 0.0);
    let [w3, w4] = double_pendulum_omega2(&p, p.ig[2][2], 0.0);
    let yaw = p.kgc / p.ig[0][0];
    let expected = oscillators(&[w1, w2, w3, w4, yaw], 6);
    let err = worst_match(&computed, &expected);
    assert!(err < 1e-6, "off by {err:e}: {computed:?}");
}

#[test]
fn namelist_model_is_undamped_and_its_slowest_pendulum_mode_is_near_sqrt_g_over_lc_plus_rcm() {
    let p = ReportParams::default();
    let (a, _) = report_state_space(&p, 0.0).unwrap();
    let computed = eigenvalues(&a).unwrap();
    let top = computed.iter().fold(0.0f64, |s, e| s.max(e.0.hypot(e.1)));
    println!("eigenvalues of A at a_B(LS1) = 0 (namelist parameters):");
    for &(re, im) in &computed {
        let period = if im > 0.0 {
            format!(
                "  f = {:.6} Hz, period {:.3} s",
                im / std::f64::consts::TAU,
                std::f64::consts::TAU / im
            )
        } else {
            String::new()
        };
        println!("  {re:+.3e} {im:+.9} i{period}");
    }
    // No dissipation anywhere in the model: eight undamped oscillations, no zero modes (the
    // cable torsion and every bearing spring are nonzero).
    assert_eq!(computed.len(), 16);
    for &(re, im) in &computed {
        assert!(
            re.abs() < 1e-9 * top,
            "damped or unstable mode {re} ± {im} i"
        );
        assert!(im.abs() > 1e-3, "unexpected rigid mode {re} ± {im} i");
    }
    // The cable-pendulum pair: the slow root of the double pendulum, which for ℓ_C ≫ ρ lies
    // just below the simple-pendulum value √(g/(ℓ_C + ρ_CM)).
    let simple = (p.g / (p.lc + p.rcm())).sqrt();
    let [slow, fast] = double_pendulum_omega2(&p, p.ig[1][1], 0.0).map(f64::sqrt);
    let nearest = |w: f64| {
        computed
            .iter()
            .map(|e| (e.1 - w).abs())
            .fold(f64::INFINITY, f64::min)
    };
    println!(
        "simple pendulum √(g/(LC+RCM)) = {simple:.6} rad/s; double-pendulum closed form \
         (no springs): {slow:.6} and {fast:.6} rad/s; nearest model modes differ by {:.2e}, {:.2e}",
        nearest(slow),
        nearest(fast)
    );
    assert!(slow < simple && slow > 0.98 * simple, "{slow} vs {simple}");
    // The bearing springs (≤ 11 ft·lb/rad against ≥ 8·10⁴ ft·lb/rad of gravity) barely move it.
    assert!(
        nearest(slow) < 1e-3 * slow,
        "cable mode moved by {}",
        nearest(slow)
    );
    assert!(
        nearest(fast) < 1e-2 * fast,
        "gondola mode moved by {}",
        nearest(fast)
    );
}

/// ω² of every mode of the report's system from its own Lagrangian (no listing involved),
/// in the coordinates `q = [θ_G1, φ_C2, φ_G2, φ_C3, φ_G3, ψ_1, ψ_2, ψ_3]`: φ_C the cable
/// angles, φ_G = θ_C + θ_G the gondola's absolute tilts, ψ the instrument's absolute small
/// rotations in gondola axes (ψ_1 = θ_G1 + θ_P1, ψ_2 = φ_G2 + θ_P2, ψ_3 = φ_G3 + θ_P3).
/// `T = ½ Σ_planes [m_G (ℓφ̇_C + ρ_G φ̇_G)² + m_P (ℓφ̇_C + ρ_P φ̇_G)²] + ½ ω_Gᵀ I_G ω_G
///    + ½ ψ̇ᵀ Rᵀ I_P R ψ̇`, with ω_G = (θ̇_G1, φ̇_G2, φ̇_G3) and `R` the coarse-elevation rotation
/// of Appendix A (`v_P = R v_G`); `V = ½ Σ_planes g'[m_T ℓ φ_C² + m_T ρ_CM φ_G²] + ½ K_G/C θ_G1²
///    + ½ J_A θ_P1² + ½ J_E θ_P2² + ½ J_R θ_P3²`, g' = g + a_B(LS1).
fn lagrangian_omega2(p: &ReportParams, ab1: f64) -> Vec<f64> {
    let (mg, mp, l, g) = (p.mg(), p.mp(), p.lc, p.g + ab1);
    let mut m = [[0.0; 8]; 8];
    let mut k = [[0.0; 8]; 8];
    // The gondola's rotation ω_G = (q0, q2, q4).
    let g_axes = [0, 2, 4];
    for (a, &i) in g_axes.iter().enumerate() {
        for (b, &j) in g_axes.iter().enumerate() {
            m[i][j] += p.ig[a][b];
        }
    }
    // The two pendulum planes: (cable, gondola) = (1, 2) and (3, 4).
    for (c, gdl) in [(1, 2), (3, 4)] {
        m[c][c] += (mg + mp) * l * l;
        m[c][gdl] += (mg * p.rg + mp * p.rp) * l;
        m[gdl][c] += (mg * p.rg + mp * p.rp) * l;
        m[gdl][gdl] += mg * p.rg * p.rg + mp * p.rp * p.rp;
        k[c][c] += (mg + mp) * g * l;
        k[gdl][gdl] += (mg * p.rg + mp * p.rp) * g;
    }
    // The instrument: Rᵀ I_P R on ψ = (q5, q6, q7).
    let (c, s) = (p.tce.cos(), p.tce.sin());
    let r = [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]];
    for a in 0..3 {
        for b in 0..3 {
            let mut v = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    v += r[i][a] * p.ip[i][j] * r[j][b];
                }
            }
            m[5 + a][5 + b] = v;
        }
    }
    // Cable torsion on θ_G1; pivot springs on ψ_a − (gondola angle a).
    k[0][0] += p.kgc;
    for (a, (&gq, j)) in g_axes.iter().zip([p.tfa, p.tfe, p.tfr]).enumerate() {
        let pq = 5 + a;
        k[pq][pq] += j;
        k[gq][gq] += j;
        k[pq][gq] -= j;
        k[gq][pq] -= j;
    }
    let w = solve(&m, &k).unwrap();
    eigenvalues(&w).unwrap().iter().map(|e| e.0).collect()
}

#[test]
fn full_model_has_the_frequencies_of_the_lagrangian_of_the_reports_assumptions() {
    // All 16 eigenvalues, with every spring and (in the second set) products of inertia in
    // both bodies: the listing's Newton–Euler rows against an energy derivation.
    let products = ReportParams {
        ip: [
            [79.0, 20.0, -15.0],
            [20.0, 1830.0, 30.0],
            [-15.0, 30.0, 1830.0],
        ],
        ig: [
            [3425.0, 150.0, -80.0],
            [150.0, 1713.0, 60.0],
            [-80.0, 60.0, 1713.0],
        ],
        ..ReportParams::default()
    };
    for p in [ReportParams::default(), products] {
        for ab1 in [0.0, 3.0, -4.0] {
            let omega2 = lagrangian_omega2(&p, ab1);
            assert!(omega2.iter().all(|&w| w > 0.0), "{omega2:?}");
            let (a, _) = report_state_space(&p, ab1).unwrap();
            let computed = eigenvalues(&a).unwrap();
            let expected = oscillators(&omega2, 0);
            let top = omega2.iter().fold(0.0f64, |s, &w| s.max(w.sqrt()));
            let err = worst_match(&computed, &expected);
            assert!(
                err < 1e-9 * top,
                "ab1 = {ab1}: off by {err:e}\nlisting {computed:?}\nLagrangian {expected:?}"
            );
        }
    }
}

#[test]
fn the_printed_bearing_sign_would_make_the_instrument_unstable() {
    // Eqs. (43)–(45) print T' = T + J θ; the listing's T' = T − J θ is what the fixture
    // builds. Flipping J reproduces the printed sign: a negative spring, a real positive root.
    let printed = ReportParams {
        tfa: -11.0,
        tfe: -4.5,
        tfr: -4.5,
        ..ReportParams::default()
    };
    let (a, _) = report_state_space(&printed, 0.0).unwrap();
    let computed = eigenvalues(&a).unwrap();
    let worst = computed.iter().fold(f64::NEG_INFINITY, |s, e| s.max(e.0));
    // The elevation pivot alone: √(J_E / I_P22) is the growth rate, give or take the gondola.
    let rate = (4.5f64 / 1830.0).sqrt();
    assert!(
        worst > 0.5 * rate,
        "largest real part {worst} with the printed sign"
    );
}

/// Products of inertia in both bodies (positive definite), for tests that must see them.
fn with_products() -> ReportParams {
    ReportParams {
        ip: [
            [79.0, 20.0, -15.0],
            [20.0, 1830.0, 30.0],
            [-15.0, 30.0, 1830.0],
        ],
        ig: [
            [3425.0, 150.0, -80.0],
            [150.0, 1713.0, 60.0],
            [-80.0, 60.0, 1713.0],
        ],
        ..ReportParams::default()
    }
}

/// The state `x` with `A x + B u = 0`.
fn steady_state(p: &ReportParams, ab1: f64, u: &[f64; N_INPUTS]) -> [f64; N_STATES] {
    let (a, b) = report_state_space(p, ab1).unwrap();
    let rhs = mat_vec(&b, u).map(|v| [-v]);
    solve(&a, &rhs).unwrap().map(|r| r[0])
}

/// Asserts `got` equals `want` entry by entry, to `tol` relative to the largest entry.
fn assert_state(got: &[f64; N_STATES], want: &[f64; N_STATES], tol: f64, what: &str) {
    let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for i in 0..N_STATES {
        assert!(
            (got[i] - want[i]).abs() <= tol * scale,
            "{what}: {} = {:e}, expected {:e}",
            STATE_NAMES[i],
            got[i],
            want[i]
        );
    }
}

#[test]
fn constant_inputs_give_the_static_deflections_of_gravity_and_the_pivot_springs() {
    // A constant gimbal torque winds only its own pivot spring (the reaction on the gondola
    // cancels the spring's); a constant horizontal acceleration of the balloon tilts the whole
    // system, cable and gondola alike, onto the effective gravity g' = g + a_B(LS1).
    for p in [ReportParams::default(), with_products()] {
        for ab1 in [0.0, 3.0] {
            let g = p.g + ab1;
            let cases: [(usize, usize, f64); 5] = [
                (0, 13, 1.0 / p.tfa), // T_A → θ_P1 = T_A / J_A
                (1, 14, 1.0 / p.tfe), // T_E → θ_P2 = T_E / J_E
                (2, 15, 1.0 / p.tfr), // T_R → θ_P3 = T_R / J_R
                (3, 9, 1.0 / g),      // a_B(LS2) → θ_C3 = a_B2 / g'
                (4, 8, -1.0 / g),     // a_B(LS3) → θ_C2 = −a_B3 / g'
            ];
            for (input, state, value) in cases {
                let mut u = [0.0; N_INPUTS];
                u[input] = 1.0;
                let mut want = [0.0; N_STATES];
                want[state] = value;
                let got = steady_state(&p, ab1, &u);
                assert_state(&got, &want, 1e-9, INPUT_NAMES[input]);
            }
        }
    }
}

#[test]
fn balloon_spin_up_at_constant_rate_gives_the_co_rotating_deflections() {
    // Ω_B1 = α t: everything co-rotates with the balloon, x(t) = x0 + t x1, the instrument's
    // absolute rate growing along the vertical, i_G1 = cos θ_CE i_P1 + sin θ_CE i_P3, and the
    // springs twisted by just the torques that spin the bodies up:
    //   instrument: J θ_Pa = −α gₐᵀ I_P g₁ (gₐ the gondola axes in P axes),
    //   cable:      K_G/C θ_G1 = J_A θ_P1 − α I_G11,
    //   gondola tilt against the pendulum stiffness W_T ρ_CM:
    //               W_T ρ_CM θ_G2 = J_E θ_P2 − α I_G21,  W_T ρ_CM θ_G3 = J_R θ_P3 − α I_G31.
    let alpha = 1e-3;
    for p in [ReportParams::default(), with_products()] {
        let (a, b) = report_state_space(&p, 0.0).unwrap();
        let (c, s) = (p.tce.cos(), p.tce.sin());
        let axes = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]; // G1, G2, G3 in P axes
        let quad = |x: &[f64; 3], y: &[f64; 3]| -> f64 {
            (0..3)
                .map(|i| (0..3).map(|j| x[i] * p.ip[i][j] * y[j]).sum::<f64>())
                .sum()
        };
        let springs = [p.tfa, p.tfe, p.tfr];
        let theta_p: [f64; 3] =
            std::array::from_fn(|k| -alpha * quad(&axes[k], &axes[0]) / springs[k]);
        let stiff = p.wt() * p.rcm();
        let mut x0 = [0.0; N_STATES];
        x0[10] = (p.tfa * theta_p[0] - alpha * p.ig[0][0]) / p.kgc;
        x0[11] = (p.tfe * theta_p[1] - alpha * p.ig[1][0]) / stiff;
        x0[12] = (p.tfr * theta_p[2] - alpha * p.ig[2][0]) / stiff;
        x0[13..16].copy_from_slice(&theta_p);
        let mut x1 = [0.0; N_STATES];
        x1[5] = alpha * c;
        x1[7] = alpha * s;
        // ẋ = A(x0 + t x1) + B u(t), u = (0,…, α, α t): the constant and the t terms.
        let mut u0 = [0.0; N_INPUTS];
        u0[5] = alpha;
        let mut u1 = [0.0; N_INPUTS];
        u1[6] = alpha;
        let constant: [f64; N_STATES] =
            std::array::from_fn(|i| mat_vec(&a, &x0)[i] + mat_vec(&b, &u0)[i] - x1[i]);
        let slope: [f64; N_STATES] =
            std::array::from_fn(|i| mat_vec(&a, &x1)[i] + mat_vec(&b, &u1)[i]);
        let tol = 1e-12 * alpha;
        for i in 0..N_STATES {
            assert!(
                constant[i].abs() < tol,
                "{}: constant term {:e}",
                STATE_NAMES[i],
                constant[i]
            );
            assert!(
                slope[i].abs() < tol,
                "{}: t term {:e}",
                STATE_NAMES[i],
                slope[i]
            );
        }
    }
}
