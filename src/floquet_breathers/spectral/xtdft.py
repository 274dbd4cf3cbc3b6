"""Space-time discrete Fourier transform (XTDFT) of sampled trajectories.

Numerical dispersion relations (paper App. ``app:numericaldispersion_obtention``, eq.
``XTDFTdef``): from samples ``u_n(t_l)``, ``t_l = l dt``, ``l = 0 .. N_t - 1``,

.. math::

    F(q_k, \\omega_r) = \\frac{1}{\\sqrt{N_t N}} \\sum_{n=0}^{N-1} \\sum_{l=0}^{N_t-1}
        e^{i (q_k n - \\omega_r t_l)} u_n(t_l),
    \\qquad q_k = \\frac{2\\pi k}{N}, \\quad \\omega_r = \\frac{2\\pi r}{N_t\\, dt},

and the intensity ``I = |F|^2`` normalized to a maximum of 1.  The frequency resolution
is ``dw = 2 pi / t_record`` with ``t_record = N_t dt`` and the Nyquist frequency is
``pi / dt``; only the half ``0 <= w <= pi / dt`` is kept.

Sign convention.  ``u`` is real, so ``|F(q, w)|^2 = |F(-q, -w)|^2``: a travelling wave
``cos(q0 n - w0 t)`` with ``w0 > 0`` (the real part of ``exp(i[q0 n - w0 t])``) shows in
the kept half at ``(+q0, +w0)`` (its other exponential sits at ``(-q0, -w0)``).  A
complex wave ``exp(i[q0 n - w0 t])`` alone would, with this kernel, show at
``(-q0, -w0)`` only, which is why complex input is refused.  A band ``w(q) < 0`` of a
theory (e.g. a far replica ``-m Omega + w_q``) appears in the kept half at
``(-q, -w(q))``; :func:`band_agreement` folds such curves accordingly.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers._repr import Displayed, number
from floquet_breathers.io import read_result, write_result
from floquet_breathers.model.params import LatticeParams

KIND = "DispersionMap"

#: ``t_record`` must span at least this many of the longest period of interest
#: (``2 pi / omega0`` and, when modulated, ``2 pi / Omega``).
MIN_RECORD_PERIODS = 3.0

#: Replica orders above the band top that must lie below the Nyquist frequency.
NYQUIST_REPLICAS = 3

WINDOWS = (None, "hann")

Curves = Callable[[np.ndarray], np.ndarray] | np.ndarray | Mapping[Any, Any] | Sequence[Any]


class SpectralInputError(ValueError):
    """Samples that cannot give a meaningful spectrum; the message says what to change."""


# -- input checks ------------------------------------------------------------------------------
def band_top_of_interest(params: LatticeParams, replicas: int = NYQUIST_REPLICAS) -> float:
    """Highest frequency a run is expected to show: ``sqrt(w_lin^2 + 4 kappa) + replicas Omega``.

    The unmodulated band top plus ``replicas`` first-order replicas
    ``-m Omega + w_q`` (paper eq. ``phonon_spmodulation``, ``m = -replicas``).
    """
    top = params.band_edges[1]
    if params.is_modulated and params.Omega > 0:
        top += replicas * params.Omega
    return top


def longest_period_of_interest(params: LatticeParams) -> tuple[float, str]:
    """(period, name): the longer of ``2 pi / omega_lin`` and the modulation period."""
    period, name = 2 * math.pi / params.linear_frequency, "the on-site period 2 pi / omega_lin"
    if params.is_modulated and params.Omega > 0 and params.modulation_period > period:
        period, name = params.modulation_period, "the modulation period 2 pi / Omega"
    return period, name


def check_sampling(sample_dt: float, n_samples: int, *, params: LatticeParams | None = None,
                   w_max: float | None = None, longest_period: float | None = None) -> None:
    """Refuse a sampling that aliases the band or a record too short to resolve it.

    Requires ``pi / sample_dt > w_max`` (default :func:`band_top_of_interest`) and
    ``n_samples * sample_dt >= MIN_RECORD_PERIODS * longest_period`` (default
    :func:`longest_period_of_interest`, or ``2 pi`` for ``omega0 = 1`` without params).

    Raises
    ------
    SpectralInputError
        Naming the limit that is violated and the value that would satisfy it.
    """
    if not (isinstance(sample_dt, int | float | np.floating) and math.isfinite(sample_dt)
            and sample_dt > 0):
        raise SpectralInputError(f"sample_dt must be a positive number, got {sample_dt!r}")
    nyquist = math.pi / sample_dt
    what = "the given w_max"
    if w_max is None and params is not None:
        w_max = band_top_of_interest(params)
        what = ("the phonon band top sqrt(omega_lin^2 + 4 kappa)"
                + (f" plus {NYQUIST_REPLICAS} replicas of Omega"
                   if params.Omega > 0 and params.is_modulated else ""))
    if w_max is not None and not nyquist > w_max:
        raise SpectralInputError(
            f"sample_dt = {sample_dt:g} gives a Nyquist frequency pi/sample_dt = {nyquist:.4g} "
            f"not above {what} = {w_max:.4g}; the band would alias. Use sample_dt < "
            f"pi / {w_max:.4g} = {math.pi / w_max:.4g}")
    name = "the given longest_period"
    if longest_period is None:
        if params is not None:
            longest_period, name = longest_period_of_interest(params)
        else:
            longest_period, name = 2 * math.pi, "the on-site period 2 pi (omega0 = 1)"
    t_record = n_samples * sample_dt
    needed = MIN_RECORD_PERIODS * longest_period
    if t_record < needed:
        raise SpectralInputError(
            f"t_record = n_samples * sample_dt = {t_record:.4g} is shorter than "
            f"{MIN_RECORD_PERIODS:g} times {name} = {longest_period:.4g}; the frequency "
            f"resolution 2 pi / t_record = {2 * math.pi / t_record:.3g} cannot resolve it. "
            f"Record at least t_record = {needed:.4g}")


def _as_samples(u_samples: Any) -> np.ndarray:
    u = np.asarray(u_samples)
    if np.iscomplexobj(u):
        raise SpectralInputError(
            "u_samples must be real displacements u_n(t); for a complex field the kernel "
            "exp(i[q n - w t]) puts exp(i[q0 n - w0 t]) at (-q0, -w0) - pass its real part")
    try:
        u = np.asarray(u, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise SpectralInputError(f"u_samples must be a numeric array: {exc}") from exc
    if u.ndim != 2 or u.shape[0] < 2 or u.shape[1] < 2:
        raise SpectralInputError(
            f"u_samples must have shape (n_samples, N) with both >= 2, got {u.shape}")
    bad = ~np.isfinite(u)
    if bad.any():
        sample, site = (int(i) for i in np.argwhere(bad)[0])
        raise SpectralInputError(
            f"u_samples has {int(bad.sum())} non-finite values (first at sample {sample}, "
            f"site {site}); the run blew up or the file is damaged - rerun with a smaller dt")
    return u


def _window(kind: str | None, n: int) -> np.ndarray:
    if kind not in WINDOWS:
        raise SpectralInputError(f"window must be one of {WINDOWS}, got {kind!r}")
    if kind is None:
        return np.ones(n)
    # Hann window scaled to unit mean power so intensities stay comparable.
    w = np.hanning(n)
    return w / math.sqrt(np.mean(w * w))


# -- result object -----------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class DispersionMap(Displayed):
    """Normalized XTDFT intensity over (q, w) (module docstring).

    Attributes
    ----------
    q : (N,) array
        Wave numbers ``2 pi k / N`` in ``[0, 2 pi)``.
    w : (R,) array
        Frequencies ``2 pi r / t_record`` from 0 to the Nyquist frequency.
    intensity : (R, N) array
        ``|F(q, w)|^2 / peak`` (rows: w, columns: q).
    peak : float
        ``max |F|^2`` over the kept half (undo the normalization with ``intensity * peak``).
    sample_dt, t_record : float
        Sampling interval and record length ``n_samples * sample_dt``.
    n_samples : int
    window : str or None
        Time window applied before the transform (``None``: the paper's plain sum).
    params : LatticeParams or None
        Model of the run, when known.
    metadata : dict
        Free-form run information (seed, initial condition, ...).
    """

    q: np.ndarray
    w: np.ndarray
    intensity: np.ndarray
    peak: float
    sample_dt: float
    t_record: float
    n_samples: int
    window: str | None = None
    params: LatticeParams | None = None
    metadata: dict = field(default_factory=dict)

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        finite = bool(np.all(np.isfinite(self.intensity)))
        fields: list[tuple[str, Any]] = [
            ("q", int(np.size(self.q))), ("w", int(np.size(self.w))),
            ("w_max", number(float(np.max(self.w)) if np.size(self.w) else math.nan)),
            ("t_record", number(self.t_record)), ("window", repr(self.window)),
            ("status", "'ok'" if finite else "'non-finite intensity'")]
        rows = [("sample dt, samples", f"{number(self.sample_dt)}, {self.n_samples}"),
                ("resolution 2 pi / t_record", number(self.resolution, 4)),
                ("peak |F|^2 (before scaling to 1)", number(self.peak, 4))]
        if self.params is not None:
            rows.append(("N, kappa", f"{self.params.N}, {number(self.params.kappa)}"))
        return fields, rows

    @property
    def resolution(self) -> float:
        """Frequency resolution ``2 pi / t_record``."""
        return 2 * math.pi / self.t_record

    @property
    def nyquist(self) -> float:
        """``pi / sample_dt``."""
        return math.pi / self.sample_dt

    def window_mask(self, w_range: tuple[float, float] | None) -> np.ndarray:
        """Boolean mask over ``w`` of the closed interval ``w_range`` (all if None)."""
        if w_range is None:
            return np.ones(self.w.size, dtype=bool)
        lo, hi = w_range
        return (self.w >= lo) & (self.w <= hi)

    def ridge(self, w_range: tuple[float, float] | None = None) -> np.ndarray:
        """Frequency of maximal intensity for every q (within ``w_range``), shape (N,)."""
        mask = self.window_mask(w_range)
        if not mask.any():
            raise SpectralInputError(f"w_range {w_range} contains no frequency of the map")
        rows = np.argmax(self.intensity[mask], axis=0)
        return self.w[mask][rows]

    def cropped(self, w_range: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """(w, intensity) restricted to ``w_range`` (for plotting)."""
        mask = self.window_mask(w_range)
        return self.w[mask], self.intensity[mask]

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the map, its axes and the run parameters to an HDF5 file."""
        parameters = self.params.to_dict() if self.params is not None else {}
        return write_result(
            path, KIND,
            arrays={"q": self.q, "w": self.w, "intensity": self.intensity},
            parameters=parameters,
            extra_attrs={"peak": float(self.peak), "sample_dt": float(self.sample_dt),
                         "t_record": float(self.t_record), "n_samples": int(self.n_samples),
                         "window": self.window, "has_params": self.params is not None,
                         **{f"meta_{k}": v for k, v in self.metadata.items()}})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> DispersionMap:
        arrays, parameters, attrs = read_result(path, KIND)
        params = LatticeParams.from_dict(parameters) if bool(attrs["has_params"]) else None
        # no attribute (or "None" in files written before) is no window
        window = None if attrs.get("window", "None") == "None" else str(attrs["window"])
        meta = {k[5:]: v for k, v in attrs.items() if k.startswith("meta_")}
        return cls(arrays["q"], arrays["w"], arrays["intensity"], float(attrs["peak"]),
                   float(attrs["sample_dt"]), float(attrs["t_record"]), int(attrs["n_samples"]),
                   window=window, params=params, metadata=meta)


# -- transforms --------------------------------------------------------------------------------
def _xtdft_full(u: np.ndarray, window: str | None) -> np.ndarray:
    """F over the full (w_r, q_k) grid, r = 0..N_t-1, k = 0..N-1 (eq. ``XTDFTdef``)."""
    n_t, n = u.shape
    x = u * _window(window, n_t)[:, None]
    # sum_n exp(+i q_k n) = N * ifft over sites; sum_l exp(-i w_r t_l) = fft over time.
    spatial = np.fft.ifft(x, axis=1) * n
    return np.fft.fft(spatial, axis=0) / math.sqrt(n_t * n)


def xtdft(u_samples: Any, sample_dt: float, *, params: LatticeParams | None = None,
          w_max: float | None = None, longest_period: float | None = None,
          window: str | None = None, metadata: dict | None = None) -> DispersionMap:
    """Normalized XTDFT intensity of real samples ``u_n(t_l)`` (module docstring).

    Parameters
    ----------
    u_samples : (N_t, N) array
        Displacements at equally spaced times (rows) and sites (columns).
    sample_dt : float
        Sampling interval dt.
    params : LatticeParams, optional
        Model of the run; used for the input checks of :func:`check_sampling` and stored.
    w_max, longest_period : float, optional
        Override the checks (highest frequency of interest; longest period to resolve).
    window : {None, "hann"}
        ``None`` is the paper's plain sum; ``"hann"`` lowers the spectral leakage.
    metadata : dict, optional
        Stored with the map.

    Returns
    -------
    DispersionMap
        Intensity on ``q_k = 2 pi k / N`` and ``w_r = 2 pi r / t_record``, ``r <= N_t / 2``.

    Raises
    ------
    SpectralInputError
        Non-finite or complex data, aliasing sampling, too short a record.
    """
    u = _as_samples(u_samples)
    n_t, n = u.shape
    check_sampling(sample_dt, n_t, params=params, w_max=w_max, longest_period=longest_period)
    f = _xtdft_full(u, window)[: n_t // 2 + 1]
    return _dispersion_map(f, sample_dt, n_t, window, params, metadata)


def _dispersion_map(f: np.ndarray, sample_dt: float, n_t: int, window: str | None,
                    params: LatticeParams | None, metadata: dict | None) -> DispersionMap:
    """The normalized map of ``F`` on the kept half ``r = 0 .. N_t/2``."""
    n = f.shape[1]
    power = np.abs(f) ** 2
    peak = float(power.max())
    intensity = power / peak if peak > 0 else power
    t_record = n_t * sample_dt
    q = 2 * math.pi * np.arange(n) / n
    w = 2 * math.pi * np.arange(n_t // 2 + 1) / t_record
    return DispersionMap(q, w, intensity, peak, float(sample_dt), float(t_record), n_t,
                         window=window, params=params, metadata=dict(metadata or {}))


class XtdftAccumulator:
    r"""The XTDFT of eq. ``XTDFTdef`` summed sample by sample, without storing the record.

    With ``N_t`` known in advance (and so the grid ``w_r = 2 pi r / (N_t dt)`` and the
    window ``W_l``), each sample adds its spatial transform to every kept frequency,

    .. math::

        F(q_k, \omega_r) \mathrel{+}= \frac{W_l\, e^{-2\pi i\, r l / N_t}}{\sqrt{N_t N}}
            \sum_n e^{i q_k n} u_n(t_l), \qquad r = 0 .. N_t/2,

    so memory is the map itself, ``(N_t/2 + 1) x N`` complex numbers, whatever the run
    holds.  Samples are summed in groups aligned to multiples of ``group`` (the partial
    group is part of :meth:`state`), so a stream cut anywhere and resumed gives the same
    numbers.  A group of ``G`` samples from ``l_0`` on adds
    ``e^{-2 pi i r l_0 / N_t} sum_j x_{l_0 + j} e^{-2 pi i r j / N_t}``: the second factor
    is the FFT of the group zero-padded to ``N_t``, so the whole sum costs
    ``N_t / G`` FFTs of length ``N_t`` instead of the ``N_t^2 / 2`` products of the
    direct sum.  It agrees with :func:`xtdft` of the stored samples to round-off.

    Parameters
    ----------
    n_sites, n_samples : int
        Sites N and record samples N_t (samples from ``n_samples`` on are ignored).
    sample_dt : float
    window : {None, "hann"}
    group : int or None
        Samples per group; default ``max(256, N_t / 32)`` (at most 32 FFTs of the whole
        length; the group's samples are the only record held).
    """

    def __init__(self, n_sites: int, n_samples: int, sample_dt: float,
                 window: str | None = None, group: int | None = None):
        if n_sites < 2 or n_samples < 2:
            raise SpectralInputError(f"the XTDFT needs at least 2 sites and 2 samples, got "
                                     f"N = {n_sites}, N_t = {n_samples}")
        self.n_sites, self.n_samples = int(n_sites), int(n_samples)
        self.sample_dt = float(sample_dt)
        self.window = window
        self.weights = _window(window, self.n_samples)
        self.group = int(group) if group is not None else max(256, -(-self.n_samples // 32))
        self.f = np.zeros((self.n_samples // 2 + 1, self.n_sites), dtype=complex)
        self.pending = np.zeros((self.group, self.n_sites))
        self.done = 0  # samples added to f (a multiple of group until the end)
        self.held = 0  # samples in pending

    @property
    def added(self) -> int:
        """Samples taken so far."""
        return self.done + self.held

    def add(self, first: int, u_rows: np.ndarray) -> None:
        """Take samples ``first, first + 1, ...`` (``first`` must be :attr:`added`)."""
        u_rows = np.asarray(u_rows, dtype=np.float64)
        if first != self.added:
            raise ValueError(f"samples must come in order: expected sample {self.added}, "
                             f"got {first}")
        u_rows = u_rows[:max(0, self.n_samples - first)]
        while u_rows.shape[0]:
            take = min(self.group - self.held, u_rows.shape[0])
            self.pending[self.held:self.held + take] = u_rows[:take]
            self.held += take
            u_rows = u_rows[take:]
            if self.held == self.group or self.added == self.n_samples:
                self._flush()

    def _flush(self) -> None:
        rows = self.pending[:self.held]
        index = np.arange(self.done, self.done + self.held)
        x = rows * self.weights[index, None]
        spatial = np.fft.ifft(x, axis=1) * self.n_sites
        # sum_j spatial_j e^{-2 pi i r j / N_t} for every r: the zero-padded group's FFT
        block = np.fft.fft(spatial, n=self.n_samples, axis=0)[:self.f.shape[0]]
        r = np.arange(self.f.shape[0])
        # the group's start: exact phase, (r l_0) mod N_t in integers before the division
        start = np.exp(-2j * np.pi * ((r * self.done) % self.n_samples) / self.n_samples)
        self.f += start[:, None] * block
        self.done += self.held
        self.held = 0

    def state(self) -> tuple[dict[str, int], dict[str, np.ndarray]]:
        """(attributes, arrays) to resume from (:meth:`restore`)."""
        return ({"xtdft_done": self.done, "xtdft_held": self.held},
                {"xtdft_real": self.f.real, "xtdft_imag": self.f.imag,
                 "xtdft_pending": self.pending[:self.held]})

    def restore(self, attrs: dict[str, Any], arrays: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`state`."""
        self.done, self.held = int(attrs["xtdft_done"]), int(attrs["xtdft_held"])
        self.f = np.asarray(arrays["xtdft_real"]) + 1j * np.asarray(arrays["xtdft_imag"])
        self.pending[:self.held] = arrays["xtdft_pending"]

    def result(self, *, params: LatticeParams | None = None, w_max: float | None = None,
               longest_period: float | None = None, metadata: dict | None = None
               ) -> DispersionMap:
        """The map (the checks and normalization of :func:`xtdft`)."""
        if self.added != self.n_samples:
            raise SpectralInputError(f"the XTDFT took {self.added} of its {self.n_samples} "
                                     "samples; the run ended early")
        check_sampling(self.sample_dt, self.n_samples, params=params, w_max=w_max,
                       longest_period=longest_period)
        f = self.f / math.sqrt(self.n_samples * self.n_sites)
        if not np.all(np.isfinite(f)):
            raise SpectralInputError("the accumulated XTDFT is not finite; the run blew up - "
                                     "rerun with a smaller dt")
        return _dispersion_map(f, self.sample_dt, self.n_samples, self.window, params,
                               metadata)


def site_summed_spectrum(u_samples: Any, sample_dt: float, *, params: LatticeParams | None = None,
                         w_max: float | None = None, longest_period: float | None = None,
                         window: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Fourier intensities in time added over all sites (paper Fig. ``O_wdiv20_fft``, bottom).

    .. math::

        S(\\omega_r) = \\frac{1}{N_t} \\sum_n
                       \\Big| \\sum_l e^{-i \\omega_r t_l} u_n(t_l) \\Big|^2
                    = \\sum_k |F(q_k, \\omega_r)|^2 \\quad \\text{(Parseval over sites)}.

    Returns ``(w, S)`` on the kept half ``0 <= w <= pi / sample_dt`` (not normalized).
    Same checks and errors as :func:`xtdft`.
    """
    u = _as_samples(u_samples)
    n_t, n = u.shape
    check_sampling(sample_dt, n_t, params=params, w_max=w_max, longest_period=longest_period)
    x = u * _window(window, n_t)[:, None]
    spec = np.fft.rfft(x, axis=0)
    power = (np.abs(spec) ** 2).sum(axis=1) / n_t
    w = 2 * math.pi * np.arange(power.size) / (n_t * sample_dt)
    return w, power


# -- agreement with theoretical bands -----------------------------------------------------------
@dataclass(frozen=True)
class BandAgreement:
    """Share of the XTDFT weight near a set of curves w(q), with a shifted control.

    Attributes
    ----------
    fraction : float
        Weight within ``width_bins`` frequency bins of any curve / total weight (in the window).
    control_fraction : float
        The same for the curves shifted by ``control_shift``.
    width_bins : float
    control_shift : float
    w_range : tuple or None
        Window of frequencies over which the weights are added.
    n_curves : int
    coverage : float
        Share of the (q, w) bins of the window counted as "near a curve".  Intensity
        spread evenly would give ``fraction = coverage``; when it approaches 1 (replicas
        closer than ~2 (2 width_bins + 1) bins) the metric cannot discriminate - record
        longer.
    """

    fraction: float
    control_fraction: float
    width_bins: float
    control_shift: float
    w_range: tuple[float, float] | None
    n_curves: int
    coverage: float = math.nan

    @property
    def contrast(self) -> float:
        """fraction / control_fraction (inf when the control holds no weight)."""
        return math.inf if self.control_fraction == 0 else self.fraction / self.control_fraction

    def summary(self) -> dict[str, Any]:
        return {"band_weight_fraction": self.fraction,
                "control_weight_fraction": self.control_fraction,
                "contrast": self.contrast, "width_bins": self.width_bins,
                "control_shift": self.control_shift, "n_curves": self.n_curves,
                "coverage": self.coverage,
                "w_range": list(self.w_range) if self.w_range is not None else None}


def curves_on_grid(curves: Curves, q: np.ndarray) -> np.ndarray:
    """Curves as an array (n_curves, len(q)).

    ``curves`` may be a callable ``q -> w``, one array of shape (len(q),), an array
    (n_curves, len(q)), a mapping (e.g. ``{m: w_m(q)}``) or a sequence of such arrays.
    NaN marks a q where a curve is absent.
    """
    if callable(curves):
        rows = [curves(q)]
    elif isinstance(curves, Mapping):
        rows = list(curves.values())
    else:
        try:
            arr = np.asarray(curves, dtype=float)
        except (TypeError, ValueError) as exc:
            raise SpectralInputError(f"curves must be arrays of shape (len(q),): {exc}") from exc
        rows = [arr] if arr.ndim <= 1 else list(arr)
    out = np.vstack([np.broadcast_to(np.asarray(r, dtype=float), q.shape) for r in rows])
    if out.shape[1] != q.size:
        raise SpectralInputError(
            f"each curve needs one frequency per q of the map ({q.size}), got {out.shape[1]}; "
            "evaluate the bands on DispersionMap.q")
    return out


def _fold(curves: np.ndarray) -> np.ndarray:
    """Curves in the kept half: w(q) >= 0 as is, w(q) < 0 moved to (-q, -w(q))."""
    n = curves.shape[1]
    minus_q = (-np.arange(n)) % n
    positive = np.where(curves >= 0, curves, np.nan)
    mirrored = np.where(curves[:, minus_q] < 0, -curves[:, minus_q], np.nan)
    return np.vstack([positive, mirrored])


def _near_mask(w: np.ndarray, curves: np.ndarray, half_width: float) -> np.ndarray:
    """(R, N) mask of bins within ``half_width`` of any curve."""
    mask = np.zeros((w.size, curves.shape[1]), dtype=bool)
    for c in curves:
        with np.errstate(invalid="ignore"):
            mask |= np.abs(w[:, None] - c[None, :]) <= half_width
    return mask


def _default_control_shift(curves: np.ndarray, resolution: float, width_bins: float) -> float:
    floor = 5 * (2 * width_bins + 1) * resolution
    if curves.shape[0] < 2:
        return floor
    ordered = np.sort(curves, axis=0)
    gaps = np.diff(ordered, axis=0)
    gaps = gaps[np.isfinite(gaps) & (gaps > 2 * (2 * width_bins + 1) * resolution)]
    if gaps.size == 0:
        return floor
    return 0.5 * float(np.median(gaps))


def band_agreement(dmap: DispersionMap, curves: Curves, *, width_bins: float = 2.0,
                   w_range: tuple[float, float] | None = None,
                   control_shift: float | None = None) -> BandAgreement:
    """Fraction of XTDFT weight within ``width_bins`` frequency bins of the curves.

    .. math::

        f = \\frac{\\sum_{(q_k, w_r):\\ \\min_c |w_r - w_c(q_k)| \\le b\\, dw} I(q_k, w_r)}
                 {\\sum_{(q_k, w_r)} I(q_k, w_r)},  \\qquad dw = 2\\pi / t_{record},

    sums over ``w_r`` in ``w_range``.  Curves with ``w < 0`` are folded to ``(-q, -w)``.
    The control is the same sum for the curves shifted by ``control_shift`` (default:
    half the median gap between neighbouring curves when there are several curves, else
    ``5 (2 b + 1) dw``); a real agreement has ``fraction`` well above it.
    """
    if not width_bins > 0:
        raise SpectralInputError(f"width_bins must be > 0, got {width_bins}")
    grid = curves_on_grid(curves, dmap.q)
    if control_shift is None:
        control_shift = _default_control_shift(grid, dmap.resolution, width_bins)
    rows = dmap.window_mask(w_range)
    if not rows.any():
        raise SpectralInputError(f"w_range {w_range} contains no frequency of the map")
    w = dmap.w[rows]
    weights = dmap.intensity[rows]
    total = float(weights.sum())
    if total == 0:
        raise SpectralInputError("the map holds no weight in the window (all intensities 0)")
    half = width_bins * dmap.resolution
    near = _near_mask(w, _fold(grid), half)
    control = _near_mask(w, _fold(grid + control_shift), half)
    return BandAgreement(float(weights[near].sum() / total), float(weights[control].sum() / total),
                         float(width_bins), float(control_shift),
                         (float(w_range[0]), float(w_range[1])) if w_range is not None
                         else None, grid.shape[0],
                         float(near.mean()))
