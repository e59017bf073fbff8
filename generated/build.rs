//! Derives every shipped model spec and writes its module into `OUT_DIR`. A spec error fails
//! the build with the validator's message (file, line/column or field path).

/// The models generated with the batched right-hand side `rhs_lanes`: the balloon, whose
/// Monte Carlo (`scenarios/balloon_step_monte_carlo.json`) runs its draws in lanes, and its
/// Dahl-friction variant. The others' ensembles run lane by lane: `rhs_lanes` would double
/// their compile time, which a spec change pays again.
const LANES_MODELS: &[&str] = &["balloon_pointing", "balloon_pointing_dahl"];

fn main() {
    let specs = concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models");
    if let Err(e) = gimbalgen_codegen::Builder::new()
        .spec_dir(specs)
        .lanes_for(LANES_MODELS)
        .generate()
    {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
