//! Generates the chains' code: writes the chain specs (from `src/chain.rs`) to
//! `$OUT_DIR/specs/` and derives and emits each into `$OUT_DIR`, with the `models.rs` that
//! declares and lists them. The shipped models come from `gimbalgen-models`, generated once.
//! A spec error fails the build with the validator's message.

#[path = "src/chain.rs"]
mod chain;

use std::path::{Path, PathBuf};

use gimbalgen_codegen::{JacobianMethod, JacobianSolve};

fn main() {
    if let Err(message) = run() {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let out = PathBuf::from(env_var("OUT_DIR")?);
    let chains = out.join("specs");

    // The chain specs are a function of src/chain.rs, so the build reruns on this script and
    // that file, not on the chain specs it writes itself.
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=src/chain.rs");

    std::fs::create_dir_all(&chains)
        .map_err(|e| format!("{}: cannot create: {e}", chains.display()))?;
    for n in chain::CHAIN_SIZES {
        let path = chains.join(format!("{}.json", chain::chain_name(n)));
        write_if_changed(&path, &chain::chain_spec_json(n))?;
    }

    // Without the linearization: the benches time `rhs`, and the Jacobians and descriptor
    // form of the 16-link chain alone take rustc minutes at opt-level 3. Without the runtime's
    // `Model` impl: the chains are called through their functions only.
    // With the FMA variant: `rhs` is what the benches time.
    gimbalgen_codegen::Builder::new()
        .spec_dir(&chains)
        .out_dir(&out)
        .emission(gimbalgen_codegen::Emission::Fma)
        .linearization(false)
        .runtime_impl(false)
        .lanes(true)
        .cargo_output(false)
        .generate()
        .map_err(|e| e.to_string())?;

    // The 8- and 16-link chains again with their Jacobians, by the analytical derivatives of
    // the recursive algorithms (`chain_16_analytical`, ...) and, with the feature
    // `jacobian-baseline`, by forward mode (`chain_16_forward`: about a minute of rustc), each
    // set in its own folder; their modules join the index the chains' builder wrote, outside
    // its `for_each_model!` (the registry lists the rhs chains only).
    let mut methods = vec![("analytical", JacobianMethod::Analytical)];
    if std::env::var_os("CARGO_FEATURE_JACOBIAN_BASELINE").is_some() {
        methods.push(("forward", JacobianMethod::ForwardMode));
    }
    let mut index = std::fs::read_to_string(out.join("models.rs"))
        .map_err(|e| format!("{}: cannot read: {e}", out.join("models.rs").display()))?;
    for (suffix, method) in methods {
        let mut builder = gimbalgen_codegen::Builder::new()
            .out_dir(out.join(suffix))
            .jacobian_method(method)
            .runtime_impl(false)
            .cargo_output(false);
        for n in JACOBIAN_CHAINS {
            let name = chain::chain_name(n);
            builder = builder.spec_as(
                chains.join(format!("{name}.json")),
                &format!("{name}_{suffix}"),
            );
        }
        for made in builder.generate().map_err(|e| e.to_string())? {
            index.push_str(&format!(
                "#[path = {:?}]\npub mod {};\n",
                made.file.display().to_string(),
                made.module
            ));
        }
    }
    // The 8-link chain once more with its analytical Jacobians' loop stage forced on
    // (`chain_8_loop`), which a test holds against the straight-line `chain_8_analytical`.
    let name = chain::chain_name(8);
    let made = gimbalgen_codegen::Builder::new()
        .out_dir(out.join("loop"))
        .jacobian_method(JacobianMethod::Analytical)
        .jacobian_solve(JacobianSolve::Loop)
        .runtime_impl(false)
        .cargo_output(false)
        .spec_as(chains.join(format!("{name}.json")), &format!("{name}_loop"))
        .generate()
        .map_err(|e| e.to_string())?;
    for m in made {
        index.push_str(&format!(
            "#[path = {:?}]\npub mod {};\n",
            m.file.display().to_string(),
            m.module
        ));
    }
    write_if_changed(&out.join("models.rs"), &index)?;

    // The 4- and 16-link chains once more as the printer wrote them before its tuning, for
    // `benches/rhs.rs` to time both emissions in one run: modules `baseline::chain_4`, ...,
    // declared by `baseline.rs` (their own `models.rs` is not used).
    let mut builder = gimbalgen_codegen::Builder::new()
        .out_dir(out.join("baseline"))
        .emission(gimbalgen_codegen::Emission::Baseline)
        .linearization(false)
        .runtime_impl(false)
        .cargo_output(false);
    for n in BASELINE_CHAINS {
        builder = builder.spec(chains.join(format!("{}.json", chain::chain_name(n))));
    }
    let made = builder.generate().map_err(|e| e.to_string())?;
    let baseline: String = made
        .iter()
        .map(|m| {
            format!(
                "#[path = {:?}]\npub mod {};\n",
                m.file.display().to_string(),
                m.module
            )
        })
        .collect();
    write_if_changed(&out.join("baseline.rs"), &baseline)
}

/// The chains also generated with the baseline emission (`baseline::chain_4`,
/// `baseline::chain_16`), which `benches/rhs.rs` times against the default one.
const BASELINE_CHAINS: [usize; 2] = [4, 16];

/// The chains whose Jacobians are emitted and benchmarked.
const JACOBIAN_CHAINS: [usize; 2] = [8, 16];

fn env_var(name: &str) -> Result<String, String> {
    std::env::var(name).map_err(|_| format!("{name} is not set: this script runs under cargo"))
}

/// Writes only when the content differs, so unchanged files keep their time stamps.
fn write_if_changed(path: &Path, text: &str) -> Result<(), String> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    std::fs::write(path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))
}
