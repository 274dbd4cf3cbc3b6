"""Cosine / sine bases of T-periodic functions and their alternating frequency-time maps.

A :class:`FourierBasis` holds one of the two time-reversible families of docs/conventions.rst
or the full basis, with base frequency ``w = 2 pi / T`` of the common period ``T``:

* ``"in"`` (in phase, ``p(0) = 0``): ``u(t) = sum_{k=0}^{K} a_k cos(k w t)``;
* ``"quad"`` (in quadrature, ``u(0) = 0``): ``u(t) = sum_{k=1}^{K} b_k sin(k w t)``;
* ``"full"`` (no symmetry: damped or driven orbits, which time reversal does not map onto
  themselves): ``u(t) = a_0 + sum_{k=1}^{K} (a_k cos(k w t) + b_k sin(k w t))``, unknowns
  ordered ``a_0 .. a_K, b_1 .. b_K``.

Functions are sampled on the uniform grid ``t_i = i T / M``, ``i = 0..M-1`` (the whole
period; ``M`` even, ``M > 2K``), and projected back with the discrete (Galerkin) inner
products, evaluated by real FFTs along axis 0:

.. math::

    a_0 = \\frac1M \\sum_i f_i,\\qquad a_k = \\frac2M \\sum_i f_i \\cos(k w t_i),\\qquad
    b_k = \\frac2M \\sum_i f_i \\sin(k w t_i).

The projection of a product ``c(t) phi_j(t)`` with an even ``c`` (e.g. the on-site
stiffness along a symmetric orbit) onto ``phi_k`` is, exactly for the discrete sums,

.. math::

    \\text{cos: } \\tfrac12 (\\hat c_{|k-j|} + \\hat c_{k+j}) \\;(\\text{halved for } k = 0),
    \\qquad \\text{sin: } \\tfrac12 (\\hat c_{|k-j|} - \\hat c_{k+j}),
    \\qquad \\hat c_m = \\frac2M \\sum_i c_i \\cos(m w t_i),

which :meth:`FourierBasis.product_blocks` uses to assemble Jacobian blocks from one FFT
per site instead of an ``M x K`` matrix product.  In the full basis ``c`` need not be even:
with its sine moments ``check c_m = (2/M) sum_i c_i sin(m w t_i)`` (``check c_{-m} =
-check c_m``) the four blocks are

.. math::

    [\\cos_k, \\cos_j] = \\tfrac12 (\\hat c_{|k-j|} + \\hat c_{k+j}), \\quad
    [\\cos_k, \\sin_j] = \\tfrac12 (\\check c_{j+k} + \\check c_{j-k}), \\quad
    [\\sin_k, \\cos_j] = \\tfrac12 (\\check c_{k+j} + \\check c_{k-j}), \\quad
    [\\sin_k, \\sin_j] = \\tfrac12 (\\hat c_{|k-j|} - \\hat c_{k+j}),

the ``k = 0`` row halved.  :meth:`FourierBasis.derivative_matrix` is ``d/dt`` on the full
coefficients: ``(a_k, b_k) -> (k w b_k, -k w a_k)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.fft as sfft
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]
Family = Literal["in", "quad", "full"]

#: The time-reversible families.
FAMILIES: tuple[str, ...] = ("in", "quad")
#: Every basis: the reversible families and the full cosine-and-sine basis.
BASES: tuple[str, ...] = ("in", "quad", "full")
_ALIASES = {"in": "in", "in-phase": "in", "in_phase": "in", "cos": "in", "cosine": "in",
            "quad": "quad", "quadrature": "quad", "in-quadrature": "quad", "sin": "quad",
            "sine": "quad", "full": "full", "cos-sin": "full"}


def normalize_family(family: str) -> Family:
    """``"in"``, ``"quad"`` or ``"full"`` from the accepted spellings; ValueError otherwise."""
    key = str(family).strip().lower()
    if key not in _ALIASES:
        raise ValueError(f"family must be 'in' (in phase, cosine series), 'quad' (in "
                         f"quadrature, sine series) or 'full' (cosine and sine series), got "
                         f"{family!r}")
    return _ALIASES[key]  # type: ignore[return-value]


def grid_size(n_harmonics: int, oversampling: float = 4.0) -> int:
    """Even FFT-friendly ``M >= oversampling (K + 1)``, at least ``2K + 2``.

    ``oversampling >= 3`` keeps the aliasing of a quadratic nonlinearity out of the
    first ``K`` harmonics; the default 4 also makes every ``hat c_m`` used by the
    Jacobian (``m <= 2K``) an unaliased DFT bin.
    """
    if oversampling < 2:
        raise ValueError(f"oversampling must be >= 2 (>= 3 to avoid aliasing), got {oversampling}")
    m = max(int(math.ceil(oversampling * (n_harmonics + 1))), 2 * n_harmonics + 2)
    m = sfft.next_fast_len(m, real=True)
    while m % 2:
        m = sfft.next_fast_len(m + 1, real=True)
    return m


@dataclass(frozen=True)
class FourierBasis:
    """A cosine (``"in"``), sine (``"quad"``) or full (``"full"``) basis of ``K`` harmonics
    of ``w = 2 pi / T``.

    Parameters
    ----------
    family : {"in", "quad", "full"}
        Cosine series (``k = 0..K``), sine series (``k = 1..K``) or both (``a_0..a_K``,
        ``b_1..b_K``).
    n_harmonics : int
        Highest harmonic ``K`` (in units of ``w``), ``K >= 1``.
    period : float
        The common period ``T``.
    n_grid : int
        Number ``M`` of time samples on ``[0, T)``; even and ``> 2K``.
    """

    family: Family
    n_harmonics: int
    period: float
    n_grid: int

    def __post_init__(self) -> None:
        object.__setattr__(self, "family", normalize_family(self.family))
        if not (isinstance(self.n_harmonics, int | np.integer) and self.n_harmonics >= 1):
            raise ValueError(f"n_harmonics must be an integer >= 1, got {self.n_harmonics!r}")
        if not (math.isfinite(self.period) and self.period > 0):
            raise ValueError(f"period must be a positive finite number, got {self.period!r}")
        if self.n_grid % 2 or self.n_grid <= 2 * self.n_harmonics:
            raise ValueError(f"n_grid must be even and > 2 n_harmonics = {2 * self.n_harmonics}, "
                             f"got {self.n_grid}")

    @classmethod
    def build(cls, family: str, n_harmonics: int, period: float,
              oversampling: float = 4.0) -> FourierBasis:
        """A basis on the grid chosen by :func:`grid_size`."""
        return cls(normalize_family(family), int(n_harmonics), float(period),
                   grid_size(int(n_harmonics), oversampling))

    # -- sizes and grids ------------------------------------------------------------------
    @property
    def omega(self) -> float:
        """Base frequency w = 2 pi / T."""
        return 2 * math.pi / self.period

    @property
    def harmonics(self) -> NDArray[np.int64]:
        """The harmonic numbers of the unknowns: 0..K (cos), 1..K (sin), 0..K then 1..K
        (full)."""
        if self.family == "full":
            return np.concatenate([np.arange(self.n_harmonics + 1),
                                   np.arange(1, self.n_harmonics + 1)])
        start = 0 if self.family == "in" else 1
        return np.arange(start, self.n_harmonics + 1)

    @property
    def size(self) -> int:
        """Unknowns per site: K + 1 (cos), K (sin) or 2K + 1 (full)."""
        if self.family == "full":
            return 2 * self.n_harmonics + 1
        return self.n_harmonics + 1 if self.family == "in" else self.n_harmonics

    @property
    def stored_rows(self) -> int:
        """Rows of the stored coefficients (:meth:`to_full`): K + 1, or 2K + 1 (full)."""
        return self.size if self.family == "full" else self.n_harmonics + 1

    @property
    def times(self) -> Array:
        """The grid t_i = i T / M, i = 0..M-1."""
        return np.arange(self.n_grid) * (self.period / self.n_grid)

    # -- coefficient layout ---------------------------------------------------------------
    def to_full(self, coeffs: ArrayLike) -> Array:
        """Coefficients of the unknowns (size, ...) as the stored array: (K + 1, ...) for
        the reversible families (b_0 = 0), the unknowns themselves for the full basis."""
        c = np.asarray(coeffs, dtype=float)
        if self.family in ("in", "full"):
            return c.copy()
        return np.concatenate([np.zeros((1,) + c.shape[1:]), c], axis=0)

    def from_full(self, full: ArrayLike) -> Array:
        """Inverse of :meth:`to_full` (drops b_0 for the sine family)."""
        f = np.asarray(full, dtype=float)
        if f.shape[0] != self.stored_rows:
            what = "2K + 1" if self.family == "full" else "K + 1"
            raise ValueError(f"coefficients must have {what} = {self.stored_rows} rows, got "
                             f"{f.shape[0]}")
        return f.copy() if self.family in ("in", "full") else f[1:].copy()

    def amplitudes(self, stored: ArrayLike) -> Array:
        """Amplitude of every harmonic ``k = 0..K`` of stored coefficients, (K + 1, ...):
        ``|a_k|`` or ``|b_k|``, ``hypot(a_k, b_k)`` in the full basis."""
        f = np.abs(np.asarray(stored, dtype=float))
        if self.family != "full":
            return f
        out = f[:self.n_harmonics + 1].copy()
        out[1:] = np.hypot(out[1:], f[self.n_harmonics + 1:])
        return out

    def derivative_matrix(self) -> Array:
        """``d/dt`` on the full basis's unknowns (size x size): ``(a_k, b_k) ->
        (k w b_k, -k w a_k)``.  The reversible families are not closed under ``d/dt``."""
        if self.family != "full":
            raise ValueError("d/dt maps the cosine series onto the sine series: only the "
                             "full basis has a derivative matrix")
        k = np.arange(1, self.n_harmonics + 1)
        d = np.zeros((self.size, self.size))
        d[k, self.n_harmonics + k] = k * self.omega
        d[self.n_harmonics + k, k] = -k * self.omega
        return d

    # -- AFT maps -------------------------------------------------------------------------
    def _spectrum(self, coeffs: Array) -> np.ndarray:
        """rfft bins X_k whose irfft is the series (k = 0..M/2, zeros above K)."""
        m = self.n_grid
        spec = np.zeros((m // 2 + 1,) + coeffs.shape[1:], dtype=complex)
        k = self.harmonics
        if self.family == "full":
            n_cos = self.n_harmonics + 1
            spec[:n_cos] = coeffs[:n_cos] * (m / 2)
            spec[1:n_cos] -= 1j * (m / 2) * coeffs[n_cos:]
            spec[0] *= 2
        elif self.family == "in":
            spec[k] = coeffs * (m / 2)
            spec[0] *= 2
        else:
            spec[k] = -1j * (m / 2) * coeffs
        return spec

    def synthesize(self, coeffs: ArrayLike) -> Array:
        """Samples of u(t_i) on the grid, shape (M, ...), from coefficients (size, ...)."""
        c = np.asarray(coeffs, dtype=float)
        return sfft.irfft(self._spectrum(c), n=self.n_grid, axis=0)

    def synthesize_derivative(self, coeffs: ArrayLike, order: int = 1) -> Array:
        """Samples of d^order u / dt^order on the grid (spectral derivative)."""
        c = np.asarray(coeffs, dtype=float)
        spec = self._spectrum(c)
        k = np.arange(spec.shape[0]).reshape((-1,) + (1,) * (c.ndim - 1))
        spec = spec * (1j * k * self.omega) ** order
        return sfft.irfft(spec, n=self.n_grid, axis=0)

    def project(self, samples: ArrayLike) -> Array:
        """Discrete Galerkin projection of grid samples (M, ...) onto the basis (size, ...)."""
        f = np.asarray(samples, dtype=float)
        if f.shape[0] != self.n_grid:
            raise ValueError(f"samples must have M = {self.n_grid} rows, got {f.shape[0]}")
        spec = sfft.rfft(f, axis=0)[self.harmonics]
        m = self.n_grid
        if self.family == "full":
            out = spec.real * (2 / m)
            out[0] *= 0.5
            out[self.n_harmonics + 1:] = spec[self.n_harmonics + 1:].imag * (-2 / m)
            return out
        if self.family == "in":
            out = spec.real * (2 / m)
            out[0] *= 0.5
            return out
        return spec.imag * (-2 / m)

    def cosine_moments(self, samples: ArrayLike, highest: int) -> Array:
        """hat c_m = (2/M) sum_i c_i cos(m w t_i) for m = 0..highest (folded past M/2)."""
        f = np.asarray(samples, dtype=float)
        real = sfft.rfft(f, axis=0).real * (2 / self.n_grid)
        m = np.arange(highest + 1) % self.n_grid
        m = np.where(m > self.n_grid // 2, self.n_grid - m, m)
        return real[m]

    def sine_moments(self, samples: ArrayLike, highest: int) -> Array:
        """check c_m = (2/M) sum_i c_i sin(m w t_i) for m = 0..highest (folded past M/2:
        ``check c_{M-m} = -check c_m``)."""
        f = np.asarray(samples, dtype=float)
        imag = sfft.rfft(f, axis=0).imag * (-2 / self.n_grid)
        m = np.arange(highest + 1) % self.n_grid
        sign = np.where(m > self.n_grid // 2, -1.0, 1.0).reshape((-1,) + (1,) * (f.ndim - 1))
        m = np.where(m > self.n_grid // 2, self.n_grid - m, m)
        return sign * imag[m]

    def product_blocks(self, even_samples: ArrayLike) -> Array:
        """Projection matrices of ``f -> c f`` for ``c`` sampled as (M, N): (N, size, size).

        Block ``[n, k, j]`` is the projection of ``c_n(t) phi_j(t)`` onto ``phi_k``
        (module docstring), exact for the discrete inner product.  ``c`` must be even in
        ``t`` for the reversible families (the stiffness along a symmetric orbit); any ``c``
        in the full basis.
        """
        c = np.asarray(even_samples, dtype=float)
        if c.ndim == 1:
            c = c[:, None]
        if self.family == "full":
            return self._full_product_blocks(c)
        moments = self.cosine_moments(c, 2 * self.n_harmonics)  # (2K+1, N)
        k = self.harmonics
        diff = np.abs(k[:, None] - k[None, :])
        summ = k[:, None] + k[None, :]
        moments_t = moments.T  # (N, 2K+1)
        if self.family == "in":
            blocks = 0.5 * (moments_t[:, diff] + moments_t[:, summ])
            blocks[:, 0, :] *= 0.5
        else:
            blocks = 0.5 * (moments_t[:, diff] - moments_t[:, summ])
        return blocks

    def _full_product_blocks(self, c: Array) -> Array:
        """:meth:`product_blocks` of the full basis (module docstring), (N, 2K+1, 2K+1)."""
        big_k = self.n_harmonics
        cos_m = self.cosine_moments(c, 2 * big_k).T  # (N, 2K+1)
        sin_m = self.sine_moments(c, 2 * big_k).T
        kc = np.arange(big_k + 1)
        ks = np.arange(1, big_k + 1)

        def sine(k: NDArray[np.int64], j: NDArray[np.int64]) -> Array:
            """check c_{k + j} + check c_{k - j} (odd in its index) for the grids k, j."""
            diff = k[:, None] - j[None, :]
            return sin_m[:, k[:, None] + j[None, :]] + np.sign(diff) * sin_m[:, np.abs(diff)]

        blocks = np.empty((c.shape[1], self.size, self.size))
        cc = slice(0, big_k + 1)
        ss = slice(big_k + 1, self.size)
        blocks[:, cc, cc] = 0.5 * (cos_m[:, np.abs(kc[:, None] - kc[None, :])]
                                   + cos_m[:, kc[:, None] + kc[None, :]])
        blocks[:, cc, ss] = 0.5 * sine(ks, kc).transpose(0, 2, 1)
        blocks[:, ss, cc] = 0.5 * sine(ks, kc)
        blocks[:, ss, ss] = 0.5 * (cos_m[:, np.abs(ks[:, None] - ks[None, :])]
                                   - cos_m[:, ks[:, None] + ks[None, :]])
        blocks[:, 0, :] *= 0.5
        return blocks

    # -- evaluation anywhere --------------------------------------------------------------
    def evaluate(self, coeffs: ArrayLike, times: ArrayLike, derivative: int = 0) -> Array:
        """The series (or its ``derivative``-th time derivative) at arbitrary times.

        Returns shape ``times.shape + coeffs.shape[1:]``.
        """
        c = np.asarray(coeffs, dtype=float)
        t = np.asarray(times, dtype=float)
        k = self.harmonics.astype(float)
        phase = np.multiply.outer(t, k * self.omega)  # times.shape + (size,)
        # d^r/dt^r cos(x) = cos(x + r pi/2), d^r/dt^r sin(x) = sin(x + r pi/2)
        shift = derivative * math.pi / 2
        if self.family == "full":
            n_cos = self.n_harmonics + 1
            basis = np.concatenate([np.cos(phase[..., :n_cos] + shift),
                                    np.sin(phase[..., n_cos:] + shift)], axis=-1)
        else:
            basis = np.cos(phase + shift) if self.family == "in" else np.sin(phase + shift)
        basis = basis * (k * self.omega) ** derivative
        return np.tensordot(basis, c, axes=([-1], [0]))
