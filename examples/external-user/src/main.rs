//! Simulates the pan/tilt gimbal that `build.rs` generated from `models/pan_tilt.json`: 5 s
//! from the spec's initial state with constant motor torques, classical RK4 with a 1 ms step,
//! and prints the run and its final state as JSON.
//!
//! The generated module is used both ways: its plain functions (`rhs` over arrays and
//! `Params`, no runtime needed) and its `System`, which implements the runtime's `Model`.

// One module per spec: `pan_tilt`.
include!(concat!(env!("OUT_DIR"), "/models.rs"));

use gimbalgen_runtime::{Method, Model, SimOptions, simulate};
use pan_tilt::{INPUT_NAMES, N_INPUTS, N_STATES, Params, STATE_NAMES, System};

/// The constant motor torques (N m), in `INPUT_NAMES` order.
const TORQUE: [f64; N_INPUTS] = [0.02, 0.01];
/// Simulated time (s) and RK4 step (s).
const DURATION: f64 = 5.0;
const STEP: f64 = 1e-3;

fn main() {
    let system = System {
        params: Params::default(),
    };
    let x0 = system.initial_state();

    // The plain function: the state derivative at the start.
    let mut xdot = [0.0; N_STATES];
    let start: [f64; N_STATES] = pan_tilt::INITIAL_STATE;
    pan_tilt::rhs(0.0, &start, &TORQUE, &system.params, &mut xdot);

    // Through the runtime's Model trait.
    let input = |_t: f64, _x: &[f64], u: &mut [f64]| u.copy_from_slice(&TORQUE);
    let opts = SimOptions::new(0.0, DURATION, Method::rk4(STEP)).with_output_interval(0.01);
    let traj = match simulate(&system, &x0, &input, &opts) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let final_state = traj.final_state().unwrap_or(&x0);
    let named = |names: &[&str], values: &[f64]| {
        let items: Vec<String> = names
            .iter()
            .zip(values)
            .map(|(n, v)| format!("\"{n}\": {v:?}"))
            .collect();
        format!("{{{}}}", items.join(", "))
    };
    println!("{{");
    println!("  \"model\": \"{}\",", pan_tilt::NAME);
    println!("  \"method\": \"rk4\", \"step\": {STEP:?}, \"duration\": {DURATION:?},");
    println!("  \"input\": {},", named(&INPUT_NAMES, &TORQUE));
    println!("  \"initial_rates\": {},", named(&STATE_NAMES, &xdot));
    println!("  \"final_time\": {:?},", traj.final_time().unwrap_or(0.0));
    println!("  \"final_state\": {}", named(&STATE_NAMES, final_state));
    println!("}}");
}
