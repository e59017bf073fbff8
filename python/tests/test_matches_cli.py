"""``load(spec).rhs`` and ``jacobians`` (and outputs, energy, mass matrix) equal what
``gimbalgen eval`` and ``gimbalgen linearize`` print, on every shipped spec, and the compiled
model of the same name agrees with both; ``simulate`` equals ``gimbalgen simulate``'s CSV at
its samples."""

import csv

import numpy as np
import pytest

import gimbalgen
from conftest import SPECS

TOL = 1e-12


def close(a, b, tol=TOL):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = np.maximum(1.0, np.abs(b))
    assert np.all(np.abs(a - b) <= tol * scale), f"largest difference {np.max(np.abs(a - b))}"


def point(m):
    """A point away from the initial state: every state moved, every input set."""
    k = np.arange(len(m.state_names))
    x = m.initial_state + 0.05 * (1 + k) * (-1.0) ** k
    u = 0.01 * (1 + np.arange(len(m.input_names)))
    return 0.3, x, u


def point_args(m, x, u):
    args = []
    for name, v in zip(m.state_names, x):
        args += ["--state", f"{name}={float(v)!r}"]
    for name, v in zip(m.input_names, u):
        args += ["--input", f"{name}={float(v)!r}"]
    return args


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_load_rhs_and_jacobians_equal_cli_eval_and_linearize(spec, cli_json):
    m = gimbalgen.load(spec)
    t, x, u = point(m)
    args = point_args(m, x, u)
    ev = cli_json("eval", spec, "--t", repr(t), *args)
    close(m.rhs(t, x, u), [ev["rhs"][f"d/dt {n}"] for n in m.state_names])
    close(m.outputs(t, x, u), [ev["outputs"][n] for n in m.output_names])
    close(m.energy(t, x, u), ev["energy"])
    close(m.mass_matrix(t, x, u), np.array(ev["mass_matrix"]).reshape(m.n_speeds, m.n_speeds))
    lin = cli_json("linearize", spec, "--t", repr(t), "--format", "json", *args)
    a, b = m.jacobians(t, x, u)
    c, d = m.output_jacobians(t, x, u)
    ns, ni, no = len(m.state_names), len(m.input_names), len(m.output_names)
    close(a, np.array(lin["A"]).reshape(ns, ns))
    close(b, np.array(lin["B"]).reshape(ns, ni))
    close(c, np.array(lin["C"]).reshape(no, ns))
    close(d, np.array(lin["D"]).reshape(no, ni))
    assert lin["states"] == m.state_names and lin["inputs"] == m.input_names


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_compiled_model_equals_the_evaluated_spec(spec):
    evaluated = gimbalgen.load(spec)
    compiled = gimbalgen.model(evaluated.name)
    assert compiled.kind == "compiled" and evaluated.kind == "evaluator"
    for attr in ("state_names", "input_names", "output_names", "param_names", "units"):
        assert getattr(compiled, attr) == getattr(evaluated, attr), attr
    assert compiled.param_defaults == evaluated.param_defaults
    t, x, u = point(evaluated)
    for f in ("rhs", "outputs", "energy", "mass_matrix"):
        close(getattr(compiled, f)(t, x, u), getattr(evaluated, f)(t, x, u))
    for p, q in zip(compiled.jacobians(t, x, u), evaluated.jacobians(t, x, u)):
        close(p, q)


def test_params_by_name_equal_cli_param(cli_json):
    spec = SPECS[0].parent / "double_pendulum.json"
    m = gimbalgen.load(spec)
    compiled = gimbalgen.model("double_pendulum")
    t, x, u = point(m)
    params = {"m2": 0.9, "l1": 1.2}
    ev = cli_json("eval", spec, "--t", repr(t), *point_args(m, x, u),
                  "--param", "m2=0.9", "--param", "l1=1.2")
    want = [ev["rhs"][f"d/dt {n}"] for n in m.state_names]
    close(m.rhs(t, x, u, params=params), want)
    close(compiled.rhs(t, x, u, params=params), want)
    assert not np.allclose(m.rhs(t, x, u), want), "the parameters changed nothing"
    by_name = m.rhs(t, dict(zip(m.state_names, x)), dict(zip(m.input_names, u)), params)
    close(by_name, want)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize(
    "name, compiled, method",
    [("double_pendulum", False, "dopri5"), ("balloon_pointing", True, "rosenbrock")],
)
def test_simulate_equals_cli_simulate_csv(name, compiled, method, cli, tmp_path):
    spec = SPECS[0].parent / f"{name}.json"
    m = gimbalgen.model(name) if compiled else gimbalgen.load(spec)
    u = 0.01 * (1 + np.arange(len(m.input_names)))
    inputs = [a for n, v in zip(m.input_names, u) for a in ("--input", f"{n}={float(v)!r}")]
    source = ["--model", name] if compiled else [spec]
    csv_path = tmp_path / "run.csv"
    cli("simulate", *source, "--duration", "2", "--output-interval", "0.05", "--method", method,
        "--csv", csv_path, "--plot", tmp_path / "run.svg", *inputs)
    header, rows = read_csv(csv_path)
    traj = m.simulate(2.0, inputs=u, method=method, output_interval=0.05, frame=False)
    # the CSV labels each column with its unit, `t [s]`: the names come first
    assert [h.split(" [")[0] for h in header] == ["t"] + traj.names
    assert len(traj) == len(rows) == 41
    close(traj.t, rows[:, 0], 1e-10)
    close(np.hstack([traj.x, traj.u, traj.y]), rows[:, 1:], 1e-10)
