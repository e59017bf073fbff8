"""gimbalgen from Python: any model spec through the evaluator (``load``), the shipped models
compiled into the package (``model``), their right-hand side, exact Jacobians, outputs, mass
matrix and energy on numpy arrays, linearization into python-control, trim, simulation with
the runtime's integrators, ensembles on all cores, and scenario and sweep files (``run``,
``sweep``).

>>> import gimbalgen
>>> pendulum = gimbalgen.model("simple_pendulum")
>>> pendulum.state_names
['theta', 'theta_dot']
"""

from ._gimbalgen import (
    GimbalgenError,
    ParameterError,
    ScenarioError,
    SimulationError,
    SpecError,
    TrimError,
)
from ._model import Model, compiled_models, load, model
from ._results import Ensemble, Linearization, Trajectory, TrimPoint
from ._studies import RunResult, SweepResult, merge, run, sweep

__all__ = [
    "Ensemble",
    "GimbalgenError",
    "Linearization",
    "Model",
    "ParameterError",
    "RunResult",
    "ScenarioError",
    "SimulationError",
    "SpecError",
    "SweepResult",
    "Trajectory",
    "TrimError",
    "TrimPoint",
    "compiled_models",
    "load",
    "merge",
    "model",
    "run",
    "sweep",
]
