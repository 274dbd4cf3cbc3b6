"""Natural continuation of a breather in the coupling kappa, from the anticontinuous limit.

At ``kappa = 0`` the anticontinuous seed is an exact orbit (:mod:`.seeds`).  The
coupling is raised in steps ``kappa_{k+1} = kappa_k + dk``; each step starts Newton
(:func:`.shooting.newton_shooting`) from the secant prediction
``x_{k+1} = x_k + (x_k - x_{k-1}) dk / dk_prev``; a failed step is retried with ``dk``
halved, a good one lets ``dk`` grow by 1.5 (capped at the initial step).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from floquet_breathers.orbits.identity import check_identity
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.seeds import anticontinuous_seed
from floquet_breathers.orbits.shooting import (
    ShootingOptions,
    ShootingResult,
    newton_shooting,
    periodicity_error,
    resolve_form,
    shooting_residual,
    steps_per_period,
    unknowns,
)
from floquet_breathers.orbits.status import SolverStatus


def continue_in_kappa(problem: BreatherProblem, form: str = "auto",
                      options: ShootingOptions | None = None, initial_steps: int = 4,
                      max_halvings: int = 8, start: tuple[np.ndarray, np.ndarray] | None = None,
                      start_kappa: float = 0.0) -> ShootingResult:
    """Continue the anticontinuous breather from ``kappa = 0`` (or the orbit ``start`` at
    ``start_kappa``) to ``problem.params.kappa``.

    Every step must keep the family (:func:`.identity.check_identity` between neighbours:
    coding, largest amplitude on a coded site, no participation jump; and coded
    amplitudes within half their size), else it is halved.

    Parameters
    ----------
    problem : BreatherProblem
        Target problem (its kappa is the end of the path).
    form : {"auto", "reduced", "full"}
        Shooting form, see :func:`.shooting.newton_shooting`.
    options : ShootingOptions, optional
    initial_steps : int
        The first step is ``(kappa - start_kappa) / initial_steps``.
    max_halvings : int
        A step is halved at most this many times in a row before giving up.
    start : (u0, p0), optional
        The orbit at ``start_kappa``; default the anticontinuous seed on the same time grid
        (then ``start_kappa`` must be 0).
    start_kappa : float
        Coupling of ``start``.

    Returns
    -------
    ShootingResult
        The last Newton result; ``kappa_path`` lists the kappas reached.  On failure the
        status says where the continuation stopped, the state is the last orbit reached
        and ``residual`` / ``periodicity_error`` are those of that state for the target
        problem.
    """
    options = options or ShootingOptions()
    chosen = resolve_form(problem, form)
    target = problem.params.kappa
    n_steps = steps_per_period(problem, options)
    if start is None:
        start = anticontinuous_seed(problem.with_(kappa=0.0), dt_max=options.dt_max,
                                    n_half=n_steps // 2)
        start_kappa = 0.0
    current = newton_shooting(problem.with_(kappa=start_kappa), *start, form=chosen,
                              options=options)
    path = [float(start_kappa)]
    if not current.status.converged or target == start_kappa:
        return replace(current, kappa_path=tuple(path))
    previous = None
    direction = 1.0 if target > start_kappa else -1.0
    first = abs(target - start_kappa) / max(1, int(initial_steps))
    dk = first
    dk_prev = None
    kappa = float(start_kappa)
    halvings = 0
    jac_evals = current.jacobian_evaluations
    iterations = current.iterations
    while (target - kappa) * direction > 0:
        step = min(dk, abs(target - kappa))
        guess_u, guess_p = current.u0.copy(), current.p0.copy()
        if previous is not None and dk_prev:
            scale = step / dk_prev
            guess_u += scale * (current.u0 - previous.u0)
            guess_p += scale * (current.p0 - previous.p0)
        value = target if step == abs(target - kappa) else kappa + direction * step
        trial = newton_shooting(problem.with_(kappa=value), guess_u, guess_p,
                                form=chosen, options=options)
        jac_evals += trial.jacobian_evaluations
        iterations += trial.iterations
        if trial.status.converged and _keeps_coding(problem, current, trial):
            previous, current = current, trial
            kappa = value
            path.append(kappa)
            dk_prev = step
            dk = min(first, 1.5 * step)
            halvings = 0
            continue
        halvings += 1
        if halvings > max_halvings or step < 1e-6 * abs(target - start_kappa):
            status = SolverStatus(
                False,
                f"continuation in kappa stopped at kappa = {kappa:.6g} (target {target:.6g}): "
                f"Newton failed with steps down to {step:.3g} ({trial.status.reason})",
                ("the breather may not exist at the target kappa with this coding / family: "
                 "try a smaller kappa, another wb, or the other family",
                 *(a for a in trial.status.advice if "continue in kappa" not in a)))
            # report the last continued orbit, with its residual for the *target* problem
            x = unknowns(problem, current.u0, current.p0, chosen)
            r_target, _ = shooting_residual(problem, x, chosen, n_steps, jacobian=False,
                                            scheme=options.scheme)
            return replace(current, status=status, kappa_path=tuple(path),
                           jacobian_evaluations=jac_evals, iterations=iterations,
                           residual=float(np.max(np.abs(r_target))),
                           periodicity_error=periodicity_error(problem, current.u0, current.p0,
                                                               n_steps, options.scheme))
        dk = 0.5 * step
    return replace(current, kappa_path=tuple(path), jacobian_evaluations=jac_evals,
                   iterations=iterations)


def _keeps_coding(problem: BreatherProblem, before: ShootingResult, after: ShootingResult
                  ) -> bool:
    """A continuation step must not jump to another branch: the family check between
    neighbours holds and the coded amplitudes stay close."""
    if not math.isfinite(after.residual):
        return False
    sites = problem.sites
    a = np.hypot(before.u0[sites], before.p0[sites])
    b = np.hypot(after.u0[sites], after.p0[sites])
    scale = max(float(np.max(a)), 1e-300)
    if not np.max(np.abs(a - b)) < 0.5 * scale:
        return False
    return check_identity(problem, (before.u0, before.p0), (after.u0, after.p0),
                          accuracy_known=False).holds


__all__ = ["continue_in_kappa"]
