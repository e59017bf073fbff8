//! The package's exceptions (`gimbalgen.GimbalgenError` and its kinds) and the conversion of
//! every Rust error into one, carrying the Rust message as it is (a spec error names the file,
//! line and column or the field path, as the validator wrote it).

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyException;

create_exception!(
    gimbalgen,
    GimbalgenError,
    PyException,
    "Every error of gimbalgen."
);
create_exception!(
    gimbalgen,
    SpecError,
    GimbalgenError,
    "A spec that does not load, validate or derive (the message names file:line:col or the field path)."
);
create_exception!(
    gimbalgen,
    ParameterError,
    GimbalgenError,
    "A parameter value breaking a physical requirement of the spec, or a wrong count of values."
);
create_exception!(
    gimbalgen,
    SimulationError,
    GimbalgenError,
    "A simulation that could not start or stopped (a used-up budget, a non-finite value)."
);
create_exception!(
    gimbalgen,
    TrimError,
    GimbalgenError,
    "No equilibrium near the start, or a trim problem that does not fit the model."
);
create_exception!(
    gimbalgen,
    ScenarioError,
    GimbalgenError,
    "A scenario or sweep file that does not load or prepare, or a run of it that failed."
);

/// A spec error with this message.
pub fn spec(message: impl std::fmt::Display) -> PyErr {
    SpecError::new_err(message.to_string())
}

/// A parameter error with this message.
pub fn param(message: impl std::fmt::Display) -> PyErr {
    ParameterError::new_err(message.to_string())
}

/// A simulation error with this message.
pub fn sim(message: impl std::fmt::Display) -> PyErr {
    SimulationError::new_err(message.to_string())
}

/// A scenario error with this message.
pub fn scenario(message: impl std::fmt::Display) -> PyErr {
    ScenarioError::new_err(message.to_string())
}

/// A trim error with this message.
pub fn trim(message: impl std::fmt::Display) -> PyErr {
    TrimError::new_err(message.to_string())
}
