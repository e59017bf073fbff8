"""Errors are Python exceptions carrying the Rust message: a broken spec's names the file and
line, a bad parameter value the spec field, an unknown name the known ones."""

import json

import numpy as np
import pytest

import gimbalgen
from conftest import SPECS


def test_broken_spec_raises_spec_error_naming_the_line(tmp_path):
    text = (SPECS[0].parent / "simple_pendulum.json").read_text()
    lines = text.splitlines()
    # misspell the first "bodies" key: the validator names the line it is on
    at = next(i for i, l in enumerate(lines) if '"bodies"' in l)
    lines[at] = lines[at].replace('"bodies"', '"bodiez"')
    broken = tmp_path / "broken.json"
    broken.write_text("\n".join(lines) + "\n")
    with pytest.raises(gimbalgen.SpecError) as e:
        gimbalgen.load(broken)
    message = str(e.value)
    assert f"{broken}:{at + 1}:" in message, message
    assert "bodiez" in message


def test_invalid_json_raises_spec_error_naming_the_line(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text('{\n  "name": "broken",\n  "bodies": [,]\n}\n')
    with pytest.raises(gimbalgen.SpecError, match=r"broken\.json:3:"):
        gimbalgen.load(broken)
    assert issubclass(gimbalgen.SpecError, gimbalgen.GimbalgenError)


def test_missing_file_raises_spec_error(tmp_path):
    with pytest.raises(gimbalgen.SpecError, match="nothing.json"):
        gimbalgen.load(tmp_path / "nothing.json")


def test_negative_mass_raises_parameter_error_naming_the_field():
    for m in (gimbalgen.load(SPECS[0].parent / "double_pendulum.json"),
              gimbalgen.model("double_pendulum")):
        with pytest.raises(gimbalgen.ParameterError, match=r"bodies\[\d\]"):
            m.rhs(0.0, m.initial_state, params={"m1": -1.0})


def test_unknown_names_are_errors_that_suggest_the_closest():
    m = gimbalgen.model("double_pendulum")
    with pytest.raises(gimbalgen.ParameterError, match="did you mean `m1`"):
        m.rhs(0.0, m.initial_state, params={"m_1": 2.0})
    with pytest.raises(ValueError, match="did you mean `theta1`"):
        m.rhs(0.0, {"theta_1": 0.1})
    with pytest.raises(ValueError, match="no compiled model `nope`"):
        gimbalgen.model("nope")
    with pytest.raises(ValueError, match="4 states"):
        m.rhs(0.0, np.zeros(3))


def test_a_failing_simulation_raises_simulation_error():
    m = gimbalgen.model("simple_pendulum")
    with pytest.raises(gimbalgen.SimulationError, match="step"):
        m.simulate(10.0, max_steps=5, frame=False)


def test_an_input_callable_that_raises_stops_the_run_with_its_error():
    m = gimbalgen.model("simple_pendulum")

    def u(t, x):
        if t > 0.5:
            raise RuntimeError("the controller broke")
        return [0.0]

    with pytest.raises(RuntimeError, match="the controller broke"):
        m.simulate(1.0, inputs=u, frame=False)


def test_a_bad_scenario_raises_scenario_error_naming_the_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"name": "bad"}))
    with pytest.raises(gimbalgen.ScenarioError, match="bad.json"):
        gimbalgen.run(bad)


def test_arrays_of_other_dtypes_and_strides_are_converted():
    m = gimbalgen.model("simple_pendulum")
    want = m.rhs(0.0, np.array([1.0, 0.0]))
    np.testing.assert_array_equal(m.rhs(0.0, np.array([1, 0])), want)
    np.testing.assert_array_equal(m.rhs(0.0, np.array([1.0, 9.0, 0.0])[::2]), want)
    np.testing.assert_array_equal(m.rhs(0.0, [1.0, 0.0]), want)
