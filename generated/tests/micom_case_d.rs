//! The MICOM mirror's linearized equations against the report's case d) (eqs. 196–201),
//! coefficient by coefficient, and the mass-unbalance terms of its case c) for the mirror and
//! the platform.
//!
//! Case d) is the balanced (`m_u = P_u = 0`), small-motion case. Each printed equation is
//! written here as a list of left-hand-side coefficients, each a formula of the parameters,
//! and compared with the generated descriptor form `M ẋ = K x + C u` at rest (`M` holds the
//! coefficients of the accelerations, `-K` those of the states, `-C` those of the inputs).
//! Where the print is wrong, the coefficient carries the printed and the derived value and the
//! reason; the model must equal the derived one. Every entry not listed must be zero.
//! Coulomb friction is set to zero: its exact law is not linear (the print writes it as
//! `C sgn θ̇`), and the model's smoothed law adds `C/ε` to the damping, checked separately.
//! Case c) keeps the unbalances `m` (the mirror's centre of mass at `m m2`) and `P` (the
//! platform's at `−P p2`): their gravity and base-acceleration terms are added to the same
//! rows and checked the same way.

use gimbalgen_models::micom_mirror as mm;

mod micom_common;
use micom_common::{N, NU, conservative, input, state, without_coulomb};

/// The case d) parameter set: the model's defaults, balanced, without Coulomb friction and
/// without the wire damping the report does not have.
fn case_d() -> mm::Params {
    without_coulomb(mm::Params {
        m_u: 0.0,
        P_u: 0.0,
        c_w: 0.0,
        ..mm::Params::default()
    })
}

/// What a left-hand-side coefficient multiplies.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Of {
    /// The second derivative of a coordinate.
    Accel(&'static str),
    /// A state (a coordinate or its rate).
    State(&'static str),
    /// An input.
    Input(&'static str),
}

/// One coefficient of a printed equation: the printed value and, where the print is wrong,
/// the derived value and why.
struct Coef {
    of: Of,
    printed: f64,
    derived: Option<(f64, &'static str)>,
}

impl Coef {
    fn value(&self) -> f64 {
        self.derived.map_or(self.printed, |(d, _)| d)
    }
}

fn c(of: Of, printed: f64) -> Coef {
    Coef {
        of,
        printed,
        derived: None,
    }
}

fn fixed(of: Of, printed: f64, derived: f64, why: &'static str) -> Coef {
    Coef {
        of,
        printed,
        derived: Some((derived, why)),
    }
}

use Of::{Accel, Input, State};

/// Equations 196–201 as printed, with the corrections, as (equation, its coordinate, terms).
fn equations(p: &mm::Params) -> Rows {
    let g = 9.80665;
    let h = p.R_spin * p.spin; // ω R12 = ω R22: the rotor momentum
    let gyro_out = p.R_tr + p.C_out; // R11 + C11 = R23 + C23
    let gyro_in = p.R_tr + p.C_in; // R21 + C21, R13 + C13
    let m_gyros = 2.0 * (p.m_C + p.m_R); // both gyros, at the platform axis P_O
    // G33: every body's moment about g3 plus m x2² of each centre of mass (all x1 = 0).
    let g33_printed = p.G3
        + p.B2
        + p.P3
        + p.M3 * 0.5
        + p.M2 * 0.5
        + p.m_G * p.g2 * p.g2
        + p.m_P * p.P2o * p.P2o
        + p.m_M * p.m2o * p.m2o
        + p.m_B * p.b2 * p.b2;
    let g33 = g33_printed + gyro_in + gyro_out + m_gyros * p.P2o * p.P2o;
    let p1 = p.P1 + gyro_out + gyro_in;
    // First and product moments about G_O of the bodies the report lists, and of all.
    let first_printed = p.m_G * p.g2 - p.m_P * p.P2o + p.m_B * p.b2 + p.m_M * p.m2o;
    let first = p.m_G * p.g2 + p.m_P * p.P2o + p.m_B * p.b2 + p.m_M * p.m2o + m_gyros * p.P2o;
    let product_printed = p.m_G * p.g2 * p.g3
        + (p.M2 - p.M3) * 0.5
        + p.m_M * p.m2o * p.m3o
        + p.m_P * p.P2o * p.P3o
        + p.m_B * p.b2 * p.b3;
    let product = product_printed + m_gyros * p.P2o * p.P3o;
    let (rp, rm, rb) = (p.r_P, p.r_M, p.r_B);
    vec![
        (
            "196",
            "theta_M",
            vec![
                c(Accel("theta_M"), p.M1),
                c(Input("phi_E_ddot"), p.M1),
                c(State("theta_M_dot"), p.N_M),
                c(State("theta_M"), rm * rm * (p.K1 + p.KM)),
                c(State("theta_P"), -rm * rp * p.K1),
                c(State("theta_B"), -rm * rb * p.KM),
            ],
        ),
        (
            "197",
            "theta_P",
            vec![
                fixed(
                    Accel("theta_P"),
                    p.P1,
                    p1,
                    "the gyro floats and rotors ride on the platform: their moments about p1 \
                     (R11 + C11 for the azimuth gyro's output axis, R21 + C21 for the elevation \
                     gyro's input axis) add to P1",
                ),
                fixed(
                    Accel("beta_1"),
                    0.0,
                    -gyro_out,
                    "the mass matrix is symmetric: eq. 200 couples beta_1 to theta_P by \
                     -(R11 + C11), so eq. 197 has the same coefficient on beta_1''",
                ),
                fixed(
                    Input("phi_E_ddot"),
                    p.P1,
                    p1,
                    "as theta_P'': the gyros turn with P",
                ),
                c(State("theta_P_dot"), p.N_P),
                fixed(
                    State("theta_P"),
                    rp * rp * (p.K1 + p.KP),
                    rp * rp * (p.K1 + p.KP) + p.K_S,
                    "the flex lead's torque -K_S theta_P (eq. 127) is dropped from the printed \
                     equation of motion",
                ),
                c(State("theta_M"), -rp * rm * p.K1),
                c(State("theta_B"), -rp * rb * p.KP),
                c(Input("T_mP"), -1.0),
                fixed(
                    State("theta_G_dot"),
                    0.0,
                    2.0 * h,
                    "gyroscopic reaction of both rotors (momentum H along -p2) to the azimuth \
                     rate: the velocity-coupling matrix is skew (G[P][G] = -G[G][P]) so that \
                     the rotors do no work; the print keeps only the gyros' side (one-way)",
                ),
                fixed(
                    Input("phi_A_dot"),
                    0.0,
                    2.0 * h,
                    "as theta_G': the azimuth rate",
                ),
                fixed(
                    State("beta_2_dot"),
                    0.0,
                    h,
                    "reaction of eq. 201's -omega R22 theta_P' (skew symmetry: no work)",
                ),
            ],
        ),
        (
            "198",
            "theta_B",
            vec![
                c(Accel("theta_B"), p.B1),
                c(Input("phi_E_ddot"), -p.B1),
                c(State("theta_B_dot"), p.N_B),
                c(State("theta_B"), rb * rb * (p.KP + p.KM)),
                c(State("theta_P"), -rb * rp * p.KP),
                c(State("theta_M"), -rb * rm * p.KM),
            ],
        ),
        (
            "199",
            "theta_G",
            vec![
                fixed(
                    Accel("theta_G"),
                    g33_printed,
                    g33,
                    "G33 is the moment of everything G carries about g3: the gyros on the \
                     platform add R13 + C13, R23 + C23 and their m x2²",
                ),
                fixed(Input("phi_A_ddot"), g33_printed, g33, "as theta_G''"),
                fixed(
                    Accel("beta_2"),
                    0.0,
                    gyro_out,
                    "symmetric mass matrix: eq. 201 couples theta_G to beta_2 by R23 + C23",
                ),
                c(State("theta_G_dot"), p.N_G),
                c(Input("T_mG"), -1.0),
                fixed(
                    Input("phi_R_ddot"),
                    -product_printed,
                    -product,
                    "the product of inertia about (g2, g3) of everything G carries includes \
                     the gyros' m x2 x3 (the print's (M2 - M3)C² is (M2 - M3) s_alpha c_alpha = \
                     (M2 - M3)/2 at alpha = 45 deg, as its case b) prints it)",
                ),
                fixed(
                    Input("V1_dot"),
                    first_printed,
                    -first,
                    "d'Alembert's force -m V1' e1 at a centre of mass x2 e2 turns G by \
                     +m x2 V1' about e3, so the left side carries -sum(m x2) V1' with every \
                     body's first moment of the same sign, as the print's own case b) writes \
                     it in its V3 omega2 and V_G2 omega3 terms; the printed signs (+ for G, B, \
                     M, - for P) are not even consistent between cases b), c) and d)",
                ),
                fixed(
                    Input("phi_R"),
                    0.0,
                    g * first,
                    "gravity and base acceleration enter only as their difference (the \
                     equivalence principle): a roll phi_R tilts gravity to +g phi_R e1, which \
                     acts as V1' = -g phi_R; the print drops it with the gravity terms",
                ),
                fixed(
                    State("theta_P_dot"),
                    0.0,
                    -2.0 * h,
                    "the rotors' momentum H along -p2 turns with the platform's elevation rate \
                     and the bearings carry the torque to G (skew partner of eq. 197's term)",
                ),
                fixed(
                    Input("phi_E_dot"),
                    0.0,
                    -2.0 * h,
                    "as theta_P': the elevation rate",
                ),
                fixed(
                    State("beta_1_dot"),
                    0.0,
                    h,
                    "reaction of eq. 200's -omega R12 theta_G' (skew symmetry: no work)",
                ),
            ],
        ),
        (
            "200",
            "beta_1",
            vec![
                c(Accel("beta_1"), gyro_out),
                c(Accel("theta_P"), -gyro_out),
                c(Input("phi_E_ddot"), -gyro_out),
                c(State("beta_1_dot"), p.N_A),
                c(State("theta_G_dot"), -h),
                c(Input("phi_A_dot"), -h),
                c(Input("T_mA"), -1.0),
            ],
        ),
        (
            "201",
            "beta_2",
            vec![
                c(Accel("beta_2"), gyro_out),
                c(Accel("theta_G"), gyro_out),
                c(Input("phi_A_ddot"), gyro_out),
                c(State("beta_2_dot"), p.N_E),
                c(State("theta_P_dot"), -h),
                c(Input("phi_E_dot"), -h),
                c(Input("T_mE"), -1.0),
            ],
        ),
    ]
}

/// The descriptor form `M ẋ = K x + C u`: (M, K, C).
type Descriptor = ([[f64; N]; N], [[f64; N]; N], [[f64; NU]; N]);

/// The descriptor form at rest.
fn descriptor(p: &mm::Params) -> Descriptor {
    let (mut m, mut k, mut cu) = ([[0.0; N]; N], [[0.0; N]; N], [[0.0; NU]; N]);
    mm::descriptor(0.0, &[0.0; N], &[0.0; NU], p, &mut m, &mut k, &mut cu);
    (m, k, cu)
}

/// The model's left-hand-side coefficient of `of` in the speed row of `coordinate`.
fn model_coefficient(d: &Descriptor, coordinate: &str, of: Of) -> f64 {
    let row = state(&format!("{coordinate}_dot"));
    match of {
        Of::Accel(q) => d.0[row][state(&format!("{q}_dot"))],
        Of::State(x) => -d.1[row][state(x)],
        Of::Input(u) => -d.2[row][input(u)],
    }
}

/// Rows of printed equations: (equation, its coordinate, terms).
type Rows = Vec<(&'static str, &'static str, Vec<Coef>)>;

/// Checks each row against the model: every listed coefficient equals its (derived) value, each
/// correction changes the printed value, and nothing unlisted is in the row. Returns the number
/// of corrections.
fn check_rows(d: &Descriptor, rows: &Rows) -> usize {
    let mut corrections = 0;
    for (eq, coordinate, terms) in rows {
        let row = state(&format!("{coordinate}_dot"));
        // every listed coefficient, against the derived value where the print is wrong
        let scale = terms.iter().map(|t| t.value().abs()).fold(0.0, f64::max);
        for t in terms {
            let got = model_coefficient(d, coordinate, t.of);
            assert!(
                (got - t.value()).abs() <= 1e-9 * t.value().abs().max(1e-9 * scale),
                "eq. {eq} ({coordinate}), coefficient of {:?}: model {got:e}, expected {:e}",
                t.of,
                t.value()
            );
            if let Some((derived, why)) = t.derived {
                assert!(
                    (derived - t.printed).abs() > 1e-6 * derived.abs().max(t.printed.abs()),
                    "eq. {eq} {:?}: the correction changes nothing ({why})",
                    t.of
                );
                corrections += 1;
            }
        }
        // and nothing else in the row
        let listed = |of: Of| terms.iter().any(|t| t.of == of);
        for j in 0..N {
            let name = mm::STATE_NAMES[j];
            if j >= N / 2 {
                let q: &'static str = mm::STATE_NAMES[j - N / 2];
                assert!(
                    listed(Of::Accel(q)) || d.0[row][j].abs() <= 1e-9 * scale,
                    "eq. {eq}: unlisted mass entry on {q}'': {:e}",
                    d.0[row][j]
                );
            }
            assert!(
                listed(Of::State(name)) || d.1[row][j].abs() <= 1e-9 * scale,
                "eq. {eq}: unlisted state coefficient on {name}: {:e}",
                d.1[row][j]
            );
        }
        for (j, name) in mm::INPUT_NAMES.iter().enumerate() {
            assert!(
                listed(Of::Input(name)) || d.2[row][j].abs() <= 1e-9 * scale,
                "eq. {eq}: unlisted input coefficient on {name}: {:e}",
                d.2[row][j]
            );
        }
    }
    corrections
}

#[test]
fn linearized_model_equals_case_d_equations_196_to_201_with_the_corrections_stated() {
    let p = case_d();
    let corrections = check_rows(&descriptor(&p), &equations(&p));
    assert_eq!(corrections, 16, "the corrections listed above");
}

/// Adds a term to a row: to the coefficient of the same quantity if there is one.
fn add(terms: &mut Vec<Coef>, of: Of, printed: f64, derived: Option<(f64, &'static str)>) {
    match terms.iter_mut().find(|t| t.of == of) {
        Some(t) => {
            t.derived = match (t.derived, derived) {
                (Some((d, why)), _) => Some((d + derived.map_or(printed, |(e, _)| e), why)),
                (None, Some((e, why))) => Some((t.printed + e, why)),
                (None, None) => None,
            };
            t.printed += printed;
        }
        None => terms.push(Coef {
            of,
            printed,
            derived,
        }),
    }
}

/// The mirror's and the platform's rows of case c) (the linearized equations with the mass
/// unbalances m and P): case d)'s rows 196 and 197 with the unbalance terms added.
fn case_c_rows(p: &mm::Params) -> Rows {
    let g = 9.80665;
    let (c, s) = (
        std::f64::consts::FRAC_1_SQRT_2,
        std::f64::consts::FRAC_1_SQRT_2,
    ); // α = 45°
    let (mm_, mu, mp, pu) = (p.m_M, p.m_u, p.m_P, p.P_u);
    let mut rows: Rows = equations(p)
        .into_iter()
        .filter(|(eq, _, _)| *eq == "196" || *eq == "197")
        .collect();
    let mirror = &mut rows[0].2;
    // (M1 + m_M m²) ω̇1M, ω̇1M = θ̈M + ω̇1G, and m_M m (m2 cα − m3 sα) ω̇1G
    add(mirror, Accel("theta_M"), mm_ * mu * mu, None);
    let tangential = mm_ * mu * (p.m2o * c - p.m3o * s);
    add(
        mirror,
        Input("phi_E_ddot"),
        mm_ * mu * mu + tangential,
        None,
    );
    add(mirror, Input("V3_dot"), mm_ * mu * c, None);
    add(
        mirror,
        State("theta_M"),
        -mm_ * g * mu * s,
        Some((
            mm_ * g * mu * s,
            "the print's + m_M m g c_alpha has gravity's sign flipped against its own V3' \
             term: with e3 up, gravity and the base's acceleration enter as g + V3' (the \
             equivalence principle), so the weight of the offset m m2 restores the 45 deg \
             position instead of toppling it",
        )),
    );
    add(
        mirror,
        Input("phi_E"),
        0.0,
        Some((
            mm_ * g * mu * s,
            "the base's elevation tilts gravity in the mirror's plane: the offset's angle to \
             the vertical is theta_M + phi_E, so phi_E has theta_M's gravity coefficient",
        )),
    );
    add(
        mirror,
        Input("V2_dot"),
        0.0,
        Some((
            mm_ * mu * s,
            "the offset m m2 at 45 deg has a vertical component m s_alpha, on which the \
             d'Alembert force of a forward acceleration V2' acts; the print keeps V3' only",
        )),
    );
    let platform = &mut rows[1].2;
    // (P1 + m_P P²) ω̇1P, −m_P P (V3' + P2 ω̇1G); the gravity torque −m_P g P is constant
    let inertia = mp * pu * pu;
    add(
        platform,
        Accel("theta_P"),
        inertia,
        Some((inertia, "(as case d)")),
    );
    let tangential = -mp * pu * p.P2o;
    add(
        platform,
        Input("phi_E_ddot"),
        inertia + tangential,
        Some((inertia + tangential, "(as case d)")),
    );
    add(platform, Input("V3_dot"), -mp * pu, None);
    rows
}

#[test]
fn mass_unbalance_terms_equal_case_c_for_the_mirror_and_platform_with_the_corrections_stated() {
    let p = without_coulomb(mm::Params {
        c_w: 0.0,
        ..mm::Params::default()
    });
    assert!(p.m_u > 0.0 && p.P_u > 0.0);
    let corrections = check_rows(&descriptor(&p), &case_c_rows(&p));
    // the platform row's seven from case d), and three in the mirror's unbalance terms
    assert_eq!(corrections, 10);
}

#[test]
fn velocity_coupling_of_the_gyros_is_skew_so_the_rotors_do_no_work() {
    // The full Lagrangian's damping-free velocity matrix on (theta_G, theta_P, beta_1, beta_2)
    // is skew: the rotors' gyroscopic forces are workless. The report's one-way coupling (the
    // gyro terms of eqs. 200-201 only) is not.
    let p = conservative();
    let (_, k, _) = descriptor(&p);
    let coords = [
        "theta_G", "theta_P", "theta_M", "theta_B", "beta_1", "beta_2",
    ];
    let h = p.R_spin * p.spin;
    for a in coords {
        for b in coords {
            let gab = -k[state(&format!("{a}_dot"))][state(&format!("{b}_dot"))];
            let gba = -k[state(&format!("{b}_dot"))][state(&format!("{a}_dot"))];
            assert!((gab + gba).abs() < 1e-12 * h, "{a}/{b}: {gab:e} vs {gba:e}");
        }
    }
}

#[test]
fn smoothed_coulomb_friction_adds_c_over_epsilon_to_the_damping_at_rest() {
    let with_friction = mm::Params {
        m_u: 0.0,
        P_u: 0.0,
        c_w: 0.0,
        ..mm::Params::default()
    };
    let p = with_friction;
    let (d0, d1) = (descriptor(&case_d()), descriptor(&p));
    for (q, cf) in [
        ("theta_G", p.C_G),
        ("theta_P", p.C_P),
        ("theta_M", p.C_M),
        ("theta_B", p.C_B),
    ] {
        let row = state(&format!("{q}_dot"));
        let col = row;
        let extra = d0.1[row][col] - d1.1[row][col];
        assert!(
            (extra - cf / p.eps_C).abs() < 1e-9 * cf / p.eps_C,
            "{q}: {extra} vs C/eps = {}",
            cf / p.eps_C
        );
    }
}
