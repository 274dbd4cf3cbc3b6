"""Natural-parameter continuation of breathers with a secant predictor and step control.

Along a parameter ``s`` (``wb`` at a fixed ratio, or a lattice field at fixed ``wb``) the
breather ``x(s) = (u0, p0)(s)`` is followed in steps ``s_{k+1} = s_k + h``:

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
* **step control** - a refused step is halved; an accepted one with at most
  ``easy_iterations`` Newton updates lets the step grow by ``grow`` up to ``max_step``.
  A step refused at ``min_step`` ends that side of the branch with the refusal's code
  (:data:`.branch.STOP_CODES`), as does entering a phonon band when ``stop_at_band``
  asks for it, reaching the end value, or ``max_points``.

At every accepted point the Floquet spectrum is computed (:func:`.branch.point_spectrum`;
with the family's reversor when the orbit was found with the reduced symmetric form).

Pseudo-arclength continuation is not used: at a fixed ratio the ST breathers of the
paper's range (N = 16, wb = 0.955 .. band edge, 29 ratios 10/m_m) are graphs over ``wb``;
the only fold met is at amplitudes ``u ~ 8 d0`` near wb = 0.950, just above the lowest
frequency of the coupled oscillator, and the branches end at the band edge by
delocalization, which arclength would not cure.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from floquet_breathers.continuation.branch import Branch, BranchEnd, BranchPoint, point_spectrum
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.parameter import (
    check_parameter,
    parameter_value,
    problem_at,
    validate_target,
)
from floquet_breathers.orbits import (
    Breather,
    BreatherProblem,
    SeedError,
    ShootingResult,
    find_breather,
    newton_shooting,
)
from floquet_breathers.orbits.shooting import resolve_form

Progress = Callable[[Branch], None]
#: Parameters whose change breaks the time-reversal symmetry of the lattice.
SYMMETRY_BREAKING = ("h", "phi")
PathLike = str | os.PathLike[str]


# -- the first point ---------------------------------------------------------------------
def _start(problem: BreatherProblem, parameter: str, options: ContinuationOptions,
           seed: Breather | tuple[np.ndarray, np.ndarray] | None) -> tuple[Branch, str]:
    """An empty branch at ``problem`` and the first point (or the reason it failed)."""
    check_parameter(parameter)
    origin = parameter_value(problem, parameter)
    form = options.form
    if parameter in SYMMETRY_BREAKING:
        # away from h = 0, phi in {0, pi} the reversor is lost: only the full form applies
        if form == "reduced":
            raise ContinuationError(
                f"continuing in {parameter} leaves the time-reversible lattices (h = 0, phi = "
                "0 or pi), so the reduced symmetric form cannot follow it; use form='full'")
        form = "full"
    form = resolve_form(problem, form)
    symmetry = problem.family if form == "reduced" else None
    branch = Branch(problem, parameter, (), form, symmetry, options, origin)
    start = time.perf_counter()
    try:
        found = find_breather(problem, seed=seed, form=form, options=options.shooting)
    except SeedError as exc:  # no anticontinuous orbit at this wb: an outcome, not bad input
        return branch, f"no breather at the start {parameter} = {origin:.8g}: {exc}"
    if not found.converged:
        return branch, f"no breather at the start {parameter} = {origin:.8g}: {found.status}"
    result = ShootingResult(found.u0, found.p0, found.status, found.form, found.n_steps,
                            found.iterations, 0, found.residual, found.residual_history,
                            found.sigma_min, found.periodicity_error)
    point = _make_point(branch, problem, origin, result, 0.0, start)
    return branch.with_points([point]), ""


def _make_point(branch: Branch, problem: BreatherProblem, value: float, result: ShootingResult,
                step: float, start: float) -> BranchPoint:
    options = branch.options
    breather = Breather(problem, result.u0, result.p0, result.status, "shooting", result.form,
                        result.n_steps, result.iterations, result.residual)
    flags = [r.describe() for r in problem.resonances]
    status = result.status.reason + "".join(f"; {f}" for f in flags)
    point = BranchPoint(value=float(value), wb=problem.wb, Omega=problem.Omega,
                        period=problem.period, n_steps=int(result.n_steps),
                        u0=np.array(result.u0, float), p0=np.array(result.p0, float),
                        iterations=int(result.iterations),
                        jacobian_evaluations=int(result.jacobian_evaluations),
                        residual=float(result.residual),
                        periodicity_error=float(result.periodicity_error), status=status,
                        step=float(step), background=float(breather.background().relative),
                        in_band=problem.in_band, in_replica=problem.in_replica)
    if options.spectrum:
        spec = point_spectrum(problem, point.u0, point.p0, point.n_steps, branch.symmetry,
                              options.shooting.scheme)
        point = replace(point, multipliers=np.asarray(spec.multipliers),
                        krein=np.asarray(spec.krein, int), mu=np.asarray(spec.mu, complex),
                        stability=spec.stability, max_abs=float(spec.max_abs),
                        tolerance=float(spec.tolerance), spectrum_message=spec.message)
    return replace(point, wall_time=time.perf_counter() - start)


# -- acceptance of a step ----------------------------------------------------------------------
def _amplitudes(problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray) -> np.ndarray:
    """Site amplitudes ``sqrt(u_n^2 + (p_n / wb)^2)`` at ``t = 0``."""
    return np.hypot(u0, p0 / problem.wb)


def _refusal(problem: BreatherProblem, previous: BranchPoint, result: ShootingResult,
             options: ContinuationOptions) -> tuple[str, str] | None:
    """``(code, reason)`` when the Newton result cannot be the next point, else None."""
    before = _amplitudes(problem, previous.u0, previous.p0)
    after = _amplitudes(problem, result.u0, result.p0)
    if not np.all(np.isfinite(after)):
        return "failed", "the orbit blew up (non-finite state)"
    scale = float(np.max(before))
    if float(np.max(after)) < 1e-6 * scale:
        return "vanished", (f"Newton went to the trivial orbit (max amplitude "
                            f"{float(np.max(after)):.1e}): the breather has shrunk to zero")
    if not result.status.converged:
        return "failed", f"Newton failed: {result.status.reason}"
    coded = problem.sites[np.asarray(problem.coding) != 0]
    signs_before = np.sign(previous.u0[coded] + previous.p0[coded] / problem.wb)
    signs_after = np.sign(result.u0[coded] + result.p0[coded] / problem.wb)
    if np.any(signs_before != signs_after):
        return "coding", "a coded site changed sign"
    if int(np.argmax(after)) not in set(coded.tolist()):
        return "coding", (f"the largest amplitude moved to site {int(np.argmax(after))}, "
                          f"off the coded sites {coded.tolist()}")
    jump = float(np.max(np.abs(after[coded] - before[coded]))) / scale
    if jump > options.max_jump:
        return "coding", (f"the coded amplitudes changed by {jump:.2f} of their size in one "
                          f"step (limit {options.max_jump}): Newton jumped to another orbit")
    background = Breather(problem, result.u0, result.p0, result.status).background().relative
    if background > options.max_background:
        return "delocalized", (f"far-site amplitude {background:.2g} of the core (limit "
                               f"{options.max_background}): the orbit is no longer localized")
    return None


def _band_stop(problem: BreatherProblem, options: ContinuationOptions) -> str | None:
    mode = options.stop_at_band
    hits = []
    if mode in ("band", "any") and problem.in_band:
        hits.append("wb inside the phonon band")
    if mode in ("replica", "any") and problem.in_replica:
        hits += [r.describe() for r in problem.resonances if not (r.m == 0 and r.sign == 1)]
    if not hits:
        return None
    return f"stop_at_band={mode!r}: wb = {problem.wb:.8g} enters: " + "; ".join(hits)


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
             progress: Progress | None) -> Branch:
    """Extend ``branch`` from its end on the side of ``stop`` until one of the stop
    conditions (module docstring); the end is recorded on the returned branch."""
    options = branch.options
    branch = branch.with_target(stop)
    side = branch.side_of(stop)
    direction = 1.0 if side == "up" else -1.0
    if side == "up":
        anchor = branch.points[-1]
        previous = branch.points[-2] if len(branch) > 1 else None
    else:
        anchor = branch.points[0]
        previous = branch.points[1] if len(branch) > 1 else None
    # a side that was started before goes on with the step it had reached
    step = abs(anchor.step) if anchor.step != 0.0 else options.step
    step = min(max(step, options.min_step), options.max_step)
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
        band = _band_stop(problem, options)
        if band is not None:
            end = BranchEnd(side, "band", band, anchor.value)
            break
        start = time.perf_counter()
        guess = _predict(anchor, previous, value, options.predictor)
        result = newton_shooting(problem, *guess, form=branch.form, options=options.shooting)
        refusal = _refusal(problem, anchor, result, options)
        if refusal is None:
            point = _make_point(branch, problem, value, result, value - anchor.value, start)
            branch = branch.with_points([point])
            previous, anchor = anchor, point
            if result.iterations <= options.easy_iterations:
                step = min(options.max_step, h * options.grow)
            else:
                step = h
            if save is not None:
                save(branch)
            if progress is not None:
                progress(branch)
            continue
        if 0.5 * h >= options.min_step * (1.0 - 1e-9):
            step = 0.5 * h
            continue
        code, reason = refusal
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
def continue_in_parameter(problem: BreatherProblem, parameter: str, stop: float,
                          options: ContinuationOptions | None = None,
                          seed: Breather | tuple[np.ndarray, np.ndarray] | None = None,
                          path: PathLike | None = None, progress: Progress | None = None
                          ) -> Branch:
    """Continue the breather of ``problem`` in ``parameter`` up or down to ``stop``.

    Parameters
    ----------
    problem : BreatherProblem
        The first point (its value of ``parameter`` is the start).
    parameter : str
        ``"wb"`` (fixed ratio; Omega and T follow wb) or a lattice field such as
        ``"kappa"``, ``"d2"`` (fixed wb); see :mod:`.parameter`.
    stop : float
        End value; the direction is the sign of ``stop - start``.
    options : ContinuationOptions, optional
        Steps, predictor and stop conditions.
    seed : Breather or (u0, p0), optional
        Newton guess for the first point (default: :func:`find_breather`'s
        anticontinuous seed, with continuation in kappa when needed).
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
                          seed: Breather | tuple[np.ndarray, np.ndarray] | None = None,
                          path: PathLike | None = None, progress: Progress | None = None
                          ) -> Branch:
    """Continue in ``wb`` at the fixed ratio ``wb/Omega = m_b/m_m`` of ``problem`` (so
    ``Omega = wb m_m/m_b`` and ``T = 2 pi m_b / wb`` change along the branch) up or down
    to ``wb_stop``; see :func:`continue_in_parameter`."""
    return continue_in_parameter(problem, "wb", wb_stop, options, seed, path, progress)


def continue_both_ways(problem: BreatherProblem, lower: float, upper: float,
                       parameter: str = "wb", options: ContinuationOptions | None = None,
                       seed: Breather | tuple[np.ndarray, np.ndarray] | None = None,
                       path: PathLike | None = None, progress: Progress | None = None
                       ) -> Branch:
    """Continue from ``problem`` down to ``lower`` and then up to ``upper`` (one branch,
    both ends recorded); ``lower <= start <= upper`` is required."""
    options = options or ContinuationOptions()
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
                  progress: Progress | None = None) -> Branch:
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
        branch = Branch(branch.problem, branch.parameter, branch.points, branch.form,
                        branch.symmetry, options, branch.origin, branch.targets, branch.ends)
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
