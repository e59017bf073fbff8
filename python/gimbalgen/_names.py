"""Values by name or as arrays: a dict ``{name: value}`` over defaults, or an array in the
model's order, made a contiguous ``float64`` array; an unknown name is an error that lists the
known ones and suggests the closest."""

import difflib

import numpy as np

from ._gimbalgen import ParameterError


def unknown(name, names, what, model):
    close = difflib.get_close_matches(name, names, n=1)
    hint = f"; did you mean `{close[0]}`?" if close else ""
    known = ", ".join(names) if names else "none"
    return f"model `{model}` has no {what} `{name}`{hint} (its {what}s: {known})"


def vector(values, names, defaults, what, model, error=ValueError):
    """``values`` (None, a dict by name, or an array) as a float64 array of len(names)."""
    if values is None:
        return np.array(defaults, dtype=np.float64)
    if isinstance(values, dict):
        out = np.array(defaults, dtype=np.float64)
        for name, value in values.items():
            try:
                out[names.index(name)] = value
            except ValueError:
                raise error(unknown(name, names, what, model)) from None
        return out
    out = np.ascontiguousarray(values, dtype=np.float64)
    if out.ndim != 1 or out.shape[0] != len(names):
        raise ValueError(
            f"{what}s: an array of shape {out.shape} for model `{model}`, which has "
            f"{len(names)} {what}s ({', '.join(names)}); give {len(names)} values or a dict by name"
        )
    return out


def params(values, core):
    """A parameter dict or array as the full parameter vector (None stays None)."""
    if values is None:
        return None
    if isinstance(values, dict):
        formulas = dict(core.formula_params)
        for name in values:
            if name in formulas:
                raise ParameterError(
                    f"parameter `{name}` is the formula `{formulas[name]}` in the spec; set "
                    "the parameters it uses instead, or edit the spec"
                )
    return vector(
        values, core.param_names, core.param_defaults, "parameter", core.name, ParameterError
    )
