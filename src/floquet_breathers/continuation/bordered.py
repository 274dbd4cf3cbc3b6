"""The orbit equations with the parameter as an unknown: bordered Newton and tangents.

A family of periodic orbits is the solution set of ``R(x, s) = 0`` in the unknowns
``z = (x, s)``: ``x`` the shooting unknowns of the family's form (reduced: ``u0`` or
``p0``; full and traveling: ``(u0, p0)``), ``s`` the continuation parameter, on a time
grid of ``n_steps`` steps per period held fixed while one point is corrected (so
``R`` is a smooth function of ``s``; for ``s = wb`` the step ``dt = T(wb) / n_steps``
follows ``T``).  On the curve ``R = 0`` this module provides

* the **weighted norm** ``||dz||_W^2 = ds^2 + (w^2 / n) ||dx||^2`` (``n`` unknowns,
  ``w = ContinuationOptions.norm_weight``): the arclength counts the solution's change
  as a root-mean-square per unknown, so a family that changes fast at a nearly fixed
  parameter (a fold, a turn) is stepped in its solution, not in ``s``;
* :func:`solve_on_plane` - **bordered Newton**: ``R(x, s) = 0`` together with one
  linear condition ``<d, z - a>_W = 0`` (``d`` a direction, ``a`` a point), i.e. the
  Newton matrix

  .. math::

      \\begin{pmatrix} R_x & R_s \\\\ W d_x^T & d_s \\end{pmatrix},

  with ``R_x`` the exact tangent-map Jacobian of the shooting residual and ``R_s`` its
  derivative in the parameter by a central difference of the residual,
  ``(R(x, s + e) - R(x, s - e)) / 2e`` with ``e = 1e-6 max(1, |s|)`` (two residual-only
  integrations; truncation ``~e^2 R_sss``, round-off ``~1e-16 / e``, both far below what
  changes a Newton step's convergence, and the solution itself is exact: only ``R`` is
  driven to zero).  Pseudo-arclength correction is the plane through the predicted
  point perpendicular to the tangent; event location uses planes along a chord.  The
  step is the SVD pseudo-inverse step of :func:`floquet_breathers.orbits.newton_solve`
  (near-null directions of ``R_x`` at slow modulation are dropped, as in shooting);
* :func:`tangent` - the unit tangent ``t`` of the curve: ``[R_x R_s] t = 0`` with
  ``<t_prev, t>_W = 1`` (the bordered tangent), normalized in ``W`` and oriented along
  ``t_prev``.  Its parameter component ``t_s`` changes sign at a fold.

Phase conditions of a family (the free directions of a traveling orbit) are extra rows
``[C 0]`` in both systems.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from floquet_breathers.continuation.family import family_of
from floquet_breathers.continuation.options import ContinuationError, ContinuationOptions
from floquet_breathers.continuation.parameter import Problem, problem_at
from floquet_breathers.orbits.newton import NewtonResult, newton_solve, pseudo_inverse_step

#: Relative step of the central difference in the parameter.
FD_STEP = 1e-6


@dataclass(frozen=True)
class PathSystem:
    """``R(x, s)`` of one orbit family on a fixed time grid.

    Attributes
    ----------
    base : BreatherProblem or TravelingProblem
        The problem; ``parameter`` is set to ``s`` on it (:func:`.parameter.problem_at`).
    parameter : str
    form : str
        Shooting form of the unknowns (``reduced``, ``full``, ``shifted``).
    n_steps : int
        Integration steps per period (held fixed).
    scheme : str
    phase_rows : array or None
        Phase conditions ``C`` on ``x`` (traveling orbits: the previous free directions).
    weight : float
        ``w`` of the weighted norm.
    """

    base: Problem
    parameter: str
    form: str
    n_steps: int
    scheme: str
    phase_rows: np.ndarray | None = None
    weight: float = 1.0

    @classmethod
    def create(cls, base: Problem, parameter: str, form: str, value: float,
               options: ContinuationOptions, phase_rows: np.ndarray | None = None,
               n_steps: int | None = None) -> PathSystem:
        """The system with the time grid of the problem at ``value`` (unless given)."""
        family = family_of(base)
        if n_steps is None:
            n_steps = family.steps(problem_at(base, parameter, value), options)
        rows = None if phase_rows is None or not np.asarray(phase_rows).size else (
            np.atleast_2d(np.asarray(phase_rows, float)))
        return cls(base, parameter, form, int(n_steps), options.shooting.scheme, rows,
                   float(options.norm_weight))

    # -- the equations ----------------------------------------------------------------------
    def problem(self, value: float) -> Problem:
        return problem_at(self.base, self.parameter, value)

    def unknowns(self, u0: np.ndarray, p0: np.ndarray) -> np.ndarray:
        return family_of(self.base).unknowns(self.base, u0, p0, self.form)

    def state(self, x: np.ndarray, value: float) -> tuple[np.ndarray, np.ndarray]:
        return family_of(self.base).state(self.problem(value), x, self.form)

    def residual(self, x: np.ndarray, value: float, jacobian: bool
                 ) -> tuple[np.ndarray, np.ndarray | None]:
        """``R(x, s)`` and ``R_x`` (exact tangent map) when asked."""
        return family_of(self.base).residual(self.problem(value), x, self.form, self.n_steps,
                                             jacobian, self.scheme)

    def parameter_derivative(self, x: np.ndarray, value: float) -> np.ndarray:
        """``R_s`` by the central difference of the module docstring; at the edge of the
        parameter's range (e.g. ``d2 = 0``) the second-order one-sided difference
        ``(-3 R(s) + 4 R(s + e) - R(s + 2e)) / 2e`` into the range."""
        e = FD_STEP * max(1.0, abs(value))
        try:
            plus, _ = self.residual(x, value + e, False)
            minus, _ = self.residual(x, value - e, False)
            return (plus - minus) / (2.0 * e)
        except ContinuationError:  # one side is outside the range: go into it
            pass
        sign = 1.0
        try:
            self.problem(value + 2 * e)
        except ContinuationError:
            sign = -1.0
        here, _ = self.residual(x, value, False)
        one, _ = self.residual(x, value + sign * e, False)
        two, _ = self.residual(x, value + 2 * sign * e, False)
        return sign * (-3.0 * here + 4.0 * one - two) / (2.0 * e)

    def weights(self, size: int) -> np.ndarray:
        """Diagonal of ``W`` for ``z`` of length ``size`` (``n`` unknowns and ``s``)."""
        n = size - 1
        return np.concatenate([np.full(n, self.weight ** 2 / max(n, 1)), [1.0]])

    def norm(self, dz: np.ndarray) -> float:
        return float(math.sqrt(float(np.sum(self.weights(dz.size) * dz * dz))))

    def full_jacobian(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``R`` and ``[R_x R_s]`` at ``z`` (with the phase rows appended)."""
        x, s = z[:-1], float(z[-1])
        r, jx = self.residual(x, s, True)
        rs = self.parameter_derivative(x, s)
        jac = np.column_stack([jx, rs])
        if self.phase_rows is not None:
            jac = np.vstack([jac, np.column_stack([self.phase_rows,
                                                   np.zeros(self.phase_rows.shape[0])])])
            r = np.concatenate([r, np.zeros(self.phase_rows.shape[0])])
        return r, jac


def solve_on_plane(system: PathSystem, z0: np.ndarray, direction: np.ndarray,
                   anchor: np.ndarray, options: ContinuationOptions,
                   phase_anchor: np.ndarray | None = None) -> NewtonResult:
    """Bordered Newton for ``R(x, s) = 0``, ``<direction, z - anchor>_W = 0`` from ``z0``.

    The phase rows (if any) are imposed as ``C (x - phase_anchor) = 0`` (default: the
    ``x`` of ``z0``).  Returns the :class:`~floquet_breathers.orbits.newton.NewtonResult`
    on the unknowns ``z = (x, s)``; a parameter value outside its range counts as a
    non-finite residual (Newton damps the step).
    """
    w_dir = system.weights(z0.size) * direction
    ref_x = np.asarray(z0[:-1] if phase_anchor is None else phase_anchor, float)
    rows = system.phase_rows

    def evaluate(z: np.ndarray, jac: bool):
        x, s = z[:-1], float(z[-1])
        try:
            r, jx = system.residual(x, s, jac)
        except ContinuationError:  # s outside the parameter's range
            return np.full(x.size + 1, np.inf), None
        extra = [float(w_dir @ (z - anchor))]
        r_full = np.concatenate([r, extra] if rows is None else [r, rows @ (x - ref_x), extra])
        if not jac or jx is None:
            return r_full, None
        rs = system.parameter_derivative(x, s)
        top = np.column_stack([jx, rs])
        blocks = [top] if rows is None else [top, np.column_stack(
            [rows, np.zeros(rows.shape[0])])]
        blocks.append(w_dir[None, :])
        return r_full, np.vstack(blocks)

    return newton_solve(evaluate, np.asarray(z0, float), options.shooting)


def tangent(system: PathSystem, z: np.ndarray, previous: np.ndarray,
            jacobian: np.ndarray | None = None) -> np.ndarray:
    """Unit tangent (in ``W``) of ``R = 0`` at ``z``, oriented along ``previous``.

    Solves ``[R_x R_s; W previous^T] t = [0; 1]`` by the pseudo-inverse (module
    docstring); ``jacobian`` is ``[R_x R_s]`` at ``z`` when already known.
    """
    if jacobian is None:
        _, jacobian = system.full_jacobian(z)
    w = system.weights(z.size)
    border = np.vstack([jacobian, (w * previous)[None, :]])
    rhs = np.zeros(border.shape[0])
    rhs[-1] = 1.0
    step, _, _ = pseudo_inverse_step(border, -rhs, 1e-12)
    t = step / system.norm(step)
    if float(np.sum(w * t * previous)) < 0:
        t = -t
    return t


def initial_tangent(size: int, direction: float) -> np.ndarray:
    """The parameter axis ``(0, .., 0, +-1)``: the tangent guess at a first point."""
    t = np.zeros(size)
    t[-1] = 1.0 if direction >= 0 else -1.0
    return t


def point_z(system: PathSystem, point: Any) -> np.ndarray:
    """``z = (x, s)`` of a stored branch point."""
    return np.concatenate([system.unknowns(point.u0, point.p0), [float(point.value)]])



__all__ = ["FD_STEP", "PathSystem", "initial_tangent", "point_z", "solve_on_plane", "tangent"]
