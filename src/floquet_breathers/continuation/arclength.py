"""Pseudo-arclength steps of the continuation engine (``predictor="arclength"``).

From an accepted point ``z_k = (x_k, s_k)`` with unit tangent ``t_k`` (:mod:`.bordered`:
weighted norm ``ds^2 + (w^2/n) ||dx||^2``, bordered tangent):

* **predictor** ``z^(0) = z_k + h t_k``;
* **corrector**: bordered Newton on ``R(x, s) = 0``, ``<t_k, z - z^(0)>_W = 0`` (the
  plane through the prediction perpendicular to the tangent) with the exact tangent-map
  Jacobian ``R_x``, on the time grid of the predicted parameter value; the converged
  orbit is then polished by the family's own corrector at its parameter value (usually
  no update), so every stored point is an ordinary solution of the fixed-parameter
  problem on its own grid and passes the family's acceptance checks (coding, jump,
  background);
* **acceptance** also requires the new tangent to turn by less than ``max_turn`` from
  the last (a sharper turn means the corrector left the family);
* **step control** as for natural steps: halve on refusal, grow by ``grow`` after an
  easy corrector, end at ``min_step``;
* **window**: the run ends when the parameter leaves ``[lower, upper]`` (the requested
  end values, or the start and the end for one direction); the last point is put on the
  edge exactly.  After a fold the branch may come back to the start's side: it ends there
  ("returned").

Points carry their arclength position and oriented tangent, so folds are located
(:mod:`.events`, the tangent's parameter component) and a saved branch resumes.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from floquet_breathers.continuation.bordered import (
    PathSystem,
    initial_tangent,
    point_z,
    solve_on_plane,
    tangent,
)
from floquet_breathers.continuation.branch import Branch, BranchEnd, BranchPoint
from floquet_breathers.continuation.events import terminal_reason
from floquet_breathers.continuation.family import family_of
from floquet_breathers.continuation.options import ContinuationError
from floquet_breathers.continuation.parameter import problem_at


def _oriented(point: BranchPoint, direction: float) -> np.ndarray:
    return direction * np.asarray(point.tangent, float)


def _start_tangent(branch: Branch, anchor: BranchPoint, previous: BranchPoint | None,
                   system: PathSystem, direction: float, stop: float) -> np.ndarray:
    """The tangent at the anchor, pointing away from the branch (or towards ``stop``)."""
    z = point_z(system, anchor)
    if anchor.tangent.size == z.size:
        guess = _oriented(anchor, direction)
    elif previous is not None:
        guess = z - point_z(system, previous)
    else:
        guess = initial_tangent(z.size, stop - anchor.value)
    return tangent(system, z, guess)


def advance_arclength(branch: Branch, stop: float, window: tuple[float, float],
                      save: Callable[[Branch], None] | None,
                      progress: Callable[[Branch], None] | None,
                      events: Callable[[Branch, BranchPoint, BranchPoint],
                                       tuple[Branch, tuple[str, str] | None]]) -> Branch:
    """Extend ``branch`` from its end on the side of ``stop`` by pseudo-arclength steps
    (module docstring); ``events(branch, a, b)`` adds the new neighbour ``b`` of ``a`` with
    the events between them, or refuses the step (:func:`.engine._checked`)."""
    options = branch.options
    min_step, max_step = options.step_range
    family = family_of(branch.problem)
    branch = branch.with_target(stop)
    side = branch.side_of(stop)
    direction = 1.0 if side == "up" else -1.0
    anchor, previous = branch.side_end(side)
    lower, upper = window
    system = PathSystem.create(branch.problem, branch.parameter, branch.form, anchor.value,
                               options, getattr(anchor, "null_vectors", None))
    t = _start_tangent(branch, anchor, previous, system, direction, stop)
    if anchor.tangent.size != t.size:
        anchor = replace(anchor, tangent=direction * t)
        branch = replace(branch, points=tuple(anchor if p is branch.points[
            -1 if side == "up" else 0] else p for p in branch.points))
    step = abs(anchor.step) if anchor.step != 0.0 and anchor.tangent.size else options.step
    step = min(max(step, min_step), max_step)
    end: BranchEnd | None = None
    while end is None:
        if len(branch) >= options.max_points:
            end = BranchEnd(side, "max_points", f"max_points = {options.max_points} reached",
                            anchor.value)
            break
        h = step
        z_a = point_z(system, anchor)
        z_pred = z_a + h * t
        edge = None
        if z_pred[-1] > upper or z_pred[-1] < lower:
            edge = upper if z_pred[-1] > upper else lower
        start = time.perf_counter()
        outcome = _correct(branch, system, z_a, z_pred, t, edge, anchor, options)
        if len(outcome) == 6:
            point_problem, corrected, z_new, t_new, value, bordered = outcome
            band = family.stop_before(point_problem, options)
            if band is not None:
                end = BranchEnd(side, "band", band, anchor.value)
                break
            refusal = family.refusal(point_problem, anchor, corrected, options)
            turn = math.acos(float(np.clip(np.sum(system.weights(t.size) * t * t_new), -1, 1)))
            if refusal is None and turn > options.max_turn:
                refusal = ("coding", f"the tangent turned by {turn:.2f} rad in one step (limit "
                                     f"max_turn = {options.max_turn}): the corrector may have "
                                     "left the family")
        else:
            refusal = outcome
        if refusal is None:
            length = system.norm(z_new - z_a)
            point = family.point(point_problem, value, corrected, value - anchor.value,
                                 branch.symmetry, options, start)
            point = replace(point, arclength=anchor.position(branch.origin) + direction * length,
                            tangent=direction * t_new)
            # the point's Newton work: the bordered corrector's and the polish's
            point = replace(point, step=math.copysign(h, value - anchor.value)
                            if value != anchor.value else h,
                            iterations=point.iterations + bordered.iterations,
                            jacobian_evaluations=(point.jacobian_evaluations
                                                  + bordered.jacobian_evaluations))
            extended, refusal = events(branch, anchor, point)
        if refusal is None:
            fired = terminal_reason(branch, extended, anchor)
            branch = extended
            anchor, t = point, t_new
            system = PathSystem.create(branch.problem, branch.parameter, branch.form,
                                       anchor.value, options,
                                       getattr(anchor, "null_vectors", None))
            if bordered.iterations <= options.easy_iterations:
                step = min(max_step, h * options.grow)
            if save is not None:
                save(branch)
            if progress is not None:
                progress(branch)
            if fired is not None:
                end = BranchEnd(side, "event", fired, value)
            elif edge is not None:
                came_back = (edge == lower) == (direction > 0)
                what = (f"returned to {branch.parameter} = {edge:.8g} (the start's side) "
                        "after a fold" if came_back else
                        f"reached {branch.parameter} = {edge:.8g}")
                end = BranchEnd(side, "end", what, value)
            continue
        if 0.5 * h >= min_step * (1.0 - 1e-9):
            step = 0.5 * h
            continue
        code, reason = refusal
        end = BranchEnd(side, code, f"{reason} (arclength step {h:.3g} = min_step, from "
                                    f"{branch.parameter} = {anchor.value:.8g})", anchor.value)
    return branch.with_end(end)


def _correct(branch: Branch, system: PathSystem, z_a: np.ndarray, z_pred: np.ndarray,
             t: np.ndarray, edge: float | None, anchor: BranchPoint, options: Any
             ) -> tuple[Any, Any, np.ndarray, np.ndarray, float, Any] | tuple[str, str]:
    """Corrector (module docstring): the problem, the family's correction, ``z``, the new
    tangent, the parameter value and the bordered Newton's result - or a refusal
    ``(code, reason)``."""
    family = family_of(branch.problem)
    if edge is not None:  # land on the window's edge: the plane s = edge
        frac = (edge - z_a[-1]) / (z_pred[-1] - z_a[-1])
        guess = z_a + frac * (z_pred - z_a)
        guess[-1] = edge
        direction = initial_tangent(z_a.size, 1.0)
        plane_at = guess
    else:
        guess, direction, plane_at = z_pred, t, z_pred
    try:
        grid = PathSystem.create(branch.problem, branch.parameter, branch.form,
                                 float(guess[-1]), options, system.phase_rows)
    except ContinuationError as exc:
        return "failed", str(exc)
    result = solve_on_plane(grid, guess, direction, plane_at, options,
                            phase_anchor=z_a[:-1])
    if not result.converged or not np.all(np.isfinite(result.x)):
        return "failed", f"bordered Newton failed: {result.reason}"
    # on the edge's plane s = edge holds up to round-off: land on the edge exactly
    value = float(edge) if edge is not None else float(result.x[-1])
    try:
        problem = problem_at(branch.problem, branch.parameter, value)
    except ContinuationError as exc:
        return "failed", str(exc)
    u0, p0 = grid.state(result.x[:-1], value)
    corrected = family.correct(problem, (u0, p0), branch.form, options, anchor)
    if not corrected.result.status.converged:
        return "failed", f"Newton failed at the corrected point: {corrected.result.status.reason}"
    polished = PathSystem.create(branch.problem, branch.parameter, branch.form, value, options,
                                 system.phase_rows, n_steps=corrected.result.n_steps)
    z_new = np.concatenate([polished.unknowns(corrected.result.u0, corrected.result.p0),
                            [value]])
    t_new = tangent(polished, z_new, t)
    return problem, corrected, z_new, t_new, value, result


__all__ = ["advance_arclength"]
