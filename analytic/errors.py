"""Errors raised by leafgrip: bad input names its parameter and bound; solver failures carry a residual."""

from __future__ import annotations


class ParameterError(ValueError):
    """An input outside its valid range.

    ``parameter`` names the offending input, ``value`` is what was given and ``bound`` says which
    bound it broke, e.g. ``"> 0"`` or ``"distance between supports < finger length 1"``.
    """

    def __init__(self, parameter: str, value, bound: str, detail: str = ""):
        self.parameter = parameter
        self.value = value
        self.bound = bound
        message = f"{parameter} = {show(value)} is invalid: must be {bound}"
        if detail:
            message += f" ({detail})"
        super().__init__(message)


def show(value) -> str:
    """``value`` as a user reads it: numpy scalars and arrays as plain Python numbers and lists
    (``nan``, not ``np.float64(nan)``), strings quoted, everything else by its repr."""
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        return repr(value)
    if isinstance(value, np.ndarray):
        return repr(value.tolist()) if value.size <= 8 else f"array of shape {value.shape}"
    if isinstance(value, np.generic):
        return repr(value.item())
    if isinstance(value, (tuple, list)):
        inner = ", ".join(show(v) for v in value)
        return f"({inner}{',' if len(value) == 1 else ''})" if isinstance(value, tuple) else f"[{inner}]"
    return repr(value)


class EnvironmentProblem(RuntimeError):
    """What was asked is fine, but this machine cannot do it: an output folder that cannot be
    written, no offscreen renderer, a report folder another run is writing. ``what`` names the
    thing (a path, a renderer), ``advice`` what to do about it."""

    def __init__(self, what: str, problem: str, advice: str = ""):
        self.what = what
        self.problem = problem
        self.advice = advice
        super().__init__(f"{what}: {problem}" + (f" ({advice})" if advice else ""))


class ConvergenceError(RuntimeError):
    """A solve that did not converge; ``residual`` is the largest residual it reached."""

    def __init__(self, message: str, residual: float):
        self.residual = float(residual)
        self.message = message
        super().__init__(f"{message} (residual {self.residual:.3e})")


class BranchError(ConvergenceError):
    """The solver converged to an equilibrium on the other buckling branch than the one asked for."""


def require_finite(name: str, value) -> float:
    """``value`` as a float, or a ParameterError when it is not a finite real number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a real number") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise ParameterError(name, value, "finite")
    return v


def require_positive(name: str, value) -> float:
    v = require_finite(name, value)
    if v <= 0.0:
        raise ParameterError(name, value, "> 0")
    return v
