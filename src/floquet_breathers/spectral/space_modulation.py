"""Static modulation (Omega = 0, h = 2 pi j / L): Bloch bands and perturbation theory.

Paper App. ``app:onlyspacededuction``.  The linear equations are
``u_n'' = -(omega0^2 + delta cos(h n + phi)) u_n + kappa (u_{n+1} + u_{n-1} - 2 u_n)``;
normal modes ``u_n = U_n exp(-i w t)`` solve ``D U = w^2 U`` with the dynamical matrix

.. math::

    D_{nn'} = (\\omega_0^2 + 2\\kappa + \\delta\\cos(h n + \\phi))\\,\\delta_{nn'}
              - \\kappa(\\delta_{n',n+1} + \\delta_{n',n-1}).

Exact Bloch bands.  If ``h/2 pi = j/L`` (reduced fraction), ``D`` commutes with
``n -> n + L`` and ``U_n = exp(i q n) sum_{l} B_l exp(i l h n)`` over ``L`` consecutive
harmonics ``l`` (wave numbers ``q + l h``, taken cyclically because ``L h = 2 pi j``):

.. math::

    w^2 B_l = \\bar\\omega^2_{q + l h} B_l + \\tfrac{\\delta}{2}(B_{l+1} + B_{l-1}),
    \\qquad B_{l + L} \\equiv B_l,

with the hopping ``(delta/2) e^{-i phi}`` from ``l + 1`` to ``l`` and its conjugate back: an
``L x L`` Hermitian matrix per Bloch wave number ``q``.  Unlike the time-modulated case
(where ``phi`` is a shift of time) the static phase matters: the cycle of ``L`` hoppings
encloses a phase ``L phi``, i.e. where the lattice sites sit on the modulating wave.
Shifting ``phi`` by ``h`` (one site) or ``phi -> -phi`` (reflection) changes nothing.

First-order degenerate perturbation theory on a ring of ``N = R L`` sites (paper eqs.
``eq:diagonal`` and ``eq:bspread``): the degenerate pair ``|k>, |-k>`` of
``w^2 = bar w^2_{q_k}``, ``q_k = 2 pi k / N``, splits into ``bar w^2 + delta (a -+ |b|)``,

.. math::

    a = \\mathrm{Re}\\,\\frac1N \\sum_n e^{i (h n + \\phi)}, \\qquad
    b(q_k) = \\frac1N \\sum_n e^{2 i q_k n} \\cos(h n + \\phi),

(the paper has ``phi = 0``) and ``|b| = 1/2`` where ``2 q +- h = 0 (mod 2 pi)``:
``q = h/2, pi - h/2, pi + h/2, 2 pi - h/2`` (for ``0 < h < pi``).  At ``h = pi`` both
sums of ``b`` hit at once and ``|b| = |cos phi|`` (1 for the paper's ``phi = 0``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from floquet_breathers._repr import Displayed, number
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import ParameterError
from floquet_breathers.spectral._checks import (
    model_numbers,
    modulation_depth,
    real_number,
    wavenumbers,
)

KIND_SPLITTING = "SpaceModulationSplitting"

#: Largest Bloch period L accepted for h = 2 pi j / L.
MAX_BLOCH_PERIOD = 1000

#: Tolerance on |h / 2 pi - j / L| (mod 1) for h to count as commensurate.
COMMENSURATE_TOL = 1e-10


class IncommensurateModulationError(ParameterError):
    """h is not 2 pi j / L (or the ring size is not a multiple of L): no Bloch theorem applies."""


def bloch_period(h: float, max_period: int = MAX_BLOCH_PERIOD,
                 tol: float = COMMENSURATE_TOL) -> tuple[int, int]:
    """(j, L) with ``h = 2 pi j / L`` (mod 2 pi), ``0 <= j < L``, ``gcd(j, L) = 1``.

    The static modulation ``cos(h n)`` then has period ``L`` sites (``L = 1``: ``h = 0``,
    no symmetry breaking).

    Raises
    ------
    IncommensurateModulationError
        When ``h / 2 pi`` is not within ``tol`` of a fraction with denominator
        ``<= max_period``.
    """
    h = real_number("h", h)
    x = (h / (2 * math.pi)) % 1.0
    frac = Fraction(x).limit_denominator(max_period)
    error = abs(x - float(frac))
    error = min(error, abs(1.0 - error))
    if error > tol:
        raise IncommensurateModulationError(
            f"h = {h!r} is not 2 pi j / L for integers j, L <= {max_period} "
            f"(h / 2 pi = {x:.12g}); a static modulation needs a rational h / 2 pi for "
            "Bloch bands: use e.g. h = 2 pi / 3, or a finite ring (ring_dynamical_matrix)")
    j, L = frac.numerator % frac.denominator, frac.denominator
    return j, L


def centered_harmonics(L: int) -> np.ndarray:
    """The ``L`` harmonic labels ``l = -(L-1)//2 .. L//2`` used for the Bloch basis."""
    return np.arange(L) - (L - 1) // 2


def static_bloch_eigensystem(q: ArrayLike, kappa: float, delta: float, h: float,
                             omega0: float = 1.0, phi: float = 0.0, epsilon: float = 0.0
                             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact ``L``-band Bloch spectrum of the statically modulated chain (module docstring).

    Parameters
    ----------
    q : array_like, 1-D
        Bloch wave numbers (any real values; the spectrum has period ``2 pi / L``).
    kappa, delta, h, omega0 : float
        Coupling, modulation depth (``0 <= delta < omega0^2``), wave number
        ``h = 2 pi j / L``, on-site frequency.
    phi : float
        Phase of the modulation at site 0.
    epsilon : float
        Stiffness modulation of the bonds (``kappa_b = kappa (1 + epsilon cos(h (b + 1/2)
        + phi))``), which adds ``2 kappa epsilon sin(k_l/2) sin((k_l + h)/2)`` to the
        neighbour elements (see :mod:`floquet_breathers.spectral.hill`).

    Returns
    -------
    harmonics : (L,) int array
        Labels ``l`` of the basis (wave numbers ``q + l h``), see :func:`centered_harmonics`.
    w2 : (nq, L) array
        Eigenvalues ``w^2``, ascending.
    vectors : (nq, L, L) complex array
        Normalized eigenvectors ``B_l`` (columns), rows ordered as ``harmonics``.
    """
    kappa, omega0, _, h = model_numbers(kappa, omega0, 0.0, h)
    delta = modulation_depth(delta, omega0)
    phi = real_number("phi", phi)
    q = wavenumbers(q, one_dimensional=True)
    _, L = bloch_period(h)
    labels = centered_harmonics(L)
    matrix = np.zeros((q.size, L, L), complex)
    idx = np.arange(L)
    matrix[:, idx, idx] = omega0**2 + 2 * kappa * (1 - np.cos(q[:, None] + labels * h))
    # cyclic neighbours; for L = 1, 2 both neighbours coincide and the entries add up.  The
    # element to the next harmonic uses the unreduced wave numbers k and k + h.
    k = q[:, None] + labels * h
    forward = 0.5 * delta + 2.0 * kappa * epsilon * np.sin(0.5 * k) * np.sin(0.5 * (k + h))
    np.add.at(matrix, (slice(None), idx, (idx + 1) % L), forward * np.exp(-1j * phi))
    np.add.at(matrix, (slice(None), (idx + 1) % L, idx), forward * np.exp(1j * phi))
    w2, vectors = np.linalg.eigh(matrix)
    return labels, w2, vectors


def ring_dynamical_matrix(N: int, kappa: float, delta: float, h: float, omega0: float = 1.0,
                          phi: float = 0.0) -> np.ndarray:
    """The ``N x N`` dynamical matrix ``D`` of the statically modulated ring (module docstring).

    Works for any ``h`` (the ring need not be compatible with the modulation); its
    eigenvalues are the exact ``w^2`` of the finite ring.
    """
    N = _ring_size(N)
    kappa, omega0, _, h = model_numbers(kappa, omega0, 0.0, h)
    delta = modulation_depth(delta, omega0)
    phi = real_number("phi", phi)
    n = np.arange(N)
    matrix = np.diag(omega0**2 + 2 * kappa + delta * np.cos(h * n + phi))
    matrix[n, (n + 1) % N] -= kappa
    matrix[n, (n - 1) % N] -= kappa
    return matrix


def ring_bloch_wavenumbers(N: int, h: float) -> np.ndarray:
    """Bloch wave numbers ``q_r = 2 pi r / N``, ``r = 0 .. N/L - 1``, of a ring of ``N = R L``."""
    N = _ring_size(N)
    _, L = _ring_period(N, h)
    return 2 * math.pi * np.arange(N // L) / N


def ring_static_spectrum(N: int, kappa: float, delta: float, h: float,
                         omega0: float = 1.0, phi: float = 0.0) -> np.ndarray:
    """All ``N`` values ``w^2`` of the compatible ring from the Bloch bands, ascending.

    Each Bloch wave number of :func:`ring_bloch_wavenumbers` contributes its ``L``
    bands; together they are the spectrum of :func:`ring_dynamical_matrix`.
    """
    q = ring_bloch_wavenumbers(N, h)
    _, w2, _ = static_bloch_eigensystem(q, kappa, delta, h, omega0, phi)
    return np.sort(w2.ravel())


def split_points(h: float) -> np.ndarray:
    """Wave numbers in ``[0, 2 pi)`` where ``2 q +- h = 0 (mod 2 pi)`` (``|b| = 1/2``).

    For ``0 < h < pi`` these are ``h/2, pi - h/2, pi + h/2, 2 pi - h/2``; for ``h = pi``
    they coincide pairwise (``pi/2, 3 pi/2``); for ``h = 0 (mod 2 pi)`` there is no
    symmetry breaking and the array is empty.
    """
    h = real_number("h", h) % (2 * math.pi)
    if min(h, 2 * math.pi - h) < 1e-12:
        return np.zeros(0)
    cand = np.array([h / 2, math.pi - h / 2, math.pi + h / 2, 2 * math.pi - h / 2])
    cand = np.sort(cand % (2 * math.pi))
    keep = np.concatenate([[True], np.diff(cand) > 1e-12])
    return cand[keep]


def degenerate_matrix_elements(q: ArrayLike, N: int, h: float, phi: float = 0.0
                               ) -> tuple[float, np.ndarray]:
    """``(a, b(q))`` of paper eqs. ``eq:diagonal`` and ``eq:bspread`` on a ring of ``N`` sites.

    ``a = Re (1/N) sum_n exp(i (h n + phi))`` and
    ``b(q) = (1/N) sum_n exp(2 i q n) cos(h n + phi)``, ``n = 0 .. N-1`` (paper:
    ``phi = 0``).  The ring must be compatible with the modulation (``N`` a multiple of
    the Bloch period ``L``); then ``a = 0`` unless ``h = 0``.
    """
    N = _ring_size(N)
    _ring_period(N, h)
    h = real_number("h", h)
    phi = real_number("phi", phi)
    q = wavenumbers(q)
    n = np.arange(N)
    a = float(np.mean(np.cos(h * n + phi)))
    b = np.mean(np.exp(2j * q[..., None] * n) * np.cos(h * n + phi), axis=-1)
    return a, b


@dataclass(frozen=True, repr=False)
class SpaceModulationSplitting(Displayed):
    """First-order splitting of ``w^2`` on a compatible ring (module docstring).

    Attributes
    ----------
    N, kappa, delta, h, omega0, phi : model numbers
    q : (N,) array
        Ring wave numbers ``q_k = 2 pi k / N``.
    a : float
        Diagonal element (global shift ``delta a``).
    b : (N,) complex array
        Off-diagonal element ``<k|H1|-k>``.
    w2_unperturbed, w2_lower, w2_upper : (N,) arrays
        ``bar w^2(q_k)`` and ``bar w^2 + delta (a -+ |b|)``; at the non-degenerate
        ``q = 0, pi`` both are ``bar w^2 + delta a``.
    """

    N: int
    kappa: float
    delta: float
    h: float
    omega0: float
    phi: float
    q: np.ndarray
    a: float
    b: np.ndarray
    w2_unperturbed: np.ndarray
    w2_lower: np.ndarray
    w2_upper: np.ndarray

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        finite = bool(np.all(np.isfinite(self.w2_lower)) and np.all(np.isfinite(self.w2_upper)))
        split = float(np.max(self.splitting)) if np.size(self.splitting) else math.nan
        fields: list[tuple[str, Any]] = [
            ("N", self.N), ("kappa", number(self.kappa)), ("delta", number(self.delta)),
            ("h", number(self.h)), ("max_splitting", number(split, 4)),
            ("status", "'ok'" if finite else "'non-finite frequencies'")]
        rows = [("omega0, phi", f"{number(self.omega0)}, {number(self.phi)}"),
                ("a", number(self.a, 6)), ("wave numbers", int(np.size(self.q)))]
        return fields, rows

    @property
    def splitting(self) -> np.ndarray:
        """``w2_upper - w2_lower = 2 delta |b|`` (zero where nothing splits)."""
        return self.w2_upper - self.w2_lower

    def parameters(self) -> dict[str, Any]:
        return dict(N=self.N, kappa=self.kappa, delta=self.delta, h=self.h, omega0=self.omega0,
                    phi=self.phi)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write to an HDF5 result file (kind ``SpaceModulationSplitting``)."""
        arrays = dict(q=self.q, b=self.b, w2_unperturbed=self.w2_unperturbed,
                      w2_lower=self.w2_lower, w2_upper=self.w2_upper)
        return write_result(path, KIND_SPLITTING, arrays, self.parameters(),
                            extra_attrs={"a": self.a})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SpaceModulationSplitting:
        arrays, params, attrs = read_result(path, KIND_SPLITTING)
        return cls(N=int(params["N"]), kappa=float(params["kappa"]),
                   delta=float(params["delta"]), h=float(params["h"]),
                   omega0=float(params["omega0"]), phi=float(params["phi"]), q=arrays["q"],
                   a=float(attrs["a"]),
                   b=arrays["b"], w2_unperturbed=arrays["w2_unperturbed"],
                   w2_lower=arrays["w2_lower"], w2_upper=arrays["w2_upper"])


def first_order_splitting(N: int, kappa: float, delta: float, h: float,
                          omega0: float = 1.0, phi: float = 0.0) -> SpaceModulationSplitting:
    """Degenerate first-order perturbation theory of paper App. ``app:onlyspacededuction``.

    ``w^2 = bar w^2(q_k) + delta (a -+ |b(q_k)|)`` on the ring ``q_k = 2 pi k / N``; at
    ``q_k = -q_k`` (``k = 0, N/2``) the level is not degenerate and moves by ``delta a``.
    Requires ``h = 2 pi j / L`` and ``N`` a multiple of ``L``.
    """
    N = _ring_size(N)
    kappa, omega0, _, h = model_numbers(kappa, omega0, 0.0, h)
    delta = modulation_depth(delta, omega0)
    k = np.arange(N)
    q = 2 * math.pi * k / N
    a, b = degenerate_matrix_elements(q, N, h, phi)
    w2 = omega0**2 + 2 * kappa * (1 - np.cos(q))
    self_conjugate = (2 * k) % N == 0
    spread = np.where(self_conjugate, 0.0, np.abs(b))
    return SpaceModulationSplitting(N=N, kappa=kappa, delta=delta, h=h, omega0=omega0,
                                    phi=float(phi), q=q,
                                    a=a, b=b, w2_unperturbed=w2,
                                    w2_lower=w2 + delta * (a - spread),
                                    w2_upper=w2 + delta * (a + spread))


def _ring_size(N: Any) -> int:
    if isinstance(N, bool) or not isinstance(N, int | np.integer | float) or \
            not float(N).is_integer() or N < 3:
        raise ParameterError(f"N must be an integer >= 3 (sites of the ring), got {N!r}")
    return int(N)


def _ring_period(N: int, h: float) -> tuple[int, int]:
    j, L = bloch_period(h)
    if N % L:
        raise IncommensurateModulationError(
            f"the ring of N = {N} sites is not compatible with h = 2 pi {j}/{L}: N must be a "
            f"multiple of the modulation period L = {L} (e.g. N = {L * max(1, round(N / L))})")
    return j, L
