//! `gimbalgen eval SPEC`: evaluates the right-hand side, mass matrix, forcing, outputs and
//! energy of a spec at one point (time, state, input and parameters, each set by name) through
//! the tape evaluator, and prints them as JSON keyed by name. A point where the model cannot move
//! (a singular mass matrix) or any value is not finite is an error naming it.

use super::{check_point, check_time, evaluator};
use crate::assign::PointArgs;
use crate::error::CliError;
use clap::Args;
use gimbalgen_codegen::model::Signal;
use gimbalgen_spec::Motion;
use serde::ser::{Serialize, SerializeMap, Serializer};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The spec file (JSON).
    pub spec: PathBuf,
    /// The point: states, inputs and parameters by name.
    #[command(flatten)]
    pub point: PointArgs,
    /// The time (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub t: f64,
}

/// Values keyed by name, serialized as a JSON object in their order.
struct Named(Vec<(String, f64)>);

impl Named {
    fn new(names: impl IntoIterator<Item = String>, values: &[f64]) -> Self {
        Named(names.into_iter().zip(values.iter().copied()).collect())
    }
}

impl Serialize for Named {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// The printed report (every number in it finite: `run` fails on any other).
#[derive(serde::Serialize)]
struct Report<'a> {
    model: &'a str,
    t: f64,
    state: Named,
    input: Named,
    params: Named,
    rhs: Named,
    mass_matrix: Vec<&'a [f64]>,
    forcing: Named,
    outputs: Named,
    energy: f64,
}

/// Runs `eval`.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    check_time(args.t)?;
    let (spec, eval) = evaluator(&args.spec, &args.point.params)?;
    let m = &eval.model;
    let layout = &m.layout;
    let names = |list: &[Signal]| -> Vec<String> { list.iter().map(|s| s.name.clone()).collect() };
    let state_names = names(&layout.states);
    let input_names = names(&layout.inputs);

    let mut x = layout.initial.clone();
    let mut u = vec![0.0; input_names.len()];
    args.point
        .point(&m.name)
        .apply(&state_names, &mut x, &input_names, &mut u)?;

    let nq = layout.n_speeds;
    let free_coordinates = spec
        .coordinates()
        .into_iter()
        .filter(|c| matches!(c.motion, Motion::Free))
        .map(|c| c.name.to_string());
    let place = format!("at this point (t = {})", args.t);
    check_point(
        &args.spec,
        &eval,
        (args.t, &x, &u),
        &place,
        &args.point.params,
    )?;
    let mut ws = eval.workspace();
    let mut xdot = vec![0.0; x.len()];
    let mut mass = vec![0.0; nq * nq];
    let mut forcing = vec![0.0; nq];
    let mut y = vec![0.0; m.outputs.len()];
    eval.rhs(args.t, &x, &u, &mut xdot, &mut ws);
    eval.mass_matrix(args.t, &x, &u, &mut mass, &mut ws);
    eval.forcing(args.t, &x, &u, &mut forcing, &mut ws);
    eval.outputs(args.t, &x, &u, &mut y, &mut ws);
    let energy = eval.energy(args.t, &x, &u, &mut ws);
    // `check_point` covered the derivatives and outputs; a JSON `null` hides a NaN.
    let blocks: [(&str, &[f64]); 3] = [
        ("the mass matrix", &mass),
        ("the forcing", &forcing),
        ("the energy", &[energy]),
    ];
    for (what, values) in blocks {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(CliError::usage(format!(
                "{}: {what} is {v} at this point; check the spec's formulas and parameter values",
                args.spec.display()
            )));
        }
    }

    let report = Report {
        model: &m.name,
        t: args.t,
        rhs: Named::new(state_names.iter().map(|n| format!("d/dt {n}")), &xdot),
        // `M q̈ = f`: one row per free coordinate, in tree order.
        forcing: Named::new(free_coordinates, &forcing),
        state: Named::new(state_names, &x),
        input: Named::new(input_names, &u),
        params: Named::new(layout.params.iter().map(|p| p.name.clone()), &eval.params),
        mass_matrix: mass.chunks(nq.max(1)).collect(),
        outputs: Named::new(names(&m.outputs), &y),
        energy,
    };
    serde_json::to_writer_pretty(&mut *out, &report)?;
    writeln!(out)?;
    Ok(())
}
