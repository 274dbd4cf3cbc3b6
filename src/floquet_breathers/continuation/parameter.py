"""The continuation parameter: ``wb`` at a fixed ratio, or a named lattice field.

* ``"wb"``: the breather frequency at fixed ``wb/Omega = m_b/m_m``, so ``Omega = wb m_m/m_b``
  and the common period ``T = 2 pi m_b / wb`` change with ``wb``
  (:meth:`BreatherProblem.with_` keeps ``Omega`` tied to ``wb``);
* a float field of :class:`~floquet_breathers.model.LatticeParams` (``kappa``, ``d2``,
  ``d0``, ``h``, ``phi``, ``omega0``, ``delta``) at fixed ``wb`` and ratio.

``N``, ``potential`` (not continuous) and ``Omega`` (set by ``wb`` and the ratio) cannot
be continued.
"""

from __future__ import annotations

import math

from floquet_breathers.continuation.options import ContinuationError
from floquet_breathers.model.params import ParameterError
from floquet_breathers.orbits import BreatherProblem, ProblemError

#: Lattice fields that can be continued.
LATTICE_FIELDS = ("kappa", "d0", "d2", "omega0", "h", "phi", "delta")
PARAMETERS = ("wb", *LATTICE_FIELDS)


def check_parameter(name: str) -> str:
    """``name`` if it can be continued, else :class:`ContinuationError` saying what can."""
    if name in PARAMETERS:
        return name
    if name == "Omega":
        raise ContinuationError(
            "Omega cannot be continued on its own: it is set by wb and the ratio "
            "(Omega = wb m_m / m_b); continue in wb, or change the ratio")
    if name in ("N", "potential"):
        raise ContinuationError(f"{name} is not a continuous parameter; continue in one of "
                                f"{', '.join(PARAMETERS)}")
    raise ContinuationError(f"unknown continuation parameter {name!r}; use one of "
                            f"{', '.join(PARAMETERS)}")


def parameter_value(problem: BreatherProblem, name: str) -> float:
    """Current value of the parameter ``name`` in ``problem``."""
    check_parameter(name)
    if name == "wb":
        return float(problem.wb)
    value = getattr(problem.params, name)
    if value is None:  # delta of the cantilever potential: derived, not a field
        raise ContinuationError(
            "delta is only a free field of the linear potential; for the cantilever potential "
            "continue in d2 (delta = d2 / d0^3)")
    return float(value)


def problem_at(problem: BreatherProblem, name: str, value: float) -> BreatherProblem:
    """``problem`` with the parameter ``name`` set to ``value`` (Omega follows wb).

    Raises :class:`ContinuationError` when the value is outside the field's range (the
    message of the model's check is kept).
    """
    check_parameter(name)
    if not math.isfinite(value):
        raise ContinuationError(f"{name} = {value!r} is not finite")
    try:
        return problem.with_(**{name: float(value)})
    except (ParameterError, ProblemError) as exc:
        raise ContinuationError(f"cannot set {name} = {value:.10g}: {exc}") from None


def validate_target(problem: BreatherProblem, name: str, stop: float) -> float:
    """Check that the end value is a valid value of the parameter (e.g. ``wb > 0``)."""
    try:
        stop = float(stop)
    except (TypeError, ValueError):
        raise ContinuationError(f"the end value of {name} must be a number, got {stop!r}"
                                ) from None
    problem_at(problem, name, stop)
    return stop


__all__ = ["LATTICE_FIELDS", "PARAMETERS", "check_parameter", "parameter_value", "problem_at",
           "validate_target"]
