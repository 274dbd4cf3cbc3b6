"""The one contract every periodic orbit meets: :class:`PeriodicOrbit`.

A leaf of the orbits layer (it imports only the model): the stability and continuation
layers take an orbit by these members, never by a type test on a class (DESIGN.md,
"Contracts that cross layers").  An orbit is a solution ``x(t) = (u(t), p(t))`` with

.. math::

    u_{n+s}(t_0 + T) = u_n(t_0), \\qquad p_{n+s}(t_0 + T) = p_n(t_0), \\qquad t_0 = 0,

on the time grid of ``n_steps`` steps of the splitting ``scheme`` over ``T`` (the
``period``); ``s`` is the ``shift`` (0 for a stationary orbit, the step of a traveling
one, whose ``period`` is its fundamental time ``T_F``).  ``symmetry`` names the reversor
(``"in"``: ``p(0) = 0``, ``"quad"``: ``u(0) = 0``) when the orbit is time-reversible
about ``t = 0``, else ``None``; ``center`` is the site the localization is measured
around.

Implemented by :class:`~floquet_breathers.orbits.Breather`,
:class:`~floquet_breathers.orbits.TravelingBreather` and
:class:`~floquet_breathers.continuation.BranchPoint` (which carries its lattice and grid
in an :class:`OrbitContext`, because the lattice changes along a branch).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from floquet_breathers.model.params import LatticeParams


@runtime_checkable
class PeriodicOrbit(Protocol):
    """A (shift-)periodic orbit of the lattice: state, period, time grid, scheme,
    symmetry, centre and model (read-only members).

    ``n_steps`` is the solver's number of steps over ``period`` (the orbit is periodic
    on that grid); ``0`` when the solver had no time grid (harmonic balance), and then
    the default grid of the consumer is used.
    """

    @property
    def params(self) -> LatticeParams: ...
    @property
    def u0(self) -> np.ndarray: ...
    @property
    def p0(self) -> np.ndarray: ...
    @property
    def period(self) -> float: ...
    @property
    def n_steps(self) -> int: ...
    @property
    def scheme(self) -> str: ...
    @property
    def symmetry(self) -> str | None: ...
    @property
    def center(self) -> int | None: ...
    @property
    def shift(self) -> int: ...


@dataclass(frozen=True)
class OrbitContext:
    """What a bare state needs besides ``(u0, p0, period, n_steps)`` to be a
    :class:`PeriodicOrbit`: the lattice (at this point of a branch), the splitting
    scheme, the reversor, the centre site (``None``: the site of largest
    ``u0^2 + p0^2``) and the shift ``s`` (0: stationary)."""

    params: LatticeParams
    scheme: str
    symmetry: str | None = None
    center: int | None = None
    shift: int = 0


class ContextMembers:
    """The protocol's ``params``, ``scheme``, ``symmetry``, ``center`` and ``shift`` read
    from a ``context`` attribute (an :class:`OrbitContext` or ``None``).

    Without a context the members raise ``AttributeError``, so the object is then not a
    :class:`PeriodicOrbit` (``isinstance`` is False) rather than a wrong one.
    """

    context: OrbitContext | None

    def _orbit_context(self, member: str) -> OrbitContext:
        if self.context is None:
            raise AttributeError(
                f"{type(self).__name__}.{member}: no OrbitContext (lattice, scheme, reversor, "
                "centre, shift), e.g. it was read from a file; give it one with "
                "dataclasses.replace(obj, context=OrbitContext(...))")
        return self.context

    @property
    def params(self) -> LatticeParams:
        """The lattice of the orbit."""
        return self._orbit_context("params").params

    @property
    def scheme(self) -> str:
        """Splitting scheme of the orbit's time grid."""
        return self._orbit_context("scheme").scheme

    @property
    def symmetry(self) -> str | None:
        """Reversor of the half-period reduction, or ``None``."""
        return self._orbit_context("symmetry").symmetry

    @property
    def center(self) -> int | None:
        """Centre site of the localization measure."""
        return self._orbit_context("center").center

    @property
    def shift(self) -> int:
        """Step ``s`` of a traveling orbit (0: stationary)."""
        return self._orbit_context("shift").shift


@dataclass(frozen=True, eq=False)
class StateOrbit(ContextMembers):
    """A :class:`PeriodicOrbit` from a bare state ``(u0, p0)`` at ``t0`` (the raw-state
    form of the stability functions); ``t0`` is the initial time (the modulation phase
    there matters), 0 for the protocol's orbits.  ``n_steps = 0``: default grid."""

    u0: np.ndarray
    p0: np.ndarray
    period: float
    n_steps: int
    context: OrbitContext | None
    t0: float = 0.0

    @classmethod
    def of(cls, orbit: PeriodicOrbit) -> StateOrbit:
        """The state, grid and context of any :class:`PeriodicOrbit` (``t0`` kept when
        it has one, else 0)."""
        if isinstance(orbit, StateOrbit):
            return orbit
        return cls(orbit.u0, orbit.p0, orbit.period, orbit.n_steps,
                   OrbitContext(orbit.params, orbit.scheme, orbit.symmetry, orbit.center,
                                orbit.shift), 0.0)


__all__ = ["ContextMembers", "OrbitContext", "PeriodicOrbit", "StateOrbit"]
