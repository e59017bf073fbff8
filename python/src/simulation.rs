//! Simulation from Python: one run (`simulate`) with constant inputs (run with the GIL
//! released) or a Python callable `u(t, x)`, and an ensemble over many parameter sets
//! (`ensemble`) on a pool of threads with the GIL released. Both run the runtime's integrators
//! as `gimbalgen simulate` does: a model with hybrid elements (stick–slip friction, impact end
//! stops) through `gimbalgen_sim::hybrid::simulate_hybrid`, any other through `simulate`.

use crate::errors;
use crate::model::{PyModel, matrix};
use gimbalgen_runtime::{Method, Model, SimError, SimOptions, Trajectory};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::cell::RefCell;

/// The run's settings, a dict with every key (the Python layer fills in the defaults).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct Settings {
    /// `dopri5`, `rk4` or `rosenbrock`.
    method: String,
    rtol: f64,
    atol: f64,
    /// rk4's step; the adaptive methods' largest step (`None`: no bound).
    step: Option<f64>,
    t0: f64,
    t_end: f64,
    /// Sample every this many seconds (`None`: every step).
    output_interval: Option<f64>,
    max_steps: Option<usize>,
}

impl Settings {
    /// The runtime's options, checked.
    fn options(&self) -> PyResult<SimOptions> {
        let max_step = self.step.unwrap_or(f64::INFINITY);
        let method = match self.method.as_str() {
            "dopri5" => Method::Dopri5 {
                rtol: self.rtol,
                atol: self.atol,
                max_step,
            },
            "rosenbrock" => Method::Rosenbrock {
                rtol: self.rtol,
                atol: self.atol,
                max_step,
            },
            "rk4" => Method::rk4(self.step.unwrap_or(1e-3)),
            other => {
                return Err(PyValueError::new_err(format!(
                    "method `{other}`: give dopri5, rk4 or rosenbrock"
                )));
            }
        };
        let mut opts = SimOptions::new(self.t0, self.t_end, method);
        opts.output_interval = self.output_interval;
        opts.max_steps = self.max_steps;
        opts.validate().map_err(errors::sim)?;
        Ok(opts)
    }
}

/// One run: with the hybrid elements run exactly when the model has any.
fn run(
    model: &dyn Model,
    x0: &[f64],
    input: &gimbalgen_runtime::InputFn<'_>,
    opts: &SimOptions,
) -> Result<Trajectory, SimError> {
    match gimbalgen_sim::hybrid::simulate_hybrid(model, x0, input, opts)? {
        Some(run) => Ok(run.trajectory),
        None => gimbalgen_runtime::simulate(model, x0, input, opts),
    }
}

/// The samples of `rows` (each `width` long) as a `len(rows) × width` array.
fn rows_matrix<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    width: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Ok(matrix(py, flat, rows.len(), width)?.into_any())
}

/// A trajectory as a dict: `t`, `x`, `u`, `y` (samples × signals) and the names and units.
pub fn trajectory_dict<'py>(py: Python<'py>, traj: &Trajectory) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_vec(py, traj.t.clone()))?;
    d.set_item("x", rows_matrix(py, &traj.x, traj.state_names.len())?)?;
    d.set_item("u", rows_matrix(py, &traj.u, traj.input_names.len())?)?;
    d.set_item("y", rows_matrix(py, &traj.y, traj.output_names.len())?)?;
    d.set_item("state_names", &traj.state_names)?;
    d.set_item("input_names", &traj.input_names)?;
    d.set_item("output_names", &traj.output_names)?;
    d.set_item("state_units", &traj.state_units)?;
    d.set_item("input_units", &traj.input_units)?;
    d.set_item("output_units", &traj.output_units)?;
    Ok(d)
}

/// Simulates `model` from `x0` with the inputs `u` (an array of constant values, or a
/// callable `u(t, x)` returning one) and `settings`; returns the trajectory as a dict.
#[pyfunction]
#[pyo3(signature = (model, x0, u, settings, params=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    model: &PyModel,
    x0: PyReadonlyArray1<'py, f64>,
    u: &Bound<'py, PyAny>,
    settings: Settings,
    params: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = settings.options()?;
    let x0 = model.state(&x0)?.to_vec();
    let instance = model.instance_of(params)?;
    let m = instance.bound.model();
    let traj = if u.is_callable() {
        let failure: RefCell<Option<PyErr>> = RefCell::new(None);
        let input = |t: f64, x: &[f64], out: &mut [f64]| {
            let value = (|| -> PyResult<Vec<f64>> {
                let x = PyArray1::from_slice(py, x);
                let v: Vec<f64> = u.call1((t, x))?.extract()?;
                if v.len() != out.len() {
                    return Err(PyValueError::new_err(format!(
                        "the input function returned {} values at t = {t}; the model has {} inputs",
                        v.len(),
                        out.len()
                    )));
                }
                Ok(v)
            })();
            match value {
                Ok(v) => out.copy_from_slice(&v),
                Err(e) => {
                    // NaN inputs stop the run at once; the error raised is this one.
                    failure.borrow_mut().get_or_insert(e);
                    out.fill(f64::NAN);
                }
            }
        };
        let result = run(m, &x0, &input, &opts);
        if let Some(e) = failure.into_inner() {
            return Err(e);
        }
        result
    } else {
        let u: PyReadonlyArray1<'py, f64> = u.extract()?;
        let u = model.input(&u)?.to_vec();
        py.detach(|| {
            let input = |_t: f64, _x: &[f64], out: &mut [f64]| out.copy_from_slice(&u);
            run(m, &x0, &input, &opts)
        })
    }
    .map_err(errors::sim)?;
    trajectory_dict(py, &traj)
}

/// One ensemble run's samples, or why it failed.
type Outcome = Result<Trajectory, String>;

/// Runs `model` once per row of `params` (all parameters, in order) from `x0` (one state, or
/// one row per run) with constant inputs `u`, on `threads` threads (all cores when `None`)
/// with the GIL released. Returns `t` (the first successful run's sample times), `x` and `y`
/// (runs × samples × signals; NaN past where a run failed) and `errors` (per run, `None`
/// or the message).
#[pyfunction]
#[pyo3(signature = (model, x0, u, params, settings, threads=None))]
pub fn ensemble<'py>(
    py: Python<'py>,
    model: &PyModel,
    x0: PyReadonlyArray2<'py, f64>,
    u: PyReadonlyArray1<'py, f64>,
    params: PyReadonlyArray2<'py, f64>,
    settings: Settings,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = settings.options()?;
    let u = model.input(&u)?.to_vec();
    let params = params.as_array();
    let x0 = x0.as_array();
    let (runs, n_params) = params.dim();
    if n_params != model.defaults().len() {
        return Err(errors::param(format!(
            "params has {n_params} columns; the model has {} parameters",
            model.defaults().len()
        )));
    }
    if x0.nrows() != 1 && x0.nrows() != runs {
        return Err(PyValueError::new_err(format!(
            "x0 has {} rows: give one state, or one per run ({runs})",
            x0.nrows()
        )));
    }
    let initial = |r: usize| x0.row(if x0.nrows() == 1 { 0 } else { r }).to_vec();
    let jobs: Vec<(Vec<f64>, Vec<f64>)> = (0..runs)
        .map(|r| (params.row(r).to_vec(), initial(r)))
        .collect();
    for (_, x) in jobs.iter().take(1) {
        if x.len() != model.initial_len() {
            return Err(PyValueError::new_err(format!(
                "x0 has {} columns; the model has {} states",
                x.len(),
                model.initial_len()
            )));
        }
    }
    // Bound here, with the GIL: a parameter error is raised before anything runs.
    let instances = jobs
        .iter()
        .map(|(p, _)| model.bind_fresh(p))
        .collect::<PyResult<Vec<_>>>()?;
    let outcomes: Vec<Outcome> = py
        .detach(|| {
            let work = || {
                instances
                    .par_iter()
                    .zip(&jobs)
                    .map(|(instance, (_, x0))| {
                        let input = |_t: f64, _x: &[f64], out: &mut [f64]| out.copy_from_slice(&u);
                        run(instance.bound.model(), x0, &input, &opts).map_err(|e| e.to_string())
                    })
                    .collect()
            };
            match threads {
                None => Ok(work()),
                Some(n) => rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map(|pool| pool.install(work)),
            }
        })
        .map_err(|e| PyValueError::new_err(format!("cannot start {threads:?} threads: {e}")))?;
    stack(py, model, &outcomes)
}

/// The ensemble's outcomes stacked into arrays.
fn stack<'py>(
    py: Python<'py>,
    model: &PyModel,
    outcomes: &[Outcome],
) -> PyResult<Bound<'py, PyDict>> {
    let t = outcomes
        .iter()
        .filter_map(|o| o.as_ref().ok())
        .map(|traj| traj.t.clone())
        .max_by_key(Vec::len)
        .unwrap_or_default();
    let (ns, no) = (model.initial_len(), model.output_len());
    let samples = t.len();
    let mut x = vec![f64::NAN; outcomes.len() * samples * ns];
    let mut y = vec![f64::NAN; outcomes.len() * samples * no];
    let mut errors = Vec::with_capacity(outcomes.len());
    for (r, o) in outcomes.iter().enumerate() {
        match o {
            Ok(traj) => {
                for (k, (xs, ys)) in traj.x.iter().zip(&traj.y).enumerate().take(samples) {
                    let at = (r * samples + k) * ns;
                    x[at..at + ns].copy_from_slice(&xs[..ns]);
                    let at = (r * samples + k) * no;
                    y[at..at + no].copy_from_slice(&ys[..no]);
                }
                errors.push(None);
            }
            Err(e) => errors.push(Some(e.clone())),
        }
    }
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_vec(py, t))?;
    let runs = outcomes.len();
    d.set_item("x", PyArray1::from_vec(py, x).reshape([runs, samples, ns])?)?;
    d.set_item("y", PyArray1::from_vec(py, y).reshape([runs, samples, no])?)?;
    d.set_item("errors", errors)?;
    Ok(d)
}
