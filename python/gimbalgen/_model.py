"""``Model``: a gimbalgen model from Python, by name everywhere — states and inputs as dicts
or arrays, parameters as a dict (``params={"LC": 300}``) over the spec's defaults — over the
extension module's array calls."""

import os

import numpy as np

from . import _control, _gimbalgen, _names
from ._results import Ensemble, Linearization, Trajectory, TrimPoint, pandas_available


def load(path):
    """The spec at ``path`` through the evaluator: any spec, no rebuild. A spec that does not
    load, validate or derive raises ``SpecError`` naming the file, line and column or the
    field path."""
    return Model(_gimbalgen.Model.load(os.fspath(path)))


def model(name):
    """The shipped model ``name``, compiled into the package (see ``compiled_models()``)."""
    return Model(_gimbalgen.Model.compiled(name))


def compiled_models():
    """The names of the compiled models."""
    return list(_gimbalgen.compiled_names())


class Model:
    """A model: its names, units and defaults, and its functions at a point.

    States and inputs are given as dicts by name (the others at the spec's initial state and
    zero) or as arrays in ``state_names``/``input_names`` order; parameters as a dict by name
    over the spec's defaults, or an array in ``param_names`` order."""

    def __init__(self, core):
        self._core = core
        self.name = core.name
        self.kind = core.kind
        self.spec_file = core.spec_file
        self.state_names = list(core.state_names)
        self.input_names = list(core.input_names)
        self.output_names = list(core.output_names)
        self.param_names = list(core.param_names)
        self.state_units = dict(zip(self.state_names, core.state_units))
        self.input_units = dict(zip(self.input_names, core.input_units))
        self.output_units = dict(zip(self.output_names, core.output_units))
        self.param_units = dict(zip(self.param_names, core.param_units))
        self.param_defaults = dict(zip(self.param_names, core.param_defaults))
        self.formula_params = dict(core.formula_params)
        self.initial_state = np.asarray(core.initial_state)
        self.n_speeds = core.n_speeds
        self._zero_u = np.zeros(len(self.input_names))

    def __repr__(self):
        return (
            f"<gimbalgen.Model {self.name} ({self.kind}): {len(self.state_names)} states, "
            f"{len(self.input_names)} inputs, {len(self.output_names)} outputs, "
            f"{len(self.param_names)} parameters>"
        )

    @property
    def units(self):
        """Every state's, input's, output's and parameter's unit by name."""
        return {**self.state_units, **self.input_units, **self.output_units, **self.param_units}

    # -- names to arrays -------------------------------------------------------------------

    def state(self, x=None):
        """A state (dict by name over the initial state, or an array) as an array."""
        return _names.vector(x, self.state_names, self.initial_state, "state", self.name)

    def input(self, u=None):
        """An input (dict by name over zeros, or an array) as an array."""
        if u is None:
            return self._zero_u
        return _names.vector(u, self.input_names, self._zero_u, "input", self.name)

    def params(self, params=None):
        """Parameters (dict by name over the defaults, or an array) as the full array."""
        p = _names.params(params, self._core)
        return np.array(self._core.param_defaults) if p is None else p

    def _point(self, x, u, params):
        return self.state(x), self.input(u), _names.params(params, self._core)

    # -- functions at a point --------------------------------------------------------------

    def rhs(self, t, x, u=None, params=None):
        """``xdot = f(t, x, u)``."""
        if type(x) is np.ndarray and u is None and params is None:
            try:  # the fast path: a float64 array as it is
                return self._core.rhs(t, x, self._zero_u)
            except (TypeError, ValueError):
                pass  # another dtype, a strided array or the wrong length: checked below
        return self._core.rhs(t, *self._point(x, u, params))

    def jacobians(self, t, x, u=None, params=None):
        """``(A, B)``: the exact ``∂f/∂x`` and ``∂f/∂u``."""
        return self._core.jacobians(t, *self._point(x, u, params))

    def output_jacobians(self, t, x, u=None, params=None):
        """``(C, D)``: the exact ``∂h/∂x`` and ``∂h/∂u``."""
        return self._core.output_jacobians(t, *self._point(x, u, params))

    def outputs(self, t, x, u=None, params=None):
        """``y = h(t, x, u)``."""
        return self._core.outputs(t, *self._point(x, u, params))

    def energy(self, t, x, u=None, params=None):
        """The total energy."""
        return self._core.energy(t, *self._point(x, u, params))

    def mass_matrix(self, t, x, u=None, params=None):
        """The mass matrix ``M`` of ``M q̈ = f`` (``n_speeds x n_speeds``)."""
        return self._core.mass_matrix(t, *self._point(x, u, params))

    def ode(self, inputs=None, params=None):
        """``(fun, jac)`` for ``scipy.integrate.solve_ivp(fun, ..., jac=jac)``: the right-hand
        side with constant ``inputs`` and its exact Jacobian ``∂f/∂x``."""
        u = self.input(inputs)
        p = _names.params(params, self._core)
        core = self._core

        def fun(t, x):
            return core.rhs(t, np.ascontiguousarray(x, dtype=np.float64), u, p)

        def jac(t, x):
            return core.jacobians(t, np.ascontiguousarray(x, dtype=np.float64), u, p)[0]

        return fun, jac

    # -- operating points ------------------------------------------------------------------

    def linearize(self, at=None, inputs=None, t=0.0, params=None, trim=False):
        """The linearization at the state ``at`` and the inputs ``inputs`` (or, with
        ``trim=True``, at the equilibrium trimmed from there, every state free): a
        ``Linearization`` with ``A``, ``B``, ``C``, ``D``, ``f0`` and the names, and ``ss``,
        the python-control system, when python-control is installed."""
        x, u, p = self._point(at, inputs, params)
        if trim:
            point = self.trim(at=x, inputs=u, t=t, params=params)
            x, u = point.x, point.u
        f0, a, b, c, d = self._core.linearization(t, x, u, p)
        lin = Linearization(
            self.name, t, x, u, f0, a, b, c, d,
            list(self.state_names), list(self.input_names), list(self.output_names),
        )
        if _control.available():
            lin.ss = lin.to_ss()
        return lin

    def trim(
        self, at=None, inputs=None, free=None, fix=None, free_inputs=(), t=0.0,
        tolerance=1e-10, max_iterations=100, params=None,
    ):
        """An equilibrium ``f(t, x, u) = 0`` from ``(at, inputs)``: the states ``free`` (by
        default every state not in ``fix``) and the inputs ``free_inputs`` are solved for, the
        others held. Raises ``TrimError`` (naming the nonzero derivatives) when there is none
        near the start."""
        x, u, p = self._point(at, inputs, params)
        if free is not None and fix is not None:
            raise ValueError("give free or fix, not both")
        for name in list(free or ()) + list(fix or ()):
            if name not in self.state_names:
                raise ValueError(_names.unknown(name, self.state_names, "state", self.name))
        for name in free_inputs:
            if name not in self.input_names:
                raise ValueError(_names.unknown(name, self.input_names, "input", self.name))
        if free is not None:
            free_states = [n in free for n in self.state_names]
        else:
            free_states = [n not in (fix or ()) for n in self.state_names]
        flags = (free_states, [n in free_inputs for n in self.input_names])
        xt, ut, residual, iterations = self._core.trim(
            x, u, flags, (t, tolerance, max_iterations), p
        )
        return TrimPoint(
            xt, ut, residual, iterations,
            dict(zip(self.state_names, xt)), dict(zip(self.input_names, ut)),
        )

    # -- simulation ------------------------------------------------------------------------

    def _settings(self, t_end, t0, method, rtol, atol, step, output_interval, max_steps):
        return {
            "method": method, "rtol": rtol, "atol": atol, "step": step, "t0": t0,
            "t_end": t_end, "output_interval": output_interval, "max_steps": max_steps,
        }

    def simulate(
        self, t_end, x0=None, inputs=None, method="dopri5", rtol=1e-8, atol=1e-10,
        step=None, output_interval=None, max_steps=None, params=None, t0=0.0, frame=None,
    ):
        """Simulates from ``x0`` (the initial state by default) to ``t_end`` with the runtime's
        integrator ``method`` (``dopri5``, ``rk4`` with its fixed ``step``, ``rosenbrock``);
        ``inputs`` are constant (a dict or an array) or a callable ``u(t, x)`` returning a dict
        or an array. Samples every ``output_interval`` s (every step when None). Returns a
        pandas DataFrame indexed by ``t`` when pandas is installed (``frame=False``: a
        ``Trajectory`` of arrays). A hybrid model (stick–slip, end stops) runs with its
        events, as ``gimbalgen simulate`` runs it."""
        x = self.state(x0)
        if callable(inputs):
            user = inputs

            def u(t, xs):
                return self.input(user(t, xs))
        else:
            u = self.input(inputs)
        settings = self._settings(t_end, t0, method, rtol, atol, step, output_interval, max_steps)
        raw = _gimbalgen.simulate(self._core, x, u, settings, _names.params(params, self._core))
        traj = Trajectory(raw)
        if frame or (frame is None and pandas_available()):
            return traj.to_frame()
        return traj

    def ensemble(
        self, params, t_end, x0=None, inputs=None, method="dopri5", rtol=1e-8, atol=1e-10,
        step=None, output_interval=None, max_steps=None, t0=0.0, threads=None,
    ):
        """Runs once per parameter set of ``params`` (a list of dicts over the defaults, or a
        runs x parameters array) on ``threads`` threads (all cores by default) with the GIL
        released, every run with the same ``x0`` (or one state per run: a runs x states
        array) and constant ``inputs``, sampled every ``output_interval`` s (by default at
        ``t0`` and ``t_end`` only). Returns an ``Ensemble``."""
        if isinstance(params, (list, tuple)) and all(isinstance(p, dict) for p in params):
            table = np.array([self.params(p) for p in params], dtype=np.float64).reshape(
                len(params), len(self.param_names)
            )
        else:
            table = np.ascontiguousarray(params, dtype=np.float64)
        if x0 is None or isinstance(x0, dict) or np.ndim(x0) == 1:
            x = self.state(x0)[None, :]
        else:
            x = np.ascontiguousarray(x0, dtype=np.float64)
        interval = t_end - t0 if output_interval is None else output_interval
        settings = self._settings(t_end, t0, method, rtol, atol, step, interval, max_steps)
        raw = _gimbalgen.ensemble(self._core, x, self.input(inputs), table, settings, threads)
        return Ensemble(raw, self.state_names, self.output_names)
