//! The n-link spatial chain family of the benchmarks, as spec JSON.
//!
//! The chain hangs along −z from a fixed base. Link `i` turns on joint `q_i` about z, y, x in
//! turn; joint `i + 1` sits 0.5 m below joint `i` (the first one at the base origin), and each
//! link's centre of mass is 0.3 m down the link. Masses run 1, 1.25, …, 2 kg and repeat; the
//! inertia tensors about the centres of mass are diagonal and differ per axis and per link.
//! Every joint has a spring (2 N m/rad, rest angle 0), a damper (0.1 N m s/rad) and an
//! actuator torque `tau_i` from an input. All values are literal numbers, so the emitted code
//! sees them as constants — as a symbolic articulated-body code for the same chain would.
//!
//! `build.rs` includes this file too (`#[path = "src/chain.rs"] mod chain;`), so the specs the
//! build generates code from and the ones the benches and tests derive at run time are one.

use serde_json::{Value, json};

/// The chain lengths benchmarked: `chain_2`, `chain_4`, `chain_8`, `chain_16`.
pub const CHAIN_SIZES: [usize; 4] = [2, 4, 8, 16];

/// The model name of the `n`-link chain: `chain_<n>`.
pub fn chain_name(n: usize) -> String {
    format!("chain_{n}")
}

/// The spec of the `n`-link chain, as pretty-printed JSON text.
pub fn chain_spec_json(n: usize) -> String {
    let axes = ["z", "y", "x"];
    let inputs: Vec<Value> = (0..n)
        .map(|i| json!({ "name": format!("tau_{i}"), "unit": "N m", "doc": format!("actuator torque at joint q_{i}") }))
        .collect();
    let bodies: Vec<Value> = (0..n)
        .map(|i| {
            let parent = if i == 0 { "base".to_string() } else { format!("link_{}", i - 1) };
            let offset = if i == 0 { [0.0, 0.0, 0.0] } else { [0.0, 0.0, -0.5] };
            let k = i as f64;
            json!({
                "name": format!("link_{i}"),
                "parent": parent,
                "doc": format!("link {i}: 0.5 m long, turning about the {} axis of {parent}", axes[i % 3]),
                "joint": {
                    "type": "revolute",
                    "axis": axes[i % 3],
                    "coordinate": format!("q_{i}"),
                    "offset": offset,
                },
                "mass": 1.0 + (i % 5) as f64 / 4.0,
                "com": [0.0, 0.0, -0.3],
                "inertia": {
                    "xx": (20.0 + k) / 1000.0,
                    "yy": (30.0 + k) / 1000.0,
                    "zz": (10.0 + 0.5 * k) / 1000.0,
                },
            })
        })
        .collect();
    let forces: Vec<Value> = (0..n)
        .flat_map(|i| {
            let q = format!("q_{i}");
            [
                json!({ "type": "spring", "coordinate": q, "stiffness": 2.0, "rest": 0.0 }),
                json!({ "type": "damper", "coordinate": q, "coefficient": 0.1 }),
                json!({ "type": "actuator", "coordinate": q, "torque": format!("tau_{i}") }),
            ]
        })
        .collect();
    let spec = json!({
        "name": chain_name(n),
        "doc": format!(
            "A {n}-link spatial chain hanging along -z from a fixed base: joint axes cycling z, y, x, \
             links 0.5 m long, centres of mass 0.3 m down each link, a spring, a damper and an \
             actuator torque at every joint. The benchmark family of gimbalgen-benches."
        ),
        "units": { "system": "si" },
        "gravity": [0.0, 0.0, "-g"],
        "inputs": inputs,
        "bodies": bodies,
        "forces": forces,
    });
    format!("{spec:#}\n")
}
