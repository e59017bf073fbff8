//! The MICOM mirror model against conservation laws and static closed forms: its Jacobi
//! integral, the 2:1 wire drive under a slow slew, each gyro's steady angle under a constant
//! rate, and where its parameter set puts the wire drive's modes.

use gimbalgen_models::micom_mirror as mm;
use gimbalgen_runtime::StateFeedback;
use gimbalgen_runtime::{Method, Model, SimOptions, Trajectory, simulate, zero_input};

mod micom_common;
use micom_common::{N, NU, conservative, input, state, static_mirror_angle, without_coulomb};

/// The Jacobi integral `h = Σ q̇ ∂L/∂q̇ − L` over the free coordinates. With the rotor angles
/// prescribed (`spin · t`), `h = E − spin · p_spin` where `E = T + V` is the model's energy and
/// `p_spin = ∂T/∂(spin)` the rotors' momenta about their axes. `E` is quadratic in `spin` (the
/// rotors are symmetric, so their angle does not enter), so the central difference below is
/// exact up to rounding.
fn jacobi_integral(p: &mm::Params, t: f64, x: &[f64; N]) -> f64 {
    let u = [0.0; NU];
    let d = 1.0;
    let at = |spin: f64| mm::energy(t, x, &u, &mm::Params { spin, ..*p });
    let p_spin = (at(p.spin + d) - at(p.spin - d)) / (2.0 * d);
    mm::energy(t, x, &u, p) - p.spin * p_spin
}

#[test]
fn jacobi_integral_is_conserved_with_friction_and_motors_off_on_a_fixed_base() {
    // Not the energy T + V: the rotor motors hold the spin against the gyroscopic torques, and
    // do work doing it. What is conserved, for a Lagrangian without explicit time (the rotors are
    // symmetric), is the Jacobi integral.
    let p = conservative();
    let model = mm::System { params: p };
    let mut x0 = [0.0; N];
    for (name, v) in [
        ("theta_G", 0.3),
        ("theta_P", 0.05),
        ("theta_M", 0.02),
        ("theta_B", 0.03),
        ("beta_1", 0.02),
        ("beta_2", -0.01),
        ("theta_G_dot", 0.8),
        ("theta_P_dot", -1.2),
        ("theta_M_dot", 0.4),
        ("beta_1_dot", 0.5),
    ] {
        x0[state(name)] = v;
    }
    let opts = SimOptions::new(0.0, 1.0, Method::dopri5(1e-12, 1e-14)).with_output_interval(1e-3);
    let traj = simulate(&model, &x0, &zero_input, &opts).unwrap();
    // The scale: the energy of the motion, the state's energy above the rest state's.
    let rest = mm::energy(0.0, &[0.0; N], &[0.0; NU], &p);
    let scale = mm::energy(0.0, &x0, &[0.0; NU], &p) - rest;
    let h0 = jacobi_integral(&p, 0.0, &x0);
    let e0 = mm::energy(0.0, &x0, &[0.0; NU], &p);
    let (mut drift_h, mut drift_e) = (0.0f64, 0.0f64);
    for (k, &t) in traj.t.iter().enumerate() {
        let x: [f64; N] = traj.x[k].as_slice().try_into().unwrap();
        drift_h = drift_h.max((jacobi_integral(&p, t, &x) - h0).abs() / scale);
        drift_e = drift_e.max((mm::energy(t, &x, &[0.0; NU], &p) - e0).abs() / scale);
    }
    assert!(
        drift_h < 1e-8,
        "Jacobi integral drifts by {drift_h:e} of {scale} J"
    );
    // T + V is not conserved: the motors holding the rotor speed do work.
    assert!(drift_e > 1e-3, "T + V drifts by only {drift_e:e}");
}

/// A PD servo of `coordinate` to zero through the motor `motor`, as gain-matrix entries.
fn hold(k: &mut [f64], motor: &str, coordinate: &str, kp: f64, kd: f64) {
    let row = input(motor) * N;
    k[row + state(coordinate)] = -kp;
    k[row + state(&format!("{coordinate}_dot"))] = -kd;
}

fn run(model: &StateFeedback<'_, mm::System>, t_end: f64, dt: f64) -> Trajectory {
    let opts = SimOptions::new(0.0, t_end, Method::dopri5(1e-10, 1e-12)).with_output_interval(dt);
    simulate(model, &model.model().initial_state(), &zero_input, &opts).unwrap()
}

#[test]
fn two_to_one_drive_keeps_the_mirror_at_half_the_platform_angle_under_a_slow_slew() {
    // Equal segment stiffness and r_M = 2 r_P. The platform follows a slow smooth slew
    // theta_ref(t) through a stiff PD servo; the mirror and balancer follow on the wire alone,
    // against their friction. Statically, the wire's torques on M and B balance the friction:
    //   r_M² (K1 + KM) θM − r_M r_B KM θB = r_M r_P K1 θP − τ_M
    //   r_B² (KP + KM) θB − r_B r_M KM θM = r_B r_P KP θP − τ_B
    // with τ = N θ̇ + C tanh(θ̇/ε); with no friction this is θM = θP/2, θB = θP r_P / r_B.
    let p = mm::Params {
        m_u: 0.0, // the mirror balanced: its load is friction only
        C_G: 0.0, // the gimbal is held still: its friction law would only make the run stiff
        ..mm::Params::default()
    };
    let model = mm::System { params: p };
    assert_eq!(p.r_M, 2.0 * p.r_P);
    assert!(p.K1 == p.KM && p.KM == p.KP);
    let (rate, tau) = (0.2, 0.1); // slew rate (rad/s), smooth start time constant (s)
    let kp = 200.0;
    let reference = move |t: f64| rate * (t - tau * (1.0 - (-t / tau).exp()));
    let reference_rate = move |t: f64| rate * (1.0 - (-t / tau).exp());
    let motor = input("T_mP");
    let feedforward = move |t: f64, u: &mut [f64]| {
        u.fill(0.0);
        u[motor] = kp * reference(t) + 2.0 * reference_rate(t);
    };
    let mut k = vec![0.0; NU * N];
    hold(&mut k, "T_mP", "theta_P", kp, 2.0);
    hold(&mut k, "T_mG", "theta_G", 50.0, 2.0);
    let servo = StateFeedback::new(&model, &feedforward, k).unwrap();
    let traj = run(&servo, 1.5, 1e-3);
    let (tp, tm, tb) = (
        traj.column("theta_P").unwrap(),
        traj.column("theta_M").unwrap(),
        traj.column("theta_B").unwrap(),
    );
    let (wm, wb) = (
        traj.column("theta_M_dot").unwrap(),
        traj.column("theta_B_dot").unwrap(),
    );
    // The last 0.2 s, averaged (the wire modes ring at a few hundred Hz, barely damped).
    let last: Vec<usize> = (traj.len() - 200..traj.len()).collect();
    let mean = |v: &[f64]| last.iter().map(|&i| v[i]).sum::<f64>() / last.len() as f64;
    let (mut dev_sim, mut dev_pred) = (0.0, 0.0);
    for &i in &last {
        let friction = |n: f64, c: f64, w: f64| n * w + c * (w / p.eps_C).tanh();
        let (tau_m, tau_b) = (friction(p.N_M, p.C_M, wm[i]), friction(p.N_B, p.C_B, wb[i]));
        let theta_m = static_mirror_angle(&p, tp[i], tau_m, tau_b);
        dev_pred += (theta_m - tp[i] / 2.0) / last.len() as f64;
        dev_sim += (tm[i] - tp[i] / 2.0) / last.len() as f64;
    }
    let (theta_p, theta_m, theta_b) = (mean(&tp), mean(&tm), mean(&tb));
    assert!(theta_p > 0.2, "the platform slewed to {theta_p}");
    assert!(
        (theta_m / (theta_p / 2.0) - 1.0).abs() < 1e-3,
        "mirror {theta_m} vs half the platform {theta_p}"
    );
    assert!((theta_b / (theta_p * p.r_P / p.r_B) - 1.0).abs() < 1e-3);
    // The drive's stretch is the static stiffness formula's, to 0.1 % (measured: 5e-8).
    assert!(dev_pred.abs() > 1e-6, "a load to measure: {dev_pred:e}");
    assert!(
        (dev_sim / dev_pred - 1.0).abs() < 1e-3,
        "mirror lags half the platform by {dev_sim:e}, the stiffness formula says {dev_pred:e}"
    );
}

/// A gyro's steady angle under a constant rate `rate` of the base about `axis_rate`, with its
/// torquer closed as an electrical spring `T = −K β` and the gimbal and platform held to the
/// base by stiff servos.
fn steady_gyro_angle(rate_input: &str, torquer: &str, gyro: &str, spring: f64, rate: f64) -> f64 {
    // Bearing friction off: the servos hold the gimbal and platform, and the smoothed law's
    // steep slope at rest would only make the run stiff.
    let model = mm::System {
        params: without_coulomb(mm::Params::default()),
    };
    let angle = rate_input.trim_end_matches("_dot").to_string();
    let (ia, ir) = (input(&angle), input(rate_input));
    let feedforward = move |t: f64, u: &mut [f64]| {
        u.fill(0.0);
        u[ia] = rate * t;
        u[ir] = rate;
    };
    let mut k = vec![0.0; NU * N];
    hold(&mut k, "T_mP", "theta_P", 400.0, 3.0);
    hold(&mut k, "T_mG", "theta_G", 4000.0, 30.0);
    k[input(torquer) * N + state(gyro)] = -spring;
    let servo = StateFeedback::new(&model, &feedforward, k).unwrap();
    let traj = run(&servo, 1.0, 1e-2);
    *traj.column(gyro).unwrap().last().unwrap()
}

#[test]
fn each_gyro_settles_at_h_omega_over_k_under_a_constant_rate() {
    let p = mm::Params::default();
    let h = p.R_spin * p.spin;
    let (spring, rate) = (0.5, 0.1);
    // eq. 201: N_E β2' − H (θP' + φE') = T_mE = −K β2  ⇒  β2 = H Ω / K about the platform axis
    let beta_2 = steady_gyro_angle("phi_E_dot", "T_mE", "beta_2", spring, rate);
    // eq. 200: N_A β1' − H (θG' + φA') = T_mA = −K β1  ⇒  β1 = H Ω / K about the azimuth axis
    let beta_1 = steady_gyro_angle("phi_A_dot", "T_mA", "beta_1", spring, rate);
    let expected = h * rate / spring;
    for (name, beta) in [("beta_1", beta_1), ("beta_2", beta_2)] {
        // small angles: the pick-off torque is H Ω cos β, 1e-5 off at β = 4 mrad
        assert!(
            (beta / expected - 1.0).abs() < 1e-4,
            "{name} = {beta:e}, H Ω / K = {expected:e}"
        );
    }
}

#[test]
fn wire_drive_modes_sit_at_a_few_hundred_hz_with_two_percent_damping() {
    // The linearization at rest, Coulomb friction off (its smoothed law is a steep damper at
    // rest): the fastest modes are the wire drive's.
    let p = without_coulomb(mm::Params::default());
    let (mut a, mut b) = ([[0.0; N]; N], [[0.0; NU]; N]);
    mm::jacobians(0.0, &[0.0; N], &[0.0; NU], &p, &mut a, &mut b);
    let eig = nalgebra::DMatrix::from_fn(N, N, |i, j| a[i][j]).complex_eigenvalues();
    let fastest = eig
        .iter()
        .filter(|l| l.im > 0.0)
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap();
    let hz = fastest.norm() / (2.0 * std::f64::consts::PI);
    let zeta = -fastest.re / fastest.norm();
    assert!((200.0..600.0).contains(&hz), "fastest mode at {hz} Hz");
    assert!((0.01..0.04).contains(&zeta), "its damping ratio {zeta}");
    // without the wire's damping it barely decays (the bearings' viscous friction only)
    let (mut a0, mut b0) = ([[0.0; N]; N], [[0.0; NU]; N]);
    let undamped = mm::Params { c_w: 0.0, ..p };
    mm::jacobians(0.0, &[0.0; N], &[0.0; NU], &undamped, &mut a0, &mut b0);
    let eig0 = nalgebra::DMatrix::from_fn(N, N, |i, j| a0[i][j]).complex_eigenvalues();
    let zeta0 = eig0
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| -l.re / l.norm())
        .fold(f64::INFINITY, f64::min);
    assert!(zeta0 < 1e-3, "undamped wire: {zeta0}");
}
