"""``scipy.integrate.solve_ivp`` on the model's ``ode()`` with the exact Jacobian as ``jac``
reproduces the pendulum's period: the small-amplitude ``2π√(l/g)`` and, at a large amplitude,
the exact ``4√(l/g) K(sin²(θ₀/2))``."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import ellipk

import gimbalgen
from conftest import SPECS

G = 9.80665


def period(m, theta0, params):
    fun, jac = m.ode(params=params)

    def upward(t, x):
        return x[0]

    upward.direction = 1.0
    l = params["l"]
    t_end = 3.5 * 4 * np.sqrt(l / G) * ellipk(np.sin(theta0 / 2) ** 2)
    sol = solve_ivp(fun, (0.0, t_end), [theta0, 0.0], method="Radau", jac=jac,
                    rtol=1e-11, atol=1e-13, events=upward)
    assert sol.success, sol.message
    assert sol.njev > 0, "the exact Jacobian was not used"
    crossings = sol.t_events[0]
    assert len(crossings) >= 3
    return np.mean(np.diff(crossings))


@pytest.mark.parametrize("kind", ["evaluator", "compiled"])
def test_solve_ivp_with_exact_jac_reproduces_the_pendulum_period(kind):
    if kind == "compiled":
        m = gimbalgen.model("simple_pendulum")
    else:
        m = gimbalgen.load(SPECS[0].parent / "simple_pendulum.json")
    params = {"l": 0.8}
    small = period(m, 1e-3, params)
    assert abs(small / (2 * np.pi * np.sqrt(0.8 / G)) - 1) < 1e-6
    theta0 = 2.0
    exact = 4 * np.sqrt(0.8 / G) * ellipk(np.sin(theta0 / 2) ** 2)
    assert abs(period(m, theta0, params) / exact - 1) < 1e-8


def test_ode_jac_is_the_exact_jacobian():
    m = gimbalgen.model("simple_pendulum")
    fun, jac = m.ode(params={"l": 0.8})
    theta = 0.7
    np.testing.assert_allclose(jac(0.0, [theta, 0.1]), [[0, 1], [-G / 0.8 * np.cos(theta), 0]],
                               rtol=1e-14, atol=1e-14)
