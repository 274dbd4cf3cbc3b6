"""Thermalization diagnostics: participation, local-energy distribution, goodness of fit.

The participation and the energy centre are computed by
:mod:`floquet_breathers.model.observables` (their one implementation, in the lowest layer
that uses them); here they check the data first and raise :class:`ThermalDataError`.

Paper App. ``app:thermal``.  In approximate thermal equilibrium the local energies
follow the exponential (Boltzmann) density

.. math::

    \\rho(e) = \\frac{1}{\\mu} e^{-e/\\mu}, \\qquad \\mu = 2 \\langle p_n^2/2 \\rangle
    = \\langle p_n^2 \\rangle \\quad \\text{(virial theorem)},

and the participation function ``P = (sum_n e_n)^2 / sum_n e_n^2`` fluctuates around
``N/2`` (``<e^2> = 2 mu^2``).  The exponential law fails at low energies because part
of ``e_n`` is bond energy shared with the neighbours, so the first histogram bin is
discarded; the exponential being memoryless, the samples above a cut ``e_c`` are
tested as ``e - e_c ~ Exp(mu)``.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from floquet_breathers.model import observables as _observables

TEST_METHODS = ("ks", "chi2")

CORRELATION_CAVEAT = (
    "local energies are correlated in time and between neighbouring sites; the samples "
    "were thinned by the decorrelation lags, and mu is estimated from the same run, so "
    "the p-value is approximate (conservative for the KS test)")


class ThermalDataError(ValueError):
    """Energies that cannot be analysed (empty, non-finite, all zero)."""


def _energies(e: Any) -> np.ndarray:
    e = np.asarray(e, dtype=float)
    if e.size == 0:
        raise ThermalDataError("no local energies given")
    if not np.all(np.isfinite(e)):
        raise ThermalDataError("local energies are not finite; the run blew up - use a "
                               "smaller dt or a smaller amplitude")
    return e


def participation(e: Any) -> np.ndarray:
    """P = (sum_n e_n)^2 / sum_n e_n^2 over the last axis (sites), checked.

    :func:`floquet_breathers.model.observables.participation` of local energies: 1 when
    all energy is on one site, N when it is spread evenly; N/2 on average for
    exponentially distributed e_n.  Raises :class:`ThermalDataError` for energies that
    are empty, non-finite or all zero.
    """
    e = _energies(e)
    if np.any(np.sum(e * e, axis=-1) == 0):
        raise ThermalDataError("participation of a state with no energy is undefined")
    return _observables.participation(e)


def energy_centre(e: Any, periodic: bool = True) -> np.ndarray:
    """Energy centre over the last axis (sites), in site units, checked.

    :func:`floquet_breathers.model.observables.energy_centre`: on a ring the circular
    mean ``N/(2 pi) arg sum_n e_n exp(2 pi i n/N)`` (in ``[0, N)``, continuous across the
    seam between sites N - 1 and 0); on an open chain ``sum_n n e_n / sum_n e_n``.
    Raises :class:`ThermalDataError` for energies that are empty or non-finite, and on
    an open chain for a state with no energy.
    """
    e = _energies(e)
    if not periodic and np.any(np.sum(e, axis=-1) == 0):
        raise ThermalDataError("the energy centre of a state with no energy is undefined")
    return _observables.energy_centre(e, periodic=periodic)


def temperature(p: Any) -> float:
    """mu = kT = twice the mean kinetic energy, ``<p_n^2>`` over all samples and sites."""
    p = _energies(p)
    return float(np.mean(p * p))


def decorrelation_lag(x: Any, axis: int = 0, threshold: float = 0.1) -> int:
    """Smallest lag (in samples along ``axis``) where the autocorrelation of x drops below
    ``threshold`` (averaged over the other axis; periodic along sites, zero-padded in time).

    Used to thin correlated samples before a goodness-of-fit test; at least 1.
    """
    x = np.moveaxis(_energies(x), axis, 0)
    x = x.reshape(x.shape[0], -1)
    d = x - x.mean(axis=0)
    n = d.shape[0]
    spec = np.fft.rfft(d, n=2 * n, axis=0)
    acf = np.fft.irfft(np.abs(spec) ** 2, axis=0)[:n].sum(axis=1)
    if acf[0] <= 0:
        return 1
    acf = acf / acf[0] * n / (n - np.arange(n))
    below = np.flatnonzero(acf[1:] < threshold)
    return int(below[0] + 1) if below.size else n


@dataclass(frozen=True)
class EnergyHistogram:
    """Normalized histogram of local energies with the exponential density.

    Attributes
    ----------
    edges : (B + 1,) array
    density : (B,) array
        Histogram normalized as a probability density over all samples.
    theory : (B,) array
        ``exp(-e/mu)/mu`` averaged over each bin.
    mu : float
    discarded : int
        Leading bins excluded from comparisons (shown as discarded).
    n_samples : int
    """

    edges: np.ndarray
    density: np.ndarray
    theory: np.ndarray
    mu: float
    discarded: int
    n_samples: int

    @property
    def centers(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    def to_dict(self, prefix: str = "") -> dict[str, Any]:
        return {f"{prefix}edges": self.edges, f"{prefix}density": self.density,
                f"{prefix}theory": self.theory, f"{prefix}mu": self.mu,
                f"{prefix}discarded": self.discarded, f"{prefix}n_samples": self.n_samples}


def exponential_bin_density(edges: np.ndarray, mu: float) -> np.ndarray:
    """Mean of ``exp(-e/mu)/mu`` over each bin: ``(exp(-a/mu) - exp(-b/mu)) / (b - a)``."""
    a, b = edges[:-1], edges[1:]
    return (np.exp(-a / mu) - np.exp(-b / mu)) / (b - a)


def energy_histogram(e: Any, mu: float, *, bins: int = 40, e_max: float | None = None,
                     discard_first: int = 1) -> EnergyHistogram:
    """Histogram of all values of ``e`` on ``bins`` equal bins over ``[0, e_max]``
    (``e`` an array, or a list or generator of arrays counted one after another, so a
    record larger than the memory can be histogrammed chunk by chunk).

    ``e_max`` defaults to ``6 mu`` (probability ``e^-6 = 0.25 %`` above it); values
    above it count in the normalization but not in any bin.
    """
    if not (math.isfinite(mu) and mu > 0):
        raise ThermalDataError(f"mu must be > 0, got {mu!r}")
    e_max = 6 * mu if e_max is None else float(e_max)
    edges = np.linspace(0.0, e_max, int(bins) + 1)
    counts = np.zeros(int(bins), dtype=np.int64)
    total = 0
    for chunk in (e if isinstance(e, (list, tuple)) or inspect.isgenerator(e) else [e]):
        values = _energies(chunk).ravel()
        counts += np.histogram(values, bins=edges)[0]
        total += values.size
    if total == 0:
        raise ThermalDataError("no local energies given")
    density = counts / (total * np.diff(edges))
    return EnergyHistogram(edges, density, exponential_bin_density(edges, mu), float(mu),
                           int(discard_first), int(total))


@dataclass(frozen=True)
class ExponentialTest:
    """Goodness of fit of thinned local energies to the exponential density.

    Attributes
    ----------
    method : {"ks", "chi2"}
    statistic, p_value : float
    mu : float
        Scale of the tested density.
    e_cut : float
        Samples at or below it were discarded; ``e - e_cut ~ Exp(mu)`` was tested.
    n_samples : int
        Samples after thinning and cut.
    thin_time, thin_sites : int
        Strides applied along time and sites.
    caveat : str
    """

    method: str
    statistic: float
    p_value: float
    mu: float
    e_cut: float
    n_samples: int
    thin_time: int
    thin_sites: int
    caveat: str = CORRELATION_CAVEAT

    def rejected(self, alpha: float = 0.01) -> bool:
        """True when the exponential law is rejected at level ``alpha``."""
        return self.p_value < alpha

    def summary(self) -> dict[str, Any]:
        return {"method": self.method, "statistic": self.statistic, "p_value": self.p_value,
                "mu": self.mu, "e_cut": self.e_cut, "n_samples": self.n_samples,
                "thin_time": self.thin_time, "thin_sites": self.thin_sites,
                "caveat": self.caveat}


def exponential_test(e: Any, mu: float, *, e_cut: float = 0.0, thin_time: int | None = None,
                     thin_sites: int | None = None, method: str = "ks",
                     min_expected: float = 5.0) -> ExponentialTest:
    """Test thinned samples of ``e`` (shape (S, N)) against ``rho(e) = exp(-e/mu)/mu``.

    Samples are taken every ``thin_time`` rows and ``thin_sites`` columns (default: the
    :func:`decorrelation_lag` along each axis), those ``<= e_cut`` are dropped (the
    discarded first bin) and ``e - e_cut`` is compared with ``Exp(mu)``:

    * ``"ks"``: Kolmogorov-Smirnov, :func:`scipy.stats.kstest`;
    * ``"chi2"``: Pearson chi-square on bins of width ``mu / 4`` merged at the tail
      until each expects ``>= min_expected`` counts, :func:`scipy.stats.chisquare`.

    The samples are correlated and ``mu`` usually comes from the same run, so read the
    p-value as approximate (``ExponentialTest.caveat``).
    """
    if method not in TEST_METHODS:
        raise ThermalDataError(f"method must be one of {TEST_METHODS}, got {method!r}")
    e = _energies(e)
    if e.ndim != 2:
        raise ThermalDataError(f"e must have shape (n_samples, N), got {e.shape}")
    if not (math.isfinite(mu) and mu > 0):
        raise ThermalDataError(f"mu must be > 0, got {mu!r}")
    thin_time = decorrelation_lag(e, axis=0) if thin_time is None else int(thin_time)
    thin_sites = decorrelation_lag(e, axis=1) if thin_sites is None else int(thin_sites)
    if thin_time < 1 or thin_sites < 1:
        raise ThermalDataError("thinning strides must be >= 1")
    return exponential_test_of_samples(e[::thin_time, ::thin_sites].ravel(), mu, e_cut=e_cut,
                                       thin_time=thin_time, thin_sites=thin_sites,
                                       method=method, min_expected=min_expected)


def exponential_test_of_samples(x: Any, mu: float, *, e_cut: float, thin_time: int,
                                thin_sites: int, method: str = "ks",
                                min_expected: float = 5.0) -> ExponentialTest:
    """The test of :func:`exponential_test` on samples ``x`` already thinned (with the
    strides ``thin_time``, ``thin_sites``, recorded in the result)."""
    if method not in TEST_METHODS:
        raise ThermalDataError(f"method must be one of {TEST_METHODS}, got {method!r}")
    if not (math.isfinite(mu) and mu > 0):
        raise ThermalDataError(f"mu must be > 0, got {mu!r}")
    x = np.asarray(x, dtype=float).ravel()
    x = x[x > e_cut] - e_cut
    if x.size < 20:
        raise ThermalDataError(
            f"only {x.size} samples left after thinning (time stride {thin_time}, site stride "
            f"{thin_sites}) and the cut; record longer or use a larger lattice")
    if method == "ks":
        result = stats.kstest(x, "expon", args=(0.0, mu))
        statistic, p_value = float(result.statistic), float(result.pvalue)
    else:
        statistic, p_value = _chi_square(x, mu, min_expected)
    return ExponentialTest(method, statistic, p_value, float(mu), float(e_cut), int(x.size),
                           thin_time, thin_sites)


def _chi_square(x: np.ndarray, mu: float, min_expected: float) -> tuple[float, float]:
    width = mu / 4
    n_bins = int(np.ceil(x.max() / width)) + 1
    edges = np.arange(n_bins + 1) * width
    edges[-1] = np.inf
    observed, _ = np.histogram(x, bins=edges)
    expected = x.size * (np.exp(-edges[:-1] / mu) - np.exp(-edges[1:] / mu))
    # Merge tail bins until each expects enough counts.
    obs_m, exp_m = [], []
    o_acc = e_acc = 0.0
    for o, ex in zip(observed[::-1], expected[::-1], strict=True):
        o_acc += o
        e_acc += ex
        if e_acc >= min_expected:
            obs_m.append(o_acc)
            exp_m.append(e_acc)
            o_acc = e_acc = 0.0
    if e_acc > 0 and obs_m:
        obs_m[-1] += o_acc
        exp_m[-1] += e_acc
    if len(obs_m) < 3:
        raise ThermalDataError("too few samples for a chi-square test; use method='ks'")
    obs_arr, exp_arr = np.array(obs_m[::-1]), np.array(exp_m[::-1])
    exp_arr *= obs_arr.sum() / exp_arr.sum()
    result = stats.chisquare(obs_arr, exp_arr)
    return float(result.statistic), float(result.pvalue)
