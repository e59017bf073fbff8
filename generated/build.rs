//! Derives every shipped model spec and writes its module into `OUT_DIR`, with the batched
//! right-hand side for the models `src/lanes_models.rs` lists. A spec error fails the build
//! with the validator's message (file, line/column or field path).

#[path = "src/lanes_models.rs"]
mod lanes_models;

fn main() {
    println!("cargo::rerun-if-changed=src/lanes_models.rs");
    let specs = concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models");
    if let Err(e) = gimbalgen_codegen::Builder::new()
        .spec_dir(specs)
        .lanes_for(lanes_models::LANES_MODELS)
        .generate()
    {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
