//! `gimbalgen check SPEC`: validates a spec, derives it, checks that it can move at its initial
//! state (a mass matrix that is not singular, finite derivatives and outputs), and prints what
//! it contains — bodies,
//! coordinates and how each moves, force elements, states, inputs, outputs, parameters — and
//! the operation counts of every generated function.

use super::{check_point, derive_model};
use crate::error::CliError;
use clap::Args;
use gimbalgen_codegen::expr::OpCount;
use gimbalgen_codegen::model::Signal;
use gimbalgen_codegen::{DerivedModel, Evaluator};
use gimbalgen_spec::{Axis, Force, Motion, Scalar, Spec, UnitSystem};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
}

/// Runs `check`.
pub fn run(args: &CheckArgs, out: &mut dyn Write) -> Result<(), CliError> {
    // Nothing here needs the linearization: of a long chain it is most of the work.
    let (spec, model) = derive_model(&args.spec, false)?;
    // What simulate would meet first: the model must move at its initial state.
    let eval = Evaluator::equations(model);
    let layout = &eval.model.layout;
    let u = vec![0.0; layout.inputs.len()];
    let place = "at the initial state (t = 0, inputs 0)";
    check_point(&args.spec, &eval, (0.0, &layout.initial, &u), place, &[])?;
    let model = &eval.model;
    let values = gimbalgen_spec::parameter_values(&spec)?;
    writeln!(
        out,
        "{}: valid spec of model `{}`",
        args.spec.display(),
        spec.name
    )?;
    if let Some(line) = spec.doc.lines().find(|l| !l.trim().is_empty()) {
        writeln!(out, "  {}", line.trim())?;
    }
    let (length, mass, force, time) = spec.units.names();
    let system = match spec.units.system {
        UnitSystem::Si => "si",
        UnitSystem::FtSlugLbS => "ft_slug_lb_s",
    };
    writeln!(
        out,
        "units: {system} (length {length}, mass {mass}, force {force}, time {time}), g = {}",
        spec.units.gravity_constant()
    )?;
    bodies(&spec, out)?;
    coordinates(&spec, out)?;
    forces(&spec, out)?;
    speeds(&spec, out)?;
    signals("states", &model.layout.states, out)?;
    signals("inputs", &model.layout.inputs, out)?;
    signals("outputs", &model.outputs, out)?;
    parameters(&spec, &values, out)?;
    op_counts(model, out)
}

fn bodies(spec: &Spec, out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(out, "bodies ({}):", spec.bodies.len())?;
    for b in &spec.bodies {
        let joint = serde_json::to_value(&b.joint.kind)?
            .get("type")
            .map(json_text)
            .unwrap_or_default();
        let coords: Vec<&str> = b.joint.coordinates().iter().map(|c| c.name()).collect();
        let coords = if coords.is_empty() {
            String::new()
        } else {
            format!(" ({})", coords.join(", "))
        };
        writeln!(
            out,
            "  {}: on {}, {joint} joint{coords}, mass {}, com {}",
            b.name,
            b.parent,
            b.mass.text(),
            vector(&b.com)
        )?;
    }
    Ok(())
}

fn coordinates(spec: &Spec, out: &mut dyn Write) -> Result<(), CliError> {
    let coords = spec.coordinates();
    let count = |f: fn(&Motion) -> bool| coords.iter().filter(|c| f(&c.motion)).count();
    writeln!(
        out,
        "coordinates ({}: {} free, {} prescribed, {} locked):",
        coords.len(),
        count(|m| matches!(m, Motion::Free)),
        count(|m| matches!(m, Motion::Prescribed(_))),
        count(|m| matches!(m, Motion::Locked(_))),
    )?;
    for c in &coords {
        let motion = match c.motion {
            Motion::Free => format!("free, initially {}", c.initial),
            Motion::Prescribed(p) => format!(
                "prescribed: position {}, rate {}, acceleration {}",
                p.position.text(),
                p.rate.text(),
                p.acceleration.text()
            ),
            Motion::Locked(angle) => format!("locked at {}", angle.text()),
        };
        writeln!(
            out,
            "  {}: body {}, axis {}, {motion}",
            c.name,
            spec.bodies[c.body].name,
            axis_text(c.axis)
        )?;
    }
    Ok(())
}

fn forces(spec: &Spec, out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(out, "forces ({}):", spec.forces.len())?;
    for f in &spec.forces {
        writeln!(out, "  {}", force_line(f)?)?;
    }
    Ok(())
}

/// One force element as `<type> on <coordinate or body>: <field> <value>, ...`, read from its
/// JSON form so that every kind of force element shows all its fields.
fn force_line(f: &Force) -> Result<String, CliError> {
    let serde_json::Value::Object(mut fields) = serde_json::to_value(f)? else {
        return Ok(format!("{f:?}"));
    };
    let kind = fields
        .remove("type")
        .map(|v| json_text(&v).replace('_', " "))
        .unwrap_or_default();
    let on = ["coordinate", "body"]
        .iter()
        .find_map(|key| fields.remove(*key))
        .map(|v| format!(" on {}", json_text(&v)))
        .unwrap_or_default();
    let rest: Vec<String> = fields
        .iter()
        .filter(|(_, v)| !v.is_null())
        .map(|(k, v)| format!("{k} {}", json_text(v)))
        .collect();
    Ok(format!("{kind}{on}: {}", rest.join(", ")))
}

/// A JSON value as the spec writes it, strings without quotes.
fn json_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Array(items) => {
            let items: Vec<String> = items.iter().map(json_text).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// The user-chosen generalized speeds, if the spec names any (else they are the joint rates).
fn speeds(spec: &Spec, out: &mut dyn Write) -> Result<(), CliError> {
    if spec.speeds.is_empty() {
        return Ok(());
    }
    writeln!(out, "generalized speeds ({}):", spec.speeds.len())?;
    for s in &spec.speeds {
        let what = match (&s.rate_of, &s.body_rate) {
            (Some(coordinate), _) => format!("rate of {coordinate}"),
            (None, Some(rate)) => format!(
                "angular rate of {} about its {} axis",
                rate.body,
                axis_text(&rate.axis)
            ),
            (None, None) => "undefined".to_string(),
        };
        writeln!(out, "  {}: {what}", s.name)?;
    }
    Ok(())
}

fn signals(title: &str, list: &[Signal], out: &mut dyn Write) -> Result<(), CliError> {
    let names: Vec<String> = list.iter().map(|s| with_unit(&s.name, &s.unit)).collect();
    writeln!(out, "{title} ({}): {}", list.len(), names.join(", "))?;
    Ok(())
}

fn parameters(spec: &Spec, values: &[(String, f64)], out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(out, "parameters ({}):", spec.parameters.len())?;
    for p in &spec.parameters {
        let value = values
            .iter()
            .find(|(name, _)| *name == p.name)
            .map(|(_, v)| *v)
            .unwrap_or(f64::NAN);
        let unit = if p.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", p.unit)
        };
        let shown = match &p.value {
            Scalar::Number(_) => format!("{value}{unit}"),
            Scalar::Formula(f) => format!("{f} = {value}{unit} (formula)"),
        };
        writeln!(out, "  {} = {shown}", p.name)?;
    }
    Ok(())
}

fn op_counts(model: &DerivedModel, out: &mut dyn Write) -> Result<(), CliError> {
    let g = &model.graph;
    let rows = [
        ("rhs", model.rhs_ops()),
        ("mass_matrix", OpCount::of(g, &model.mass_matrix_flat())),
        ("forcing", OpCount::of(g, &model.forcing)),
        ("outputs", OpCount::of(g, &model.output_exprs)),
        ("energy", OpCount::of(g, &[model.energy])),
    ];
    writeln!(
        out,
        "operation counts (shared subexpressions counted once):"
    )?;
    for (name, count) in rows {
        writeln!(out, "  {name:<12} {count}")?;
    }
    Ok(())
}

fn axis_text(axis: &Axis) -> String {
    match axis {
        Axis::Named(name) => name.clone(),
        Axis::Vector(v) => format!("[{}, {}, {}]", v[0], v[1], v[2]),
    }
}

fn vector(v: &[Scalar; 3]) -> String {
    format!("[{}, {}, {}]", v[0].text(), v[1].text(), v[2].text())
}

fn with_unit(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}
