"""What the model's calls return: a trajectory (named columns; a pandas DataFrame on request),
a linearization (matrices, names, python-control), a trim point and an ensemble."""

from dataclasses import dataclass, field

import numpy as np

from . import _control


def pandas_available():
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


class Trajectory:
    """A simulated run: ``t`` (samples), ``x``, ``u``, ``y`` (samples x signals), the names and
    units; ``traj["theta"]`` is one signal's column, ``to_frame()`` a pandas DataFrame."""

    def __init__(self, raw):
        self.t = raw["t"]
        self.x = raw["x"]
        self.u = raw["u"]
        self.y = raw["y"]
        self.state_names = list(raw["state_names"])
        self.input_names = list(raw["input_names"])
        self.output_names = list(raw["output_names"])
        self.units = dict(
            zip(
                self.state_names + self.input_names + self.output_names,
                list(raw["state_units"]) + list(raw["input_units"]) + list(raw["output_units"]),
            )
        )

    @property
    def names(self):
        """Every signal's name: states, inputs, outputs."""
        return self.state_names + self.input_names + self.output_names

    def __len__(self):
        return len(self.t)

    def __getitem__(self, name):
        for names, block in (
            (self.state_names, self.x),
            (self.input_names, self.u),
            (self.output_names, self.y),
        ):
            if name in names:
                return block[:, names.index(name)]
        if name == "t":
            return self.t
        raise KeyError(f"no signal `{name}`; the signals: {', '.join(self.names)}")

    def to_frame(self):
        """A DataFrame indexed by ``t`` with one column per state, input and output."""
        import pandas as pd

        data = np.hstack([self.x, self.u, self.y])
        frame = pd.DataFrame(data, columns=self.names, index=pd.Index(self.t, name="t"))
        frame.attrs["units"] = dict(self.units)
        return frame


@dataclass
class Linearization:
    """``dx = A dx + B du``, ``dy = C dx + D du`` at ``(t, x, u)``; ``f0 = f(t, x, u)`` (zero at
    an equilibrium); ``ss`` is the python-control system with names (None without
    python-control)."""

    model: str
    t: float
    x: np.ndarray
    u: np.ndarray
    f0: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: list
    input_names: list
    output_names: list
    ss: object = field(default=None, repr=False)

    def to_ss(self):
        """The python-control system (raises ImportError without python-control)."""
        return _control.state_space(self)


@dataclass
class TrimPoint:
    """An equilibrium: state ``x``, input ``u``, the residual ``f(t, x, u)`` and the Newton
    iterations taken; ``state`` and ``input`` by name."""

    x: np.ndarray
    u: np.ndarray
    residual: np.ndarray
    iterations: int
    state: dict
    input: dict


class Ensemble:
    """Many runs on one time grid: ``t``, ``x`` and ``y`` (runs x samples x signals, NaN past
    where a run failed), ``errors`` (per run, None or the message); ``ens["theta"]`` is
    runs x samples."""

    def __init__(self, raw, state_names, output_names):
        self.t = raw["t"]
        self.x = raw["x"]
        self.y = raw["y"]
        self.errors = list(raw["errors"])
        self.state_names = list(state_names)
        self.output_names = list(output_names)

    def __len__(self):
        return self.x.shape[0]

    def __getitem__(self, name):
        if name in self.state_names:
            return self.x[:, :, self.state_names.index(name)]
        if name in self.output_names:
            return self.y[:, :, self.output_names.index(name)]
        raise KeyError(
            f"no state or output `{name}`; they are: "
            f"{', '.join(self.state_names + self.output_names)}"
        )
