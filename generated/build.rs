//! Derives every shipped model spec and writes its module into `OUT_DIR`. A spec error fails
//! the build with the validator's message (file, line/column or field path).

fn main() {
    let specs = concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models");
    if let Err(e) = gimbalgen_codegen::Builder::new()
        .spec_dir(specs)
        .lanes(true)
        .generate()
    {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
