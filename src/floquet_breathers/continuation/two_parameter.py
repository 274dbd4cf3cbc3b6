"""Two-parameter continuation of an event: its curve in a second parameter.

An event of a branch in ``s`` (fold, +1, -1, Krein collision, ...) at ``(s*, x*)`` moves
when a second parameter ``q`` changes: :func:`continue_event` follows ``s*(q)`` by
natural steps in ``q`` with a secant predictor of ``(x*, s*)``, and at every ``q`` solves
the defining system - the orbit equations plus the event's test function equal to zero -
by the one-parameter location of :mod:`.events` on a short piece of the ``q`` family
around the prediction:

* the orbit nearest the prediction ``z_pred`` on the plane ``s = s_pred`` (a fold: on the
  plane along the fold's null vector ``(v, 0)``, which crosses the branch also when
  ``s_pred`` is past the fold);
* five points from arclength ``-d`` to ``+d`` along its tangent (bordered Newton), with
  their spectra; the event of the same type located between neighbours (secant /
  bisection on the test function), ``d`` widened four-fold until it is bracketed;
* step control in ``q``: halved when the event is not found, grown after easy steps.

The points of the curve are events located to ``event_tol`` in ``s`` at exact ``q``
values, so a one-parameter continuation at one of these ``q`` locates the same ``s*``.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.continuation.bordered import (
    PathSystem,
    initial_tangent,
    solve_on_plane,
    tangent,
)
from floquet_breathers.continuation.branch import Branch
from floquet_breathers.continuation.event_record import BranchEvent
from floquet_breathers.continuation.events import locate_between
from floquet_breathers.continuation.family import (
    family_of,
    problem_attrs,
    problem_from_attrs,
)
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.parameter import (
    Problem,
    check_parameter,
    parameter_value,
    problem_at,
    validate_target,
)
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams

KIND = "EventCurve"
#: Event types that can be continued in a second parameter.
CONTINUABLE = ("fold", "real", "period-doubling", "krein-collision", "restabilization",
               "neimark-sacker")
#: Widenings of the bracket before a step in q counts as failed.
WIDENINGS = 5
#: Orbits along the bracket (the event is located between neighbouring ones, so a wide
#: bracket holding two events of the same kind still finds them).
SAMPLES = 5


@dataclass(frozen=True, eq=False, repr=False)
class EventCurve(Displayed):
    """An event followed in a second parameter.

    Attributes
    ----------
    type : str
        The event's type (:data:`CONTINUABLE`).
    parameter, second : str
        The branch's parameter ``s`` and the second one ``q``.
    problem : BreatherProblem or TravelingProblem
        The problem at the first point.
    form : str
    symmetry : str or None
    second_values, values, amplitudes : (k,) arrays
        ``q``, the event's ``s*(q)`` and the orbit's centre amplitude, in the order of the
        run (``q`` monotonic).
    u0, p0 : (k, N) arrays
        The orbits at the events.
    multipliers : (k, 2) complex
        The multipliers involved (NaN-padded).
    end : dict
        ``{"code", "reason", "value"}``: why the curve stopped.
    options : ContinuationOptions
    """

    type: str
    parameter: str
    second: str
    problem: Problem
    form: str
    symmetry: str | None
    second_values: np.ndarray
    values: np.ndarray
    amplitudes: np.ndarray
    u0: np.ndarray
    p0: np.ndarray
    multipliers: np.ndarray
    end: dict[str, Any] = field(default_factory=dict)
    options: ContinuationOptions = field(default_factory=ContinuationOptions)

    def __len__(self) -> int:
        return int(self.values.size)

    def to_dict(self, states: bool = False) -> dict[str, Any]:
        out: dict[str, Any] = {
            "kind": KIND, "type": self.type, "parameter": self.parameter,
            "second": self.second, "points": len(self),
            "second_values": self.second_values.tolist(), "values": self.values.tolist(),
            "amplitudes": self.amplitudes.tolist(), "end": dict(self.end),
            "problem": family_of(self.problem).to_dict(self.problem),
            "params": self.problem.params.to_dict()}
        if states:
            out["u0"] = self.u0.tolist()
            out["p0"] = self.p0.tolist()
        return out

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        q, s = self.second_values, self.values
        span = (f"{number(q[0])}..{number(q[-1])}" if len(self) else "empty")
        fields: list[tuple[str, Any]] = [
            ("", self.type), ("parameter", self.parameter), (self.second, span),
            ("points", len(self)), ("status", repr(self.end.get("code", "")))]
        rows: list[tuple[str, Any]] = [("stopped", self.end.get("reason", ""))]
        if len(self):
            rows.insert(0, (self.parameter, f"{number(s[0], 10)} .. {number(s[-1], 10)}"))
        return fields, rows

    def summary(self) -> str:
        """One line per point of the curve and why it stopped."""
        if not len(self):
            return f"{self.type} curve in ({self.second}, {self.parameter}): empty ({self.end})"
        lines = [f"{self.type} curve in ({self.second}, {self.parameter}): {len(self)} points, "
                 f"{self.second} from {self.second_values[0]:.6g} to "
                 f"{self.second_values[-1]:.6g}"]
        for q, s, a in zip(self.second_values, self.values, self.amplitudes, strict=True):
            lines.append(f"  {self.second} = {q:.8g}: {self.parameter} = {s:.10g} "
                         f"(amplitude {a:.4g})")
        lines.append(f"  stopped ({self.end.get('code', '')}): {self.end.get('reason', '')}")
        return "\n".join(lines)

    def save(self, path: str | os.PathLike[str]) -> Path:
        attrs = problem_attrs(self.problem)
        attrs.update({"type": self.type,
                      "parameter": self.parameter, "second": self.second, "form": self.form,
                      "symmetry": self.symmetry or "", "end_json": json.dumps(self.end),
                      "options_json": json.dumps(self.options.to_dict())})
        arrays = {"second_values": self.second_values, "values": self.values,
                  "amplitudes": self.amplitudes, "u0": self.u0, "p0": self.p0,
                  "multipliers": self.multipliers}
        return write_result(path, KIND, arrays=arrays, parameters=self.problem.params.to_dict(),
                            extra_attrs=attrs)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> EventCurve:
        arrays, parameters, attrs = read_result(path, KIND)
        problem = problem_from_attrs(LatticeParams.from_dict(parameters), attrs)
        return cls(str(attrs["type"]), str(attrs["parameter"]), str(attrs["second"]),
                   problem, str(attrs["form"]),
                   str(attrs["symmetry"]) or None,
                   np.asarray(arrays["second_values"]), np.asarray(arrays["values"]),
                   np.asarray(arrays["amplitudes"]), np.asarray(arrays["u0"]),
                   np.asarray(arrays["p0"]), np.asarray(arrays["multipliers"]),
                   json.loads(str(attrs["end_json"])),
                   ContinuationOptions.from_dict(json.loads(str(attrs["options_json"]))))


def _point(base: Problem, branch: Branch, z: np.ndarray, t: np.ndarray, position: float,
           options: ContinuationOptions) -> Any:
    """A branch point (with spectrum and tangent) of the orbit ``z`` of ``base``."""
    family = family_of(base)
    value = float(z[-1])
    problem = problem_at(base, branch.parameter, value)
    system = PathSystem.create(base, branch.parameter, branch.form, value, options)
    u0, p0 = system.state(z[:-1], value)
    corrected = family.correct(problem, (u0, p0), branch.form, options, None)
    if not corrected.result.status.converged:
        return None
    point = family.point(problem, value, corrected, 0.0, branch.symmetry, options,
                         time.perf_counter())
    grid = PathSystem.create(base, branch.parameter, branch.form, value, options,
                             n_steps=corrected.result.n_steps)
    z_p = np.concatenate([grid.unknowns(corrected.result.u0, corrected.result.p0), [value]])
    return replace(point, arclength=position, tangent=tangent(grid, z_p, t))


def locate_near(branch: Branch, base: Problem, kind: str, z_pred: np.ndarray,
                null: np.ndarray | None, width: float, options: ContinuationOptions
                ) -> BranchEvent | None:
    """The event ``kind`` of the family of ``base`` nearest the prediction ``z_pred``
    (module docstring); ``null``: the fold's null vector in the unknowns."""
    system = PathSystem.create(base, branch.parameter, branch.form, float(z_pred[-1]), options)
    if kind == "fold" and null is not None:
        direction = np.concatenate([null, [0.0]])
    else:
        direction = initial_tangent(z_pred.size, 1.0)
    result = solve_on_plane(system, z_pred, direction, z_pred, options)
    if not result.converged:
        return None
    z0 = result.x
    t0 = tangent(system, z0, initial_tangent(z0.size, 1.0) if kind != "fold"
                 else np.concatenate([null, [0.0]]))
    d = width
    probe_branch = Branch(base, branch.parameter, (), branch.form, branch.symmetry, options,
                          float(z0[-1]))
    for _ in range(WIDENINGS):
        points = []
        for position in np.linspace(-d, d, SAMPLES):
            guess = z0 + position * t0
            solved = solve_on_plane(system, guess, t0, guess, options)
            point = _point(base, branch, solved.x, t0, float(position), options) if (
                solved.converged) else None
            points.append(point)
        found = []
        for a, b in zip(points[:-1], points[1:], strict=True):
            if a is None or b is None:
                continue
            found += [e for e in locate_between(probe_branch, a, b, options)
                      if e.type == kind or {e.type, kind} == {"krein-collision",
                                                              "restabilization"}]
        if found:
            return min(found, key=lambda e: abs(e.value - float(z_pred[-1])))
        d *= 4.0
    return None


def continue_event(branch: Branch, event: BranchEvent | int, second: str,
                   stop: float | None = None, step: float | None = None,
                   values: list[float] | tuple[float, ...] | None = None,
                   options: ContinuationOptions | None = None,
                   width: float | None = None) -> EventCurve:
    """Follow ``event`` of ``branch`` in the parameter ``second`` (module docstring).

    Parameters
    ----------
    branch : Branch
        The branch the event was located on.
    event : BranchEvent or int
        The event (or its index in ``branch.events``).
    second : str
        The second parameter (a lattice field such as ``d2`` or ``kappa``; ``wb`` when the
        branch is in a lattice field; for a damped driven branch also ``drive_amplitude``
        (``A``), ``damping`` (``gamma``) or ``drive_frequency``, e.g. the fold curve of a
        bistable range in ``(omega_d, A)``).
    stop, step : float
        End value of ``second`` and the first step (its size); or
    values : sequence of float
        The exact values of ``second`` to visit, in order (monotonic).
    options : ContinuationOptions, optional
        Orbit and event options (default the branch's, with events on).
    width : float, optional
        First half-width of the bracket in arclength (default a quarter of the branch's
        step).
    """
    at_event = branch.event(event)
    if at_event.type not in CONTINUABLE:
        raise ContinuationError(f"cannot continue a {at_event.type!r} event in a second "
                                f"parameter; continuable: {', '.join(CONTINUABLE)}")
    second = check_parameter(second, branch.problem)  # an alias (A, gamma) named
    if second == branch.parameter:
        raise ContinuationError(f"the second parameter must differ from the branch's "
                                f"({branch.parameter})")
    options = (options or branch.options).with_(events=True)
    base = problem_at(branch.problem, branch.parameter, at_event.value)
    q0 = parameter_value(base, second)
    if values is not None:
        schedule = [float(v) for v in values]
        for v in schedule:
            validate_target(base, second, v)
        if len(schedule) > 1 and not (np.all(np.diff(schedule) > 0)
                                      or np.all(np.diff(schedule) < 0)):
            raise ContinuationError("values of the second parameter must be monotonic")
    else:
        if stop is None or step is None:
            raise ContinuationError("give stop and step, or the values of the second parameter")
        stop = validate_target(base, second, stop)
        schedule = []
    target = float(stop) if stop is not None else math.nan  # (only read without values)
    width = width if width is not None else 0.25 * branch.options.step
    family = family_of(base)
    system = PathSystem.create(base, branch.parameter, branch.form, at_event.value, options)
    x_star = family.unknowns(base, at_event.u0, at_event.p0, branch.form)
    null = None
    if at_event.type == "fold" and np.asarray(at_event.eigenvectors).size:
        vec = np.real(np.asarray(at_event.eigenvectors)[:, 0])
        n = base.params.N
        null = family.unknowns(base, vec[:n], vec[n:], branch.form)
    curve: list[tuple[float, BranchEvent]] = [(q0, at_event)]
    z_prev2: tuple[float, np.ndarray] | None = None
    z_prev = (q0, np.concatenate([x_star, [at_event.value]]))
    end = {"code": "end", "reason": "", "value": q0}
    h = abs(step) if step is not None else 0.0
    min_h = h / 64.0
    index = 0
    while True:
        q_last = curve[-1][0]
        if values is not None:
            if index >= len(schedule):
                end = {"code": "end", "reason": f"visited every given {second}", "value": q_last}
                break
            q = schedule[index]
        else:
            remaining = (target - q_last) * (1 if target >= q0 else -1)
            if remaining <= 1e-12 * max(1.0, abs(target)):
                end = {"code": "end", "reason": f"reached {second} = {target:.8g}",
                       "value": q_last}
                break
            q = q_last + math.copysign(min(h, remaining), target - q0)
        if z_prev2 is None or z_prev[0] == z_prev2[0]:  # (values may start at q0 itself)
            z_pred = z_prev[1].copy()
        else:
            frac = (q - z_prev[0]) / (z_prev[0] - z_prev2[0])
            z_pred = z_prev[1] + frac * (z_prev[1] - z_prev2[1])
        base_q = problem_at(base, second, q)
        found = locate_near(branch, base_q, at_event.type, z_pred, null, width, options)
        if found is None:
            if values is None and 0.5 * h >= min_h:
                h *= 0.5
                continue
            end = {"code": "failed", "reason": f"the {at_event.type} was not found at {second} = "
                                               f"{q:.8g} near {branch.parameter} = "
                                               f"{z_pred[-1]:.8g}", "value": q_last}
            break
        curve.append((q, found))
        z_prev2 = z_prev
        z_prev = (q, np.concatenate([family.unknowns(base_q, found.u0, found.p0, branch.form),
                                     [found.value]]))
        if at_event.type == "fold" and np.asarray(found.eigenvectors).size:
            vec = np.real(np.asarray(found.eigenvectors)[:, 0])
            null = family.unknowns(base_q, vec[:base.params.N], vec[base.params.N:],
                                   branch.form)
        index += 1
    n = base.params.N
    lam = np.full((len(curve), 2), np.nan, complex)
    for i, (_, e) in enumerate(curve):
        m = np.asarray(e.multipliers, complex)[:2]
        lam[i, :m.size] = m
    del system
    return EventCurve(at_event.type, branch.parameter, second, base, branch.form, branch.symmetry,
                      np.array([c[0] for c in curve]), np.array([c[1].value for c in curve]),
                      np.array([c[1].amplitude for c in curve]),
                      np.array([c[1].u0 for c in curve]).reshape(-1, n),
                      np.array([c[1].p0 for c in curve]).reshape(-1, n), lam, end, options)


__all__ = ["CONTINUABLE", "KIND", "EventCurve", "continue_event", "locate_near"]
