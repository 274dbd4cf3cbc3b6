"""Path-following in kappa from a trusted point, by pseudo-arclength: the solver's way to a
breather of the family asked for.

:func:`floquet_breathers.orbits.find_breather` accepts a direct Newton solve only when
its family is proven (:mod:`floquet_breathers.orbits.identity`); otherwise it path-follows
the orbit in kappa from a point it trusts (kappa = 0, or a breather file).  The orbits
layer may not import this one, so the follower is injected: :func:`find_breather_in_family`
is ``find_breather`` with :func:`follow_kappa`, and it is what the command line, the first
point of a continuation and the sweeps call.

:func:`follow_kappa` runs the continuation engine (:mod:`.engine`, ``predictor =
"arclength"``, no spectra, no events) from the trusted point to the requested kappa.  The
engine's acceptance checks keep the family at every step (coding, largest amplitude on a
coded site, coded amplitudes within ``max_jump``, participation, localization, tangent
turn).  Pseudo-arclength goes round a fold instead of jumping to another sheet: when the
branch turns back before the requested kappa, the run stops and says where the family
folds.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from floquet_breathers.continuation.branch import Branch, BranchPoint
from floquet_breathers.continuation.engine import continue_in_parameter
from floquet_breathers.continuation.family import register_first_point_follower
from floquet_breathers.continuation.options import ContinuationOptions
from floquet_breathers.orbits import (
    Breather,
    BreatherProblem,
    ShootingOptions,
    ShootingResult,
    SolverStatus,
    find_breather,
    newton_shooting,
)

#: First arclength step as a fraction of the kappa span (steps grow up to 4 times that, or
#: 0.25 in the arclength norm).
STEP_FRACTION = 0.125
#: Largest number of points of one path.
MAX_POINTS = 400


class _Folded(Exception):
    """Raised from the progress hook when the branch turns back before the target."""

    def __init__(self, branch: Branch) -> None:
        super().__init__("folded")
        self.branch = branch


def fold_location(points: list[BranchPoint]) -> float:
    """The kappa of the turning point: the vertex of the parabola ``kappa(arclength)``
    through the extreme point and its neighbours (the extreme value itself when they do
    not bracket it)."""
    values = np.array([p.value for p in points])
    arc = np.array([p.arclength for p in points])
    order = np.argsort(arc)
    values, arc = values[order], arc[order]
    i = int(np.argmax(np.abs(values - values[0])))
    if 0 < i < len(values) - 1:
        c2, c1, c0 = np.polyfit(arc[i - 1:i + 2], values[i - 1:i + 2], 2)
        if c2 != 0:
            vertex = -c1 / (2 * c2)
            if arc[i - 1] <= vertex <= arc[i + 1]:
                return float(c0 + c1 * vertex + c2 * vertex**2)
    return float(values[i])


def follow_kappa(problem: BreatherProblem, form: str, options: ShootingOptions,
                 start: tuple[np.ndarray, np.ndarray], start_kappa: float) -> ShootingResult:
    """Follow the orbit ``start`` (exact at ``start_kappa``) in kappa to
    ``problem.params.kappa`` by pseudo-arclength (module docstring).

    Returns
    -------
    ShootingResult
        At the target: the final Newton solve there, ``kappa_path`` the couplings of the
        path in order.  Otherwise not converged, with the last orbit reached and a status
        that says why: ``"the family folds at kappa = X before the requested value Y"``,
        or the refusal that ended the path (another family, delocalized, Newton failed).
    """
    target = float(problem.params.kappa)
    span = abs(target - start_kappa)
    if span == 0.0:  # the trusted point is the target: nothing to follow
        found = newton_shooting(problem, *start, form=form, options=options)
        return replace(found, kappa_path=(target,))
    step = STEP_FRACTION * span
    # the arclength norm counts the state too: let steps grow where the orbit changes fast
    copts = ContinuationOptions(step=step, min_step=step / 256, max_step=max(4 * step, 0.25),
                                predictor="arclength", events=False, spectrum=False,
                                form=form, max_points=MAX_POINTS, shooting=options)
    direction = 1.0 if target > start_kappa else -1.0

    def watch(branch: Branch) -> None:
        anchor, previous = branch.side_end("up" if direction > 0 else "down")
        tangent = np.asarray(anchor.tangent, float)
        if previous is not None and tangent.size and (
                (anchor.value - previous.value) * direction < 0):
            raise _Folded(branch)

    first = problem.with_(kappa=start_kappa)
    folded = None
    try:
        branch = continue_in_parameter(first, "kappa", target, copts,
                                       seed=(np.array(start[0], float),
                                             np.array(start[1], float)),
                                       progress=watch)
    except _Folded as exc:
        folded = exc.branch
    if folded is not None:
        return _stopped(problem, folded, _fold_status(folded, target))
    points = _in_path_order(branch, direction)
    if not points:
        return _stopped(problem, branch, SolverStatus(
            False, f"no orbit at the trusted point kappa = {start_kappa:.6g}: "
                   f"{branch.stop_reason}", ("check the seed or the lattice parameters",)))
    last = points[-1]
    if branch.ends and any(e.code != "end" for e in branch.ends) or last.value != target:
        reason = "; ".join(e.reason for e in branch.ends) or branch.stop_reason
        status = SolverStatus(
            False, f"path-following in kappa stopped at kappa = {last.value:.6g} before the "
                   f"requested value {target:.6g}: {reason}",
            ("the family may end or change its nature before that kappa: try a smaller "
             "kappa, or look at the branch with `continue --vary kappa --predictor arclength`",))
        return _stopped(problem, branch, status)
    final = newton_shooting(problem, last.u0, last.p0, form=branch.form, options=options)
    path = tuple(p.value for p in points)
    return replace(final, kappa_path=path,
                   iterations=final.iterations + sum(p.iterations for p in points),
                   jacobian_evaluations=final.jacobian_evaluations + sum(
                       p.jacobian_evaluations for p in points))


def _in_path_order(branch: Branch, direction: float) -> list[BranchPoint]:
    points = sorted(branch.points, key=lambda p: p.arclength)
    return points if direction > 0 else points[::-1]


def _fold_status(branch: Branch, target: float) -> SolverStatus:
    fold = fold_location(list(branch.points))
    return SolverStatus(
        False, f"the family folds at kappa = {fold:.6g} before the requested value "
               f"{target:.6g}: it has no orbit there on this sheet",
        (f"ask for a kappa below {fold:.6g}, or follow the fold with `continue --vary kappa "
         "--predictor arclength`",))


def _stopped(problem: BreatherProblem, branch: Branch, status: SolverStatus) -> ShootingResult:
    """A not-converged result holding the last orbit of the path."""
    points = sorted(branch.points, key=lambda p: p.arclength)
    if not points:
        n = problem.params.N
        return ShootingResult(np.zeros(n), np.zeros(n), status, branch.form or "full", 0, 0, 0,
                              math.nan, np.zeros(0), math.nan, math.nan)
    last = points[-1] if abs(points[-1].arclength) >= abs(points[0].arclength) else points[0]
    return ShootingResult(np.array(last.u0), np.array(last.p0), status, branch.form,
                          int(last.n_steps), sum(p.iterations for p in points),
                          sum(p.jacobian_evaluations for p in points), math.nan,
                          np.array([last.residual]), math.nan, math.nan,
                          tuple(p.value for p in points))


def find_breather_in_family(problem: BreatherProblem, **kwargs: Any) -> Breather:
    """:func:`floquet_breathers.orbits.find_breather` with the pseudo-arclength follower
    :func:`follow_kappa` (module docstring); same arguments."""
    kwargs.setdefault("follow", follow_kappa)
    return find_breather(problem, **kwargs)


register_first_point_follower(follow_kappa)

__all__ = ["find_breather_in_family", "fold_location", "follow_kappa"]
