//! Prints the operation counts of the benchmark chain family's functions (a development aid:
//! `cargo run --release -p gimbalgen-codegen --example chain_ops`).

#[path = "../../benches/src/chain.rs"]
mod chain;

use gimbalgen_codegen::DerivedModel;
use gimbalgen_codegen::expr::OpCount;

fn main() {
    for n in chain::CHAIN_SIZES {
        let spec = gimbalgen_spec::from_str(&chain::chain_spec_json(n), "chain.json")
            .expect("valid chain spec");
        let t0 = std::time::Instant::now();
        let m = DerivedModel::derive(&spec).expect("derives");
        let dt = t0.elapsed();
        let mass = OpCount::of(&m.graph, &m.mass_matrix_flat());
        println!(
            "n = {n:2}: rhs {}; mass matrix {}; derive {:?}",
            m.rhs_ops(),
            mass.total(),
            dt
        );
    }
}
