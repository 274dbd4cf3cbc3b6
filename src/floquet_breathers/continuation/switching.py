"""Branch switching: the families born at a period-doubling or a symmetry-breaking event.

At a located event the orbit ``x*`` (parameter ``s*``) has a multiplier at -1 (period
doubling) or +1 with an eigenvector ``v`` that breaks a symmetry of the orbit (odd about
the breather centre).  In both cases the new family meets the old one in a pitchfork of
a suitable problem, with tangent ``(v, 0)`` there:

* **period doubling** - the problem of period ``2T`` (the same ratio ``wb/Omega`` with
  ``periods = 2``, :meth:`FrequencyRatio.doubled`, so ``Omega`` is unchanged; on a damped
  driven lattice the drive fits twice as many periods into ``2T``): the
  ``T``-periodic orbit is a solution of it, and the ``2T``-periodic one bifurcates along
  the eigenvector of ``M`` for ``lambda = -1`` (``v(T) = -v(0)``, so ``x* + e v`` is not
  ``T``-periodic); the two are exchanged by the time shift ``t -> t + T``;
* **symmetry breaking** - the same problem; the asymmetric family bifurcates along the
  odd eigenvector of ``lambda = +1``; the two are exchanged by the reflection.

The first point of the new family is the bordered Newton solution on the plane
``<d, z - z* - e d>_W = 0`` from ``z* + e d``, ``d = (v, 0)`` less its component along
the old family's tangent (a damped orbit has no symmetry that makes them orthogonal;
``e`` set by ``amplitude``, the root-mean-square size of ``e v`` relative to ``x*``, grown
when the first step is refused); it is then followed by
pseudo-arclength continuation like any family, away from the event.  The reduced
symmetric form is kept when ``v`` respects the family's reversor (in phase: ``v_p = 0``;
in quadrature: ``v_u = 0``), else the full form is used.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any

import numpy as np

from floquet_breathers.continuation.bordered import (
    PathSystem,
    initial_tangent,
    solve_on_plane,
    tangent,
)
from floquet_breathers.continuation.branch import Branch, BranchEnd
from floquet_breathers.continuation.event_record import BranchEvent
from floquet_breathers.continuation.family import family_of
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.parameter import problem_at, validate_target
from floquet_breathers.orbits import BreatherProblem

#: Event types a branch can be switched at.
SWITCHABLE = ("period-doubling", "real")


def _real_vector(vec: np.ndarray) -> np.ndarray:
    """The real direction of an eigenvector of a real eigenvalue (phase removed)."""
    v = np.asarray(vec, complex).reshape(-1)
    k = int(np.argmax(np.abs(v)))
    v = v * np.exp(-1j * np.angle(v[k]))
    out = np.real(v)
    return out / max(float(np.linalg.norm(out)), 1e-300)


def switch_problem(branch: Branch, event: BranchEvent) -> BreatherProblem:
    """The problem of the new family at the event (doubled period for period doubling)."""
    problem = problem_at(branch.problem, branch.parameter, event.value)
    if not isinstance(problem, BreatherProblem):
        raise ContinuationError("branch switching is for stationary breathers")
    if event.type == "period-doubling":
        return problem.with_(ratio=problem.ratio.doubled())
    return problem


def _form(problem: BreatherProblem, branch: Branch, vector: np.ndarray, requested: str) -> str:
    n = problem.params.N
    if requested in ("reduced", "full"):
        return requested
    if branch.form != "reduced":
        return "full"
    u_part, p_part = np.linalg.norm(vector[:n]), np.linalg.norm(vector[n:])
    keeps = p_part <= 1e-6 * u_part if problem.family == "in" else u_part <= 1e-6 * p_part
    return "reduced" if keeps else "full"


def _off_branch(branch: Branch, event: BranchEvent, system: PathSystem, z_star: np.ndarray,
                d: np.ndarray, chosen: str, options: ContinuationOptions) -> np.ndarray:
    """The seed direction ``(v, 0)`` without its component along the old family's tangent
    (in the weighted norm), so that the seed's plane crosses the old family only
    ``O(sqrt(e))`` away and Newton from ``z* + e d`` finds the new one.  A symmetric orbit's
    ``v`` is already orthogonal to it; a damped driven orbit's is not (no symmetry relates
    ``v`` and the old tangent, the drive fixes the phase)."""
    if chosen != branch.form:
        return d
    old = PathSystem.create(branch.problem, branch.parameter, branch.form, event.value,
                            options)
    t_old = tangent(old, z_star, initial_tangent(z_star.size, 1.0))
    w = system.weights(d.size)
    out = d - float(np.sum(w * d * t_old)) * t_old
    return out / max(system.norm(out), 1e-300) * system.norm(d)


#: Growth of the seed's offset when the new family's first step is refused.
RETRY_GROWTH = 10.0
#: Seed offsets tried before the new family counts as not found.
RETRIES = 3


def switch_branch(branch: Branch, event: BranchEvent | int, stop: float,
                  options: ContinuationOptions | None = None, amplitude: float = 2e-3,
                  form: str = "auto", path: Any = None, progress: Any = None) -> Branch:
    """Start and continue the family born at ``event`` of ``branch`` (module docstring).

    A first point so near the event that its critical multiplier is still on the circle
    can have its class change at the next step with no event to bracket (the step is
    refused down to the smallest step, code ``"coding"``); the seed's offset then grows by
    :data:`RETRY_GROWTH`, up to :data:`RETRIES` offsets (a small damped orbit needs it).

    Parameters
    ----------
    branch : Branch
        A branch with located events (stationary breathers).
    event : BranchEvent or int
        The event (or its index in ``branch.events``): ``period-doubling`` or a ``real``
        event (symmetry breaking: its eigenvector odd about the centre).
    stop : float
        End value of the new family's parameter (on the side where it exists).
    options : ContinuationOptions, optional
        Default: the branch's, with ``predictor="arclength"``.
    amplitude : float
        Size of the seed's offset ``e v``, relative to ``max |x*|``.
    form : {"auto", "reduced", "full"}
        Shooting form of the new family (auto: module docstring).
    path, progress
        As for :func:`.engine.continue_in_parameter`.

    Returns
    -------
    Branch
        The new family from its first point (next to the event) towards ``stop``; an empty
        branch with a ``failed`` end when no orbit off the old one is found.
    """
    new = _switch_once(branch, event, stop, options, amplitude, form, path, progress)
    for _ in range(RETRIES - 1):
        if len(new) > 1 or not new.ends or new.ends[-1].code != "coding":
            break
        amplitude *= RETRY_GROWTH
        new = _switch_once(branch, event, stop, options, amplitude, form, path, progress)
    return new


def _switch_once(branch: Branch, event: BranchEvent | int, stop: float,
                 options: ContinuationOptions | None, amplitude: float, form: str,
                 path: Any, progress: Any) -> Branch:
    """:func:`switch_branch` with one seed offset."""
    from floquet_breathers.continuation.engine import _advance, _finish, _saver

    at_event = branch.event(event)
    if at_event.type not in SWITCHABLE:
        raise ContinuationError(f"cannot switch branches at a {at_event.type!r} event; use a "
                                "period-doubling or a (symmetry-breaking) real event")
    if family_of(branch.problem).kind != "Breather":
        raise ContinuationError("branch switching is for stationary breathers")
    if not np.asarray(at_event.eigenvectors).size:
        raise ContinuationError("the event has no eigenvector to start the new family from")
    options = (options or branch.options).with_(predictor="arclength") if (
        options is None or options.predictor != "arclength") else options
    problem = switch_problem(branch, at_event)
    stop = validate_target(problem, branch.parameter, stop)
    vector = _real_vector(at_event.eigenvectors[:, 0])
    chosen = _form(problem, branch, vector, form)
    symmetry = problem.family if chosen == "reduced" else None
    family = family_of(problem)
    system = PathSystem.create(problem, branch.parameter, chosen, at_event.value, options)
    x_star = family.unknowns(problem, at_event.u0, at_event.p0, chosen)
    n = problem.params.N
    v_x = family.unknowns(problem, vector[:n], vector[n:], chosen)
    v_x /= max(float(np.linalg.norm(v_x)), 1e-300)
    z_star = np.concatenate([x_star, [at_event.value]])
    d = _off_branch(branch, at_event, system, z_star, np.concatenate([v_x, [0.0]]), chosen,
                    options)
    scale = amplitude * max(float(np.max(np.abs(x_star))), 1e-12) * math.sqrt(x_star.size)
    start = time.perf_counter()
    empty = Branch(problem, branch.parameter, (), chosen, symmetry, options, at_event.value)
    first = None
    reason = ""
    for e in (scale, -scale, 0.5 * scale, -0.5 * scale):
        guess = z_star + e * d
        result = solve_on_plane(system, guess, d, guess, options)
        if not result.converged:
            reason = result.reason
            continue
        z1 = result.x
        off = float(np.max(np.abs(z1[:-1] - x_star)))
        if off < 0.1 * abs(e) * float(np.max(np.abs(v_x))):
            reason = "Newton went back to the old family"
            continue
        first = (z1, e)
        break
    if first is None:
        empty = empty.with_target(stop).with_end(BranchEnd(
            empty.side_of(stop), "failed", f"no new family next to the {at_event.type} event at "
            f"{branch.parameter} = {at_event.value:.10g}: {reason}", at_event.value))
        return _finish(empty, path)
    z1, e = first
    value = float(z1[-1])
    at = problem_at(problem, branch.parameter, value)
    u0, p0 = system.state(z1[:-1], value)
    corrected = family.correct(at, (u0, p0), chosen, options, None)
    if not corrected.result.status.converged:
        raise ContinuationError(f"the new family's first point did not converge: "
                                f"{corrected.result.status.reason}")
    point = family.point(at, value, corrected, 0.0, symmetry, options, start)
    z_p = np.concatenate([family.unknowns(at, corrected.result.u0, corrected.result.p0,
                                          chosen), [value]])
    grid = PathSystem.create(problem, branch.parameter, chosen, value, options,
                             n_steps=corrected.result.n_steps)
    away = tangent(grid, z_p, math.copysign(1.0, e) * d)
    new = Branch(at, branch.parameter, (), chosen, symmetry, options, value)
    if (value - at_event.value) * (stop - at_event.value) < 0:
        # the pitchfork's new family lies on the other side of the event
        new = new.with_points([replace(point, arclength=0.0)]).with_target(stop).with_end(
            BranchEnd(new.side_of(stop), "failed", f"the new family lies on the other side "
                      f"of the event ({branch.parameter} = {value:.10g} next to the event at "
                      f"{at_event.value:.10g}); give an end value on that side", value))
        return _finish(new, path)
    direction = 1.0 if new.side_of(stop) == "up" else -1.0
    point = replace(point, arclength=0.0, tangent=direction * away)
    new = new.with_points([point])
    save = _saver(path)
    if save is not None:
        save(new.with_target(stop))
    new = _advance(new, stop, save, progress)
    return _finish(new, path)


__all__ = ["RETRIES", "RETRY_GROWTH", "SWITCHABLE", "switch_branch", "switch_problem"]
