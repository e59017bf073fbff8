"""A linearization as a python-control state-space system with the model's state, input and
output names, when python-control is installed."""


def available():
    """Whether python-control can be imported."""
    try:
        import control  # noqa: F401
    except ImportError:
        return False
    return True


def state_space(lin):
    """``control.ss(A, B, C, D)`` of ``lin`` with its names (python-control must be installed)."""
    try:
        import control
    except ImportError as e:
        raise ImportError(
            "python-control is not installed: `pip install control` for Linearization.ss; "
            "the matrices are Linearization.A, .B, .C, .D"
        ) from e
    return control.ss(
        lin.A,
        lin.B,
        lin.C,
        lin.D,
        states=list(lin.state_names),
        inputs=list(lin.input_names),
        outputs=list(lin.output_names),
        name=lin.model,
    )
