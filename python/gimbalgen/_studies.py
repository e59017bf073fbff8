"""Scenario and sweep files, run on the compiled models as ``gimbalgen run`` and
``gimbalgen sweep`` run them."""

import os

import numpy as np

from . import _gimbalgen
from ._results import Trajectory, pandas_available


class RunResult:
    """A scenario run: ``trajectory`` (a DataFrame with pandas, else a ``Trajectory``),
    ``metrics`` (the summary's numbers by name, as the sweep's columns), ``report`` (the
    summary table ``gimbalgen run`` prints), the scenario's, model's and plant's names and the
    right-hand-side evaluations."""

    def __init__(self, raw, frame):
        self.scenario = raw["scenario"]
        self.model = raw["model"]
        self.plant = raw["plant"]
        traj = Trajectory(raw["trajectory"])
        self.trajectory = traj.to_frame() if frame else traj
        self.metrics = dict(raw["metrics"])
        self.report = raw["report"]
        self.rhs_evaluations = raw["rhs_evaluations"]

    def __repr__(self):
        return f"<gimbalgen.RunResult {self.scenario} on the {self.plant} plant of {self.model}>"


class SweepResult:
    """A sweep's rows — ``runs``, ``values`` (runs x (parameters + metrics)), ``errors`` —
    with the column names ``params`` and ``metrics``, the column ``statistics``, and
    ``rows``: a DataFrame (with pandas) or a dict of columns."""

    def __init__(self, raw, frame):
        self.params = list(raw["params"])
        self.metrics = list(raw["metrics"])
        self.runs = list(raw["runs"])
        self.values = np.array(raw["values"], dtype=np.float64).reshape(
            len(self.runs), len(self.params) + len(self.metrics)
        )
        self.errors = list(raw["errors"])
        self.statistics = list(raw["statistics"])
        columns = {"run": np.array(self.runs)}
        for k, name in enumerate(self.params + self.metrics):
            columns[name] = self.values[:, k]
        columns["error"] = self.errors
        if frame:
            import pandas as pd

            self.rows = pd.DataFrame(columns)
        else:
            self.rows = columns

    @property
    def failures(self):
        """The number of failed runs."""
        return sum(e is not None for e in self.errors)


def run(scenario_path, plant=None, max_steps=None, max_wall_s=None, frame=None):
    """Runs the scenario file at ``scenario_path`` (``plant``: "nonlinear" or "linear" over
    the scenario's) on its compiled model: a ``RunResult``. Errors raise ``ScenarioError``
    naming the file."""
    raw = _gimbalgen.run(os.fspath(scenario_path), plant, max_steps, max_wall_s)
    return RunResult(raw, frame if frame is not None else pandas_available())


def sweep(
    sweep_path, shard=None, out=None, threads=None, max_steps=None, max_wall_s=None, frame=None
):
    """Runs the sweep file at ``sweep_path`` (its shard ``"i/N"`` when given) in parallel on
    ``threads`` threads (all cores by default) with the GIL released: a ``SweepResult``. With
    ``out``, writes the rows CSV there and the statistics beside it, as ``gimbalgen sweep``
    writes them."""
    raw = _gimbalgen.sweep(
        os.fspath(sweep_path), shard, None if out is None else os.fspath(out), threads,
        max_steps, max_wall_s,
    )
    return SweepResult(raw, frame if frame is not None else pandas_available())


def merge(files, out=None, frame=None):
    """Merges shard CSV files (written by ``sweep(..., shard=..., out=...)`` or
    ``gimbalgen sweep --shard``) as ``gimbalgen sweep --merge`` does: a ``SweepResult``; with
    ``out``, writes the rows and the statistics files it writes."""
    raw = _gimbalgen.merge([os.fspath(f) for f in files], None if out is None else os.fspath(out))
    return SweepResult(raw, frame if frame is not None else pandas_available())
