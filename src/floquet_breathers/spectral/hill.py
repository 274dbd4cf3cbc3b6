"""Exact Floquet-Bloch phonon bands of the space-time modulated linear chain (Hill problem).

The linear lattice ``u_n'' = -(omega0^2 + delta cos(h n - Omega t + phi)) u_n + kappa Lap u_n``
(paper eq. ``linearscaled``) has Floquet-Bloch solutions (paper App. ``app:space-time``)

.. math::

    u_n(t) = e^{i(q n - \\omega t)} \\sum_{m=-M}^{M} A_m e^{i m (h n - \\Omega t)},

so harmonic ``m`` has wave number ``q + m h`` and frequency ``w + m Omega``.  Inserting it,

.. math::

    (\\omega + m\\Omega)^2 A_m = \\bar\\omega^2_{q + m h} A_m
        + c_{m, m+1} A_{m+1} + c_{m, m-1} A_{m-1},
    \\qquad \\bar\\omega^2_k = \\omega_0^2 + 2\\kappa(1 - \\cos k),

    c_{m, m \\pm 1} = \\tfrac{\\delta}{2}
        + 2 \\kappa \\epsilon \\sin\\tfrac{q + m h}{2} \\sin\\tfrac{q + (m \\pm 1) h}{2},

with ``delta`` the on-site depth and ``epsilon`` the stiffness modulation of the bonds,
``kappa_b = kappa (1 + epsilon cos(h (b + 1/2) - Omega t + phi))`` (the modulation at the
bond's midpoint makes the coupling term symmetric).  This is a quadratic eigenvalue
problem ``[(w + D)^2 - K] A = 0`` with ``D = Omega diag(m)`` and
``K`` the real symmetric tridiagonal matrix above (for ``Omega > 0`` the phase ``phi`` is
a shift of time, i.e. the gauge ``A_m -> e^{i m phi} A_m``, and drops out).  With
``B = (w + D) A`` it is the ordinary eigenproblem of size ``2(2M+1)``

.. math::

    \\omega \\begin{pmatrix} A \\\\ B \\end{pmatrix}
      = \\begin{pmatrix} -D & I \\\\ K & -D \\end{pmatrix}
        \\begin{pmatrix} A \\\\ B \\end{pmatrix},

solved for all ``q`` at once (batched ``numpy.linalg.eig``).

Eigenvalues are real or come in conjugate pairs (the problem is Hermitian); a complex
pair is a parametric-instability tongue with growth rate ``|Im w|``.  Each mode has a
Krein sign, the sign of ``sum_m (w + m Omega) |A_m|^2`` (+1 for the positive-frequency
branch, the convention of docs/conventions.rst); a complex pair is a collision of a + and a - mode.
We split the ``2(2M+1)`` modes into the two branches (complex pairs: ``Im w > 0`` to the
+ branch) and, within each branch, label the modes by harmonic ``m`` with a maximum
weight assignment of ``|A_m|^2`` (a one-to-one labelling that follows the first-order
band ``w ~ -m Omega + s bar w_{q + m h}`` of each mode, also through avoided crossings).

Weights.  An XTDFT of a thermal run shows mode ``(q, w)`` at ``(q + m h, w + m Omega)``
with relative intensity ``|A_m|^2`` (``sum_m |A_m|^2 = 1``); the intensity of the
replica drawn at ``(q, w)`` itself is ``|A_0|^2`` (:attr:`FloquetBlochBands.visibility`),
which is small for ``m != 0`` replicas, roughly ``(delta / 4 w Omega |m|)^(2|m|)`` /
``|m|!^2`` when ``Omega`` is large compared with the band width.

Zone folding.  Shifting ``q -> q + h``, ``w -> w + Omega``, ``A_m -> A_{m+1}`` maps
solutions to solutions, and the Floquet multiplier over ``T = 2 pi / Omega`` of a mode is
``exp(-i w T)``, unchanged by ``w -> w + Omega``: :attr:`FloquetBlochBands.folded_quasi_frequencies`
is ``Re w mod Omega`` in ``[0, Omega)``.  The two modes labelled ``m = 0`` at ``q`` (one
per branch) are the ones a ring mode of wave number ``q`` contributes to the monodromy
matrix (:meth:`FloquetBlochBands.floquet_multipliers`).

Damping.  With a uniform viscous damping ``u'' + gamma u' = ...`` the substitution
``u = exp(-gamma t / 2) v`` removes the first derivative exactly,

.. math::

    \\ddot v_n = -(\\omega_0^2 - \\gamma^2/4 + \\delta\\cos(h n - \\Omega t + \\phi)) v_n
        + \\kappa \\,\\mathrm{Lap}\\, v_n ,

the undamped problem with the on-site stiffness lowered by ``gamma^2/4`` (``D``, ``c`` and
the bonds unchanged).  So the damped lattice's exponents are ``w - i gamma/2`` with ``w``
the quasi-frequencies of that undamped problem (stored in ``frequencies``, labelled and
weighted as above), its growth rates are ``|Im w| - gamma/2`` and its multipliers
``exp(-i w T - gamma T/2)``.  This holds exactly for one damping at every site (a
per-site damping does not factor out) and needs ``gamma < 2 omega0`` (every unmodulated
mode underdamped, so the equivalent stiffness stays positive).  The tongue thresholds
(the depth at which ``|Im w| = gamma/2``) are :mod:`floquet_breathers.spectral.damped_tongues`.

``Omega = 0``.  Harmonics ``m`` and ``m + L`` then coincide on the lattice
(``h = 2 pi j / L``), the truncated Hill matrix would be degenerate, and the problem is
the static ``L``-band Bloch problem of :mod:`floquet_breathers.spectral.space_modulation`,
which :func:`floquet_bloch_bands` calls instead (an irrational ``h / 2 pi`` is an error;
there the phase ``phi`` does matter).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linear_sum_assignment

from floquet_breathers._repr import Displayed, number
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import ParameterError
from floquet_breathers.spectral._checks import (
    branch_sign,
    model_numbers,
    modulation_depth,
    real_number,
    wavenumbers,
)
from floquet_breathers.spectral.space_modulation import bloch_period, static_bloch_eigensystem

KIND = "FloquetBlochBands"

#: |Im w| below this (times max(1, |w|)) counts as a real quasi-frequency.  Near a
#: collision of two modes eig resolves w only to ~sqrt(machine eps) ~ 1e-8.
DEFAULT_GROWTH_TOL = 1e-8

#: Weight on the truncation edge |m| = M above which a mode counts as not converged.
EDGE_TOL = 1e-12

#: Largest number of harmonics chosen automatically.
MAX_AUTO_HARMONICS = 120


def suggest_harmonics(delta: float, Omega: float, omega0: float = 1.0, kappa: float = 0.0,
                      orders: int = 3, tol: float = 1e-16, epsilon: float = 0.0) -> int:
    """A truncation ``M`` for which replicas ``|m| <= orders`` are converged to ~``tol``.

    Away from resonances the harmonics of a mode decay like the Bessel functions
    ``J_k(beta)`` of the phase-modulation index ``beta = delta / (2 omega0 Omega)``, i.e.
    like ``(beta/2)^k / k!``.  When ``Omega`` is below the band width the diagonal of the
    Hill problem, ``(w + m Omega)^2 - bar w^2_{q + m h}``, comes back near zero for up to
    ``r = 2 kappa / (omega0 Omega)`` further harmonics (a Wannier-Stark ladder whose
    steps ``2 omega0 Omega`` are smaller than the band of ``bar w^2``, of width
    ``4 kappa``), which widens the decay by about ``r``.  Returns
    ``M = orders + ceil(r) + k`` with the smallest ``k >= 4`` where the Bessel bound is
    below ``tol``.  Raises when ``M`` would exceed ``MAX_AUTO_HARMONICS`` (very slow
    modulation: give ``n_harmonics`` explicitly).  A stiffness modulation ``epsilon``
    couples harmonics with strength up to ``2 kappa epsilon``: it counts as a depth
    ``delta + 4 kappa epsilon``.
    """
    if Omega <= 0:
        return orders
    beta = (delta + 4 * kappa * epsilon) / (2 * omega0 * Omega)
    base = orders + math.ceil(2 * kappa / (omega0 * Omega))
    k, term = 0, 1.0
    while term > tol or k < 4:
        k += 1
        term *= (beta / 2) / k
        if base + k > MAX_AUTO_HARMONICS:
            raise ParameterError(
                f"Omega = {Omega:g} is so slow (delta / (2 omega0 Omega) = {beta:.3g}, "
                f"2 kappa / (omega0 Omega) = {2 * kappa / (omega0 * Omega):.3g}) that more "
                f"than {MAX_AUTO_HARMONICS} harmonics are needed; pass n_harmonics "
                "explicitly (cost grows like M^3 per q)")
    return base + k


def equivalent_frequency(omega0: float, damping: float) -> float:
    """``sqrt(omega0^2 - gamma^2/4)``: the on-site frequency of the undamped problem that
    ``u = exp(-gamma t/2) v`` maps the damped one to (module docstring).

    Raises :class:`ParameterError` unless ``0 <= gamma < 2 omega0`` (underdamped).
    """
    if damping < 0:
        raise ParameterError(f"damping must be >= 0 (gamma of u'' + gamma u'), got {damping}")
    if damping >= 2 * omega0:
        raise ParameterError(
            f"damping = {damping:g} must be < 2 omega0 = {2 * omega0:g} (underdamped on-site "
            "modes, where u = exp(-gamma t/2) v maps the damped lattice to an undamped one); "
            "use a smaller damping")
    if damping == 0:  # keep the undamped problem bit for bit
        return omega0
    return math.sqrt(omega0**2 - 0.25 * damping**2)


def coupling_elements(k: np.ndarray, h: float, delta: float, kappa: float, epsilon: float
                      ) -> np.ndarray:
    """``c_{m, m+1} = delta/2 + 2 kappa epsilon sin(k/2) sin((k + h)/2)`` for wave numbers
    ``k = q + m h`` of harmonic ``m`` (module docstring; ``k`` unreduced)."""
    return 0.5 * delta + 2.0 * kappa * epsilon * np.sin(0.5 * k) * np.sin(0.5 * (k + h))


def hill_matrices(q: np.ndarray, kappa: float, delta: float, Omega: float, h: float,
                  n_harmonics: int, omega0: float = 1.0, epsilon: float = 0.0
                  ) -> tuple[np.ndarray, np.ndarray]:
    """``K`` (nq, 2M+1, 2M+1) and ``D`` (2M+1,) of the Hill problem (module docstring)."""
    m = np.arange(-n_harmonics, n_harmonics + 1)
    size = m.size
    stiffness = np.zeros((q.size, size, size))
    idx = np.arange(size)
    k = q[:, None] + m * h
    stiffness[:, idx, idx] = omega0**2 + 2 * kappa * (1 - np.cos(k))
    upper = coupling_elements(k[:, :-1], h, delta, kappa, epsilon)
    stiffness[:, idx[:-1], idx[1:]] = upper
    stiffness[:, idx[1:], idx[:-1]] = upper
    return stiffness, Omega * m.astype(float)


def companion_matrix(stiffness: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """Linearization ``[[-D, I], [K, -D]]`` of ``[(w + D)^2 - K] A = 0``, batched over q."""
    nq, size, _ = stiffness.shape
    out = np.zeros((nq, 2 * size, 2 * size))
    idx = np.arange(size)
    out[:, idx, idx] = -shift
    out[:, idx + size, idx + size] = -shift
    out[:, idx, idx + size] = 1.0
    out[:, size:, :size] = stiffness
    return out


@dataclass(frozen=True, repr=False)
class FloquetBlochBands(Displayed):
    """Exact Floquet-Bloch bands on a grid of wave numbers (module docstring).

    Modes are columns ``j = 0 .. 2K-1`` (``K = 2M+1``, or ``L`` for ``Omega = 0``): the
    first ``K`` are the positive branch labelled ``m = harmonics[j]``, the next ``K`` the
    negative branch labelled ``m = harmonics[j - K]``.

    Attributes
    ----------
    q : (nq,) array
        Bloch wave numbers.
    harmonics : (K,) int array
        Harmonic labels ``m`` (``-M .. M``; for ``Omega = 0`` the ``L`` Bloch labels).
    frequencies : (nq, 2K) complex array
        Quasi-frequencies ``w`` (unfolded: the band ``m`` lies near
        ``-m Omega + s bar w_{q + m h}``).
    weights : (nq, 2K, K) array
        ``|A_m|^2`` of each mode, normalized to sum 1 over ``m``.
    kappa, delta, Omega, h, omega0 : float
        Model numbers.
    epsilon : float
        Stiffness modulation of the bonds.
    n_harmonics : int
        Truncation ``M`` (``0`` for the static Bloch solver).
    method : str
        ``"hill"`` or ``"static-bloch"`` (``Omega = 0``).
    growth_tol : float
        Resolution of the stability verdict: ``|Im w| <= growth_tol max(1, |w|)`` is real.
    status : str
        ``"ok"`` or what is doubtful and what to try.
    phi : float
        Modulation phase (only the static solver depends on it).
    epsilon : float
        Stiffness modulation of the bonds.
    damping : float
        Uniform viscous damping ``gamma``; ``frequencies`` are those of the undamped
        problem with stiffness ``omega0^2 - gamma^2/4`` (module docstring), the damped
        exponents are :attr:`exponents`.
    """

    q: np.ndarray
    harmonics: np.ndarray
    frequencies: np.ndarray
    weights: np.ndarray
    kappa: float
    delta: float
    Omega: float
    h: float
    omega0: float
    n_harmonics: int
    method: str
    growth_tol: float = DEFAULT_GROWTH_TOL
    status: str = "ok"
    phi: float = 0.0
    epsilon: float = 0.0
    damping: float = 0.0

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [
            ("q", int(np.size(self.q))), ("harmonics", self.n_harmonics),
            ("kappa", number(self.kappa)), ("delta", number(self.delta)),
            ("Omega", number(self.Omega)), ("h", number(self.h)),
            ("max_growth", number(self.max_growth_rate, 3)), ("status", repr(self.status))]
        rows = [("method", self.method), ("omega0, phi, epsilon, damping",
                                          f"{number(self.omega0)}, {number(self.phi)}, "
                                          f"{number(self.epsilon)}, {number(self.damping)}"),
                ("unstable (q, band) pairs", int(np.count_nonzero(self.unstable)))]
        return fields, rows

    # -- layout ------------------------------------------------------------------------------
    @property
    def n_modes(self) -> int:
        return self.frequencies.shape[1]

    @property
    def branch(self) -> np.ndarray:
        """(2K,) +1 for the positive-frequency (Krein +) branch, -1 for the other."""
        size = self.harmonics.size
        return np.concatenate([np.ones(size, int), -np.ones(size, int)])

    @property
    def band_index(self) -> np.ndarray:
        """(2K,) harmonic label ``m`` of each mode column."""
        return np.concatenate([self.harmonics, self.harmonics])

    def column(self, m: int, branch: int = 1) -> int:
        """Column of band ``m`` in the given branch."""
        hits = np.flatnonzero(self.harmonics == int(m))
        if hits.size == 0:
            raise ParameterError(
                f"band m = {m} is outside the computed harmonics "
                f"{int(self.harmonics[0])}..{int(self.harmonics[-1])}; increase n_harmonics")
        return int(hits[0]) + (0 if branch_sign(branch) > 0 else self.harmonics.size)

    # -- derived quantities ------------------------------------------------------------------
    @property
    def quasi_frequencies(self) -> np.ndarray:
        """(nq, 2K) ``Re w``, unfolded."""
        return self.frequencies.real

    @property
    def folded_quasi_frequencies(self) -> np.ndarray:
        """(nq, 2K) ``Re w mod Omega`` in ``[0, Omega)``; unfolded when ``Omega = 0``."""
        if self.Omega == 0:
            return self.frequencies.real.copy()
        return np.mod(self.frequencies.real, self.Omega)

    @property
    def exponents(self) -> np.ndarray:
        """(nq, 2K) complex exponents ``w - i gamma/2`` of the damped lattice,
        ``u ~ exp(-i (w - i gamma/2) t)`` (equal to ``frequencies`` without damping)."""
        return self.frequencies - 0.5j * self.damping

    @property
    def growth_rates(self) -> np.ndarray:
        """(nq, 2K) ``|Im w| - gamma/2``: ``|Im w|`` where above the resolution (else 0),
        shifted by the damping (module docstring); > 0 means the mode grows.

        Without damping a stable mode has rate 0; with damping every mode outside a
        tongue decays at ``gamma/2``, and a tongue's pair grows at ``|Im w| - gamma/2``
        (the rate of its faster member, as for both members without damping).
        """
        im = np.abs(self.frequencies.imag)
        resolved = im > self.growth_tol * np.maximum(1.0, np.abs(self.frequencies))
        return np.where(resolved, im, 0.0) - 0.5 * self.damping

    @property
    def central(self) -> np.ndarray:
        """(2K,) bool: bands ``|m| <= M // 2``, far enough from the truncation edge to trust.

        The bands near ``|m| = M`` lack their outer neighbours and may show spurious
        shifts or growth; ``status``, :attr:`unstable` and :attr:`max_growth_rate` use
        the central bands only (all bands for the static solver).
        """
        if self.method != "hill":
            return np.ones(self.n_modes, bool)
        return np.abs(self.band_index) <= self.n_harmonics // 2

    @property
    def unstable(self) -> np.ndarray:
        """(nq,) bool: some central mode at this q grows (parametric instability tongue)."""
        return np.any(self.growth_rates[:, self.central] > 0, axis=1)

    @property
    def max_growth_rate(self) -> float:
        """Largest growth rate ``|Im w| - gamma/2`` of the central bands (``-gamma/2``
        when no tongue is open; 0 without damping)."""
        return float(self.growth_rates[:, self.central].max())

    @property
    def dominant_harmonic(self) -> np.ndarray:
        """(nq, 2K) the ``m`` carrying the largest ``|A_m|^2`` of each mode."""
        return self.harmonics[np.argmax(self.weights, axis=2)]

    @property
    def visibility(self) -> np.ndarray:
        """(nq, 2K) ``|A_0|^2``: relative XTDFT intensity of each mode at its own ``(q, w)``."""
        zero = np.flatnonzero(self.harmonics == 0)
        return self.weights[:, :, int(zero[0])]

    @property
    def edge_weight(self) -> np.ndarray:
        """(nq, 2K) weight on the truncation edge ``|m| = M`` (Hill solver; 0 otherwise)."""
        if self.method != "hill":
            return np.zeros(self.frequencies.shape)
        return self.weights[:, :, 0] + self.weights[:, :, -1]

    def band(self, m: int, branch: int = 1) -> np.ndarray:
        """(nq,) complex quasi-frequency of band ``m`` of a branch."""
        return self.frequencies[:, self.column(m, branch)]

    def bands(self, orders: Any = range(-3, 4), branch: int = 1) -> dict[int, np.ndarray]:
        """``m -> Re w_m(q)``, laid out like :func:`.bands.first_order_bands`."""
        return {int(m): self.band(int(m), branch).real for m in orders}

    @property
    def period(self) -> float:
        """Modulation period ``T = 2 pi / Omega`` (inf when static)."""
        return math.inf if self.Omega == 0 else 2 * math.pi / self.Omega

    def floquet_multipliers(self, period: float | None = None) -> np.ndarray:
        """(nq, 2) ``exp(-i w T - gamma T/2)`` of the two ``m = 0`` modes (branch +, branch -)
        at each q.

        For a ring of ``N`` sites with ``h = 2 pi j / N`` and ``q = 2 pi k / N`` these are
        the eigenvalues of the monodromy matrix over ``T = 2 pi / Omega`` (default).
        """
        if period is None:
            if self.Omega == 0:
                raise ParameterError("a static modulation has no period; pass period=")
            period = self.period
        period = real_number("period", period)
        w = np.stack([self.band(0, 1), self.band(0, -1)], axis=1)
        return np.exp(-1j * w * period - 0.5 * self.damping * period)

    # -- files -------------------------------------------------------------------------------
    def parameters(self) -> dict[str, Any]:
        return dict(kappa=self.kappa, delta=self.delta, Omega=self.Omega, h=self.h,
                    omega0=self.omega0, n_harmonics=self.n_harmonics, phi=self.phi,
                    epsilon=self.epsilon, damping=self.damping)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write to an HDF5 result file (kind ``FloquetBlochBands``)."""
        arrays = dict(q=self.q, harmonics=self.harmonics, frequencies=self.frequencies,
                      weights=self.weights)
        return write_result(path, KIND, arrays, self.parameters(),
                            extra_attrs=dict(method=self.method, growth_tol=self.growth_tol,
                                             status=self.status))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> FloquetBlochBands:
        arrays, params, attrs = read_result(path, KIND)
        return cls(q=arrays["q"], harmonics=arrays["harmonics"],
                   frequencies=arrays["frequencies"], weights=arrays["weights"],
                   kappa=float(params["kappa"]), delta=float(params["delta"]),
                   Omega=float(params["Omega"]), h=float(params["h"]),
                   omega0=float(params["omega0"]), n_harmonics=int(params["n_harmonics"]),
                   method=str(attrs["method"]), growth_tol=float(attrs["growth_tol"]),
                   status=str(attrs["status"]), phi=float(params.get("phi", 0.0)),
                   epsilon=float(params.get("epsilon", 0.0)),
                   damping=float(params.get("damping", 0.0)))


def _split_and_label(w: np.ndarray, amplitudes: np.ndarray, shift: np.ndarray,
                     growth_tol: float) -> tuple[np.ndarray, np.ndarray, bool]:
    """Order modes as (+ branch by label, - branch by label); returns (w, weights, clean).

    ``amplitudes`` (nq, K, 2K) holds the harmonic amplitudes of each eigenvector column.
    ``clean`` is false when some q had a Krein count different from K per branch.
    """
    nq, size, n_modes = amplitudes.shape
    weights = np.abs(amplitudes) ** 2
    weights /= weights.sum(axis=1, keepdims=True)
    weights = np.transpose(weights, (0, 2, 1))  # (nq, modes, harmonics)
    krein = np.einsum("qjm,qjm->qj", weights, w.real[:, :, None] + shift[None, None, :])
    complex_mode = np.abs(w.imag) > growth_tol * np.maximum(1.0, np.abs(w))
    # score: real + modes (2), complex Im > 0 (1), complex Im < 0 (-1), real - modes (-2);
    # ties broken by the Krein form itself
    category = np.where(complex_mode, np.sign(w.imag), 2 * np.sign(krein))
    order = np.lexsort((-krein, -category), axis=1)
    clean = bool(np.all(np.sum(category > 0, axis=1) == size))
    w_out = np.empty((nq, n_modes), complex)
    wt_out = np.empty((nq, n_modes, size))
    harmonic = np.arange(size) - (size - 1) // 2
    centroid = weights @ harmonic
    for iq in range(nq):
        for b, cols in enumerate((order[iq, :size], order[iq, size:])):
            cost = (centroid[iq, cols, None] - harmonic[None, :]) ** 2
            rows, labels = linear_sum_assignment(cost)
            dest = b * size + labels
            w_out[iq, dest] = w[iq, cols[rows]]
            wt_out[iq, dest] = weights[iq, cols[rows]]
    return w_out, wt_out, clean


def floquet_bloch_bands(q: ArrayLike, kappa: float, delta: float, Omega: float, h: float,
                        n_harmonics: int | None = None, omega0: float = 1.0,
                        growth_tol: float = DEFAULT_GROWTH_TOL,
                        phi: float = 0.0, epsilon: float = 0.0, damping: float = 0.0
                        ) -> FloquetBlochBands:
    """Exact Floquet-Bloch bands ``w(q)`` of the modulated linear chain (module docstring).

    Parameters
    ----------
    q : array_like, 1-D
        Bloch wave numbers.
    kappa : float
        Coupling, >= 0.
    delta : float
        Modulation depth, ``0 <= delta < omega0^2``.
    Omega : float
        Modulation frequency, >= 0; ``0`` selects the static Bloch problem, which needs
        ``h = 2 pi j / L``.
    h : float
        Modulation wave number.
    n_harmonics : int, optional
        Truncation ``M >= 1`` (``|m| <= M``); default :func:`suggest_harmonics`.
    omega0 : float
        On-site frequency.
    growth_tol : float
        Relative resolution below which ``Im w`` counts as zero.
    phi : float
        Modulation phase; irrelevant for ``Omega > 0`` (a shift of time), it sets where
        the sites sit on a static modulating wave for ``Omega = 0``.
    epsilon : float
        Stiffness modulation of the bonds, ``0 <= epsilon < 1``.
    damping : float
        Uniform viscous damping ``0 <= gamma < 2 omega0`` of ``u'' + gamma u'``; solved
        exactly through ``u = exp(-gamma t/2) v`` (module docstring).

    Parameters beyond ten: one per physical field of the linear chain (coupling, the
    on-site and bond modulations, the damping) and the solver's truncation and tolerance;
    each is independent and has a default.

    Returns
    -------
    FloquetBlochBands
        ``status`` says whether the truncation converged and the branch split was clean.
    """
    kappa, omega0, Omega, h = model_numbers(kappa, omega0, Omega, h)
    delta = modulation_depth(delta, omega0)
    q = wavenumbers(q, one_dimensional=True)
    growth_tol = real_number("growth_tol", growth_tol)
    phi = real_number("phi", phi)
    epsilon = real_number("epsilon", epsilon)
    if not 0 <= epsilon < 1:
        raise ParameterError(f"epsilon must be in [0, 1) so the bonds stay stiff, got {epsilon}")
    damping = real_number("damping", damping)
    stiffness0 = equivalent_frequency(omega0, damping)
    if n_harmonics is not None:
        if isinstance(n_harmonics, bool) or not float(n_harmonics).is_integer() \
                or n_harmonics < 1:
            raise ParameterError(
                f"n_harmonics must be an integer M >= 1 (harmonics |m| <= M), got {n_harmonics!r}")
        n_harmonics = int(n_harmonics)
    if Omega == 0:
        if damping > 0 and delta >= stiffness0**2:
            raise ParameterError(
                f"Omega = 0 with damping {damping:g}: delta = {delta:g} must be < omega0^2 - "
                f"gamma^2/4 = {stiffness0**2:.6g} (an overdamped static well); use a smaller "
                "delta or damping")
        result = _static_bands(q, kappa, delta, h, stiffness0, growth_tol, phi, epsilon)
        return FloquetBlochBands(**{**result.__dict__, "omega0": omega0, "damping": damping})
    if n_harmonics is None:
        n_harmonics = suggest_harmonics(delta, Omega, stiffness0, kappa, epsilon=epsilon)
    stiffness, shift = hill_matrices(q, kappa, delta, Omega, h, n_harmonics, stiffness0,
                                     epsilon)
    w, vectors = np.linalg.eig(companion_matrix(stiffness, shift))
    size = shift.size
    w_sorted, weights, clean = _split_and_label(w, vectors[:, :size, :], shift, growth_tol)
    result = FloquetBlochBands(q=q, harmonics=np.arange(-n_harmonics, n_harmonics + 1),
                               frequencies=w_sorted, weights=weights, kappa=kappa, delta=delta,
                               Omega=Omega, h=h, omega0=omega0, n_harmonics=n_harmonics,
                               method="hill", growth_tol=growth_tol, phi=phi, epsilon=epsilon,
                               damping=damping)
    return _with_status(result, clean)


def _static_bands(q: np.ndarray, kappa: float, delta: float, h: float, omega0: float,
                  growth_tol: float, phi: float, epsilon: float) -> FloquetBlochBands:
    try:
        bloch_period(h)
    except ParameterError as exc:
        raise type(exc)(f"Omega = 0: {exc}") from exc
    labels, w2, vectors = static_bloch_eigensystem(q, kappa, delta, h, omega0, phi, epsilon)
    w = np.sqrt(w2).astype(complex)
    amplitudes = np.concatenate([vectors, vectors], axis=2)
    w_sorted, weights, clean = _split_and_label(np.concatenate([w, -w], axis=1), amplitudes,
                                                np.zeros(labels.size), growth_tol)
    result = FloquetBlochBands(q=q, harmonics=labels, frequencies=w_sorted, weights=weights,
                               kappa=kappa, delta=delta, Omega=0.0, h=h, omega0=omega0,
                               n_harmonics=0, method="static-bloch", growth_tol=growth_tol,
                               phi=phi, epsilon=epsilon)
    return _with_status(result, clean)


def _with_status(result: FloquetBlochBands, clean: bool) -> FloquetBlochBands:
    problems = []
    if result.method == "hill":
        M = result.n_harmonics
        edge = float(result.edge_weight[:, result.central].max())
        if edge > EDGE_TOL:
            problems.append(
                f"not converged: bands |m| <= {M // 2} keep a weight {edge:.1e} on the "
                f"truncation edge |m| = {M}; increase n_harmonics")
    if not clean:
        problems.append(
            "the split into + / - branches was ambiguous at some q (a collision within the "
            f"resolution growth_tol = {result.growth_tol:g}); labels there may be swapped")
    if not problems:
        return result
    return FloquetBlochBands(**{**result.__dict__, "status": "; ".join(problems)})
