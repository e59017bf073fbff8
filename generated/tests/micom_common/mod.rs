//! Helpers the MICOM mirror tests share: states and inputs by name, and the parameter sets
//! without bearing friction or without any dissipation.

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
