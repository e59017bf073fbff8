//! Derives `models/pan_tilt.json` and writes its module into `OUT_DIR`; a spec mistake fails
//! the build with the validator's message (file and line, or the field path).

fn main() {
    let built = gimbalgen_codegen::Builder::new()
        .spec("models/pan_tilt.json")
        .generate();
    if let Err(e) = built {
        for line in e.to_string().lines() {
            println!("cargo::error={line}");
        }
    }
}
