"""The continuation parameter: ``wb`` at a fixed ratio, ``T_F`` / ``V_b``, or a lattice field.

Stationary breathers (:class:`~floquet_breathers.orbits.BreatherProblem`):

* ``"wb"``: the breather frequency at fixed ``wb/Omega = m_b/m_m``, so ``Omega = wb m_m/m_b``
  and the common period ``T = 2 pi m_b / wb`` change with ``wb``
  (:meth:`BreatherProblem.with_` keeps ``Omega`` tied to ``wb``);
* a float field of :class:`~floquet_breathers.model.LatticeParams` (``kappa``, ``d2``,
  ``d0``, ``h``, ``phi``, ``omega0``, ``delta``) at fixed ``wb`` and ratio.

Traveling breathers (:class:`~floquet_breathers.orbits.TravelingProblem`):

* ``"T_F"`` (fundamental time) or ``"V_b"`` (``T_F = s / V_b``) at fixed ``s, m_b, m_m``:
  ``omega_i = 2 pi m_b / T_F`` and, by Lemma 1, ``Omega = (h s + 2 pi m_m) / T_F`` follow;
* the lattice fields above except ``h``, which the ring fixes to ``2 pi j / N``.

Damped or driven stationary problems (docs/damped.rst, "Continuation and events") also
continue in

* ``"drive_frequency"`` (``omega_d``): every frequency of the problem scales with it, so
  the response period stays tied to the drive: ``wb`` follows at its ratio to ``omega_d``
  (additive drive alone) or at a fixed number of drive periods in ``T`` (with the
  parametric modulation on, ``Omega`` then follows ``wb``);
* ``"Omega"`` (modulated lattices): ``wb = Omega m_b / m_m`` follows (and ``omega_d`` with
  it when a drive acts);
* ``"drive_amplitude"`` (``A``) and ``"damping"`` (``gamma``, one value for every site;
  a problem given by a quality factor continues in ``gamma`` from ``omega_lin / Q``).

``wb`` of a driven problem moves ``omega_d`` with it for the same reason.  The aliases
``omega_d``, ``A`` and ``gamma`` name the three fields (:func:`canonical_parameter`).

``N``, ``potential`` (not continuous) and ``Omega`` of a Hamiltonian problem (set by
``wb`` and the ratio, or by Lemma 1) cannot be continued.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.continuation.options import ContinuationError
from floquet_breathers.model.params import ParameterError
from floquet_breathers.orbits import BreatherProblem, ProblemError, TravelingProblem

#: Lattice fields that can be continued.
LATTICE_FIELDS = ("kappa", "d0", "d2", "omega0", "h", "phi", "delta")
PARAMETERS = ("wb", *LATTICE_FIELDS)
#: Parameters of damped or driven stationary problems only.
DISSIPATIVE_FIELDS = ("drive_frequency", "drive_amplitude", "damping", "Omega")
DISSIPATIVE_PARAMETERS = ("wb", *DISSIPATIVE_FIELDS, *LATTICE_FIELDS)
#: Short names of the dissipative fields (the symbols of docs/damped.rst).
ALIASES = {"omega_d": "drive_frequency", "A": "drive_amplitude", "gamma": "damping"}
#: Parameters that set the time scale: the others follow them (module docstring).
TIME_SCALES = ("wb", "Omega", "drive_frequency")
#: Parameters of a traveling family (h is fixed by the ring).
TRAVELING_PARAMETERS = ("T_F", "V_b", *(f for f in LATTICE_FIELDS if f != "h"))

Problem = BreatherProblem | TravelingProblem


def is_dissipative(problem: Problem | None) -> bool:
    """A stationary problem of a damped or driven lattice."""
    return isinstance(problem, BreatherProblem) and not problem.params.is_hamiltonian


def parameters_of(problem: Problem | None) -> tuple[str, ...]:
    """The continuable parameters of ``problem``'s kind (breather ones for ``None``)."""
    if isinstance(problem, TravelingProblem):
        return TRAVELING_PARAMETERS
    return DISSIPATIVE_PARAMETERS if is_dissipative(problem) else PARAMETERS


def canonical_parameter(name: str) -> str:
    """The field an alias names (``omega_d`` -> ``drive_frequency``, ``A`` ->
    ``drive_amplitude``, ``gamma`` -> ``damping``); other names unchanged."""
    return ALIASES.get(name, name)


def check_parameter(name: str, problem: Problem | None = None) -> str:
    """``name`` if it can be continued, else :class:`ContinuationError` saying what can."""
    allowed = parameters_of(problem)
    name = canonical_parameter(name)
    if name in allowed:
        if name == "Omega" and not problem.params.is_modulated:  # type: ignore[union-attr]
            raise ContinuationError(
                "Omega cannot be continued: the lattice has no parametric modulation (d2 = 0 "
                "or delta = 0); continue in drive_frequency (omega_d) instead")
        if name == "damping" and np.ndim(problem.params.damping) != 0:  # type: ignore[union-attr]
            raise ContinuationError(
                "damping given per site cannot be continued as one gamma; give one damping "
                "value for every site")
        return name
    if isinstance(problem, TravelingProblem):
        if name in ("Omega", "omega_i", "wb"):
            raise ContinuationError(
                f"{name} of a traveling breather follows from T_F (omega_i = 2 pi m_b/T_F, "
                "Lemma 1: Omega = (h s + 2 pi m_m)/T_F); continue in T_F or V_b")
        if name == "h":
            raise ContinuationError(
                "h cannot be continued on the ring: it must stay 2 pi j/N for the shift "
                "symmetry; set another j in a new problem instead")
    if name in DISSIPATIVE_FIELDS:
        raise ContinuationError(
            f"{name} is a parameter of damped or driven lattices; give the problem a damping "
            "(gamma > 0) or a drive (A, omega_d) first, or continue in one of "
            f"{', '.join(allowed)}")
    if name == "Omega":
        raise ContinuationError(
            "Omega cannot be continued on its own: it is set by wb and the ratio "
            "(Omega = wb m_m / m_b); continue in wb, or change the ratio")
    if name in ("N", "potential"):
        raise ContinuationError(f"{name} is not a continuous parameter; continue in one of "
                                f"{', '.join(allowed)}")
    raise ContinuationError(f"unknown continuation parameter {name!r}; use one of "
                            f"{', '.join(allowed)}")


def parameter_value(problem: Problem, name: str) -> float:
    """Current value of the parameter ``name`` in ``problem``."""
    name = check_parameter(name, problem)
    if name == "wb":
        return float(problem.wb)
    if name in ("T_F", "V_b"):
        return float(getattr(problem, name))
    if name == "Omega":
        return float(problem.Omega)  # type: ignore[union-attr]
    if name == "damping":  # gamma, also of a problem given by its quality factor
        return float(problem.params.gamma[0])
    value = getattr(problem.params, name)
    if value is None:  # delta of the cantilever potential: derived, not a field
        raise ContinuationError(
            "delta is only a free field of the linear potential; for the cantilever potential "
            "continue in d2 (delta = d2 / d0^3)")
    return float(value)


def problem_at(problem: Problem, name: str, value: float) -> Problem:
    """``problem`` with the parameter ``name`` set to ``value`` (Omega follows wb, or T_F by
    Lemma 1).

    Raises :class:`ContinuationError` when the value is outside the field's range (the
    message of the model's check is kept).
    """
    name = check_parameter(name, problem)
    if not math.isfinite(value):
        raise ContinuationError(f"{name} = {value!r} is not finite")
    try:
        if is_dissipative(problem):
            return problem.with_(**_dissipative_changes(problem, name, float(value)))
        return problem.with_(**{name: float(value)})
    except (ParameterError, ProblemError, ValueError) as exc:
        raise ContinuationError(f"cannot set {name} = {value:.10g}: {exc}") from None


def _dissipative_changes(problem: BreatherProblem, name: str, value: float
                         ) -> dict[str, Any]:
    """The fields of a damped or driven problem that change with ``name = value`` (the
    time scales move together, module docstring)."""
    if name == "damping":
        return {"damping": value, "quality_factor": None}
    if name not in TIME_SCALES:
        return {name: value}
    if not value > 0:
        raise ContinuationError(f"{name} must be > 0, got {value:.10g}")
    if name == "drive_frequency":
        if not problem.params.is_driven:
            raise ContinuationError("drive_frequency cannot be continued without a drive: "
                                    "give drive_amplitude != 0")
        scale = value / problem.params.drive_frequency
    elif name == "Omega":
        scale = value / problem.Omega
    else:
        scale = value / problem.wb
    changes: dict[str, Any] = {"wb": problem.wb * scale}
    if problem.params.is_driven:
        changes["drive_frequency"] = problem.params.drive_frequency * scale
    return changes


def validate_target(problem: Problem, name: str, stop: float) -> float:
    """Check that the end value is a valid value of the parameter (e.g. ``wb > 0``)."""
    try:
        stop = float(stop)
    except (TypeError, ValueError):
        raise ContinuationError(f"the end value of {name} must be a number, got {stop!r}"
                                ) from None
    problem_at(problem, name, stop)
    return stop


__all__ = ["ALIASES", "DISSIPATIVE_FIELDS", "DISSIPATIVE_PARAMETERS", "LATTICE_FIELDS",
           "PARAMETERS", "TIME_SCALES", "TRAVELING_PARAMETERS", "Problem",
           "canonical_parameter", "check_parameter", "is_dissipative", "parameter_value",
           "parameters_of", "problem_at", "validate_target"]
