//! The binaries of FMUs and their archives, for `gimbalgen fmu`: writes a small crate per
//! model (the generated model module from the codegen `Builder`, and a `lib.rs` that exports
//! the FMI functions with `gimbalgen_fmi::export_fmi2!`) into one cargo workspace in the build
//! folder, builds them as `cdylib`s in one cargo run — against the source tree's `runtime/`
//! and `fmi/` crates by path, offline when cargo's cache has what it needs, into one target
//! folder that later builds reuse, so the runtime and the FMI layer compile once — and zips
//! `modelDescription.xml` and each binary into its `.fmu`.

use crate::error::CliError;
use gimbalgen_fmi::{CoSimulation, CosimMethod};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One model to build.
#[derive(Debug, Clone)]
pub struct BuildPlan {
    /// The spec file.
    pub spec: PathBuf,
    /// The model identifier: the generated module's and the binary's name.
    pub identifier: String,
    /// The GUID the binary checks.
    pub guid: String,
    /// The Co-Simulation integrator.
    pub cosim: CoSimulation,
}

/// Where models are built: one cargo workspace whose members are the models' crates, so one
/// `cargo build` compiles the runtime and the FMI layer once for all of them and the models'
/// crates side by side.
#[derive(Debug, Clone)]
pub struct BuildSite {
    /// Where the workspace, the crates and cargo's target folder go.
    pub build_dir: PathBuf,
    /// The gimbalgen source tree (with `runtime/`, `fmi/` and `Cargo.lock`).
    pub source_dir: PathBuf,
}

/// A built binary.
#[derive(Debug, Clone)]
pub struct Built {
    /// The shared library cargo wrote.
    pub library: PathBuf,
    /// Its path in the archive: `binaries/linux64/<identifier>.so`.
    pub archive_path: String,
}

/// The source tree this gimbalgen was built from.
pub fn default_source_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// The FMI platform folder and the shared library's prefix and extension on this host.
fn platform() -> Result<(&'static str, &'static str, &'static str), CliError> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok(("linux64", "lib", "so")),
        ("windows", "x86_64") => Ok(("win64", "", "dll")),
        ("macos", "x86_64" | "aarch64") => Ok(("darwin64", "lib", "dylib")),
        (os, arch) => Err(CliError::usage(format!(
            "gimbalgen fmu builds binaries for linux64, win64 and darwin64, and this host is \
             {os} {arch}, which FMI 2.0 names no platform folder for"
        ))),
    }
}

/// Writes one file unless it already holds `text` (so cargo need not rebuild).
fn write(path: &Path, text: &str) -> Result<(), CliError> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    std::fs::create_dir_all(path.parent().unwrap_or(Path::new(".")))
        .and_then(|()| std::fs::write(path, text))
        .map_err(|source| CliError::Write {
            path: path.to_path_buf(),
            source,
        })
}

/// Writes the models' crates and their workspace, and builds them in one cargo run; returns
/// the libraries in the order of `plans`.
pub fn build(site: &BuildSite, plans: &[BuildPlan]) -> Result<Vec<Built>, CliError> {
    let (folder, prefix, ext) = platform()?;
    let source = &site.source_dir;
    for needed in ["runtime/Cargo.toml", "fmi/Cargo.toml", "Cargo.lock"] {
        if !source.join(needed).is_file() {
            return Err(CliError::usage(format!(
                "gimbalgen fmu builds the FMU's binary against the gimbalgen source tree, and \
                 `{}` has no {needed}: give the tree with --source-dir",
                source.display()
            )));
        }
    }
    // Absolute: the generated `models.rs` names its modules' files by `#[path]`, which rustc
    // reads relative to models.rs itself.
    let build_dir = std::path::absolute(&site.build_dir).map_err(|source| CliError::Write {
        path: site.build_dir.clone(),
        source,
    })?;
    for plan in plans {
        let crate_dir = build_dir.join("crates").join(&plan.identifier);
        gimbalgen_codegen::Builder::new()
            .spec_as(&plan.spec, &plan.identifier)
            .out_dir(crate_dir.join("src").join("generated"))
            .cargo_output(false)
            .generate()?;
        write(
            &crate_dir.join("Cargo.toml"),
            &manifest(&plan.identifier, source),
        )?;
        write(&crate_dir.join("src").join("lib.rs"), &lib_rs(plan))?;
    }
    write(&build_dir.join("Cargo.toml"), &workspace_manifest(plans))?;
    let lock = build_dir.join("Cargo.lock");
    if !lock.exists() {
        // The workspace's versions (thiserror, ...), which cargo's cache already holds.
        std::fs::copy(source.join("Cargo.lock"), &lock).map_err(|source| CliError::Write {
            path: lock.clone(),
            source,
        })?;
    }
    let target = build_dir.join("target");
    cargo_build(&build_dir, plans, &target)?;
    Ok(plans
        .iter()
        .map(|plan| Built {
            library: target
                .join("release")
                .join(format!("{prefix}{}.{ext}", plan.identifier)),
            archive_path: format!("binaries/{folder}/{}.{ext}", plan.identifier),
        })
        .collect())
}

/// The workspace around the models' crates, with a release profile tuned for build time.
fn workspace_manifest(plans: &[BuildPlan]) -> String {
    let members: Vec<String> = plans
        .iter()
        .map(|p| format!("{:?}", format!("crates/{}", p.identifier)))
        .collect();
    format!(
        r#"# Written by `gimbalgen fmu`: the crates of the FMUs it built last. Do not edit.
[workspace]
resolver = "3"
members = [{}]

# opt-level 2: as fast as 3 on the generated straight-line code (balloon_pointing, 2,000 s of
# Co-Simulation: 0.28 s at 2, 0.32 s at 3, 0.27 s at 1, within noise) and it built in half the
# time of 3 (21 s against 43 s); codegen units let the cores share the large generated code.
[profile.release]
opt-level = 2
codegen-units = 16
debug = false
incremental = false
"#,
        members.join(", ")
    )
}

/// A model crate's manifest: a `cdylib` named after the model, the runtime and the FMI layer
/// by path.
fn manifest(id: &str, source: &Path) -> String {
    let path = |krate: &str| {
        let p = std::fs::canonicalize(source.join(krate)).unwrap_or_else(|_| source.join(krate));
        format!("{:?}", p.display().to_string())
    };
    format!(
        r#"# Written by `gimbalgen fmu`: the FMU binary of `{id}`. Do not edit; rerun gimbalgen fmu.
[package]
name = "fmu-{id}"
version = "0.1.0"
edition = "2024"
publish = false

[lib]
name = "{id}"
crate-type = ["cdylib"]
path = "src/lib.rs"

[dependencies]
gimbalgen-runtime = {{ path = {} }}
gimbalgen-fmi = {{ path = {} }}
"#,
        path("runtime"),
        path("fmi"),
    )
}

/// `src/lib.rs`: the generated module, and the FMI functions exported for it.
fn lib_rs(plan: &BuildPlan) -> String {
    let id = &plan.identifier;
    let method = match plan.cosim.method {
        CosimMethod::Dopri5 => "Dopri5",
        CosimMethod::Rosenbrock => "Rosenbrock",
    };
    format!(
        r#"//! The FMU binary of `{id}`, written by `gimbalgen fmu` from `{spec}`. Do not edit.

include!("generated/models.rs");

gimbalgen_fmi::export_fmi2!(gimbalgen_fmi::Definition {{
    family: &crate::{id}::Family,
    guid: {guid:?},
    cosim: gimbalgen_fmi::CoSimulation {{
        method: gimbalgen_fmi::CosimMethod::{method},
        rtol: {rtol:?},
        atol_per_rtol: {atol:?},
    }},
}});
"#,
        spec = plan.spec.display(),
        guid = plan.guid,
        rtol = plan.cosim.rtol,
        atol = plan.cosim.atol_per_rtol,
    )
}

/// `cargo build --release` of the models' crates: offline first (every crate they need is in
/// cargo's cache once gimbalgen itself was built), then online if that fails.
fn cargo_build(workspace: &Path, plans: &[BuildPlan], target: &Path) -> Result<(), CliError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let run = |offline: bool| {
        let mut cmd = Command::new(&cargo);
        cmd.arg("build")
            .arg("--release")
            .arg("--lib")
            .arg("--quiet")
            .arg("--manifest-path")
            .arg(workspace.join("Cargo.toml"))
            .arg("--target-dir")
            .arg(target)
            .env_remove("CARGO_TARGET_DIR")
            .env_remove("CARGO_BUILD_TARGET");
        for plan in plans {
            cmd.arg("-p").arg(format!("fmu-{}", plan.identifier));
        }
        if offline {
            cmd.arg("--offline");
        }
        cmd.output()
    };
    let spawn_error = |e: std::io::Error| {
        CliError::usage(format!(
            "gimbalgen fmu runs cargo to build the FMU's binary, and `{}` could not be started: \
             {e}; install Rust (rustup) or set CARGO",
            cargo.to_string_lossy()
        ))
    };
    let first = run(true).map_err(spawn_error)?;
    if first.status.success() {
        return Ok(());
    }
    let second = run(false).map_err(spawn_error)?;
    if second.status.success() {
        return Ok(());
    }
    let stderr = String::from_utf8_lossy(&second.stderr);
    Err(CliError::usage(format!(
        "cargo could not build the FMUs' binaries in `{}`:\n{}",
        workspace.display(),
        stderr.trim_end()
    )))
}

/// Writes the `.fmu`: `modelDescription.xml` and the binary, deflated.
pub fn package(output: &Path, description: &str, built: &Built) -> Result<(), CliError> {
    let binary = std::fs::read(&built.library).map_err(|e| {
        CliError::usage(format!(
            "cargo reported success but the library `{}` cannot be read: {e}",
            built.library.display()
        ))
    })?;
    if let Some(parent) = output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| CliError::Write {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    let write_error = |e: std::io::Error| CliError::Write {
        path: output.to_path_buf(),
        source: e,
    };
    let file = std::fs::File::create(output).map_err(write_error)?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let zip_error = |e: zip::result::ZipError| write_error(std::io::Error::other(e));
    zip.start_file("modelDescription.xml", options)
        .map_err(zip_error)?;
    zip.write_all(description.as_bytes()).map_err(write_error)?;
    zip.start_file(built.archive_path.as_str(), options.unix_permissions(0o755))
        .map_err(zip_error)?;
    zip.write_all(&binary).map_err(write_error)?;
    zip.finish().map_err(zip_error)?;
    Ok(())
}
