//! `gimbalgen fmu SPEC -o model.fmu`: an FMI 2.0 FMU of the spec, for Model Exchange and
//! Co-Simulation in one archive — `modelDescription.xml` (every state, derivative, input,
//! output and parameter with unit, description, causality, variability and start value; the
//! model structure from the Jacobians' sparsity) and the binary for this platform, the
//! generated model compiled as a `cdylib` over `gimbalgen-fmi` ([`crate::fmu_build`]).
//!
//! Hybrid elements (exact stick–slip friction, impact end stops) switch modes at events that
//! gimbalgen-sim's adapters drive; an FMU of this tool has no events, so such a spec is refused
//! with the smooth alternatives named.

use super::derive;
use crate::error::CliError;
use crate::fmu_build::{self, BuildPlan, BuildSite};
use clap::{Args, ValueEnum};
use gimbalgen_codegen::DerivedModel;
use gimbalgen_fmi::description::{ModelInfo, Signal, Sparsity};
use gimbalgen_fmi::{CoSimulation, CosimMethod};
use gimbalgen_spec::{Force, Spec};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The spec files (JSON): one FMU each, all built in one cargo run.
    #[arg(required = true, num_args = 1..)]
    pub specs: Vec<PathBuf>,
    /// The FMU to write, for one spec [default: out/<model>.fmu]; its folder is created if
    /// needed.
    #[arg(
        short = 'o',
        long = "output",
        value_name = "FILE",
        conflicts_with = "out_dir"
    )]
    pub output: Option<PathBuf>,
    /// The folder to write each spec's `<model>.fmu` into [default: out].
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// The integrator of fmi2DoStep (Co-Simulation): dopri5, or rosenbrock for stiff models.
    #[arg(long, value_enum, default_value_t = CosimName::Dopri5)]
    pub cs_method: CosimName,
    /// Relative tolerance of fmi2DoStep when the importer gives none (fmi2SetupExperiment);
    /// the absolute tolerance is 1/100 of the relative one.
    #[arg(
        long,
        value_name = "R",
        default_value_t = 1e-8,
        allow_negative_numbers = true
    )]
    pub rtol: f64,
    /// Where the FMUs' crates are written and built (cargo's target folder is kept there, so
    /// later builds reuse the compiled runtime) [default: .fmu-build beside the output].
    #[arg(long, value_name = "DIR")]
    pub build_dir: Option<PathBuf>,
    /// The gimbalgen source tree whose `runtime/` and `fmi/` crates the FMU is built against
    /// [default: the one this gimbalgen was built from].
    #[arg(long, value_name = "DIR")]
    pub source_dir: Option<PathBuf>,
}

/// The Co-Simulation integrators offered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CosimName {
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
    /// Rosenbrock RODAS 4(3) with the exact Jacobian, for stiff models.
    Rosenbrock,
}

/// One spec's FMU, described and planned, before the build.
struct Prepared {
    model: DerivedModel,
    info: ModelInfo,
    output: PathBuf,
    plan: BuildPlan,
}

/// Runs `fmu`.
pub fn run(args: &FmuArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(args.rtol.is_finite() && args.rtol > 0.0 && args.rtol < 1.0) {
        return Err(CliError::usage(format!(
            "--rtol {}: give a relative tolerance between 0 and 1 (e.g. 1e-8)",
            args.rtol
        )));
    }
    if args.output.is_some() && args.specs.len() > 1 {
        return Err(CliError::usage(format!(
            "-o names one FMU and {} specs were given: write them into a folder with --out-dir",
            args.specs.len()
        )));
    }
    let started = Instant::now();
    let cosim = CoSimulation {
        method: match args.cs_method {
            CosimName::Dopri5 => CosimMethod::Dopri5,
            CosimName::Rosenbrock => CosimMethod::Rosenbrock,
        },
        rtol: args.rtol,
        atol_per_rtol: 1e-2,
    };
    let mut prepared: Vec<Prepared> = Vec::new();
    for path in &args.specs {
        let one = prepare(args, path, cosim)?;
        if let Some(other) = prepared
            .iter()
            .find(|p| p.plan.identifier == one.plan.identifier)
        {
            return Err(CliError::usage(format!(
                "{} and {} both name the model `{}`, and one build holds one binary of each \
                 name: build them in separate runs",
                other.plan.spec.display(),
                path.display(),
                one.plan.identifier
            )));
        }
        prepared.push(one);
    }
    let folder = match prepared[0].output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let site = BuildSite {
        build_dir: args
            .build_dir
            .clone()
            .unwrap_or_else(|| folder.join(".fmu-build")),
        source_dir: args
            .source_dir
            .clone()
            .unwrap_or_else(fmu_build::default_source_dir),
    };
    let plans: Vec<BuildPlan> = prepared.iter().map(|p| p.plan.clone()).collect();
    let built = fmu_build::build(&site, &plans)?;
    let seconds = started.elapsed().as_secs_f64();
    for (one, built) in prepared.iter().zip(&built) {
        fmu_build::package(&one.output, &one.info.to_xml(), built)?;
        let layout = one.info.layout();
        writeln!(
            out,
            "wrote {}: FMI 2.0 Model Exchange and Co-Simulation FMU of `{}` ({} states, {} \
             inputs, {} outputs, {} parameters; fmi2DoStep: {} rtol {:e}), binary {}, in {:.1} s",
            one.output.display(),
            one.model.name,
            layout.states,
            layout.inputs,
            layout.outputs,
            layout.parameters,
            match cosim.method {
                CosimMethod::Dopri5 => "dopri5",
                CosimMethod::Rosenbrock => "rosenbrock",
            },
            cosim.rtol,
            built.archive_path,
            seconds
        )?;
    }
    Ok(())
}

/// Derives one spec, refuses a hybrid one, and describes its FMU.
fn prepare(args: &FmuArgs, path: &Path, cosim: CoSimulation) -> Result<Prepared, CliError> {
    let (spec, model) = derive(path)?;
    refuse_hybrid(path, &spec)?;
    let identifier = identifier(&model.name);
    let text = gimbalgen_spec::read_text(path, gimbalgen_spec::MAX_SPEC_BYTES, "a spec file")
        .map_err(|e| CliError::usage(format!("cannot read `{}`: {e}", path.display())))?;
    let info = model_info(&model, &identifier, guid(&identifier, &text), cosim);
    info.check_names()
        .map_err(|e| CliError::usage(format!("{}: {e}", path.display())))?;
    let output = match (&args.output, &args.out_dir) {
        (Some(file), _) => file.clone(),
        (None, Some(dir)) => dir.join(format!("{identifier}.fmu")),
        (None, None) => PathBuf::from(format!("out/{identifier}.fmu")),
    };
    if output.extension().is_none_or(|e| e != "fmu") {
        return Err(CliError::usage(format!(
            "-o {}: an FMU's file name ends in .fmu",
            output.display()
        )));
    }
    let plan = BuildPlan {
        spec: path.to_path_buf(),
        identifier,
        guid: info.guid.clone(),
        cosim,
    };
    Ok(Prepared {
        model,
        info,
        output,
        plan,
    })
}

/// Fails on a hybrid element: its modes switch at events, which these FMUs do not have.
fn refuse_hybrid(path: &Path, spec: &Spec) -> Result<(), CliError> {
    for (k, force) in spec.forces.iter().enumerate() {
        let what = match force {
            Force::StickSlip { .. } => "an exact stick-slip friction (`stick_slip`)",
            Force::EndStop {
                stiffness: None, ..
            } => "an impact end stop (`end_stop` with `restitution`)",
            _ => continue,
        };
        return Err(CliError::usage(format!(
            "{}: forces[{k}] is {what}, a hybrid element whose modes switch at events that \
             gimbalgen-sim's adapters drive; an FMU of gimbalgen fmu has no events, so it cannot \
             carry it. Build the FMU of a smooth variant instead: Coulomb friction smoothed as \
             `-C tanh(rate/eps)` (as model-spec/models/micom_mirror.json does), or an end stop \
             with `stiffness` (a spring-damper contact); or run the exact model with \
             `gimbalgen simulate` or `gimbalgen run`, which drive its events",
            path.display()
        )));
    }
    Ok(())
}

/// The model's name as a Rust identifier (the generated module and the binary's name).
fn identifier(name: &str) -> String {
    let mut id: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic()) {
        id.insert_str(0, "fmu_");
    }
    id
}

/// A GUID in the usual 8-4-4-4-12 form from the spec's digest and the identifier, so the same
/// spec gives the same GUID and any change gives another.
fn guid(identifier: &str, text: &str) -> String {
    let hash = |s: &str| {
        let digest = gimbalgen_spec::digest(s);
        let hex = digest.rsplit(':').next().unwrap_or_default().to_string();
        format!("{hex:0>16}")
    };
    let h = format!("{}{}", hash(text), hash(&format!("{identifier}\n{text}")));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// What the description says of `model`.
fn model_info(
    model: &DerivedModel,
    identifier: &str,
    guid: String,
    cosim: CoSimulation,
) -> ModelInfo {
    let signal = |s: &gimbalgen_codegen::layout::Signal| Signal {
        name: s.name.clone(),
        unit: s.unit.clone(),
        doc: s.doc.clone(),
    };
    let pattern = |entries: &[gimbalgen_codegen::expr::Entry]| {
        entries.iter().map(|&(r, c, _)| (r, c)).collect::<Vec<_>>()
    };
    let layout = &model.layout;
    ModelInfo {
        name: model.name.clone(),
        identifier: identifier.to_string(),
        guid,
        doc: model.doc.clone(),
        tool: format!("gimbalgen {}", env!("CARGO_PKG_VERSION")),
        time_unit: model.units.3.to_string(),
        states: layout.states.iter().map(signal).collect(),
        initial: layout.initial.clone(),
        inputs: layout.inputs.iter().map(signal).collect(),
        outputs: model.outputs.iter().map(signal).collect(),
        parameters: layout
            .params
            .iter()
            .map(|p| {
                let s = Signal {
                    name: p.name.clone(),
                    unit: p.unit.clone(),
                    doc: p.doc.clone(),
                };
                (s, p.default)
            })
            .collect(),
        sparsity: Sparsity {
            a: pattern(&model.jac_a),
            b: pattern(&model.jac_b),
            c: pattern(&model.jac_c),
            d: pattern(&model.jac_d),
        },
        cosim,
        stop_time: 10.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_are_rust_names_and_guids_follow_the_text() {
        assert_eq!(identifier("simple_pendulum"), "simple_pendulum");
        assert_eq!(identifier("MICOM mirror-2"), "MICOM_mirror_2");
        assert_eq!(identifier("2axis"), "fmu_2axis");
        let g = guid("a", "{}");
        assert_eq!(g.len(), 38, "{g}");
        assert!(g.starts_with('{') && g.ends_with('}') && g.matches('-').count() == 4);
        assert_eq!(g, guid("a", "{}"));
        assert_ne!(g, guid("a", "{ }"));
        assert_ne!(g, guid("b", "{}"));
    }
}
