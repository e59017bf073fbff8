"""Checks gimbalgen FMUs with FMPy, for cli/tests/fmu_fmpy.rs.

Reads a JSON list of cases on stdin; each names an FMU, the runtime's trajectory of the same
inputs (`gimbalgen simulate` CSV), the generated Jacobian at the spec's initial state
(`gimbalgen linearize -o lin.json`), the constant inputs, the stop time, output interval and
tolerances. For each FMU:

* `fmpy.validation.validate_fmu` must report nothing;
* `fmpy.simulate_fmu` in Model Exchange (FMPy's CVode) and Co-Simulation (the FMU's own
  integrator) must reproduce the CSV's states and outputs at every sample to `traj_rtol`
  relative to each signal's largest magnitude (at least 1);
* `fmi2GetDirectionalDerivative` on unit seeds of every state and input must give the columns
  of [A B; C D] to `jac_rtol` relative (at least 1) to each entry.

A case with `"bad_calls": true` also feeds bad calls through ctypes and FMPy's low-level
API and requires fmi2Error (3), a logged message, and no crash.

Prints one line per check and exits nonzero on the first failure.
"""

import ctypes
import json
import os
import shutil
import sys
import tempfile

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Model,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2StepFinishedTYPE,
)
from fmpy.validation import validate_fmu

FMI2_ERROR = 3
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def read_csv(path):
    with open(path) as f:
        # columns are labelled with their units, `t [s]`: keep the names
        header = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def compare_trajectory(case, fmi_type, md):
    header, ref = read_csv(case["csv"])
    states = [v.name for v in md.modelVariables if v.derivative is None and v.causality == "local"]
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    names = states + outputs
    result = simulate_fmu(
        case["fmu"],
        fmi_type=fmi_type,
        start_time=0.0,
        stop_time=case["stop_time"],
        output_interval=case["output_interval"],
        relative_tolerance=case["fmu_rtol"],
        start_values=case["inputs"],
        output=names,
        record_events=False,
    )
    worst = (0.0, "")
    n = min(len(result), ref.shape[0])
    check(n == ref.shape[0] and len(result) >= n, f"{case['name']} {fmi_type}: {len(result)} samples, CSV {ref.shape[0]}")
    t_ref = ref[:n, header.index("t")]
    check(np.allclose(result["time"][:n], t_ref, rtol=0, atol=1e-9), f"{case['name']} {fmi_type}: sample times")
    for name in names:
        r = ref[:n, header.index(name)]
        scale = max(1.0, float(np.max(np.abs(r))))
        err = float(np.max(np.abs(result[name][:n] - r))) / scale
        if err > worst[0]:
            worst = (err, name)
    check(
        worst[0] <= case["traj_rtol"],
        f"{case['name']} {fmi_type}: largest relative difference from the runtime's trajectory "
        f"{worst[0]:.2e} ({worst[1] or '-'}) <= {case['traj_rtol']:g}",
    )


class Log:
    """Collects the FMU's logged messages."""

    def __init__(self):
        self.messages = []

        def logger(env, instance, status, category, message):
            self.messages.append((status, message.decode("utf-8", "replace")))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(0)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(0)
        self.callbacks.stepFinished = fmi2StepFinishedTYPE(0)
        self.callbacks.componentEnvironment = None

    def last(self):
        return self.messages[-1][1] if self.messages else ""


def open_model(case, md, unzipdir, log):
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="check",
    )
    fmu.instantiate(callbacks=log.callbacks)
    return fmu


def compare_jacobian(case, md, unzipdir):
    lin = json.load(open(case["linearization"]))
    log = Log()
    fmu = open_model(case, md, unzipdir, log)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    by_name = {v.name: v.valueReference for v in md.modelVariables}
    states, inputs, outputs = lin["states"], lin["inputs"], lin["outputs"]
    unknowns = [by_name[f"der({s})"] for s in states] + [by_name[o] for o in outputs]
    knowns = [by_name[s] for s in states] + [by_name[u] for u in inputs]
    A, B = np.array(lin["A"]).reshape(len(states), -1), np.array(lin["B"]).reshape(len(states), -1)
    C = np.array(lin["C"]).reshape(len(outputs), -1) if outputs else np.zeros((0, len(states)))
    D = np.array(lin["D"]).reshape(len(outputs), -1) if outputs else np.zeros((0, len(inputs)))
    ref = np.block([[A, B], [C, D]]) if len(inputs) else np.vstack([A, C])
    worst = 0.0
    for j, known in enumerate(knowns):
        column = np.array(fmu.getDirectionalDerivative(unknowns, [known], [1.0]))
        r = ref[:, j]
        worst = max(worst, float(np.max(np.abs(column - r) / np.maximum(1.0, np.abs(r)))))
    check(
        worst <= case["jac_rtol"],
        f"{case['name']}: directional derivatives vs the generated Jacobian ({len(unknowns)}x{len(knowns)}), "
        f"largest relative difference {worst:.1e} <= {case['jac_rtol']:g}",
    )
    fmu.terminate()
    fmu.freeInstance()


def bad_calls(case, md, unzipdir):
    """Bad input must give fmi2Error and a logged message, never a crash."""
    name = case["name"]
    log = Log()
    fmu = open_model(case, md, unzipdir, log)
    lib = fmu.dll
    c_void = ctypes.c_void_p
    for f, args in {
        "fmi2GetReal": [c_void, c_void, ctypes.c_size_t, c_void],
        "fmi2SetReal": [c_void, c_void, ctypes.c_size_t, c_void],
        "fmi2GetDerivatives": [c_void, c_void, ctypes.c_size_t],
        "fmi2DoStep": [c_void, ctypes.c_double, ctypes.c_double, ctypes.c_int],
        "fmi2Reset": [c_void],
        "fmi2ExitInitializationMode": [c_void],
        "fmi2EnterInitializationMode": [c_void],
        "fmi2Instantiate": [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p, c_void, ctypes.c_int, ctypes.c_int],
    }.items():
        getattr(lib, f).argtypes = args
        getattr(lib, f).restype = c_void if f == "fmi2Instantiate" else ctypes.c_int
    comp = fmu.component
    nx = md.numberOfContinuousStates
    buf = (ctypes.c_double * max(1, nx + 1))()
    vr0 = (ctypes.c_uint * 1)(0)

    def expect_error(status, what, needle):
        logged = log.last()
        check(
            status == FMI2_ERROR and needle in logged,
            f"{name} bad call: {what} -> status {status}, logged: {logged!r}",
        )
        check(lib.fmi2Reset(comp) == 0, f"{name}: fmi2Reset after {what} recovers")

    check(lib.fmi2GetReal(None, vr0, 1, buf) == FMI2_ERROR, f"{name} bad call: fmi2GetReal on a null component -> 3")
    expect_error(lib.fmi2GetReal(comp, vr0, 1, buf), "fmi2GetReal before initialization", "not allowed in the instantiated state")
    bad_vr = (ctypes.c_uint * 1)(999999)
    lib.fmi2EnterInitializationMode(comp)
    expect_error(lib.fmi2GetReal(comp, bad_vr, 1, buf), "an unknown value reference", "unknown value reference 999999")
    lib.fmi2EnterInitializationMode(comp)
    expect_error(lib.fmi2GetReal(comp, None, 1, buf), "a null value-reference array", "null pointer")
    lib.fmi2EnterInitializationMode(comp)
    expect_error(lib.fmi2GetDerivatives(comp, buf, nx + 1), "fmi2GetDerivatives with the wrong size", f"the model has {nx} continuous states")
    expect_error(lib.fmi2DoStep(comp, 0.0, 0.1, 1), "fmi2DoStep on a Model Exchange instance", "is a Co-Simulation function")
    der = [v for v in md.modelVariables if v.derivative is not None][0]
    one = (ctypes.c_double * 1)(1.0)
    vr_der = (ctypes.c_uint * 1)(der.valueReference)
    expect_error(lib.fmi2SetReal(comp, vr_der, 1, one), f"fmi2SetReal of {der.name}", "cannot be set")
    mass = case.get("negative_parameter")
    if mass:
        vr_m = (ctypes.c_uint * 1)(next(v.valueReference for v in md.modelVariables if v.name == mass))
        minus = (ctypes.c_double * 1)(-1.0)
        lib.fmi2SetReal(comp, vr_m, 1, minus)
        lib.fmi2EnterInitializationMode(comp)
        expect_error(lib.fmi2ExitInitializationMode(comp), f"{mass} = -1 at fmi2ExitInitializationMode", "rejected")
    # A call in the error state is refused too, and says how to get out.
    lib.fmi2GetReal(comp, bad_vr, 1, buf)
    status = lib.fmi2EnterInitializationMode(comp)
    check(status == FMI2_ERROR and "fmi2Reset" in log.last(), f"{name} bad call: a call after a failure -> {status}, {log.last()!r}")
    comp2 = lib.fmi2Instantiate(b"other", 1, b"{not-the-guid}", b"", ctypes.addressof(log.callbacks), 0, 0)
    check(comp2 is None and "GUID" in log.last(), f"{name} bad call: fmi2Instantiate with a wrong GUID -> null, {log.last()!r}")
    comp3 = lib.fmi2Instantiate(b"other", 7, md.guid.encode(), b"", ctypes.addressof(log.callbacks), 0, 0)
    check(comp3 is None and "fmuType 7" in log.last(), f"{name} bad call: fmi2Instantiate with fmuType 7 -> null")
    # FMPy's own wrapper sees the status as an exception, not a crash.
    try:
        fmu.getReal([999999])
        check(False, f"{name}: FMPy getReal of an unknown value reference raised nothing")
    except FMICallException as e:
        check(e.status == FMI2_ERROR, f"{name}: FMPy's getReal of an unknown value reference raises status {e.status}")
    fmu.freeInstance()


def main():
    cases = json.load(sys.stdin)
    for case in cases:
        problems = validate_fmu(case["fmu"])
        check(problems == [], f"{case['name']}: validate_fmu reports {problems}")
        md = read_model_description(case["fmu"])
        for fmi_type in ["ModelExchange", "CoSimulation"]:
            compare_trajectory(case, fmi_type, md)
        unzipdir = extract(case["fmu"])
        try:
            compare_jacobian(case, md, unzipdir)
            if case.get("bad_calls"):
                bad_calls(case, md, unzipdir)
        finally:
            shutil.rmtree(unzipdir, ignore_errors=True)
    print(f"{len(failures)} failed checks")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
