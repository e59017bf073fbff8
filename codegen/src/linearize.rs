//! Numeric linearization at an operating point: `A, B, C, D` and the descriptor form
//! `M ẋ = K x + C u`, checked (a singular mass matrix or a non-finite entry is an error that
//! says where), with names, as JSON that MATLAB, python-control or a spreadsheet can read.

use serde_json::{Value, json};

use crate::error::CodegenError;
use crate::evaluator::Evaluator;

/// The linearized model at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// Model name.
    pub model: String,
    /// Operating time.
    pub t: f64,
    /// Operating state.
    pub x: Vec<f64>,
    /// Operating input.
    pub u: Vec<f64>,
    /// `f0 = f(t, x, u)`, the state derivative at the point: all zero at an equilibrium.
    pub f0: Vec<f64>,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// State units as the spec declares them (`rad`, `ft/s`; empty for none), in state order.
    pub state_units: Vec<String>,
    /// Input units, in input order.
    pub input_units: Vec<String>,
    /// Output units, in output order.
    pub output_units: Vec<String>,
    /// `∂f/∂x`, rows of states.
    pub a: Vec<Vec<f64>>,
    /// `∂f/∂u`.
    pub b: Vec<Vec<f64>>,
    /// `∂h/∂x`, rows of outputs.
    pub c: Vec<Vec<f64>>,
    /// `∂h/∂u`.
    pub d: Vec<Vec<f64>>,
    /// Descriptor-form mass matrix `M` of `M ẋ = K x + C u`.
    pub m: Vec<Vec<f64>>,
    /// Descriptor-form `K = M A`.
    pub k: Vec<Vec<f64>>,
    /// Descriptor-form input matrix `C = M B`.
    pub c_u: Vec<Vec<f64>>,
    /// Terms whose derivative is taken as zero (not differentiable at a switching surface).
    pub nonsmooth: Vec<String>,
}

fn rows(flat: &[f64], cols: usize, n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| flat[i * cols..(i + 1) * cols].to_vec())
        .collect()
}

/// Linearizes the evaluator's model at `(t, x, u)` with its current parameters.
pub fn linearize(
    eval: &Evaluator,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> Result<Linearization, CodegenError> {
    let m = &eval.model;
    let l = &m.layout;
    let (ns, ni, no) = (l.states.len(), l.inputs.len(), m.outputs.len());
    let err = |message: String| CodegenError::field("operating point".into(), message);
    if x.len() != ns || u.len() != ni {
        return Err(err(format!(
            "expected {ns} states and {ni} inputs, got {} and {}",
            x.len(),
            u.len()
        )));
    }
    let names = |v: &[crate::model::Signal]| v.iter().map(|s| s.name.clone()).collect::<Vec<_>>();
    let (states, inputs, outputs) = (names(&l.states), names(&l.inputs), names(&m.outputs));
    let units = |v: &[crate::model::Signal]| v.iter().map(|s| s.unit.clone()).collect::<Vec<_>>();
    for (i, v) in x.iter().enumerate() {
        if !v.is_finite() {
            return Err(err(format!("state `{}` is {v}", states[i])));
        }
    }
    for (i, v) in u.iter().enumerate() {
        if !v.is_finite() {
            return Err(err(format!("input `{}` is {v}", inputs[i])));
        }
    }
    eval.check_point(t, x, u, "at this operating point")
        .map_err(err)?;
    let mut ws = eval.workspace();
    let mut f0 = vec![0.0; ns];
    eval.rhs(t, x, u, &mut f0, &mut ws);
    let (mut a, mut b) = (vec![0.0; ns * ns], vec![0.0; ns * ni]);
    eval.jacobians(t, x, u, &mut a, &mut b, &mut ws);
    let (mut c, mut d) = (vec![0.0; no * ns], vec![0.0; no * ni]);
    eval.output_jacobians(t, x, u, &mut c, &mut d, &mut ws);
    let (mut md, mut kd, mut cd) = (vec![0.0; ns * ns], vec![0.0; ns * ns], vec![0.0; ns * ni]);
    eval.descriptor(t, x, u, &mut md, &mut kd, &mut cd, &mut ws);
    for (name, flat, cols, row_names, col_names) in [
        ("A", &a, ns, &states, &states),
        ("B", &b, ni, &states, &inputs),
        ("C", &c, ns, &outputs, &states),
        ("D", &d, ni, &outputs, &inputs),
    ] {
        if let Some(k) = flat.iter().position(|v| !v.is_finite()) {
            return Err(err(format!(
                "{name}[{}][{}] (∂ {} / ∂ {}) is {}; the model is not differentiable here",
                k / cols,
                k % cols,
                row_names[k / cols],
                col_names[k % cols],
                flat[k]
            )));
        }
    }
    Ok(Linearization {
        model: m.name.clone(),
        t,
        x: x.to_vec(),
        u: u.to_vec(),
        f0,
        a: rows(&a, ns, ns),
        b: rows(&b, ni, ns),
        c: rows(&c, ns, no),
        d: rows(&d, ni, no),
        m: rows(&md, ns, ns),
        k: rows(&kd, ns, ns),
        c_u: rows(&cd, ni, ns),
        states,
        inputs,
        outputs,
        state_units: units(&l.states),
        input_units: units(&l.inputs),
        output_units: units(&m.outputs),
        nonsmooth: m.nonsmooth.clone(),
    })
}

impl Linearization {
    /// The linearization as JSON: names and units (`state_units`, `input_units`,
    /// `output_units`), operating point, and each matrix as an array of rows, one row per line.
    pub fn to_json(&self) -> String {
        let text = |v: Value| serde_json::to_string(&v).unwrap_or_default();
        let row = |r: &[f64]| text(json!(r.iter().map(|v| v + 0.0).collect::<Vec<f64>>()));
        let matrix = |m: &[Vec<f64>], indent: &str| {
            if m.is_empty() {
                return "[]".to_string();
            }
            let rows: Vec<String> = m.iter().map(|r| format!("{indent}  {}", row(r))).collect();
            format!("[\n{}\n{indent}]", rows.join(",\n"))
        };
        let mut out = String::from("{\n");
        out += &format!("  \"model\": {},\n", text(json!(self.model)));
        out += &format!(
            "  \"operating_point\": {{ \"t\": {}, \"x\": {}, \"u\": {} }},\n",
            text(json!(self.t)),
            row(&self.x),
            row(&self.u)
        );
        out += &format!("  \"f0\": {},\n", row(&self.f0));
        for (key, names) in [
            ("states", &self.states),
            ("inputs", &self.inputs),
            ("outputs", &self.outputs),
            ("state_units", &self.state_units),
            ("input_units", &self.input_units),
            ("output_units", &self.output_units),
        ] {
            out += &format!("  \"{key}\": {},\n", text(json!(names)));
        }
        for (key, m) in [
            ("A", &self.a),
            ("B", &self.b),
            ("C", &self.c),
            ("D", &self.d),
        ] {
            out += &format!("  \"{key}\": {},\n", matrix(m, "  "));
        }
        out += &format!(
            "  \"descriptor\": {{\n    \"M\": {},\n    \"K\": {},\n    \"C\": {}\n  }}\n}}\n",
            matrix(&self.m, "    "),
            matrix(&self.k, "    "),
            matrix(&self.c_u, "    ")
        );
        out
    }
}
