"""Simulation from Python: named columns, DataFrames, input callables (a feedback law), and
the ensemble on threads with the GIL released agreeing with one run at a time."""

import threading
import time

import numpy as np

import gimbalgen
from conftest import SPECS


def test_energy_is_conserved_by_a_free_double_pendulum():
    m = gimbalgen.model("double_pendulum")
    traj = m.simulate(3.0, output_interval=0.1, rtol=1e-11, atol=1e-13, frame=False)
    e = [m.energy(t, x) for t, x in zip(traj.t, traj.x)]
    assert abs(e[-1] - e[0]) < 1e-8 * abs(e[0])
    np.testing.assert_array_equal(traj["theta1"], traj.x[:, 0])
    assert traj.units["theta1"] == "rad"


def test_simulate_returns_a_dataframe_indexed_by_time():
    m = gimbalgen.model("simple_pendulum")
    frame = m.simulate(1.0, x0={"theta": 0.2}, output_interval=0.25)
    assert list(frame.columns) == ["theta", "theta_dot", "tau", "x_bob"]
    assert list(frame.index) == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert frame["theta"].iloc[0] == 0.2


def test_a_feedback_law_as_a_callable_damps_the_pendulum():
    m = gimbalgen.model("simple_pendulum")

    def damping(t, x):
        return {"tau": -2.0 * x[1]}

    free = m.simulate(10.0, x0={"theta": 0.5}, output_interval=0.5, frame=False)
    damped = m.simulate(10.0, x0={"theta": 0.5}, inputs=damping, output_interval=0.5, frame=False)
    assert abs(damped["theta"][-1]) < 0.05 < np.max(np.abs(free["theta"][-4:]))
    np.testing.assert_allclose(damped["tau"], -2.0 * damped["theta_dot"], rtol=1e-12)


def test_ensemble_equals_single_runs_on_one_and_two_threads():
    m = gimbalgen.model("double_pendulum")
    sets = [{"m2": 0.5 + 0.1 * k, "l2": 0.6 + 0.05 * k} for k in range(6)]
    one = m.ensemble(sets, 2.0, output_interval=0.5, threads=1)
    two = m.ensemble(sets, 2.0, output_interval=0.5, threads=2)
    np.testing.assert_array_equal(one.x, two.x)
    assert one.x.shape == (6, 5, 4) and one.errors == [None] * 6
    for k, p in enumerate(sets):
        single = m.simulate(2.0, params=p, output_interval=0.5, frame=False)
        np.testing.assert_array_equal(one.x[k], single.x)
        np.testing.assert_array_equal(one["x_tip"][k], single["x_tip"])


def test_ensemble_runs_on_evaluated_specs_and_reports_failed_runs():
    m = gimbalgen.load(SPECS[0].parent / "simple_pendulum.json")
    starts = [[0.0, 0.0], [3.0, 0.0], [0.1, 0.0]]
    budget = 40
    ens = m.ensemble([{"l": 1.0}] * 3, 5.0, x0=starts, max_steps=budget, output_interval=1.0)
    failed = []
    for k, x0 in enumerate(starts):
        try:
            single = m.simulate(5.0, x0=x0, max_steps=budget, output_interval=1.0, frame=False)
        except gimbalgen.SimulationError:
            failed.append(k)
            assert ens.errors[k] is not None and np.isnan(ens.x[k, -1]).all()
        else:
            assert ens.errors[k] is None
            np.testing.assert_array_equal(ens.x[k], single.x)
    assert 0 < len(failed) < len(starts), "the budget should stop some runs, not all"


def test_ensemble_releases_the_gil():
    m = gimbalgen.model("double_pendulum")
    sets = [{"m2": 0.5 + 0.01 * k} for k in range(200)]
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=tick)
    thread.start()
    start = time.perf_counter()
    m.ensemble(sets, 10.0, threads=1)
    took = time.perf_counter() - start
    stop.set()
    thread.join()
    during = [t for t in ticks if start < t < start + took]
    assert took > 0.05, "too short a run to tell"
    # a thread holding the GIL would starve the ticker for the whole run
    assert len(during) > 5, (len(during), took)
