//! The extension module `gimbalgen._gimbalgen` of the Python package `gimbalgen`: any spec
//! through the evaluator and the shipped models compiled (`model`), their simulation and
//! ensembles (`simulation`), scenario and sweep files (`studies`), and the exceptions
//! (`errors`). The Python layer (`gimbalgen/__init__.py`) adds names, dicts, DataFrames and
//! python-control on top.

mod compiled_mass;
mod errors;
mod model;
mod simulation;
mod studies;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
#[pyo3(name = "_gimbalgen")]
fn extension(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<model::PyModel>()?;
    m.add_function(wrap_pyfunction!(model::compiled_names, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::ensemble, m)?)?;
    m.add_function(wrap_pyfunction!(studies::run, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::merge, m)?)?;
    m.add("GimbalgenError", py.get_type::<errors::GimbalgenError>())?;
    m.add("SpecError", py.get_type::<errors::SpecError>())?;
    m.add("ParameterError", py.get_type::<errors::ParameterError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add("TrimError", py.get_type::<errors::TrimError>())?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    Ok(())
}
