//! Helpers the MICOM mirror tests share: states and inputs by name, the parameter sets
//! without bearing friction or without any dissipation, and the wire drive's static solution.

#![allow(dead_code)] // each test file uses some of these

use gimbalgen_models::micom_mirror as mm;

/// Number of states.
pub const N: usize = mm::N_STATES;
/// Number of inputs.
pub const NU: usize = mm::N_INPUTS;

/// The index of state `name`.
pub fn state(name: &str) -> usize {
    mm::state_index(name).unwrap()
}

/// The index of input `name`.
pub fn input(name: &str) -> usize {
    mm::input_index(name).unwrap()
}

/// `p` with the four bearings' Coulomb friction off (its smoothed law is a steep damper at
/// rest, and the exact one is not linear).
pub fn without_coulomb(p: mm::Params) -> mm::Params {
    mm::Params {
        C_G: 0.0,
        C_P: 0.0,
        C_M: 0.0,
        C_B: 0.0,
        ..p
    }
}

/// No friction or damping of any kind: the conservative mechanism.
pub fn conservative() -> mm::Params {
    without_coulomb(mm::Params {
        c_w: 0.0,
        N_G: 0.0,
        N_P: 0.0,
        N_M: 0.0,
        N_B: 0.0,
        N_A: 0.0,
        N_E: 0.0,
        ..mm::Params::default()
    })
}

/// The mirror angle at which the wire holds the mirror and the balancer still against the
/// loads `tau_m`, `tau_b` (friction, inertia, gravity: the torques the wire must supply) with
/// the platform at `theta_p` — the static wire equations
///   r_M² (K1 + KM) θM − r_M r_B KM θB = r_M r_P K1 θP − τ_M
///   r_B² (KP + KM) θB − r_B r_M KM θM = r_B r_P KP θP − τ_B
/// solved for θM. Without loads and with r_M = 2 r_P, equal segments: θM = θP/2.
pub fn static_mirror_angle(p: &mm::Params, theta_p: f64, tau_m: f64, tau_b: f64) -> f64 {
    let a = [
        [p.r_M * p.r_M * (p.K1 + p.KM), -p.r_M * p.r_B * p.KM],
        [-p.r_B * p.r_M * p.KM, p.r_B * p.r_B * (p.KP + p.KM)],
    ];
    let b = [
        p.r_M * p.r_P * p.K1 * theta_p - tau_m,
        p.r_B * p.r_P * p.KP * theta_p - tau_b,
    ];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    (b[0] * a[1][1] - a[0][1] * b[1]) / det
}
