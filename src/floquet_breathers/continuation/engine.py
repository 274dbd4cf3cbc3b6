"""Natural-parameter continuation of orbit families with a secant predictor and step control.

One loop for every kind of orbit: what depends on the kind (solve the first point, Newton
corrector, acceptance checks, spectrum of a point, save/load of the problem) is asked of
its :class:`~.family.OrbitFamily` (:class:`~.family.BreatherFamily` for stationary
breathers, :class:`~.family.TravelingFamily` for traveling ones, whose corrector imposes
the previous point's free directions as phase conditions).

Along a parameter ``s`` (``wb`` at a fixed ratio, or a lattice field at fixed ``wb``; for
traveling breathers ``T_F``, ``V_b`` or a lattice field) the orbit
``x(s) = (u0, p0)(s)`` is followed in steps ``s_{k+1} = s_k + h``:

* **predictor** - ``natural``: ``x_{k+1}^{(0)} = x_k``; ``secant``:
  ``x_{k+1}^{(0)} = x_k + (x_k - x_{k-1}) (s_{k+1} - s_k) / (s_k - s_{k-1})``, which
  removes the first-order error of the guess, ``O(h)`` -> ``O(h^2)``;
* **corrector** - Newton shooting (:func:`floquet_breathers.orbits.newton_shooting`) on
  the problem at ``s_{k+1}``; for ``wb`` this is a new ``Omega = wb m_m / m_b`` and a new
  common period ``T = 2 pi m_b / wb`` (and step count ``n_steps``), so the state at
  ``t = 0`` is what is continued;
* **acceptance** - Newton converged; the coded sites keep their signs, stay the largest
  and change by less than ``max_jump`` of their amplitude (else Newton jumped to another
  orbit); the far-site background stays below ``max_background`` of the core (else the
  orbit has delocalized); the orbit did not shrink to zero;
* **acceptance** also refuses a step across which the stability class changes with no
  located event of that change (:func:`.events.unexplained_change`): it jumped orbits;
* **step control** - a refused step is halved; an accepted one with at most
  ``easy_iterations`` Newton updates lets the step grow by ``grow`` up to ``max_step``.
  A step refused at ``min_step`` ends that side of the branch with the refusal's code
  (:data:`.branch.STOP_CODES`), as does entering a phonon band when ``stop_at_band``
  asks for it, reaching the end value, or ``max_points``.

At every accepted point the Floquet spectrum is computed (:func:`.branch.point_spectrum`;
with the family's reversor when the orbit was found with the reduced symmetric form).

With ``predictor="arclength"`` the same loop is run by pseudo-arclength steps
(:mod:`.arclength`: tangent predictor, bordered Newton with the parameter as an unknown),
which go round folds (e.g. the single-site family at wb/Omega = 10 near wb = 0.9504,
where the amplitude grows twenty-fold while wb hardly changes).

With ``options.events`` the events between every two new neighbours are located
(:mod:`.events`: folds, multipliers through +1 / -1, Krein collisions and
restabilizations, band entries and exits, and your own kinds, :mod:`.event_kinds`) and a
branch that ends delocalized gets the place where its background passed
``max_background``.  A terminal event ends the branch at the point past it (stop code
``"event"``).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.continuation.arclength import advance_arclength
from floquet_breathers.continuation.branch import Branch, BranchEnd, BranchPoint
from floquet_breathers.continuation.events import (
    active_kinds,
    locate_between,
    locate_delocalization,
    new_events,
    terminal_reason,
    unexplained_change,
    wants,
)
from floquet_breathers.continuation.family import family_of
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.parameter import (
    Problem,
    canonical_parameter,
    check_parameter,
    parameter_value,
    problem_at,
    validate_target,
)
from floquet_breathers.orbits import BreatherProblem

#: Called with the branch after each new point (a progress hook, a watch that stops early).
PointHook = Callable[[Branch], None]
PathLike = str | os.PathLike[str]
Seed = Any


# -- the first point ---------------------------------------------------------------------
def _start(problem: Problem, parameter: str, options: ContinuationOptions,
           seed: Seed) -> tuple[Branch, str]:
    """An empty branch at ``problem`` and the first point (or the reason it failed)."""
    family = family_of(problem)
    check_parameter(parameter, problem)
    origin = parameter_value(problem, parameter)
    start = time.perf_counter()
    form, symmetry, first, failure = family.start(problem, parameter, options, seed)
    branch = Branch(problem, parameter, (), form, symmetry, options, origin)
    if first is None:
        return branch, failure
    point = family.point(problem, origin, first, 0.0, symmetry, options, start)
    return branch.with_points([replace(point, arclength=0.0)]), ""


def _with_events(branch: Branch, a: BranchPoint, b: BranchPoint) -> Branch:
    """``branch`` with the events between its neighbours ``a`` and ``b`` (if asked)."""
    if not branch.options.events:
        return branch
    return branch.with_events(locate_between(branch, a, b, branch.options))


def _checked(branch: Branch, a: BranchPoint, b: BranchPoint
             ) -> tuple[Branch, tuple[str, str] | None]:
    """``branch`` with the new neighbour ``b`` of ``a`` and the events between them, or a
    refusal when their stability classes differ with no event to explain it (the step
    jumped to another orbit: :func:`.events.unexplained_change`)."""
    extended = _with_events(branch.with_points([b]), a, b)
    if not branch.options.events:
        return extended, None
    jump = unexplained_change(a, b, new_events(branch, extended),
                              active_kinds(branch.options))
    return extended, None if jump is None else ("coding", jump)


def _window(branch: Branch) -> tuple[float, float]:
    """Parameter range of an arclength run: the start and every requested end value."""
    values = [branch.origin, *branch.targets]
    return min(values), max(values)


def _predict(anchor: BranchPoint, previous: BranchPoint | None, value: float,
             predictor: str) -> tuple[np.ndarray, np.ndarray]:
    """Initial Newton guess at ``value`` (module docstring)."""
    u, p = anchor.u0.copy(), anchor.p0.copy()
    if predictor == "secant" and previous is not None and previous.value != anchor.value:
        scale = (value - anchor.value) / (anchor.value - previous.value)
        u += scale * (anchor.u0 - previous.u0)
        p += scale * (anchor.p0 - previous.p0)
    return u, p


# -- one side of a branch ----------------------------------------------------------------------
def _advance(branch: Branch, stop: float, save: Callable[[Branch], None] | None,
             progress: PointHook | None) -> Branch:
    """Extend ``branch`` from its end on the side of ``stop`` until one of the stop
    conditions (module docstring); the end is recorded on the returned branch."""
    options = branch.options
    min_step, max_step = options.step_range
    if options.predictor == "arclength":
        targeted = branch.with_target(stop)
        return advance_arclength(branch, stop, _window(targeted), save, progress, _checked)
    family = family_of(branch.problem)
    branch = branch.with_target(stop)
    side = branch.side_of(stop)
    direction = 1.0 if side == "up" else -1.0
    anchor, previous = branch.side_end(side)
    # a side that was started before goes on with the step it had reached
    step = abs(anchor.step) if anchor.step != 0.0 else options.step
    step = min(max(step, min_step), max_step)
    tiny = 1e-12 * max(1.0, abs(stop))
    end: BranchEnd | None = None
    while end is None:
        remaining = (stop - anchor.value) * direction
        if remaining <= tiny:
            end = BranchEnd(side, "end", f"reached {branch.parameter} = {stop:.8g}",
                            anchor.value)
            break
        if len(branch) >= options.max_points:
            end = BranchEnd(side, "max_points", f"max_points = {options.max_points} reached",
                            anchor.value)
            break
        h = min(step, remaining)
        value = anchor.value + direction * h
        if remaining - h <= tiny:
            value = stop  # land on the end value exactly
        problem = problem_at(branch.problem, branch.parameter, value)
        band = family.stop_before(problem, options)
        if band is not None:
            end = BranchEnd(side, "band", band, anchor.value)
            break
        start = time.perf_counter()
        guess = _predict(anchor, previous, value, options.predictor)
        corrected = family.correct(problem, guess, branch.form, options, anchor)
        refusal = family.refusal(problem, anchor, corrected, options)
        if refusal is None:
            point = family.point(problem, value, corrected, value - anchor.value,
                                 branch.symmetry, options, start)
            point = replace(point, arclength=anchor.position(branch.origin)
                            + (value - anchor.value))
            extended, refusal = _checked(branch, anchor, point)
        if refusal is None:
            fired = terminal_reason(branch, extended, anchor)
            branch = extended
            previous, anchor = anchor, point
            if corrected.result.iterations <= options.easy_iterations:
                step = min(max_step, h * options.grow)
            else:
                step = h
            if save is not None:
                save(branch)
            if progress is not None:
                progress(branch)
            if fired is not None:
                end = BranchEnd(side, "event", fired, anchor.value)
            continue
        if 0.5 * h >= min_step * (1.0 - 1e-9):
            step = 0.5 * h
            continue
        code, reason = refusal
        if code == "delocalized" and wants(options, "delocalized"):
            result = corrected.result
            event = locate_delocalization(branch, anchor, value, result.u0, result.p0,
                                          result.n_steps, options)
            branch = branch.with_events([event]) if event is not None else branch
        end = BranchEnd(side, code, f"{reason} (at {branch.parameter} = {value:.8g}, step "
                                    f"{h:.3g} = min_step)", anchor.value)
    return branch.with_end(end)


def _saver(path: PathLike | None) -> Callable[[Branch], None] | None:
    if path is None:
        return None
    target = Path(path)

    def save(branch: Branch) -> None:
        branch.save(target)

    return save


def _finish(branch: Branch, path: PathLike | None) -> Branch:
    if path is not None:
        branch.save(path)
    return branch


# -- entry functions ---------------------------------------------------------------------------
def continue_in_parameter(problem: Problem, parameter: str, stop: float,
                          options: ContinuationOptions | None = None,
                          seed: Seed = None,
                          path: PathLike | None = None, progress: PointHook | None = None
                          ) -> Branch:
    """Continue the orbit of ``problem`` in ``parameter`` up or down to ``stop``.

    Parameters
    ----------
    problem : BreatherProblem or TravelingProblem
        The first point (its value of ``parameter`` is the start).
    parameter : str
        ``"wb"`` (fixed ratio; Omega and T follow wb) or a lattice field such as
        ``"kappa"``, ``"d2"`` (fixed wb); for a traveling breather ``"T_F"``, ``"V_b"`` or a
        lattice field; for a damped or driven problem also ``"drive_frequency"``
        (``"omega_d"``: the period follows the drive), ``"drive_amplitude"`` (``"A"``),
        ``"damping"`` (``"gamma"``) and ``"Omega"``; see :mod:`.parameter`.
    stop : float
        End value; the direction is the sign of ``stop - start``.
    options : ContinuationOptions, optional
        Steps, predictor and stop conditions.
    seed : Breather, TravelingBreather or (u0, p0), optional
        Newton guess for the first point (default: :func:`find_breather`'s
        anticontinuous seed, with continuation in kappa when needed; for a traveling
        breather the kicked seed of :func:`find_traveling_breather`).
    path : path-like, optional
        HDF5 file rewritten atomically after every point (resumable with
        :func:`resume_branch`).
    progress : callable, optional
        Called with the branch after every new point.

    Returns
    -------
    Branch
        Points in increasing parameter order; ``ends`` says why the run stopped.  If no
        breather is found at the start the branch is empty with a ``"failed"`` end.
    """
    options = options or ContinuationOptions()
    parameter = canonical_parameter(parameter)
    stop = validate_target(problem, parameter, stop)
    branch, failure = _start(problem, parameter, options, seed)
    if failure:
        branch = branch.with_target(stop).with_end(
            BranchEnd(branch.side_of(stop), "failed", failure, branch.origin))
        return _finish(branch, path)
    save = _saver(path)
    if save is not None:
        save(branch.with_target(stop))
    if progress is not None:
        progress(branch)
    return _finish(_advance(branch, stop, save, progress), path)


def continue_in_frequency(problem: BreatherProblem, wb_stop: float,
                          options: ContinuationOptions | None = None,
                          seed: Seed = None,
                          path: PathLike | None = None, progress: PointHook | None = None
                          ) -> Branch:
    """Continue in ``wb`` at the fixed ratio ``wb/Omega = m_b/m_m`` of ``problem`` (so
    ``Omega = wb m_m/m_b`` and ``T = 2 pi m_b / wb`` change along the branch) up or down
    to ``wb_stop``; see :func:`continue_in_parameter`."""
    return continue_in_parameter(problem, "wb", wb_stop, options, seed, path, progress)


def continue_both_ways(problem: Problem, lower: float, upper: float,
                       parameter: str = "wb", options: ContinuationOptions | None = None,
                       seed: Seed = None,
                       path: PathLike | None = None, progress: PointHook | None = None
                       ) -> Branch:
    """Continue from ``problem`` down to ``lower`` and then up to ``upper`` (one branch,
    both ends recorded); ``lower <= start <= upper`` is required."""
    options = options or ContinuationOptions()
    parameter = canonical_parameter(parameter)
    lower = validate_target(problem, parameter, lower)
    upper = validate_target(problem, parameter, upper)
    origin = parameter_value(problem, parameter)
    if not lower <= origin <= upper:
        raise ContinuationError(f"continue_both_ways needs lower <= start <= upper, got "
                                f"{lower:g}, {origin:g}, {upper:g}")
    branch, failure = _start(problem, parameter, options, seed)
    if failure:
        for target in (lower, upper):
            branch = branch.with_target(target).with_end(
                BranchEnd(branch.side_of(target), "failed", failure, branch.origin))
        return _finish(branch, path)
    save = _saver(path)
    if save is not None:
        save(branch.with_target(lower).with_target(upper))
    if progress is not None:
        progress(branch)
    # the up target is registered from the start so an interrupted run resumes both sides
    branch = _advance(branch.with_target(upper), lower, save, progress)
    return _finish(_advance(branch, upper, save, progress), path)


def resume_branch(branch: Branch | PathLike, stop: float | None = None,
                  options: ContinuationOptions | None = None, path: PathLike | None = None,
                  progress: PointHook | None = None) -> Branch:
    """Extend a saved or in-memory branch without recomputing its points.

    Parameters
    ----------
    branch : Branch or path
        A branch (or its file; then ``path`` defaults to the same file).
    stop : float, optional
        New end value: the branch is extended from its end on that side (below its
        lowest or above its highest point).  Default: every pending target of an
        interrupted run.
    options : ContinuationOptions, optional
        Replace the branch's options (e.g. a smaller ``min_step``).
    path : path-like, optional
        Checkpoint file (rewritten after every point).
    """
    if not isinstance(branch, Branch):
        path = branch if path is None else path
        branch = Branch.load(branch)
    if options is not None:
        branch = replace(branch, options=options)
    if not branch.points:
        raise ContinuationError("the branch has no point to resume from (its start failed: "
                                f"{branch.stop_reason}); start a new continuation instead")
    save = _saver(path)
    if stop is None:
        targets = branch.pending_targets
        if not targets:
            return _finish(branch, path)
    else:
        targets = (validate_target(branch.problem, branch.parameter, stop),)
    for target in targets:
        branch = _advance(branch, target, save, progress)
    return _finish(branch, path)


__all__ = ["continue_both_ways", "continue_in_frequency", "continue_in_parameter",
           "resume_branch"]
