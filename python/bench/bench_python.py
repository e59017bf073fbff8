"""Benchmark (issue 15): the Python call overhead of ``model.rhs`` and the ensemble throughput
(runs per second on 1 and 2 threads) against a pure-numpy/scipy baseline of the same model —
the double pendulum's rhs written by hand in numpy (checked equal to the model's first) and
integrated by ``scipy.integrate.solve_ivp`` — measured in the same run. Prints a table.

The ensemble rows also give the process's CPU time over the wall time (all threads): about
the thread count when the runs are parallel and the cores free, and the same for 1 and 2
threads when the runs are parallel but the machine is loaded (the process gets its share of
the cores either way), which wall-clock runs/s alone cannot tell from runs that serialize.

    python python/bench/bench_python.py [--runs N]
"""

import argparse
import pathlib
import resource
import time

import numpy as np
from scipy.integrate import solve_ivp

import gimbalgen

ROOT = pathlib.Path(__file__).resolve().parents[2]
G = 9.80665


def numpy_rhs(p):
    """The planar double pendulum (relative angle theta2, joint torques) in numpy."""
    m1, m2, l1, lc1, lc2, i1, i2 = (p[k] for k in ("m1", "m2", "l1", "lc1", "lc2", "I1", "I2"))

    def f(t, x, u=(0.0, 0.0)):
        q1, q2, w1, w2 = x
        c2, s2 = np.cos(q2), np.sin(q2)
        m11 = i1 + i2 + m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2)
        m12 = i2 + m2 * (lc2**2 + l1 * lc2 * c2)
        m22 = i2 + m2 * lc2**2
        h = m2 * l1 * lc2 * s2
        g1 = (m1 * lc1 + m2 * l1) * G * np.sin(q1) + m2 * lc2 * G * np.sin(q1 + q2)
        g2 = m2 * lc2 * G * np.sin(q1 + q2)
        f1 = u[0] + h * (2 * w1 * w2 + w2**2) - g1
        f2 = u[1] - h * w1**2 - g2
        det = m11 * m22 - m12 * m12
        a1 = (m22 * f1 - m12 * f2) / det
        a2 = (m11 * f2 - m12 * f1) / det
        return np.array([w1, w2, a1, a2])

    return f


def cpu_seconds():
    """The process's user and system CPU time, all threads."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def per_call(f, args, n):
    start = time.perf_counter()
    for _ in range(n):
        f(*args)
    return (time.perf_counter() - start) / n


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=400, help="ensemble runs (default 400)")
    parser.add_argument("--calls", type=int, default=100_000, help="rhs calls (default 100000)")
    args = parser.parse_args()

    compiled = gimbalgen.model("double_pendulum")
    evaluated = gimbalgen.load(ROOT / "model-spec" / "models" / "double_pendulum.json")
    baseline = numpy_rhs(compiled.param_defaults)
    rng = np.random.default_rng(1)
    for _ in range(100):
        x = rng.uniform(-2, 2, 4)
        want = compiled.rhs(0.0, x)
        got = baseline(0.0, x)
        assert np.allclose(got, want, rtol=1e-12, atol=1e-12), (x, got, want)

    x = np.array([0.4, -1.1, 0.3, 2.0])
    u = np.zeros(2)
    core = compiled._core
    fun, _ = compiled.ode()
    calls = args.calls
    rows = [
        ("rhs call: compiled, model.rhs(t, x)", per_call(compiled.rhs, (0.0, x), calls)),
        ("rhs call: compiled, ode() fun(t, x)", per_call(fun, (0.0, x), calls)),
        ("rhs call: compiled, extension directly", per_call(core.rhs, (0.0, x, u), calls)),
        ("rhs call: evaluator, model.rhs(t, x)", per_call(evaluated.rhs, (0.0, x), calls)),
        ("rhs call: numpy baseline f(t, x)", per_call(baseline, (0.0, x), calls)),
        ("call of an empty Python function", per_call(lambda t, x: None, (0.0, x), calls)),
    ]
    print(f"double pendulum; {calls} calls each")
    print(f"{'':44} {'per call':>12}")
    for name, seconds in rows:
        print(f"{name:44} {seconds * 1e6:>9.3f} µs")

    # Ensemble: runs of 10 s from the initial state, m2 varied; dopri5 / RK45 at rtol 1e-8.
    runs = args.runs
    sets = [{"m2": 0.5 + 0.4 * k / runs} for k in range(runs)]
    t_end, rtol, atol = 10.0, 1e-8, 1e-10
    print()
    print(f"ensemble: {runs} runs of {t_end} s, rtol {rtol}, atol {atol}, final state only")
    print(f"{'':44} {'runs/s':>12} {'time':>10} {'CPU/wall':>9}")
    results = {}
    for label, m in (("compiled", compiled), ("evaluator", evaluated)):
        for threads in (1, 2):
            start, cpu = time.perf_counter(), cpu_seconds()
            ens = m.ensemble(sets, t_end, rtol=rtol, atol=atol, threads=threads)
            took, cpu = time.perf_counter() - start, cpu_seconds() - cpu
            assert all(e is None for e in ens.errors)
            results[(label, threads)] = ens.x[:, -1]
            print(f"{'gimbalgen ' + label + ', ' + str(threads) + ' thread(s)':44} "
                  f"{runs / took:>12.1f} {took:>9.3f}s {cpu / took:>9.2f}")
    np.testing.assert_array_equal(results[("compiled", 1)], results[("compiled", 2)])
    base_runs = max(1, runs // 20)
    start, cpu = time.perf_counter(), cpu_seconds()
    finals = []
    for p in sets[:base_runs]:
        f = numpy_rhs({**compiled.param_defaults, **p})
        sol = solve_ivp(f, (0.0, t_end), compiled.initial_state, method="RK45",
                        rtol=rtol, atol=atol)
        finals.append(sol.y[:, -1])
    took, cpu = time.perf_counter() - start, cpu_seconds() - cpu
    print(f"{'scipy solve_ivp RK45 + numpy rhs (1 thread)':44} {base_runs / took:>12.1f} "
          f"{took:>9.3f}s {cpu / took:>9.2f}  ({base_runs} runs)")
    diff = np.max(np.abs(np.array(finals) - results[("compiled", 1)][:base_runs]))
    print(f"largest final-state difference, gimbalgen vs scipy: {diff:.2e}")


if __name__ == "__main__":
    main()
