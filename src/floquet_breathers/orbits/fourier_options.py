"""Numerical options of the Fourier (harmonic-balance) solver: :class:`FourierOptions`.

The counterpart of :class:`~floquet_breathers.orbits.shooting.ShootingOptions` for
:func:`~floquet_breathers.orbits.harmonic_balance.solve_harmonic_balance_raw`, which
solves ``R_k = -(k w)^2 c_k - P_k[F(u(t), t)] = 0`` for the Fourier coefficients of a
time-reversible orbit, ``w = 2 pi / T`` (plus the damping ``gamma (D c)_k`` for a damped
orbit in the full cosine-and-sine basis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

#: Harmonics of wb kept by default (paper Sec. 4.C: k_m = 15).
DEFAULT_HARMONICS_OF_WB = 15


class HarmonicBalanceError(ValueError):
    """An input the harmonic-balance solver cannot treat; the message says what to do."""


@dataclass(frozen=True)
class FourierOptions:
    """Numerical options of harmonic balance.

    Attributes
    ----------
    n_harmonics : int, "auto" or None
        K.  ``None``: ``harmonics_of_wb m_b + 2 m_m`` with ``m_b = wb T / 2 pi``.
        ``"auto"``: start there and raise K by 35 % (re-solving from the previous
        coefficients) until the truncation estimate is <= ``truncation_tol`` or K reaches
        ``max_harmonics``.
    tol : float
        Target for ``max |R|`` (the coefficient residual).
    max_iter : int
        Newton steps at most (per K).
    oversampling : float
        AFT grid ``M >= oversampling (K + 1)`` samples (>= 3 avoids aliasing).
    harmonics_of_wb : int
        Harmonics of wb in the default K (15 as in the paper).
    truncation_tol, max_harmonics : float, int
        Stop of ``n_harmonics="auto"``.
    linear_solver : {"dense", "block", "sparse"}, optional
        How Newton's linear systems are solved; default dense up to 800 unknowns, else
        block elimination around the ring.
    max_halvings : int
        Step halvings of the backtracking line search before giving up.
    max_memory_gb : float
        Refuse (:class:`HarmonicBalanceError`) a K whose linear solve would need more.
    """

    n_harmonics: int | str | None = None
    tol: float = 1e-13
    max_iter: int = 30
    oversampling: float = 4.0
    harmonics_of_wb: int = DEFAULT_HARMONICS_OF_WB
    truncation_tol: float = 1e-13
    max_harmonics: int = 1200
    linear_solver: str | None = None
    max_halvings: int = 12
    max_memory_gb: float = 2.0

    def __post_init__(self) -> None:
        if not (isinstance(self.tol, int | float) and self.tol > 0
                and isinstance(self.max_iter, int) and self.max_iter >= 0):
            raise HarmonicBalanceError(f"need tol > 0 and max_iter >= 0, got {self.tol!r}, "
                                       f"{self.max_iter!r}")
        # imported here: the solver's module (scipy.sparse) loads only with harmonic balance
        from floquet_breathers.orbits.fourier_system import LINEAR_SOLVERS

        if self.linear_solver is not None and self.linear_solver not in LINEAR_SOLVERS:
            raise HarmonicBalanceError(f"linear_solver must be one of {LINEAR_SOLVERS} or None, "
                                       f"got {self.linear_solver!r}")
        if not (self.max_memory_gb > 0 and math.isfinite(self.max_memory_gb)):
            raise HarmonicBalanceError(f"max_memory_gb must be a positive number, got "
                                       f"{self.max_memory_gb!r}")

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The option names (the keywords the solver's entry maps onto them)."""
        return tuple(f.name for f in fields(cls))


__all__ = ["DEFAULT_HARMONICS_OF_WB", "FourierOptions", "HarmonicBalanceError"]
