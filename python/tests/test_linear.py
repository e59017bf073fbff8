"""``linearize`` into python-control: the system's poles are the eigenvalues of ``A``, its
names the model's; ``trim`` finds an equilibrium."""

import numpy as np

import gimbalgen
from conftest import SPECS


def test_linearize_gives_a_control_ss_whose_poles_are_the_eigenvalues_of_a():
    m = gimbalgen.load(SPECS[0].parent / "balloon_pointing.json")
    lin = m.linearize()
    ss = lin.ss
    assert ss is not None, "python-control is not importable"
    poles = np.sort_complex(np.asarray(ss.poles()))
    eig = np.sort_complex(np.linalg.eigvals(lin.A))
    assert np.allclose(poles, eig, rtol=1e-9, atol=1e-12)
    assert [s for s in ss.state_labels] == m.state_names
    assert list(ss.input_labels) == m.input_names
    assert list(ss.output_labels) == m.output_names
    np.testing.assert_array_equal(ss.A, lin.A)


def test_pendulum_linearized_at_rest_oscillates_at_sqrt_g_over_l():
    m = gimbalgen.model("simple_pendulum")
    lin = m.linearize(at={"theta": 0.0, "theta_dot": 0.0}, params={"l": 2.0})
    assert np.allclose(lin.f0, 0.0)
    omega = np.sqrt(9.80665 / 2.0)
    assert np.allclose(np.sort(np.abs(np.linalg.eigvals(lin.A).imag)), [omega, omega])


def test_trim_finds_the_hanging_pendulum_with_a_held_torque():
    m = gimbalgen.load(SPECS[0].parent / "simple_pendulum.json")
    point = m.trim(at={"theta": 0.3}, inputs={"tau": 2.0})
    # tau = m g l sin(theta) at rest
    assert abs(np.sin(point.state["theta"]) - 2.0 / 9.80665) < 1e-10
    assert np.max(np.abs(point.residual)) <= 1e-10


def test_trim_without_an_equilibrium_raises_trim_error():
    m = gimbalgen.model("simple_pendulum")
    try:
        m.trim(at={"theta": 0.3}, inputs={"tau": 50.0}, fix=["theta_dot"])
    except gimbalgen.TrimError as e:
        assert "no equilibrium" in str(e)
    else:
        raise AssertionError("a torque above m g l has no equilibrium")
