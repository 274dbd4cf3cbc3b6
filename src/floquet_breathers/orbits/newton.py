"""Newton's method with pseudo-inverse steps for periodic-orbit residuals: :func:`newton_solve`.

One driver for every shooting residual of the package (stationary breathers, reduced and
full forms; traveling breathers, shifted residual).  The caller supplies
``evaluate(x, jacobian) -> (R(x), dR/dx or None)``; the driver takes

* **pseudo-inverse steps** ``dx = -J^+ R`` from the SVD of ``J``, dropping singular values
  ``<= rcond * sigma_max``.  A multiplier close to +1 (slow modulation; the time shift or
  translation of an unmodulated traveling breather) makes ``J`` nearly singular along one
  or two directions, along which the minimum-norm step does not move;
* **damping**: a step that does not lower ``max |R|`` is halved up to 6 times;
* **chord steps**: once ``max |R| < chord_below`` and falling fast the last Jacobian is
  reused (residual-only integrations); a stale Jacobian that fails is refreshed;
* **round-off floor acceptance**: when no damped step lowers ``max |R|`` any more and it is
  below ``accept_tol``, the orbit is accepted and the reason says so;
* **trivial-orbit rejection**: a "solution" with ``max |x| < 1e-6 * trivial_scale`` is the
  orbit ``u = p = 0`` (always a solution), reported as not converged;
* optional **phase conditions** ``C (x - anchor) = 0`` (rows of ``C``, e.g. the null
  directions of the Newton matrix at the previous point of a continuation): the step is
  then the least-squares solution of ``[J; C] dx = -[R; C (x - anchor)]``, which fixes the
  position along a continuous family of solutions instead of letting it drift.  Only the
  combinations of the given rows that are still free for the current Jacobian are imposed
  (``|J c| <= null_tol * sigma_max(J)``, from the SVD of ``J C^T``): a direction that a
  parameter change has pinned (the time shift once a modulation is switched on) is left to
  Newton, so the augmented system stays consistent.

The caller turns the :class:`NewtonResult` into its own status and advice.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import scipy.linalg

#: ``evaluate(x, jacobian)`` -> ``(R(x), J(x) or None)``.
Evaluate = Callable[[np.ndarray, bool], tuple[np.ndarray, "np.ndarray | None"]]

#: Relative size below which trivial states count as the orbit ``u = p = 0``.
TRIVIAL_FRACTION = 1e-6


class NewtonSettings(Protocol):
    """What :func:`newton_solve` reads from its options (e.g. ``ShootingOptions``)."""

    @property
    def tol(self) -> float: ...
    @property
    def accept_tol(self) -> float: ...
    @property
    def max_iter(self) -> int: ...
    @property
    def rcond(self) -> float: ...
    @property
    def chord_below(self) -> float: ...


@dataclass(frozen=True)
class NewtonResult:
    """What :func:`newton_solve` returns.

    Attributes
    ----------
    x : array
        Final unknowns.
    converged : bool
    reason : str
        What happened, in words.
    history : array
        ``max |R|`` (with the phase conditions, of ``[R; C (x - anchor)]``) at the start and
        after every accepted update.
    iterations, jacobian_evaluations : int
        Accepted updates; evaluations with the Jacobian.
    residual : array
        ``R`` at the final ``x`` (without the phase conditions).
    sigma_min : float
        Smallest singular value of the last fresh Newton matrix (``nan`` if none); with
        ``refresh_at_solution``, of ``J`` at the final ``x``.
    dropped : int
        Singular values ``<= rcond * sigma_max`` of that matrix (near-null directions).
    singular_values : array
        All singular values of ``J`` at the final ``x`` (descending) when they were
        computed there (``refresh_at_solution`` or no earlier SVD), else empty.
    null_vectors : array
        Right singular vectors of the dropped directions, as rows (``dropped x n``).
    trivial : bool
        The iteration went to the trivial orbit (``converged`` is then False).
    jacobian : array or None
        ``J`` at the final ``x`` when it was evaluated there (``refresh_at_solution``), else
        None; e.g. ``S_s M - I`` of a traveling orbit, whose ``S_s M`` is its Floquet operator.
    """

    x: np.ndarray
    converged: bool
    reason: str
    history: np.ndarray
    iterations: int
    jacobian_evaluations: int
    residual: np.ndarray
    sigma_min: float
    dropped: int
    singular_values: np.ndarray = field(default_factory=lambda: np.zeros(0))
    null_vectors: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    trivial: bool = False
    jacobian: np.ndarray | None = None


def pseudo_inverse_step(jac: np.ndarray, residual: np.ndarray, rcond: float
                        ) -> tuple[np.ndarray, float, int]:
    """Minimum-norm least-squares step ``-J^+ R``, the smallest singular value of ``J`` and
    the number of directions dropped (singular values ``<= rcond * sigma_max``)."""
    # LAPACK gesvd: the divide-and-conquer default (gesdd) with vectors is up to 50x slower
    # for these small matrices when the BLAS threads compete for the cores
    left, sigma, right_t = scipy.linalg.svd(jac, full_matrices=False, lapack_driver="gesvd",
                                            check_finite=False)
    keep = sigma > rcond * sigma[0]
    coeff = (left[:, :sigma.size].T @ residual)[keep] / sigma[keep]
    return -(right_t[keep].T @ coeff), float(sigma[-1]), int(np.count_nonzero(~keep))


def max_norm(residual: np.ndarray) -> float:
    """``max |R|``, ``inf`` when ``R`` has a non-finite entry."""
    if not np.all(np.isfinite(residual)):
        return math.inf
    return float(np.max(np.abs(residual))) if residual.size else 0.0


def free_combinations(jac: np.ndarray, rows: np.ndarray, null_tol: float) -> np.ndarray:
    """Orthonormal combinations ``c`` of ``rows`` with ``|J c| <= null_tol sigma_max(J)``."""
    basis, _ = np.linalg.qr(rows.T)
    _, sigma, right_t = np.linalg.svd(jac @ basis, full_matrices=False)
    scale = float(np.linalg.norm(jac, 2))
    keep = sigma <= null_tol * max(scale, np.finfo(float).tiny)
    return (right_t[keep] @ basis.T).reshape(-1, rows.shape[1])


def newton_solve(evaluate: Evaluate, x0: np.ndarray, options: NewtonSettings, *,
                 refresh_at_solution: bool = False, trivial_scale: float | None = None,
                 constraints: np.ndarray | None = None, anchor: np.ndarray | None = None,
                 null_tol: float = 1e-6, keep_null_vectors: bool = False) -> NewtonResult:
    """Solve ``R(x) = 0`` from ``x0`` (module docstring).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(x, jacobian)`` returning ``R(x)`` and, when ``jacobian`` is true, ``dR/dx``.
    x0 : array
        Starting unknowns.
    options : NewtonSettings
        ``tol, accept_tol, max_iter, rcond, chord_below``.
    refresh_at_solution : bool
        Evaluate a fresh Jacobian at the converged ``x`` (if the last one is stale) and take
        its SVD: the near-null directions of a full-form Newton matrix show only at the
        orbit itself.
    trivial_scale : float, optional
        Size of the seed; a converged ``x`` with ``max |x| < 1e-6 trivial_scale`` is rejected
        as the trivial orbit.
    constraints, anchor : arrays, optional
        Phase conditions ``C (x - anchor) = 0`` (``C`` of shape ``(k, n)``; ``anchor``
        defaults to ``x0``); only their combinations still free for the Jacobian at ``x0``
        are imposed (module docstring).
    null_tol : float
        Relative size of ``|J c|`` below which a constraint direction ``c`` counts as free.
    keep_null_vectors : bool
        Take the final SVD with its vectors in one go (the caller wants
        ``null_vectors``); otherwise the vectors are computed only when directions drop.
    """
    x = np.array(x0, dtype=float)
    given = None if constraints is None else np.atleast_2d(np.asarray(constraints, float))
    ref = x.copy() if anchor is None else np.asarray(anchor, dtype=float)
    rows = None

    def full(z: np.ndarray, jac: bool):
        r, j = evaluate(z, jac)
        if rows is None:
            return r, j, r
        aug_r = np.concatenate([r, rows @ (z - ref)])
        return aug_r, None if j is None else np.vstack([j, rows]), r

    if given is not None and given.size:
        plain, j0 = evaluate(x, True)
        picked = free_combinations(j0, given, null_tol)
        rows = picked if picked.shape[0] else None
        residual = plain if rows is None else np.concatenate([plain, rows @ (x - ref)])
        jac = j0 if rows is None else np.vstack([j0, rows])
    else:
        residual, jac, plain = full(x, True)

    jac_evals = 1
    fresh = True  # jac was computed at the current x (False: a reused chord Jacobian)
    history = [max_norm(residual)]
    sigma_min = math.nan
    dropped = 0
    iterations = 0
    converged = False
    floor = (f"at the round-off floor (<= accept_tol {options.accept_tol:.0e}, above tol "
             f"{options.tol:.0e})")
    while True:
        norm = history[-1]
        if not math.isfinite(norm):
            reason = "the orbit blew up (non-finite state) from this seed"
            break
        if norm <= options.tol:
            converged = True
            reason = f"max |R| = {norm:.2e} <= tol {options.tol:.0e}"
            break
        if iterations >= options.max_iter:
            converged = norm <= options.accept_tol
            reason = (f"max |R| = {norm:.2e} {floor}" if converged else
                      f"no convergence in {options.max_iter} updates (max |R| = {norm:.2e})")
            break
        if jac is None:
            _, jac, _ = full(x, True)
            jac_evals += 1
            fresh = True
        step, sigma, dropped_now = pseudo_inverse_step(jac, residual, options.rcond)
        if fresh:
            sigma_min, dropped = sigma, dropped_now
        lam = 1.0
        accepted = False
        # far from the solution the next update needs a fresh Jacobian anyway: compute it
        # with the trial's residual (one integration instead of two when the step is taken)
        with_jac = norm > math.sqrt(options.chord_below)
        j_trial = None
        for _ in range(7):
            trial = x + lam * step
            r_trial, j_trial, p_trial = full(trial, with_jac)
            jac_evals += int(with_jac)
            with_jac = False
            n_trial = max_norm(r_trial)
            if math.isfinite(n_trial) and n_trial < norm:
                accepted = True
                break
            lam *= 0.5
        if not accepted:
            if norm <= options.accept_tol:
                converged = True
                reason = f"max |R| = {norm:.2e} {floor}"
                break
            if not fresh:  # a stale chord Jacobian may be the culprit: retry with a fresh one
                jac = None
                continue
            reason = (f"Newton could not lower max |R| = {norm:.2e} (even with the step "
                      "damped 64 times)")
            break
        iterations += 1
        rate = n_trial / norm
        x, residual, plain = trial, r_trial, p_trial
        history.append(n_trial)
        # keep the Jacobian (chord step) only once the residual is small and falling fast
        if j_trial is not None:
            jac, fresh = j_trial, True
        elif n_trial < options.chord_below and rate < 0.1 and lam == 1.0:
            fresh = False
        else:
            jac = None
    stale = jac is None or not fresh
    singular_values = np.zeros(0)
    null_vectors = np.zeros((0, x.size))
    if converged and ((refresh_at_solution and stale) or (jac is None and math.isnan(sigma_min))):
        _, jac, _ = full(x, True)
        jac_evals += 1
        fresh = True
    if converged and (refresh_at_solution or math.isnan(sigma_min)):
        plain_jac = jac if rows is None else jac[:-rows.shape[0]]
        if keep_null_vectors:
            _, sigma_all, right_t = scipy.linalg.svd(plain_jac, lapack_driver="gesvd",
                                                     check_finite=False)
        else:
            sigma_all, right_t = np.linalg.svd(plain_jac, compute_uv=False), None
        sigma_min = float(sigma_all[-1])
        dropped = int(np.count_nonzero(sigma_all <= options.rcond * sigma_all[0]))
        singular_values = sigma_all
        if dropped:
            if right_t is None:
                right_t = scipy.linalg.svd(plain_jac, lapack_driver="gesvd",
                                           check_finite=False)[2]
            null_vectors = right_t[-dropped:]
    final_jacobian = None
    if converged and refresh_at_solution and fresh and jac is not None:
        final_jacobian = jac if rows is None else jac[:-rows.shape[0]]
    trivial = False
    if converged and trivial_scale is not None:
        size = float(np.max(np.abs(x))) if x.size else 0.0
        if size < TRIVIAL_FRACTION * max(trivial_scale, 1e-300):
            converged, trivial = False, True
            reason = (f"converged to the trivial orbit u = p = 0 (max |x0| = {size:.1e}), not "
                      "to a breather")
    return NewtonResult(x, converged, reason, np.asarray(history), iterations, jac_evals,
                        np.asarray(plain), sigma_min, dropped, singular_values, null_vectors,
                        trivial, final_jacobian)


__all__ = ["TRIVIAL_FRACTION", "Evaluate", "NewtonResult", "NewtonSettings", "max_norm",
           "newton_solve", "pseudo_inverse_step"]
