"""The reference numbers of cli/tests/analyze_python_control.rs, from python-control and numpy.

Reads a JSON case on stdin: A, B, C, D (rows), the channel (input index, output row `c`, `d`),
frequencies and the crossovers gimbalgen found; prints JSON: poles, the channel's zeros, all
its stability margins (returnall), its frequency response at both sets of frequencies, and
its step and impulse responses at the times `t`. No gimbalgen code is involved.
"""

import json
import sys

import control
import numpy as np

case = json.load(sys.stdin)
A = np.array(case["A"], dtype=float)
b = np.array(case["b"], dtype=float).reshape(-1, 1)
c = np.array(case["c"], dtype=float).reshape(1, -1)
d = np.array([[case["d"]]], dtype=float)
sys_full = control.ss(A, np.array(case["B"], dtype=float), np.array(case["C"], dtype=float),
                      np.array(case["D"], dtype=float))
siso = control.ss(A, b, c, d)

poles = control.poles(sys_full)
zeros = control.zeros(siso)
# The QZ of the Rosenbrock pencil returns its infinite eigenvalues as inf, or, after rounding,
# as huge finite numbers: keep those below 1e8 times the norm of A.
zeros = [z for z in zeros if np.isfinite(z) and abs(z) < 1e8 * np.linalg.norm(A)]
gm, pm, sm, wpc, wgc, wms = control.stability_margins(siso, returnall=True)
omega = np.array(case["omega"], dtype=float)
resp = control.frequency_response(siso, omega)
h = np.asarray(resp.complex).reshape(-1)
check = np.atleast_1d(np.asarray(
    control.frequency_response(siso, np.array(case["check_omega"], dtype=float)).complex
).reshape(-1)) if case["check_omega"] else []

def response_at(w):
    """python-control's own L(jw) at its crossings (to tell a crossing from an artefact)."""
    w = np.atleast_1d(np.asarray(w, dtype=float))
    w = np.where(w > 0, w, 1.0)  # the w = 0 entries are dropped by the test anyway
    return np.atleast_1d(np.asarray(control.frequency_response(siso, w).complex).reshape(-1))


t = np.array(case["t"], dtype=float)
step = control.step_response(siso, T=t).outputs.reshape(-1)
impulse = control.impulse_response(siso, T=t).outputs.reshape(-1)

pairs = lambda v: [[float(np.real(x)), float(np.imag(x))] for x in v]
json.dump({
    "poles": pairs(poles),
    "zeros": pairs(zeros),
    "gain_margins": [[float(w), float(g)] for w, g in zip(np.atleast_1d(wpc), np.atleast_1d(gm))],
    "phase_margins": [[float(w), float(p)] for w, p in zip(np.atleast_1d(wgc), np.atleast_1d(pm))],
    "response": pairs(h),
    "check_response": pairs(check),
    "gain_margins_response": pairs(response_at(wpc)),
    "phase_margins_response": pairs(response_at(wgc)),
    "step": [float(v) for v in step],
    "impulse": [float(v) for v in impulse],
    "versions": {"control": control.__version__, "numpy": np.__version__},
}, sys.stdout)
