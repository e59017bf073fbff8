//! [`PyModel`] (`gimbalgen._gimbalgen.Model`): a spec run through the evaluator, or a shipped
//! model compiled into the package, with its names, units and parameter defaults, and its
//! functions at a point on arrays: `rhs`, `jacobians`, `output_jacobians`, `outputs`,
//! `energy`, `mass_matrix`, the checked linearization and trim. Simulation and ensembles are
//! in [`crate::simulation`]. Names (dicts) are turned into arrays by the Python layer
//! (`gimbalgen/__init__.py`); here every argument is positional and in the model's order.

use crate::errors;
use gimbalgen_codegen::EvalModel;
use gimbalgen_codegen::{DerivedModel, Evaluator};
use gimbalgen_runtime::{Model, ModelFamily};
use gimbalgen_sim::analysis::trim::{TrimFailure, TrimProblem, trim};
use gimbalgen_spec::{Scalar, Spec};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// Where a model comes from.
enum Source {
    /// A spec file, evaluated; its evaluator has the default parameters.
    Spec {
        path: String,
        evaluator: Box<Evaluator>,
    },
    /// A compiled model of the registry.
    Compiled(&'static dyn ModelFamily),
}

/// A model with its parameters bound.
pub enum Backend {
    /// Through the evaluator.
    Eval(Box<EvalModel>),
    /// Compiled.
    Compiled(Box<dyn Model + Send + Sync>),
}

impl Backend {
    /// The runtime model.
    pub fn model(&self) -> &(dyn Model + Send + Sync) {
        match self {
            Backend::Eval(m) => m.as_ref(),
            Backend::Compiled(m) => m.as_ref(),
        }
    }
}

/// A bound model and the parameter values it was bound with.
pub struct Instance {
    params: Vec<f64>,
    /// The model.
    pub bound: Backend,
}

/// Names, units and defaults.
struct Info {
    name: String,
    states: Vec<(String, String)>,
    inputs: Vec<(String, String)>,
    outputs: Vec<(String, String)>,
    params: Vec<(String, String)>,
    formulas: Vec<(String, String)>,
    initial: Vec<f64>,
    n_speeds: usize,
}

impl Info {
    fn of(model: &dyn Model, params: Vec<(String, String)>, n_speeds: usize) -> Self {
        let pairs = |n: usize, f: &dyn Fn(usize) -> (String, String)| (0..n).map(f).collect();
        Info {
            name: model.name().to_string(),
            states: pairs(model.n_states(), &|i| {
                (model.state_name(i).into(), model.state_unit(i).into())
            }),
            inputs: pairs(model.n_inputs(), &|i| {
                (model.input_name(i).into(), model.input_unit(i).into())
            }),
            outputs: pairs(model.n_outputs(), &|i| {
                (model.output_name(i).into(), model.output_unit(i).into())
            }),
            params,
            formulas: Vec::new(),
            initial: model.initial_state(),
            n_speeds,
        }
    }
}

/// A gimbalgen model: a spec through the evaluator (`load`) or a compiled one (`compiled`).
#[pyclass(frozen, module = "gimbalgen._gimbalgen", name = "Model")]
pub struct PyModel {
    source: Source,
    info: Info,
    nominal: Arc<Instance>,
    /// The instance of the parameters of the last call that gave any, so a loop over calls
    /// with the same parameters (an ODE solver's) binds them once.
    last: Mutex<Option<Arc<Instance>>>,
}

/// A 1-d array's values, which must be `n` (the Python layer makes them contiguous `float64`).
fn values<'a>(
    a: &'a PyReadonlyArray1<'_, f64>,
    n: usize,
    (what, noun): (&str, &str),
) -> PyResult<&'a [f64]> {
    let s = a
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))?;
    if s.len() != n {
        return Err(PyValueError::new_err(format!(
            "{what} has {} values; the model has {n} {noun}",
            s.len()
        )));
    }
    Ok(s)
}

/// A 1-d array returned to Python.
pub type Vector<'py> = Bound<'py, PyArray1<f64>>;
/// A 2-d array returned to Python.
pub type Matrix<'py> = Bound<'py, PyArray2<f64>>;

/// A row-major `rows × cols` matrix as a 2-d array.
pub fn matrix<'py>(
    py: Python<'py>,
    flat: Vec<f64>,
    rows: usize,
    cols: usize,
) -> PyResult<Matrix<'py>> {
    PyArray1::from_vec(py, flat).reshape([rows, cols])
}

impl PyModel {
    fn new(source: Source, info: Info, nominal: Instance) -> Self {
        PyModel {
            source,
            info,
            nominal: Arc::new(nominal),
            last: Mutex::new(None),
        }
    }

    /// The model bound with `params` (all of them, in order).
    fn bind(&self, params: &[f64]) -> PyResult<Instance> {
        let n = self.info.params.len();
        if params.len() != n {
            return Err(errors::param(format!(
                "model `{}` has {n} parameters but {} values were given",
                self.info.name,
                params.len()
            )));
        }
        let bound = match &self.source {
            Source::Spec { path, evaluator } => {
                let mut e = Evaluator::clone(evaluator);
                e.params = params.to_vec();
                e.check_params().map_err(|v| {
                    errors::param(format!(
                        "{path}: {v} (one of {} has a wrong value)",
                        v.params.join(", ")
                    ))
                })?;
                Backend::Eval(Box::new(EvalModel::new(e)))
            }
            Source::Compiled(family) => {
                Backend::Compiled(family.instantiate(params).map_err(errors::param)?)
            }
        };
        Ok(Instance {
            params: params.to_vec(),
            bound,
        })
    }

    /// The model bound with `params`, or with the defaults.
    pub fn instance(&self, params: Option<&[f64]>) -> PyResult<Arc<Instance>> {
        let Some(p) = params.filter(|p| *p != self.nominal.params.as_slice()) else {
            return Ok(self.nominal.clone());
        };
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = last.as_ref().filter(|i| i.params == p) {
            return Ok(i.clone());
        }
        let i = Arc::new(self.bind(p)?);
        *last = Some(i.clone());
        Ok(i)
    }

    /// [`instance`](Self::instance) of an optional parameter array.
    pub fn instance_of(
        &self,
        params: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<Arc<Instance>> {
        match params {
            None => self.instance(None),
            Some(p) => self.instance(Some(values(
                &p,
                self.info.params.len(),
                ("params", "parameters"),
            )?)),
        }
    }

    /// Binds `params` (all of them) afresh: an instance of its own, for a thread.
    pub fn bind_fresh(&self, params: &[f64]) -> PyResult<Instance> {
        self.bind(params)
    }

    /// The number of states.
    pub fn initial_len(&self) -> usize {
        self.info.states.len()
    }

    /// The number of outputs.
    pub fn output_len(&self) -> usize {
        self.info.outputs.len()
    }

    /// The default parameter values.
    pub fn defaults(&self) -> &[f64] {
        &self.nominal.params
    }

    /// The state and input at a point, checked against the model's sizes.
    fn point<'a>(
        &self,
        x: &'a PyReadonlyArray1<'_, f64>,
        u: &'a PyReadonlyArray1<'_, f64>,
    ) -> PyResult<(&'a [f64], &'a [f64])> {
        Ok((
            values(x, self.info.states.len(), ("x", "states"))?,
            values(u, self.info.inputs.len(), ("u", "inputs"))?,
        ))
    }

    /// [`point`](Self::point) and the instance of `params` ([`instance_of`](Self::instance_of)):
    /// what every function of one point starts with.
    fn at<'a>(
        &self,
        x: &'a PyReadonlyArray1<'_, f64>,
        u: &'a PyReadonlyArray1<'_, f64>,
        params: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<(&'a [f64], &'a [f64], Arc<Instance>)> {
        let (x, u) = self.point(x, u)?;
        Ok((x, u, self.instance_of(params)?))
    }

    /// The state's length, checked.
    pub fn state<'a>(&self, x: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
        values(x, self.info.states.len(), ("x0", "states"))
    }

    /// The input's length, checked.
    pub fn input<'a>(&self, u: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
        values(u, self.info.inputs.len(), ("u", "inputs"))
    }
}

fn names(list: &[(String, String)]) -> Vec<String> {
    list.iter().map(|p| p.0.clone()).collect()
}

fn units(list: &[(String, String)]) -> Vec<String> {
    list.iter().map(|p| p.1.clone()).collect()
}

#[pymethods]
impl PyModel {
    /// Loads, validates and derives the spec at `path` and runs it through the evaluator.
    #[staticmethod]
    fn load(py: Python<'_>, path: &str) -> PyResult<Self> {
        let (spec, evaluator) = py.detach(|| load_spec(path))?;
        let defaults = evaluator.params.clone();
        let params = evaluator
            .model
            .layout
            .params
            .iter()
            .map(|p| (p.name.clone(), p.unit.clone()))
            .collect();
        let n_speeds = evaluator.model.layout.n_speeds;
        let nominal = EvalModel::new(evaluator.clone());
        let mut info = Info::of(&nominal, params, n_speeds);
        info.formulas = spec
            .parameters
            .iter()
            .filter_map(|p| match &p.value {
                Scalar::Formula(f) => Some((p.name.clone(), f.to_string())),
                _ => None,
            })
            .collect();
        let source = Source::Spec {
            path: path.to_string(),
            evaluator: Box::new(evaluator),
        };
        let nominal = Instance {
            params: defaults,
            bound: Backend::Eval(Box::new(nominal)),
        };
        Ok(PyModel::new(source, info, nominal))
    }

    /// The shipped model `name`, compiled into the package.
    #[staticmethod]
    fn compiled(name: &str) -> PyResult<Self> {
        let family = gimbalgen_models::find_model(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "no compiled model `{name}`; the compiled models are: {}",
                compiled_names().join(", ")
            ))
        })?;
        let defaults = family.default_params();
        let model = family.instantiate(&defaults).map_err(errors::param)?;
        let params = family
            .param_names()
            .iter()
            .zip(family.param_units())
            .map(|(n, u)| (n.to_string(), u.to_string()))
            .collect();
        let n_speeds = crate::compiled_mass::n_speeds(name).unwrap_or(0);
        let info = Info::of(model.as_ref(), params, n_speeds);
        let nominal = Instance {
            params: defaults,
            bound: Backend::Compiled(model),
        };
        Ok(PyModel::new(Source::Compiled(family), info, nominal))
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        &self.info.name
    }
    /// `"evaluator"` or `"compiled"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.source {
            Source::Spec { .. } => "evaluator",
            Source::Compiled(_) => "compiled",
        }
    }
    /// The spec file (of a loaded spec; for a compiled model the one it was generated from).
    #[getter]
    fn spec_file(&self) -> String {
        match &self.source {
            Source::Spec { path, .. } => path.clone(),
            Source::Compiled(f) => f.spec_file().to_string(),
        }
    }
    #[getter]
    fn state_names(&self) -> Vec<String> {
        names(&self.info.states)
    }
    #[getter]
    fn state_units(&self) -> Vec<String> {
        units(&self.info.states)
    }
    #[getter]
    fn input_names(&self) -> Vec<String> {
        names(&self.info.inputs)
    }
    #[getter]
    fn input_units(&self) -> Vec<String> {
        units(&self.info.inputs)
    }
    #[getter]
    fn output_names(&self) -> Vec<String> {
        names(&self.info.outputs)
    }
    #[getter]
    fn output_units(&self) -> Vec<String> {
        units(&self.info.outputs)
    }
    #[getter]
    fn param_names(&self) -> Vec<String> {
        names(&self.info.params)
    }
    #[getter]
    fn param_units(&self) -> Vec<String> {
        units(&self.info.params)
    }
    /// The spec's default parameter values, in `param_names` order.
    #[getter]
    fn param_defaults(&self) -> Vec<f64> {
        self.nominal.params.clone()
    }
    /// The formula parameters of a loaded spec, `(name, formula)`: recomputed from the
    /// numeric ones, so not settable.
    #[getter]
    fn formula_params(&self) -> Vec<(String, String)> {
        self.info.formulas.clone()
    }
    /// The spec's initial state.
    #[getter]
    fn initial_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.info.initial.clone())
    }
    /// The number of free coordinates (the mass matrix's size).
    #[getter]
    fn n_speeds(&self) -> usize {
        self.info.n_speeds
    }

    /// `xdot = f(t, x, u)`.
    #[pyo3(signature = (t, x, u, params=None))]
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Vector<'py>> {
        let (x, u, i) = self.at(&x, &u, params)?;
        let mut xdot = vec![0.0; x.len()];
        i.bound.model().rhs(t, x, u, &mut xdot);
        Ok(PyArray1::from_vec(py, xdot))
    }

    /// `(A, B)`: the exact `∂f/∂x` and `∂f/∂u`.
    #[pyo3(signature = (t, x, u, params=None))]
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>)> {
        let (x, u, i) = self.at(&x, &u, params)?;
        let (ns, ni) = (x.len(), u.len());
        let (mut a, mut b) = (vec![0.0; ns * ns], vec![0.0; ns * ni]);
        i.bound.model().jacobians(t, x, u, &mut a, &mut b);
        Ok((matrix(py, a, ns, ns)?, matrix(py, b, ns, ni)?))
    }

    /// `(C, D)`: the exact `∂h/∂x` and `∂h/∂u`.
    #[pyo3(signature = (t, x, u, params=None))]
    fn output_jacobians<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>)> {
        let (x, u, i) = self.at(&x, &u, params)?;
        let (ns, ni, no) = (x.len(), u.len(), self.info.outputs.len());
        let (mut c, mut d) = (vec![0.0; no * ns], vec![0.0; no * ni]);
        i.bound.model().output_jacobians(t, x, u, &mut c, &mut d);
        Ok((matrix(py, c, no, ns)?, matrix(py, d, no, ni)?))
    }

    /// `y = h(t, x, u)`.
    #[pyo3(signature = (t, x, u, params=None))]
    fn outputs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Vector<'py>> {
        let (x, u, i) = self.at(&x, &u, params)?;
        let mut y = vec![0.0; self.info.outputs.len()];
        i.bound.model().outputs(t, x, u, &mut y);
        Ok(PyArray1::from_vec(py, y))
    }

    /// The total energy.
    #[pyo3(signature = (t, x, u, params=None))]
    fn energy(
        &self,
        t: f64,
        x: PyReadonlyArray1<'_, f64>,
        u: PyReadonlyArray1<'_, f64>,
        params: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<f64> {
        let (x, u, i) = self.at(&x, &u, params)?;
        Ok(i.bound.model().energy(t, x, u))
    }

    /// The mass matrix `M` of `M q̈ = f` over the free coordinates (`n_speeds²`).
    #[pyo3(signature = (t, x, u, params=None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Matrix<'py>> {
        let (x, u, i) = self.at(&x, &u, params)?;
        let n = self.info.n_speeds;
        let m = match (&i.bound, &self.source) {
            (Backend::Eval(e), _) => Some(e.mass_matrix(t, x, u)),
            (Backend::Compiled(_), Source::Compiled(f)) => {
                crate::compiled_mass::mass_matrix(f.name(), (t, x, u), &i.params)
            }
            (Backend::Compiled(_), Source::Spec { .. }) => None,
        };
        let m = m.ok_or_else(|| {
            errors::GimbalgenError::new_err(format!(
                "compiled model `{}` has no generated mass matrix here; load its spec instead",
                self.info.name
            ))
        })?;
        matrix(py, m, n, n)
    }

    /// The linearization at `(t, x, u)`: `(f0, A, B, C, D)`, checked: a point where the model
    /// cannot move (a singular mass matrix, for a loaded spec) or a non-finite entry fails,
    /// naming it.
    #[pyo3(signature = (t, x, u, params=None))]
    fn linearization<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let (x, u, i) = self.at(&x, &u, params)?;
        if let (Backend::Eval(e), Source::Spec { path, .. }) = (&i.bound, &self.source) {
            e.evaluator()
                .check_point(t, x, u, &format!("at this operating point (t = {t})"))
                .map_err(|m| errors::GimbalgenError::new_err(format!("{path}: {m}")))?;
        }
        let m = i.bound.model();
        let (ns, ni, no) = (x.len(), u.len(), self.info.outputs.len());
        let mut f0 = vec![0.0; ns];
        m.rhs(t, x, u, &mut f0);
        let (mut a, mut b) = (vec![0.0; ns * ns], vec![0.0; ns * ni]);
        let (mut c, mut d) = (vec![0.0; no * ns], vec![0.0; no * ni]);
        if !(m.jacobians(t, x, u, &mut a, &mut b) && m.output_jacobians(t, x, u, &mut c, &mut d)) {
            return Err(errors::GimbalgenError::new_err(format!(
                "model `{}` has no exact Jacobians",
                self.info.name
            )));
        }
        let (states, inputs, outputs) = (
            names(&self.info.states),
            names(&self.info.inputs),
            names(&self.info.outputs),
        );
        for (what, flat, cols, rows_named, cols_named) in [
            ("A", &a, ns, &states, &states),
            ("B", &b, ni, &states, &inputs),
            ("C", &c, ns, &outputs, &states),
            ("D", &d, ni, &outputs, &inputs),
        ] {
            if let Some(k) = flat.iter().position(|v| !v.is_finite()) {
                return Err(errors::GimbalgenError::new_err(format!(
                    "{what}[{}][{}] (∂ {} / ∂ {}) is {}; the model is not differentiable here",
                    k / cols,
                    k % cols,
                    rows_named[k / cols],
                    cols_named[k % cols],
                    flat[k]
                )));
            }
        }
        let items = (
            PyArray1::from_vec(py, f0),
            matrix(py, a, ns, ns)?,
            matrix(py, b, ns, ni)?,
            matrix(py, c, no, ns)?,
            matrix(py, d, no, ni)?,
        );
        items.into_pyobject(py)
    }

    /// An equilibrium `f(t, x, u) = 0` from `(x, u)` with the states and inputs flagged in
    /// `free` (`(states, inputs)`) free, by Gauss–Newton on the exact Jacobians; `settings` is
    /// `(t, tolerance, max_iterations)`. Returns `(x, u, residual, iterations)`.
    #[pyo3(signature = (x, u, free, settings=(0.0, 1e-10, 100), params=None))]
    fn trim<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        u: PyReadonlyArray1<'py, f64>,
        free: (Vec<bool>, Vec<bool>),
        settings: (f64, f64, usize),
        params: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<(Vector<'py>, Vector<'py>, Vector<'py>, usize)> {
        let ((free_states, free_inputs), (t, tolerance, max_iterations)) = (free, settings);
        let (x, u) = self.point(&x, &u)?;
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "tolerance {tolerance} is not a positive finite number"
            )));
        }
        let i = self.instance_of(params)?;
        let problem = TrimProblem {
            free_states,
            free_inputs,
            tolerance,
            max_iterations,
            ..TrimProblem::new(t, x.to_vec(), u.to_vec())
        };
        let point = trim(i.bound.model(), &problem).map_err(|e| match &e {
            TrimFailure::NoEquilibrium { best, nonzero } => {
                let states = names(&self.info.states);
                let named: Vec<String> = nonzero
                    .iter()
                    .map(|&k| format!("d/dt {} = {:e}", states[k], best.residual[k]))
                    .collect();
                errors::trim(format!("{e}; nonzero there: {}", named.join(", ")))
            }
            TrimFailure::Unusable(_) => errors::trim(e),
        })?;
        Ok((
            PyArray1::from_vec(py, point.x),
            PyArray1::from_vec(py, point.u),
            PyArray1::from_vec(py, point.residual),
            point.iterations,
        ))
    }
}

/// The names of the compiled models.
#[pyfunction]
pub fn compiled_names() -> Vec<String> {
    gimbalgen_models::MODELS
        .iter()
        .map(|m| m.name().to_string())
        .collect()
}

/// Loads, validates and derives the spec at `path` (errors name the file).
fn load_spec(path: &str) -> PyResult<(Spec, Evaluator)> {
    let spec = gimbalgen_spec::load(Path::new(path)).map_err(errors::spec)?;
    let model = DerivedModel::derive(&spec).map_err(|e| {
        errors::spec(gimbalgen_codegen::CodegenError::InFile {
            file: path.into(),
            source: Box::new(e),
        })
    })?;
    let evaluator = Evaluator::new(model);
    Ok((spec, evaluator))
}
