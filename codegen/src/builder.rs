//! The build-script API: `Builder::new().spec("models/arm.json").generate()?` derives each spec,
//! writes one module per model into `OUT_DIR`, and a `models.rs` that declares them all and
//! lists them: `MODELS` (each module's `Family`, with the runtime implementation) and the
//! `for_each_model!` macro.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::emit::{Emission, EmitOptions, emit_module};
use crate::error::CodegenError;
use crate::model::{DerivedModel, JacobianMethod};
use crate::solve_stage::JacobianSolve;

/// Generates model modules from spec files, for a crate's `build.rs`.
///
/// In `build.rs`, a spec error becomes the build's error message (file, line and column, or
/// the field path), the way cargo shows it:
///
/// ```no_run
/// // build.rs: the body of `fn main()`
/// let built = gimbalgen_codegen::Builder::new().spec("models/arm.json").generate();
/// if let Err(e) = built {
///     for line in e.to_string().lines() {
///         println!("cargo::error={line}");
///     }
/// }
/// ```
///
/// and in `lib.rs` (or `main.rs`) one line declares a module per model:
/// `include!(concat!(env!("OUT_DIR"), "/models.rs"));`. The crate depends on
/// `gimbalgen-codegen` as a build-dependency, and on `gimbalgen-runtime` (without default
/// features) unless [`Builder::runtime_impl`] is off.
///
/// Outside a build script, name the output folder:
///
/// ```
/// let dir = std::env::temp_dir().join(format!("gimbalgen-builder-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let spec = dir.join("pendulum.json");
/// std::fs::write(&spec, r#"{
///     "name": "pendulum",
///     "parameters": [{"name": "l", "value": 2.0}],
///     "gravity": [0, 0, "-g"],
///     "bodies": [{"name": "bob", "parent": "base", "mass": 1.0, "com": [0, 0, "-l"],
///                 "joint": {"type": "revolute", "axis": "y", "coordinate": "theta"}}]
/// }"#).unwrap();
/// let made = gimbalgen_codegen::Builder::new()
///     .spec_as(&spec, "swing")
///     .out_dir(dir.join("out"))
///     .runtime_impl(false)
///     .cargo_output(false)
///     .generate()
///     .unwrap();
/// assert_eq!(made[0].module, "swing");
/// let index = std::fs::read_to_string(dir.join("out/models.rs")).unwrap();
/// assert!(index.contains("pub mod swing;"));
/// let code = std::fs::read_to_string(&made[0].file).unwrap();
/// assert!(code.contains("pub const NAME: &str = \"pendulum\";"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
///
/// # `no_std`
///
/// The generated modules are not `no_std` today. Their functions call `f64` methods (`sin`,
/// `cos`, `sqrt`, `powi`, ...) that `core` does not provide on stable Rust (`core_float_math`
/// is unstable as of Rust 1.95), and the `Model` implementation returns a `Vec`
/// (`initial_state`). They allocate nothing otherwise: with [`Builder::runtime_impl`] off, the
/// module is plain functions over arrays and `Params`. Making them `no_std` would take an
/// emitter option that writes those calls through a math crate such as `libm`
/// (`libm::sin(x)`), a dependency of the user's crate.
#[derive(Debug, Clone)]
pub struct Builder {
    /// Spec files, each with the module name asked for (else the model's name).
    specs: Vec<(PathBuf, Option<String>)>,
    dirs: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    runtime_impl: bool,
    linearization: bool,
    jacobian_method: JacobianMethod,
    jacobian_solve: JacobianSolve,
    max_ops: usize,
    emission: Emission,
    cargo_output: bool,
    lanes: LanesFor,
}

/// The models that get the batched right-hand side `rhs_lanes`.
#[derive(Debug, Clone)]
enum LanesFor {
    All,
    /// The modules named (none: no model).
    Only(Vec<String>),
}

impl Default for Builder {
    fn default() -> Self {
        Builder::new()
    }
}

/// What [`Builder::generate`] wrote for one model.
#[derive(Debug, Clone)]
pub struct GeneratedModel {
    /// Model name (the spec's `name`, the module's `NAME`).
    pub name: String,
    /// The module it is declared as in `models.rs`: the model name unless
    /// [`Builder::spec_as`] gave another.
    pub module: String,
    /// The spec it came from.
    pub spec: PathBuf,
    /// The module file written.
    pub file: PathBuf,
    /// Operations in one `rhs` call.
    pub rhs_ops: usize,
}

impl Builder {
    /// A builder with no specs; output to `$OUT_DIR`, with the runtime's `Model` impl, printing
    /// `cargo::rerun-if-changed` lines.
    pub fn new() -> Builder {
        Builder {
            specs: Vec::new(),
            dirs: Vec::new(),
            out_dir: None,
            runtime_impl: true,
            linearization: true,
            jacobian_method: JacobianMethod::default(),
            jacobian_solve: JacobianSolve::default(),
            max_ops: crate::emit::MAX_EMIT_OPS,
            emission: Emission::Tuned,
            cargo_output: true,
            lanes: LanesFor::Only(Vec::new()),
        }
    }

    /// Adds a spec file; its module is named after the model.
    pub fn spec(mut self, path: impl AsRef<Path>) -> Builder {
        self.specs.push((path.as_ref().to_path_buf(), None));
        self
    }

    /// Adds a spec file whose module is called `module` (a Rust identifier): two variants of
    /// one model, or a name that suits the crate.
    pub fn spec_as(mut self, path: impl AsRef<Path>, module: &str) -> Builder {
        self.specs
            .push((path.as_ref().to_path_buf(), Some(module.to_string())));
        self
    }

    /// Adds every `*.json` file of a directory (sorted by name); adding or removing a file
    /// there reruns the build.
    pub fn spec_dir(mut self, dir: impl AsRef<Path>) -> Builder {
        self.dirs.push(dir.as_ref().to_path_buf());
        self
    }

    /// Where to write (default: `$OUT_DIR`).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Builder {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Whether `System` implements `gimbalgen_runtime::Model` (default true). Without it the
    /// modules depend on nothing.
    pub fn runtime_impl(mut self, yes: bool) -> Builder {
        self.runtime_impl = yes;
        self
    }

    /// Whether to emit the linearization (`jacobians`, `output_jacobians`, `descriptor`, the
    /// sparsity patterns, and `<module>.linearization.json` with the numeric A, B, C, D at the
    /// spec's initial state and zero inputs; default true). Without it only the right-hand side
    /// and its companions are emitted.
    pub fn linearization(mut self, yes: bool) -> Builder {
        self.linearization = yes;
        self
    }

    /// How the linearization's `A` and `B` are derived (default [`JacobianMethod::Fewest`]:
    /// the analytical derivatives of the recursive algorithms, or forward mode on a small model
    /// where that takes fewer operations).
    pub fn jacobian_method(mut self, method: JacobianMethod) -> Builder {
        self.jacobian_method = method;
        self
    }

    /// How the analytical route solves `M⁻¹` (default [`JacobianSolve::Auto`]: in a loop from
    /// [`crate::solve_stage::LOOP_STAGE_FREE`] free coordinates on).
    pub fn jacobian_solve(mut self, solve: JacobianSolve) -> Builder {
        self.jacobian_solve = solve;
        self
    }

    /// The most operations one module may have (default [`crate::emit::MAX_EMIT_OPS`]); a
    /// larger model fails the build with its size before any code is built
    /// ([`CodegenError::TooLarge`]).
    pub fn max_ops(mut self, ops: usize) -> Builder {
        self.max_ops = ops;
        self
    }

    /// Whether to emit the batched right-hand side `rhs_lanes` (default false): `rhs` for
    /// several states at once, structure of arrays, bit-identical to `rhs` lane by lane, and
    /// with the runtime implementation `SystemLanes` (`Family::instantiate_lanes`), which
    /// ensembles and Monte Carlo runs use. It costs a second and third copy of the `rhs` body
    /// to compile (portable and AVX2), instantiated where it is used.
    pub fn lanes(mut self, yes: bool) -> Builder {
        self.lanes = if yes {
            LanesFor::All
        } else {
            LanesFor::Only(Vec::new())
        };
        self
    }

    /// Emits `rhs_lanes` (see [`Builder::lanes`]) for the named modules only: the models whose
    /// ensembles or Monte Carlo runs use it, since its two copies of the `rhs` body can double
    /// a module's compile time. The others run an ensemble lane by lane (their
    /// `instantiate_lanes` gives `None`). A name no spec generates fails [`Builder::generate`].
    pub fn lanes_for(mut self, modules: &[&str]) -> Builder {
        self.lanes = LanesFor::Only(modules.iter().map(|m| m.to_string()).collect());
        self
    }

    /// How function bodies are written (default [`Emission::Tuned`]; [`Emission::Fma`] adds
    /// the FMA variants of `rhs` and `outputs`, [`Emission::Baseline`] is the emission before
    /// tuning, for benchmarks that time both).
    pub fn emission(mut self, emission: Emission) -> Builder {
        self.emission = emission;
        self
    }

    /// Whether to print `cargo::rerun-if-changed` lines (default true; off outside build.rs).
    pub fn cargo_output(mut self, yes: bool) -> Builder {
        self.cargo_output = yes;
        self
    }

    /// Derives and writes every model. The first spec error stops the build with its message.
    pub fn generate(self) -> Result<Vec<GeneratedModel>, CodegenError> {
        let out = match self
            .out_dir
            .clone()
            .or_else(|| std::env::var_os("OUT_DIR").map(PathBuf::from))
        {
            Some(d) => d,
            None => {
                return Err(CodegenError::Io {
                    path: PathBuf::from("$OUT_DIR"),
                    source: std::io::Error::other(
                        "OUT_DIR is not set: call out_dir(..) outside a build script",
                    ),
                });
            }
        };
        let mut specs = self.specs.clone();
        for dir in &self.dirs {
            if self.cargo_output {
                println!("cargo::rerun-if-changed={}", dir.display());
            }
            let entries = std::fs::read_dir(dir).map_err(|e| CodegenError::Io {
                path: dir.clone(),
                source: e,
            })?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                .collect();
            found.sort();
            specs.extend(found.into_iter().map(|p| (p, None)));
        }
        std::fs::create_dir_all(&out).map_err(|e| CodegenError::Io {
            path: out.clone(),
            source: e,
        })?;
        let mut made = Vec::new();
        let mut index =
            String::from("// Generated by gimbalgen: one module per model spec. Do not edit.\n");
        let mut modules: HashMap<String, PathBuf> = HashMap::new();
        let mut idents = Vec::new();
        for (path, module) in specs {
            if self.cargo_output {
                println!("cargo::rerun-if-changed={}", path.display());
            }
            let spec = gimbalgen_spec::load(&path)?;
            // read again for its digest (`load` already reported any read error)
            let limit = gimbalgen_spec::MAX_SPEC_BYTES;
            let text = gimbalgen_spec::read_text(&path, limit, "a spec file").map_err(|e| {
                CodegenError::Io {
                    path: path.clone(),
                    source: e,
                }
            })?;
            let module = module.unwrap_or_else(|| spec.name.clone());
            let in_file = |message: String| CodegenError::InFile {
                file: path.clone(),
                source: Box::new(CodegenError::field("module name".into(), message)),
            };
            if !is_module_name(&module) {
                return Err(in_file(format!(
                    "`{module}` cannot name a module: give `spec_as` letters, digits and `_`, not \
                     starting with a digit (and not `self`, `super`, `crate` or `_`)"
                )));
            }
            if let Some(first) = modules.insert(module.clone(), path.clone()) {
                return Err(in_file(format!(
                    "module `{module}` is already generated from `{}`; give one of them another \
                     module name with `Builder::spec_as`",
                    first.display()
                )));
            }
            let derived = DerivedModel::derive_equations(&spec).map(|mut m| {
                if self.linearization {
                    m.linearize_solving(self.jacobian_method, self.jacobian_solve);
                }
                m
            });
            let model = derived.map_err(|e| CodegenError::InFile {
                file: path.clone(),
                source: Box::new(e),
            })?;
            let opts = EmitOptions {
                source: display_path(&path),
                // canonical, so it names the file wherever the build ran from
                spec_file: std::fs::canonicalize(&path)
                    .unwrap_or_else(|_| path.clone())
                    .display()
                    .to_string(),
                spec_digest: gimbalgen_spec::digest(&text),
                runtime_impl: self.runtime_impl,
                linearization: self.linearization,
                max_ops: self.max_ops,
                lanes: match &self.lanes {
                    LanesFor::All => true,
                    LanesFor::Only(names) => names.contains(&module),
                },
                emission: self.emission,
            };
            let code = emit_module(&model, &opts).map_err(|e| CodegenError::InFile {
                file: path.clone(),
                source: Box::new(e),
            })?;
            if self.linearization {
                // The numeric linearization at the spec's operating point (its initial state,
                // zero inputs, default parameters), for tools that read JSON.
                let eval = crate::Evaluator::new(model.clone());
                let x = model.layout.initial.clone();
                let u = vec![0.0; model.layout.inputs.len()];
                let lin =
                    crate::linearize(&eval, 0.0, &x, &u).map_err(|e| CodegenError::InFile {
                        file: path.clone(),
                        source: Box::new(e),
                    })?;
                write_if_changed(
                    &out.join(format!("{module}.linearization.json")),
                    &lin.to_json(),
                )?;
            }
            let file = out.join(format!("{module}.rs"));
            write_if_changed(&file, &code)?;
            let ident = crate::emit::rust::ident(&module).to_string();
            let _ = writeln!(
                index,
                "#[path = {:?}]\npub mod {ident};",
                file.display().to_string(),
            );
            idents.push(ident);
            made.push(GeneratedModel {
                name: model.name.clone(),
                module,
                spec: path,
                file,
                rhs_ops: model.rhs_ops().total(),
            });
        }
        if let LanesFor::Only(names) = &self.lanes
            && let Some(name) = names.iter().find(|n| !modules.contains_key(*n))
        {
            let hint = gimbalgen_spec::did_you_mean(name, modules.keys().map(String::as_str));
            return Err(CodegenError::field(
                "lanes_for".into(),
                format!("no spec generates module `{name}`{hint}: name a generated module"),
            ));
        }
        index.push_str(&crate::emit::contract::registry(&idents, self.runtime_impl));
        write_if_changed(&out.join("models.rs"), &index)?;
        Ok(made)
    }
}

/// Whether `name` can be a module's name (keywords are written as raw identifiers).
fn is_module_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !["_", "self", "Self", "super", "crate"].contains(&name)
}

/// The path as the header names it: relative to the crate when possible, `/`-separated.
fn display_path(path: &Path) -> String {
    let rel = std::env::var_os("CARGO_MANIFEST_DIR")
        .and_then(|d| path.strip_prefix(d).ok().map(Path::to_path_buf))
        .unwrap_or_else(|| path.to_path_buf());
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}

/// Writes only when the content differs, so unchanged models do not recompile.
fn write_if_changed(path: &Path, text: &str) -> Result<(), CodegenError> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    std::fs::write(path, text).map_err(|e| CodegenError::Io {
        path: path.to_path_buf(),
        source: e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const PENDULUM: &str = r#"{
        "name": "pendulum",
        "gravity": [0, 0, "-g"],
        "bodies": [{"name": "bob", "parent": "base", "mass": 1.0, "com": [0, 0, -1.0],
                    "joint": {"type": "revolute", "axis": "y", "coordinate": "theta"}}]
    }"#;

    fn folder(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gimbalgen-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("pendulum.json"), PENDULUM).unwrap();
        dir
    }

    #[test]
    fn one_spec_under_two_module_names_makes_two_modules() {
        let dir = folder("two-modules");
        let spec = dir.join("pendulum.json");
        let made = Builder::new()
            .spec(&spec)
            .spec_as(&spec, "r#type")
            .spec_as(&spec, "type")
            .out_dir(dir.join("out"))
            .runtime_impl(false)
            .linearization(false)
            .cargo_output(false)
            .generate();
        // `r#type` is not a module name as written; `type` is (as a raw identifier).
        let e = made.unwrap_err().to_string();
        assert!(e.contains("`r#type` cannot name a module"), "{e}");
        let made = Builder::new()
            .spec(&spec)
            .spec_as(&spec, "type")
            .out_dir(dir.join("out"))
            .runtime_impl(false)
            .cargo_output(false)
            .generate()
            .unwrap();
        let modules: Vec<&str> = made.iter().map(|m| m.module.as_str()).collect();
        assert_eq!(modules, ["pendulum", "type"]);
        let index = std::fs::read_to_string(dir.join("out/models.rs")).unwrap();
        assert!(index.contains("pub mod pendulum;") && index.contains("pub mod r#type;"));
        // the registry: the macro over both modules, and no `MODELS` without the runtime impl
        assert!(index.contains("$callback!(pendulum);\n        $callback!(r#type);"));
        assert!(!index.contains("MODELS"));
        assert!(dir.join("out/type.linearization.json").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn lanes_for_gives_rhs_lanes_to_the_named_modules_only() {
        let dir = folder("lanes-for");
        let spec = dir.join("pendulum.json");
        let made = Builder::new()
            .spec(&spec)
            .spec_as(&spec, "batched")
            .lanes_for(&["batched"])
            .out_dir(dir.join("out"))
            .cargo_output(false)
            .generate()
            .unwrap();
        let code = |i: usize| std::fs::read_to_string(&made[i].file).unwrap();
        assert!(!code(0).contains("fn rhs_lanes"));
        assert!(!code(0).contains("SystemLanes"));
        assert!(code(1).contains("pub fn rhs_lanes"));
        assert!(code(1).contains("Ok(Some(Box::new(SystemLanes"));
        let e = Builder::new()
            .spec(&spec)
            .lanes_for(&["pendulm"])
            .out_dir(dir.join("out"))
            .cargo_output(false)
            .generate()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("lanes_for: no spec generates module `pendulm` (did you mean `pendulum`?)"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn two_specs_for_one_module_are_an_error_naming_both() {
        let dir = folder("same-module");
        std::fs::write(dir.join("copy.json"), PENDULUM).unwrap();
        let e = Builder::new()
            .spec(dir.join("pendulum.json"))
            .spec(dir.join("copy.json"))
            .out_dir(dir.join("out"))
            .cargo_output(false)
            .generate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("copy.json"), "{e}");
        assert!(
            e.contains("module `pendulum` is already generated from"),
            "{e}"
        );
        assert!(e.contains("pendulum.json"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
